"""The sling's geometry as the original AIBIRDS vision (MBR) measures it, in one place.

Vision measures it in a screenshot (``vision.sling``); the simulator's camera draws the
sling so that an original agent measures exactly the same (``sim.birds.camera``); the
planner works in its units (``vision.planner_model``). In screenshot pixels, origin
top-left, y down:

- the sling box: the post's flood-fill box, enlarged (:func:`mbr_sling_box`);
- the scene scale ``s = width + height`` of the box (docs/vision.md, section 5, :func:`scale`);
- the reference point, where the bird sits and leaves from,
  ``((int)(x + 0.5 w), (int)(y + 0.65 w))``: both offsets use the width, and the
  planner returns a ``java.awt.Point`` (docs/vision.md, section 5, :func:`reference_point`).

>>> box = mbr_sling_box((114, 396, 12, 44))
>>> box, scale(box), reference_point(box)
((113, 382, 12, 57), 69, (119, 389))
"""

from __future__ import annotations

Box = tuple[int, int, int, int]  # x, y, width, height (pixels), like java.awt.Rectangle


def mbr_sling_box(drawn: Box) -> Box:
    """The box the MBR vision reports for a drawn post ``(x, y, W0, H0)``.

    Its flood fill grows a java.awt.Rectangle point by point, so the box spans
    ``w = W0 - 1`` by ``h = H0 - 1``; the union with the enlarged rectangle
    ``(x - w/10, y - h/3, w/10*12, h/3*4)`` (integer division; the vision contract's
    "x - w/10, y - h/3, 1.2 w, 4 h/3") is reported.
    """
    x, y, w0, h0 = drawn
    w, h = w0 - 1, h0 - 1
    ex, ey, ew, eh = x - w // 10, y - h // 3, w // 10 * 12, h // 3 * 4
    x1, y1 = min(x, ex), min(y, ey)
    return (x1, y1, max(x + w, ex + ew) - x1, max(y + h, ey + eh) - y1)


def scale(box: Box) -> int:
    """The planner's scene scale ``s`` = width + height of the sling box (docs/vision.md, section 5)."""
    return box[2] + box[3]


def reference_point(box: Box) -> tuple[int, int]:
    """``((int)(x + 0.5 w), (int)(y + 0.65 w))`` of the sling box (docs/vision.md, section 5)."""
    x, y, w, _ = box
    return (int(x + 0.5 * w), int(y + 0.65 * w))


# BamBirds' newer sling detector (dwolter/BamBirds, vision/VisionSling.java) reports the real
# sling's box: its height is 201/65 of its width (common/database/ScreenScale.java, SLINGSHOT),
# and its pivot, where the bird leaves from, (x + 0.56 w, y + 0.54 w) (common/objects/ab/Slingshot.java).
BAMBIRDS_RATIO = 201 / 65
BAMBIRDS_PIVOT = (0.56, 0.54)


def bambirds_box(box: Box) -> Box:
    """The box that BamBirds' newer detector should report for the sling of MBR box ``box``:
    with the real sling's proportions, its scale (w + h) the MBR scale's and its pivot on the
    reference point's pixel centre, to the pixel (docs/vision.md, section 10).

    >>> bambirds_box((113, 382, 12, 57)), bambirds_pivot(bambirds_box((113, 382, 12, 57)))
    ((110, 380, 17, 53), (119.52, 389.18))
    """
    rx, ry = reference_point(box)
    w = round(scale(box) / (1 + BAMBIRDS_RATIO))
    x = round(rx + 0.5 - BAMBIRDS_PIVOT[0] * w)
    y = round(ry + 0.5 - BAMBIRDS_PIVOT[1] * w)
    return (x, y, w, round(BAMBIRDS_RATIO * w))


def bambirds_pivot(box: Box) -> tuple[float, float]:
    """BamBirds' pivot of its sling box ``box``."""
    x, y, w, _ = box
    return (round(x + BAMBIRDS_PIVOT[0] * w, 2), round(y + BAMBIRDS_PIVOT[1] * w, 2))
