"""What vision sees in a screenshot: a :class:`Scene` of typed objects, the sling and the terrain.

Plain frozen dataclasses, in screenshot pixels (origin top-left, y down). Type ids are
the ABType ids of the original AIBIRDS vision (docs/vision.md, section 4), so a
scene can be compared with, or handed to, code written for the original framework.
Angles are radians, counter-clockwise as seen on the screen (the world's convention:
y up), like ``sim.birds.objects.GameObject.angle``.

>>> block = SceneObject(ABType.WOOD, Shape.RECT, (100.0, 200.0), (20.0, 8.0), angle=0.0)
>>> block.material, block.bbox, round(block.area)
('wood', (90, 196, 20, 8), 160)
>>> Sling((113, 382, 12, 57)).scale, Sling((113, 382, 12, 57)).reference_point
(69, (119, 389))
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from enum import Enum, IntEnum
from typing import Any

from arena.vision import sling_geometry
from arena.vision.sling_geometry import Box

Point = tuple[float, float]


class ABType(IntEnum):
    """Object types with the ids of the original vision (docs/vision.md, section 4)."""

    UNKNOWN = 0
    GROUND = 1
    HILL = 2
    SLING = 3
    RED_BIRD = 4
    YELLOW_BIRD = 5
    BLUE_BIRD = 6
    BLACK_BIRD = 7
    WHITE_BIRD = 8
    PIG = 9
    ICE = 10
    WOOD = 11
    STONE = 12
    TNT = 18

    @property
    def label(self) -> str:
        """Lower-case domain name: 'wood', 'pig', 'red_bird', ..."""
        return self.name.lower()


MATERIAL_TYPES = {"wood": ABType.WOOD, "ice": ABType.ICE, "stone": ABType.STONE}
BIRD_TYPES = {
    "red": ABType.RED_BIRD,
    "yellow": ABType.YELLOW_BIRD,
    "blue": ABType.BLUE_BIRD,
    "black": ABType.BLACK_BIRD,
    "white": ABType.WHITE_BIRD,
}
_MATERIAL_OF = {v: k for k, v in MATERIAL_TYPES.items()}
_COLOUR_OF = {v: k for k, v in BIRD_TYPES.items()}


class Shape(str, Enum):  # noqa: UP042 (its str() and JSON stay those of a str-valued Enum)
    """Outline kinds of the original real-shape vision: Rect (with angle), Circle, Triangle, Poly."""

    RECT = "rect"
    CIRCLE = "circle"
    TRIANGLE = "triangle"
    POLY = "poly"


@dataclass(frozen=True)
class SceneObject:
    """One object as seen: type, outline and its measures, in screen pixels.

    ``size`` is (width, height) with width >= height for rectangles, the diameter twice
    for circles, the bounding box of the vertices otherwise; ``angle`` is the direction
    of the width side in [0, pi). Circles have a ``radius``; other shapes have their
    outline ``vertices`` (counter-clockwise on screen). ``hollow`` marks a block drawn
    with a hole (SquareHole, TriangleHole).
    """

    type: ABType
    shape: Shape
    centre: Point
    size: tuple[float, float]
    angle: float = 0.0
    radius: float = 0.0
    vertices: tuple[Point, ...] = ()
    hollow: bool = False

    def __post_init__(self) -> None:
        if self.shape is Shape.RECT and not self.vertices:
            object.__setattr__(self, "vertices", rect_vertices(self.centre, self.size, self.angle))

    # -- what it is -------------------------------------------------------------------

    @property
    def kind(self) -> str:
        """'block', 'pig', 'tnt', 'bird', 'hill' or 'unknown'."""
        if self.type in _MATERIAL_OF:
            return "block"
        if self.type in _COLOUR_OF:
            return "bird"
        return {ABType.PIG: "pig", ABType.TNT: "tnt", ABType.HILL: "hill"}.get(self.type, "unknown")

    @property
    def material(self) -> str:
        """'wood', 'ice' or 'stone' for blocks, '' otherwise."""
        return _MATERIAL_OF.get(self.type, "")

    @property
    def colour(self) -> str:
        """A bird's colour ('red', ...), '' otherwise."""
        return _COLOUR_OF.get(self.type, "")

    @property
    def target_class(self) -> str:
        """The thesis' seven target materials (ch. 7.3.4): ice, wood, stone, rolling_wood,
        rolling_stone, pig, tnt ('' for anything else, e.g. birds and hills)."""
        if self.material:
            return f"rolling_{self.material}" if self.shape is Shape.CIRCLE else self.material
        return self.kind if self.kind in ("pig", "tnt") else ""

    # -- measures ---------------------------------------------------------------------

    @property
    def area(self) -> float:
        """Area of the outline (holes included), px^2."""
        if self.shape is Shape.CIRCLE:
            return math.pi * self.radius**2
        return polygon_area(self.vertices)

    @property
    def bbox(self) -> Box:
        """Integer bounding box (x, y, w, h) covering the outline."""
        x0, y0, x1, y1 = self.extent
        ix, iy = math.floor(x0 + 1e-9), math.floor(y0 + 1e-9)
        return (ix, iy, math.ceil(x1 - 1e-9) - ix, math.ceil(y1 - 1e-9) - iy)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the outline, px."""
        if self.shape is Shape.CIRCLE:
            (x, y), r = self.centre, self.radius
            return (x - r, y - r, x + r, y + r)
        xs = [v[0] for v in self.vertices]
        ys = [v[1] for v in self.vertices]
        return (min(xs), min(ys), max(xs), max(ys))

    def outline(self, segments: int = 32) -> tuple[Point, ...]:
        """The outline as a polygon (a circle as a regular ``segments``-gon)."""
        if self.shape is Shape.CIRCLE:
            (x, y), r = self.centre, self.radius
            return tuple(
                (x + r * math.cos(2 * math.pi * k / segments), y - r * math.sin(2 * math.pi * k / segments))
                for k in range(segments)
            )
        return self.vertices

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "type": self.type.label,
            "ab_type": int(self.type),
            "shape": self.shape.value,
            "bbox": list(self.bbox),
            "centre": _r(self.centre),
            "size": _r(self.size),
            "angle": round(self.angle, 4),
            "area": round(self.area, 1),
        }
        if self.shape is Shape.CIRCLE:
            d["radius"] = round(self.radius, 2)
        else:
            d["vertices"] = [_r(v) for v in self.vertices]
        if self.hollow:
            d["hollow"] = True
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> SceneObject:
        return cls(
            ABType(d["ab_type"]),
            Shape(d["shape"]),
            tuple(d["centre"]),
            tuple(d["size"]),
            d.get("angle", 0.0),
            d.get("radius", 0.0),
            tuple(tuple(v) for v in d.get("vertices", ())),
            d.get("hollow", False),
        )


@dataclass(frozen=True)
class Sling:
    """The sling as the original MBR vision reports it (docs/vision.md, section 5).

    ``bbox`` is the enlarged box of the post's flood-fill box
    (:func:`vision.sling_geometry.mbr_sling_box`); ``drawn`` the post as seen (pixels it
    covers).
    """

    bbox: Box
    drawn: Box | None = None

    @property
    def scale(self) -> int:
        """The planner's scene scale (:func:`vision.sling_geometry.scale`)."""
        return sling_geometry.scale(self.bbox)

    @property
    def reference_point(self) -> tuple[int, int]:
        """Where the bird leaves from (:func:`vision.sling_geometry.reference_point`)."""
        return sling_geometry.reference_point(self.bbox)

    def to_dict(self) -> dict[str, Any]:
        return {
            "bbox": list(self.bbox),
            "drawn": list(self.drawn) if self.drawn else None,
            "scale": self.scale,
            "reference_point": list(self.reference_point),
        }


