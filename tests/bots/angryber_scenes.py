"""Hand-built scenes for the AngryBER tests, in screen pixels (y down, the ground at 440),
with the bundled levels' sling (scale 69, reference point (119, 389)).

``table_7_1()`` is a layout of our own that has the tree of the thesis' Fig. 7.3 as its
Table 7.1 describes it: 16 nodes over 9 levels, of the listed types and with the listed
areas (x1; the pig's area 14 px^2 gives its x1 = 140), and the parents that its x3 column
implies (each x3 is the sum over the parents p of x1(p) + x3(p)):

    level 9  s91 wood 78                       (roof)
    level 8  s81 stone 156       under s91
    level 7  s71 wood 182        under s81
    level 6  s61 pig             under s71
    level 5  s51 wood 318, s53 wood 318 under s71; s52 wood 72 under the pig s61
    level 4  s41 wood 371        under s51, s52, s53
    level 3  s31 wood 156        under s41
    level 2  s21 ice 156, s22 ice 130 under s31
    level 1  s11 wood 78 (roof), s12 wood 318 under s41, s13 wood 188 under s21 and s22,
             s14 wood 318 under s41, s15 wood 78 (roof)

The posts s12 and s14 are each two stacked halves and the plank s41 two planks end to
end, so the complete tree has 19 nodes and the reduction must merge them.
"""

from __future__ import annotations

import math

from arena.vision.scene import ABType, SceneObject, Shape, Sling

SLING = Sling((113, 382, 12, 57))
GROUND = 440
W, I, S = ABType.WOOD, ABType.ICE, ABType.STONE


def box(kind: ABType, x0: float, y0: float, x1: float, y1: float) -> SceneObject:
    """An axis-aligned block with the extent (x0, y0, x1, y1)."""
    return SceneObject(kind, Shape.RECT, ((x0 + x1) / 2, (y0 + y1) / 2), (x1 - x0, y1 - y0))


def ball(kind: ABType, x: float, y: float, radius: float) -> SceneObject:
    """A pig or a rolling block centred at (x, y)."""
    return SceneObject(kind, Shape.CIRCLE, (x, y), (2 * radius, 2 * radius), radius=radius)


def hill(*vertices: tuple[float, float]) -> SceneObject:
    xs, ys = [v[0] for v in vertices], [v[1] for v in vertices]
    return SceneObject(
        ABType.HILL,
        Shape.POLY,
        ((min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2),
        (max(xs) - min(xs), max(ys) - min(ys)),
        vertices=tuple(vertices),
    )


def bird(colour: str, radius: float = 6.0) -> SceneObject:
    kind = {"red": ABType.RED_BIRD, "white": ABType.WHITE_BIRD}[colour]
    return ball(kind, *SLING.reference_point, radius)


PIG_RADIUS_71 = math.sqrt(14 / math.pi)  # area 14 px^2: x1 = 140
X = 450.1  # the structure's axis


def table_7_1() -> dict[str, list[SceneObject]]:
    """The objects of each node of the Table 7.1 layout, by the node's name."""
    return {
        "s11": [box(W, 390, 427, 396, 440)],
        "s12": [box(W, 413, 413.5, 419, 440), box(W, 413, 387, 419, 413.5)],
        "s13": [box(W, 426.6, 436, 473.6, 440)],
        "s14": [box(W, 481.2, 413.5, 487.2, 440), box(W, 481.2, 387, 487.2, 413.5)],
        "s15": [box(W, 504.2, 427, 510.2, 440)],
        "s21": [box(I, 435.1, 423, 447.1, 436)],
        "s22": [box(I, 453.1, 423, 463.1, 436)],
        "s31": [box(W, 437.1, 417, 463.1, 423)],
        "s41": [box(W, 413, 382, 450.1, 387), box(W, 450.1, 382, 487.2, 387)],
        "s51": [box(W, 437.1, 329, 443.1, 382)],
        "s52": [box(W, 447.1, 370, 453.1, 382)],
        "s53": [box(W, 457.1, 329, 463.1, 382)],
        "s61": [ball(ABType.PIG, X, 370 - PIG_RADIUS_71, PIG_RADIUS_71)],
        "s71": [box(W, 437.1, 322, 463.1, 329)],
        "s81": [box(S, 444.1, 309, 456.1, 322)],
        "s91": [box(W, 447.1, 296, 453.1, 309)],
    }


# Table 7.1 of the thesis: node -> (level, type, x1, x2, x3, x4)
TABLE_7_1 = {
    "s11": (1, "wood", 78, 0.818, 0, 0),
    "s12": (1, "wood", 318, 0.501, 2467, 0.65),
    "s13": (1, "wood", 188, 0.660, 5532, 0.64),
    "s14": (1, "wood", 318, 0.501, 2467, 0.645),
    "s15": (1, "wood", 78, 0.818, 0, 0),
    "s21": (2, "ice", 156, 0.504, 2623, 0.61),
    "s22": (2, "ice", 130, 0.504, 2623, 0.61),
    "s31": (3, "wood", 156, 0.341, 2467, 0.48),
    "s41": (4, "wood", 371, 0.151, 2096, 0.385),
    "s51": (5, "wood", 318, 0.164, 416, 0.36),
    "s52": (5, "wood", 72, 0.082, 556, 0.35),
    "s53": (5, "wood", 318, 0.198, 416, 0.36),
    "s61": (6, "pig", 140, 0.170, 416, 0.32),
    "s71": (7, "wood", 182, 0.431, 234, 0.1),
    "s81": (8, "stone", 156, 0.521, 78, 0.065),
    "s91": (9, "wood", 78, 0.651, 0, 0),
}
FEASIBLE_7_1 = {"s11", "s12", "s41", "s51", "s61", "s71", "s81", "s91"}  # Fig. 7.7
