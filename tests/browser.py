"""Headless Chromium for the tests that open our pages in a real browser: the distribution's
``chromium`` and ``chromium-driver`` (Debian's packages; .ci/run installs them), driven by
Selenium with that driver given explicitly, so that Selenium Manager never downloads one.
Without them the tests skip with one line that says how to install them."""

from __future__ import annotations

import base64
import io
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
except ImportError:  # a checkout installed without the test extra: the browser tests skip
    webdriver = None

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
INSTALL = (
    "no headless Chromium: the browser tests need Debian's packages (apt-get install chromium chromium-driver) "
    "and selenium (pip install -e '.[test]')"
)
DOCS_IMAGES = Path(__file__).resolve().parent.parent / "docs" / "images"


def have_chromium() -> bool:
    return webdriver is not None and CHROMIUM.is_file() and CHROMEDRIVER.is_file()


@contextmanager
def chromium(width: int = 1400, height: int = 900) -> Iterator:
    """A headless Chromium (a Selenium driver) with its console log kept; skips the test without one."""
    if not have_chromium():
        pytest.skip(INSTALL)
    os.environ["SE_OFFLINE"] = "true"  # Selenium Manager stays offline: the driver is given
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", f"--window-size={width},{height}"):
        options.add_argument(arg)
    options.add_argument("--force-color-profile=srgb")  # canvas pixels as drawn
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
    driver.set_script_timeout(60)
    try:
        yield driver
    finally:
        driver.quit()


def console_errors(driver) -> list[str]:
    """The page's console errors so far (a JavaScript error, a resource that failed)."""
    return [entry["message"] for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]


def canvas(driver, element_id: str, alpha: bool = False) -> np.ndarray:
    """A canvas's pixels, RGB (``alpha``: RGBA)."""
    url = driver.execute_script(f"return document.getElementById({element_id!r}).toDataURL('image/png')")
    image = Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1])))
    return np.array(image.convert("RGBA" if alpha else "RGB"))


def keep_screenshot(driver, name: str, tmp_path: Path) -> Path:
    """A screenshot of the page; with ARENA_DOCS_SCREENSHOTS=1 it is also saved as
    ``docs/images/NAME`` (how the pictures in docs/tournaments-and-replays.md are made)."""
    path = tmp_path / name
    assert driver.save_screenshot(str(path))
    if os.environ.get("ARENA_DOCS_SCREENSHOTS") == "1":
        shutil.copy(path, DOCS_IMAGES / name)
    return path
