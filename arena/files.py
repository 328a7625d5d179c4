"""The files arena's uses work on: levels and packs, level numbers, PNGs, and the JSON-lines
records and settings that make game records replayable and tournaments and experiments
resumable.

A JSON-lines file here is appended a whole line at a time and forced to disk
(:func:`append_lines`), so a process killed at any moment leaves at most one torn last
line, which :func:`read_lines` drops; a bad line anywhere else is an error that names it.

>>> parse_levels("1,4,7-9")
[1, 4, 7, 8, 9]
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import cv2
import numpy as np

from arena.sim.birds import LEVELS, Level, bundled_packs, load_any

LEVEL_SUFFIXES = (".json", ".xml")


def level_path(ref: str) -> Path:
    """A level file from a path or a bundled ``PACK/NAME``."""
    path = Path(ref)
    if not path.exists() and not path.suffix and (LEVELS / f"{ref}.json").exists():
        return LEVELS / f"{ref}.json"
    return path


def level_paths(refs: list[str]) -> list[Path]:
    """Level files named by pack names, folders, files or ``PACK/NAME`` (in order, no duplicates)."""
    out: list[Path] = []
    for ref in refs:
        folder = Path(ref) if Path(ref).is_dir() else LEVELS / ref if (LEVELS / ref).is_dir() else None
        if folder is not None:
            found = sorted(p for p in folder.iterdir() if p.suffix.lower() in LEVEL_SUFFIXES and p.is_file())
            if not found:
                raise OSError(f"no level files in {ref!r}")
            out += found
        else:
            path = level_path(ref)
            if not path.exists():
                raise OSError(f"no such level, pack or folder: {ref!r} (bundled packs: {', '.join(bundled_packs())})")
            out.append(path)
    return list(dict.fromkeys(out))


def parse_levels(text: str) -> list[int]:
    """Level numbers from "1-21", "3" or "1,4,7-9" (1-based, in order, no duplicates)."""
    out: list[int] = []
    for part in text.split(","):
        numbers = number_range(part, 1, "level")
        out += [n for n in numbers if n not in out]
    return out


def number_range(text: str, lowest: int, what: str) -> range:
    """The numbers ``A-B`` (both included) or ``A`` names, none below ``lowest``; an error
    names ``what`` they count (levels, seeds).

    >>> number_range("0-41", 0, "seed"), number_range(" 7", 1, "level")
    (range(0, 42), range(7, 8))
    """
    lo, sep, hi = text.strip().partition("-")
    try:
        first, last = int(lo), int(hi) if sep else int(lo)
    except ValueError:
        raise ValueError(f"{text.strip()!r} is not a {what} number or a range like 7-9") from None
    if first < lowest or last < first:
        raise ValueError(f"{text.strip()!r} is not a range of {what}s from {lowest} up")
    return range(first, last + 1)


def load_level(ref: str) -> Level:
    """A level from a file path (JSON or Science Birds XML) or a bundled ``PACK/NAME``."""
    return load_any(level_path(ref))


def write_png(path: str | Path, image: np.ndarray) -> None:
    """Write an RGB image (numpy, H x W x 3) as PNG, creating the folder."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), cv2.cvtColor(image, cv2.COLOR_RGB2BGR)):
        raise OSError(f"cannot write {path}")


def read_image(path: str | Path) -> np.ndarray:
    """An image file as (h, w, 3) uint8 RGB; OSError if it cannot be read."""
    bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if bgr is None:
        raise OSError(f"cannot read an image from {path}")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def keep_settings(stored: Path, settings: dict, what: str, retry: str) -> None:
    """Write ``settings`` to ``stored``, or check them against the ones an earlier invocation
    wrote there: a ValueError naming the keys that differ (``what``: the folder's kind,
    ``retry``: how to re-run it)."""
    if stored.exists():
        old = json.loads(stored.read_text(encoding="utf-8"))
        if old != settings:
            differ = sorted(k for k in settings.keys() | old.keys() if settings.get(k) != old.get(k))
            raise ValueError(
                f"{stored.parent} holds a {what} with other settings ({', '.join(differ)} differ): "
                f"re-run it with {retry} or choose another -o DIR"
            )
    else:
        stored.parent.mkdir(parents=True, exist_ok=True)
        stored.write_text(json.dumps(settings, indent=1) + "\n", encoding="utf-8")


def append_lines(path: Path, lines: list[dict]) -> None:
    """JSON lines in one append, on disk (fsync) before the caller reports them done."""
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, "".join(json.dumps(line) + "\n" for line in lines).encode())
        os.fsync(fd)
    finally:
        os.close(fd)


def rewrite_lines(path: Path, lines: list[dict]) -> None:
    """Replace ``path`` by ``lines`` atomically (a record without its torn or partial lines)."""
    tmp = path.with_suffix(".tmp")
    tmp.write_text("".join(json.dumps(line) + "\n" for line in lines), encoding="utf-8")
    os.replace(tmp, path)


def read_lines(path: str | Path) -> list[dict]:
    """The JSON lines of ``path``; a torn last line (a killed writer) is dropped, a bad line
    elsewhere is an error naming ``path:line``."""
    lines = []
    rows = Path(path).read_text(encoding="utf-8").splitlines()
    for number, row in enumerate(rows, 1):
        try:
            lines.append(json.loads(row))
        except json.JSONDecodeError:
            if number == len(rows):
                break
            raise ValueError(f"{path}:{number}: not a JSON line") from None
    return lines


def resume_lines(path: Path) -> list[dict]:
    """The complete lines of a record being resumed; a torn last line is cut off the file too,
    so that the next append starts on a line of its own."""
    lines = read_lines(path)
    if not path.read_bytes().endswith(b"\n") and path.stat().st_size:
        rewrite_lines(path, lines)
    return lines
