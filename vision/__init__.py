"""Vision: from an 840 x 480 screenshot to a :class:`Scene` of typed objects.

>>> from arena.vision import segment
>>> import numpy as np
>>> segment(np.zeros((480, 840, 3), np.uint8)).empty
True

The names below load on first use, so ``from vision import palette`` (the renderer's
import) stays light.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "segment": "arena.vision.segmentation",
    "ABType": "arena.vision.scene",
    "Scene": "arena.vision.scene",
    "SceneObject": "arena.vision.scene",
    "Shape": "arena.vision.scene",
    "Sling": "arena.vision.scene",
    "mbr_sling_box": "arena.vision.sling_geometry",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'vision' has no attribute {name!r}")
