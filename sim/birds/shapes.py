"""The Science Birds block set and the sizes of pigs, TNT and birds, in world units.

World units are Science Birds units (docs/level-format.md, section 3): a RectSmall is 0.85 x 0.22.
Sizes marked "ours" are not published for Science Birds and are chosen here.

Every block shape has an *outline* (its outer boundary, used for drawing, overlap
checks and the ground truth) and one or more convex *pieces* (what pymunk simulates).
The two hollow shapes are simulated as a frame of convex bars around their hole;
the hole itself is drawn as a circle. A round shape is a disc, or (``chamfer`` > 0)
a flat-sided one: its collider is its ``width`` x ``height`` box with the corners cut
off ``chamfer`` along each side (an octagon), while it is still drawn as the disc of
``radius`` (half its smaller side) - the way Science Birds draws round sprites over
polygon colliders. Pigs' bodies are described by the same class (``sim.birds.physics``).

>>> BLOCKS["RectSmall"].width, BLOCKS["RectSmall"].height
(0.85, 0.22)
>>> round(BLOCKS["SquareHole"].area, 4) < round(0.84 * 0.84, 4)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

Point = tuple[float, float]

# ours: the hollow shapes' bar thickness and the drawn hole diameter
_HOLE_BAR = 0.2
_TRIANGLE_LEG = 0.82  # ours: "about 0.82 on a side" (docs/level-format.md, section 3)


@dataclass(frozen=True)
class BlockShape:
    """One Science Birds block type, unrotated, centred on its centre of area box."""

    name: str
    width: float
    height: float
    kind: str  # "rect", "circle" or "triangle"
    hole: float = 0.0  # diameter of the drawn hole, 0 for solid blocks
    apex: float = -1.0  # triangles: x of the top corner in half-widths (-1: over the base's left end, 0: its middle)
    chamfer: float = 0.0  # round shapes: 0 a disc, else the corner cut of the flat-sided collider

    @property
    def radius(self) -> float:
        """Radius of a round shape as drawn (0 for the others)."""
        return min(self.width, self.height) / 2 if self.kind == "circle" else 0.0

    def outline(self) -> tuple[Point, ...]:
        """Outer boundary, counter-clockwise, in body coordinates (empty for discs)."""
        w, h = self.width / 2, self.height / 2
        if self.kind == "rect":
            return ((-w, -h), (w, -h), (w, h), (-w, h))
        if self.kind == "triangle":
            # apex -1: a right triangle, the right angle bottom-left; apex 0: isosceles, apex on top
            return ((-w, -h), (w, -h), (self.apex * w, h))
        if self.chamfer:
            c = self.chamfer
            return (
                (-w + c, -h),
                (w - c, -h),
                (w, -h + c),
                (w, h - c),
                (w - c, h),
                (-w + c, h),
                (-w, h - c),
                (-w, -h + c),
            )
        return ()

    def pieces(self) -> tuple[tuple[Point, ...], ...]:
        """Convex polygons pymunk simulates (empty for circles)."""
        if self.kind == "rect" and self.hole:
            w, h, t = self.width / 2, self.height / 2, _HOLE_BAR
            return (
                ((-w, -h), (w, -h), (w, -h + t), (-w, -h + t)),  # bottom bar
                ((-w, h - t), (w, h - t), (w, h), (-w, h)),  # top bar
                ((-w, -h + t), (-w + t, -h + t), (-w + t, h - t), (-w, h - t)),  # left
                ((w - t, -h + t), (w, -h + t), (w, h - t), (w - t, h - t)),  # right
            )
        if self.kind == "circle" and not self.chamfer:
            return ()
        return (self.outline(),)

    @property
    def area(self) -> float:
        """Simulated area (world units squared): what the mass is computed from."""
        if self.kind == "circle" and not self.chamfer:
            return math.pi * self.radius**2
        return sum(polygon_area(p) for p in self.pieces())


def polygon_area(vertices: tuple[Point, ...]) -> float:
    """Absolute area of a simple polygon (shoelace formula)."""
    n = len(vertices)
    s = 0.0
    for i in range(n):
        x0, y0 = vertices[i]
        x1, y1 = vertices[(i + 1) % n]
        s += x0 * y1 - x1 * y0
    return abs(s) / 2


def transform(vertices: tuple[Point, ...], x: float, y: float, angle: float) -> tuple[Point, ...]:
    """Rotate body-frame vertices by ``angle`` (radians, counter-clockwise) and move them to (x, y)."""
    c, s = math.cos(angle), math.sin(angle)
    return tuple((x + c * vx - s * vy, y + s * vx + c * vy) for vx, vy in vertices)


def _shapes(*shapes: BlockShape) -> dict[str, BlockShape]:
    return {s.name: s for s in shapes}


#: The Science Birds sizes of docs/level-format.md, section 3; Circle, CircleSmall and the triangles are ours.
BLOCKS: dict[str, BlockShape] = _shapes(
    BlockShape("SquareHole", 0.84, 0.84, "rect", hole=0.84 - 2 * _HOLE_BAR),
    BlockShape("RectFat", 0.85, 0.43, "rect"),
    BlockShape("SquareSmall", 0.43, 0.43, "rect"),
    BlockShape("SquareTiny", 0.22, 0.22, "rect"),
    BlockShape("RectTiny", 0.43, 0.22, "rect"),
    BlockShape("RectSmall", 0.85, 0.22, "rect"),
    BlockShape("RectMedium", 1.68, 0.22, "rect"),
    BlockShape("RectBig", 2.06, 0.22, "rect"),
    BlockShape("Circle", 0.80, 0.80, "circle"),
    BlockShape("CircleSmall", 0.45, 0.45, "circle"),
    BlockShape("Triangle", _TRIANGLE_LEG, _TRIANGLE_LEG, "triangle"),
    BlockShape("TriangleHole", _TRIANGLE_LEG, _TRIANGLE_LEG, "triangle", hole=0.24),
)

#: Pig radii by size (ours; public generators give "BasicSmall about 0.5 across").
PIG_RADIUS: dict[str, float] = {"small": 0.25, "medium": 0.35, "big": 0.48}

#: Science Birds pig type names and our sizes.
SB_PIGS: dict[str, str] = {"BasicSmall": "small", "BasicMedium": "medium", "BasicBig": "big"}

#: TNT crate side (ours).
TNT_SIZE = 0.55

#: Bird radii (ours), in shot order names used on the wire and in level files.
BIRD_RADIUS: dict[str, float] = {"red": 0.22, "blue": 0.15, "yellow": 0.25, "black": 0.27, "white": 0.30}

#: Science Birds bird type names and ours.
SB_BIRDS: dict[str, str] = {
    "BirdRed": "red",
    "BirdBlue": "blue",
    "BirdYellow": "yellow",
    "BirdBlack": "black",
    "BirdWhite": "white",
}

#: The white bird's egg radius (ours).
EGG_RADIUS = 0.14
