"""Angry Birds levels: a validated, immutable description.

Coordinates are world units (Science Birds units), origin at the bottom-left corner
of the world, y up, rotations in degrees counter-clockwise. The ground is the
horizontal line ``y = world.ground``; everything stands on or above it.

A level names the physics profile it is played with (:mod:`sim.birds.physics`):
``"arena"``, ours, for the levels made here, or ``"science-birds"``, Science Birds' body
shapes and friction, which a level imported from a plain Science Birds file gets. A pig
may be turned too: the flat-sided pigs of the ``science-birds`` profile rest turned on
slopes.

A level is read from our JSON format (:mod:`sim.birds.level_json`) or from Science
Birds XML (:mod:`sim.birds.science_birds`), and checked by
:func:`sim.birds.geometry.validate`. Every check raises :class:`LevelError`, which
names the file, the element (``blocks[7].material``) and the problem.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from arena.sim.birds.physics import ARENA
from arena.sim.birds.shapes import BIRD_RADIUS, PIG_RADIUS

MATERIALS = ("wood", "ice", "stone")
PIG_SIZES = tuple(PIG_RADIUS)
BIRDS = tuple(BIRD_RADIUS)


class LevelError(ValueError):
    """A level that cannot be played: names the file, the element and the problem."""

    def __init__(self, source: str, element: str, problem: str):
        self.source, self.element, self.problem = source, element, problem
        super().__init__(f"{source}: {element}: {problem}")


@dataclass(frozen=True)
class World:
    """The rectangle [0, width] x [0, height]; the ground surface is at y = ground."""

    width: float
    height: float
    ground: float


@dataclass(frozen=True)
class Sling:
    """The sling, standing with its foot at (x, y)."""

    x: float
    y: float


@dataclass(frozen=True)
class Hill:
    """Static terrain: a simple polygon (world vertices, either orientation)."""

    vertices: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Platform:
    """A static rectangle centred at (x, y)."""

    x: float
    y: float
    width: float
    height: float
    rotation: float = 0.0


@dataclass(frozen=True)
class Block:
    """A movable block: a Science Birds shape (see ``shapes.BLOCKS``) of one material."""

    shape: str
    material: str
    x: float
    y: float
    rotation: float = 0.0


@dataclass(frozen=True)
class Pig:
    """A pig of size small / medium / big, centred at (x, y)."""

    size: str
    x: float
    y: float
    rotation: float = 0.0


@dataclass(frozen=True)
class Tnt:
    """A TNT crate centred at (x, y)."""

    x: float
    y: float
    rotation: float = 0.0


@dataclass(frozen=True)
class Level:
    """A validated level. Build it with ``level_json.load`` or ``level_json.from_dict``,
    or as ``Level(...)`` followed by ``geometry.validate``."""

    name: str
    world: World
    sling: Sling
    birds: tuple[str, ...]
    stars: tuple[int, ...]
    hills: tuple[Hill, ...] = ()
    platforms: tuple[Platform, ...] = ()
    blocks: tuple[Block, ...] = ()
    pigs: tuple[Pig, ...] = ()
    tnt: tuple[Tnt, ...] = ()
    source: str = field(default="<level>", compare=False)
    physics: str = ARENA  # the physics profile (sim.birds.physics)
