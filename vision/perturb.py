"""Image perturbations vision must survive: JPEG, noise, blur, brightness.

Each takes and returns an (h, w, 3) uint8 RGB frame and is deterministic for a seed.

>>> import numpy as np
>>> frame = np.full((48, 84, 3), 128, np.uint8)
>>> [PERTURBATIONS[name](frame, 0).shape for name in PERTURBATIONS] == [frame.shape] * len(PERTURBATIONS)
True
"""

from __future__ import annotations

from collections.abc import Callable

import cv2
import numpy as np


def jpeg(img: np.ndarray, quality: int = 60) -> np.ndarray:
    """Encode and decode as JPEG (OpenCV's default 4:2:0 chroma subsampling)."""
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(img, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality])
    decoded = cv2.imdecode(buf, cv2.IMREAD_COLOR) if ok else None
    if decoded is None:
        raise ValueError("JPEG encoding failed")
    return cv2.cvtColor(decoded, cv2.COLOR_BGR2RGB)


def noise(img: np.ndarray, sigma: float = 6.0, seed: int = 0) -> np.ndarray:
    """Add independent Gaussian noise of standard deviation ``sigma`` to every channel."""
    rng = np.random.default_rng(seed)
    return np.clip(img + rng.normal(0.0, sigma, img.shape), 0, 255).round().astype(np.uint8)


def blur(img: np.ndarray, sigma: float = 1.0) -> np.ndarray:
    """A 1-px Gaussian blur: 3 x 3 kernel, standard deviation ``sigma`` px."""
    return cv2.GaussianBlur(img, (3, 3), sigma)


def brightness(img: np.ndarray, factor: float) -> np.ndarray:
    """Scale every channel by ``factor`` (0.9 / 1.1 for -+10 %), clipped to 0..255."""
    return cv2.convertScaleAbs(img, alpha=factor)


PERTURBATIONS: dict[str, Callable[[np.ndarray, int], np.ndarray]] = {
    "jpeg60": lambda img, seed: jpeg(img, 60),
    "noise6": lambda img, seed: noise(img, 6.0, seed),
    "blur1": lambda img, seed: blur(img, 1.0),
    "bright+10": lambda img, seed: brightness(img, 1.1),
    "bright-10": lambda img, seed: brightness(img, 0.9),
}
