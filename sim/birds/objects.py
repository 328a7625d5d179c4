"""Ground truth: the objects of a level or a running world, as plain values.

This is what the renderer draws, what the server's symbolic mode reports and what
tests and benchmarks compare vision against. Never an input to an agent that claims
to play from pixels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from arena.sim.birds.level import Level
from arena.sim.birds.physics import ARENA, PHYSICS
from arena.sim.birds.shapes import BIRD_RADIUS, EGG_RADIUS, TNT_SIZE, transform

Point = tuple[float, float]

KINDS = ("block", "pig", "tnt", "bird", "egg", "hill", "platform")


@dataclass(frozen=True)
class GameObject:
    """One object in world units.

    ``kind`` is one of KINDS; ``type`` is the material of a block (wood / ice / stone),
    the size of a pig, the colour of a bird, "" otherwise; ``shape`` is the Science
    Birds block shape for blocks and the kind for the others. Discs have a
    ``radius`` and no vertices; polygons have their world ``vertices`` (outline,
    counter-clockwise); a flat-sided round body (``sim.birds.physics``) has both: the
    radius it is drawn with and its collider's vertices. ``hole`` is the diameter of
    a hollow block's hole.
    """

    id: int
    kind: str
    type: str
    shape: str
    x: float
    y: float
    angle: float = 0.0
    radius: float = 0.0
    vertices: tuple[Point, ...] = ()
    hole: float = 0.0

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the collider in world units."""
        if not self.vertices:
            r = self.radius
            return (self.x - r, self.y - r, self.x + r, self.y + r)
        xs = [v[0] for v in self.vertices]
        ys = [v[1] for v in self.vertices]
        return (min(xs), min(ys), max(xs), max(ys))

    @property
    def hole_centre(self) -> Point:
        """Where the hole of a hollow block is drawn: the centroid of its outline."""
        n = len(self.vertices)
        return (sum(v[0] for v in self.vertices) / n, sum(v[1] for v in self.vertices) / n)


def block_object(
    oid: int, shape: str, material: str, x: float, y: float, angle: float, physics: str = ARENA
) -> GameObject:
    """A block of ``shape`` as the ``physics`` profile builds it."""
    s = PHYSICS[physics].blocks[shape]
    return GameObject(oid, "block", material, shape, x, y, angle, s.radius, transform(s.outline(), x, y, angle), s.hole)


def pig_object(oid: int, size: str, x: float, y: float, angle: float = 0.0, physics: str = ARENA) -> GameObject:
    """A pig of ``size`` as the ``physics`` profile builds it."""
    s = PHYSICS[physics].pigs[size]
    return GameObject(oid, "pig", size, "pig", x, y, angle, s.radius, transform(s.outline(), x, y, angle))


def tnt_object(oid: int, x: float, y: float, angle: float) -> GameObject:
    h = TNT_SIZE / 2
    return GameObject(
        oid, "tnt", "", "tnt", x, y, angle, 0.0, transform(((-h, -h), (h, -h), (h, h), (-h, h)), x, y, angle)
    )


def bird_object(oid: int, bird: str, x: float, y: float, angle: float = 0.0) -> GameObject:
    return GameObject(oid, "bird", bird, "bird", x, y, angle, BIRD_RADIUS[bird])


def egg_object(oid: int, x: float, y: float) -> GameObject:
    return GameObject(oid, "egg", "", "egg", x, y, 0.0, EGG_RADIUS)


def terrain_objects(level: Level) -> list[GameObject]:
    """Hills and platforms (static), ids -1, -2, ... so they never clash with bodies."""
    out = []
    for i, h in enumerate(level.hills):
        cx = sum(v[0] for v in h.vertices) / len(h.vertices)
        cy = sum(v[1] for v in h.vertices) / len(h.vertices)
        out.append(GameObject(-1 - i, "hill", "", "hill", cx, cy, 0.0, 0.0, tuple(h.vertices)))
    for i, p in enumerate(level.platforms):
        a = math.radians(p.rotation)
        hw, hh = p.width / 2, p.height / 2
        out.append(
            GameObject(
                -1 - len(level.hills) - i,
                "platform",
                "",
                "platform",
                p.x,
                p.y,
                a,
                0.0,
                transform(((-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)), p.x, p.y, a),
            )
        )
    return out


def level_objects(level: Level) -> list[GameObject]:
    """The movable objects of a level at the start, ids 0.. in file order: blocks, pigs, TNT."""
    out: list[GameObject] = []
    for b in level.blocks:
        out.append(block_object(len(out), b.shape, b.material, b.x, b.y, math.radians(b.rotation), level.physics))
    for p in level.pigs:
        out.append(pig_object(len(out), p.size, p.x, p.y, math.radians(p.rotation), level.physics))
    for t in level.tnt:
        out.append(tnt_object(len(out), t.x, t.y, math.radians(t.rotation)))
    return out
