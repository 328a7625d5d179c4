"""Drawing a Scene over its screenshot, for debugging (``arena vision IMAGE --draw OUT.png``).

Outlines in a colour per kind (blocks by material), the sling's MBR box and reference
point, the ground line, the trajectory dots, and a short label at each object.

>>> import numpy as np
>>> from arena.vision.scene import Scene
>>> draw(np.zeros((48, 84, 3), np.uint8), Scene()).shape
(48, 84, 3)
"""

from __future__ import annotations

import cv2
import numpy as np

from arena.vision.scene import Scene, SceneObject

COLOURS = {  # RGB of each kind of object in a drawing
    "wood": (255, 0, 255),
    "ice": (0, 0, 255),
    "stone": (255, 255, 0),
    "pig": (255, 0, 0),
    "tnt": (0, 255, 0),
    "bird": (255, 128, 0),
    "hill": (255, 255, 255),
}
_LABEL = {"wood": "W", "ice": "I", "stone": "S", "pig": "P", "tnt": "T", "hill": "H"}


def draw(image: np.ndarray, scene: Scene, labels: bool = True) -> np.ndarray:
    """A copy of ``image`` (RGB) with ``scene`` drawn over it."""
    out = np.ascontiguousarray(image[..., :3]).copy()
    if scene.ground is not None:
        cv2.line(out, (0, scene.ground), (out.shape[1] - 1, scene.ground), (255, 255, 255), 1)
    for o in scene.hills:
        _outline(out, o, COLOURS["hill"], labels)
    for o in scene.objects:
        _outline(out, o, COLOURS[o.material or o.kind], labels)
    for b in scene.birds:
        _outline(out, b, COLOURS["bird"], labels, b.colour[:2])
    for x, y in scene.trajectory:
        cv2.circle(out, (round(x), round(y)), 2, (255, 0, 0), 1)
    if scene.sling is not None:
        x, y, w, h = scene.sling.bbox
        cv2.rectangle(out, (x, y), (x + w, y + h), (0, 255, 0), 1)
        cv2.drawMarker(out, scene.sling.reference_point, (255, 0, 0), cv2.MARKER_CROSS, 7, 1)
    return out


def _outline(out: np.ndarray, o: SceneObject, colour: tuple[int, int, int], labels: bool, text: str = "") -> None:
    pts = np.round(np.array(o.outline(24))).astype(np.int32)
    cv2.polylines(out, [pts], True, colour, 1)
    if labels:
        text = text or _LABEL.get(o.material or o.kind, "?") + ("o" if o.hollow else "")
        cx, cy = round(o.centre[0]), round(o.centre[1])
        cv2.putText(out, text, (cx - 3, cy + 3), cv2.FONT_HERSHEY_PLAIN, 0.6, colour, 1, cv2.LINE_AA)