@dataclass(frozen=True)
class Scene:
    """Everything vision found in one screenshot.

    ``objects`` are the blocks, pigs and TNT, left to right; ``hills`` the static
    terrain (hills and platforms) as polygons; ``ground`` the screen y of the ground
    surface (its first row); the birds are split into the one on the sling, the queue
    beside the sling and birds in flight; ``trajectory`` holds the centres of drawn
    trajectory dots. ``reason`` says why the scene is empty or has no sling ('' if fine).
    """

    sling: Sling | None = None
    ground: int | None = None
    hills: tuple[SceneObject, ...] = ()
    objects: tuple[SceneObject, ...] = ()
    sling_bird: SceneObject | None = None
    queue: tuple[SceneObject, ...] = ()
    flying: tuple[SceneObject, ...] = ()
    trajectory: tuple[Point, ...] = ()
    reason: str = ""
    seconds: float = field(default=0.0, compare=False)

    @property
    def empty(self) -> bool:
        return self.sling is None and not self.objects and not self.hills

    @property
    def pigs(self) -> tuple[SceneObject, ...]:
        return tuple(o for o in self.objects if o.type is ABType.PIG)

    @property
    def blocks(self) -> tuple[SceneObject, ...]:
        return tuple(o for o in self.objects if o.kind == "block")

    @property
    def tnt(self) -> tuple[SceneObject, ...]:
        return tuple(o for o in self.objects if o.type is ABType.TNT)

    @property
    def birds(self) -> tuple[SceneObject, ...]:
        """Every bird: the sling bird, the queue, then those in flight."""
        return ((self.sling_bird,) if self.sling_bird else ()) + self.queue + self.flying

    def to_dict(self) -> dict[str, Any]:
        return {
            "reason": self.reason,
            "sling": self.sling.to_dict() if self.sling else None,
            "ground": self.ground,
            "hills": [h.to_dict() for h in self.hills],
            "objects": [o.to_dict() for o in self.objects],
            "sling_bird": self.sling_bird.to_dict() if self.sling_bird else None,
            "queue": [b.to_dict() for b in self.queue],
            "flying": [b.to_dict() for b in self.flying],
            "trajectory": [_r(p) for p in self.trajectory],
        }

    def to_json(self, **kw: Any) -> str:
        return json.dumps(self.to_dict(), **kw)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Scene:
        obj = SceneObject.from_dict
        sling = d.get("sling")
        return cls(
            Sling(tuple(sling["bbox"]), tuple(sling["drawn"]) if sling.get("drawn") else None) if sling else None,
            d.get("ground"),
            tuple(map(obj, d.get("hills", ()))),
            tuple(map(obj, d.get("objects", ()))),
            obj(d["sling_bird"]) if d.get("sling_bird") else None,
            tuple(map(obj, d.get("queue", ()))),
            tuple(map(obj, d.get("flying", ()))),
            tuple(tuple(p) for p in d.get("trajectory", ())),
            d.get("reason", ""),
        )


# --------------------------------------------------------------------------- geometry


def rect_vertices(centre: Point, size: tuple[float, float], angle: float) -> tuple[Point, ...]:
    """Corners of a rotated rectangle (angle ccw, y up), in counter-clockwise order as seen with y up."""
    (cx, cy), (w, h) = centre, size
    c, s = math.cos(angle), math.sin(angle)
    out = []
    for u, v in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)):
        out.append((cx + c * u - s * v, cy - (s * u + c * v)))
    return tuple(out)


def polygon_area(vertices: tuple[Point, ...] | list[Point]) -> float:
    """Absolute area (shoelace)."""
    n = len(vertices)
    return abs(sum(vertices[i - 1][0] * vertices[i][1] - vertices[i][0] * vertices[i - 1][1] for i in range(n))) / 2


def _r(p: tuple[float, ...]) -> list[float]:
    return [round(float(v), 2) for v in p]
