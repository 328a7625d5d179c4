"""Vision: from an 840 x 480 screenshot to a :class:`Scene` of typed objects.

>>> from vision import segment
>>> import numpy as np
>>> segment(np.zeros((480, 840, 3), np.uint8)).empty
True
"""

from vision.scene import ABType, Scene, SceneObject, Shape, Sling, mbr_sling_box
from vision.segmentation import segment

__all__ = ["ABType", "Scene", "SceneObject", "Shape", "Sling", "mbr_sling_box", "segment"]
