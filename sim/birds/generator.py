"""Procedural levels from the Science Birds block set, and the structures they are built of.

The structures (:class:`Builder` methods) are the building blocks the bundled episodes
and the generator share: shelters and towers (vertical posts under a horizontal
roof), heavy bunkers, tables, boxes (hollow squares: floor, walls and roof around a
pig), stepped pyramids (of SquareSmall or SquareHole), gables of triangles and round
blocks resting on a flat top. Each stands
exactly on its base (coordinates are computed, never eyeballed, and rounded to
1e-6 so that the Science Birds export round-trips) and hands back where pigs fit.

:func:`generate` builds a level from a seed and a difficulty 1..5 (the AIBIRDS level
generation competition's setting, ``DIFFICULTY``): 1-3 structures, each in its own
slot of the range a bird can reach (so more structures need more shots), taller,
heavier (stone bunkers) and more often raised on platforms or behind a hill as the
difficulty grows; pigs in their rooms and on their roofs; TNT in a spare room or
beside them; and a bird queue matched to the materials (ice: blue, wood: yellow,
stone: black; spares drawn from all five), with fewer spare birds when harder; every
pig within the 2014 planner's full-speed reach (a draw that misses one is redrawn).
The same (seed, difficulty, attempt) always gives the same level.
:func:`rest_problem` checks a level stands still at rest, the other half of the
generator's acceptance test (the solver's winnability check lives in ``arena``).

>>> level = generate(7, 3)
>>> level == generate(7, 3), 2 <= len(level.birds) <= 5, rest_problem(level)
(True, True, None)
"""

from __future__ import annotations

import math
import random
import re
from dataclasses import dataclass, field

from arena.sim.birds import world as game
from arena.sim.birds.geometry import validate
from arena.sim.birds.level import Block, Hill, Level, LevelError, Pig, Platform, Sling, Tnt, World
from arena.sim.birds.reach import unreachable_pigs
from arena.sim.birds.shapes import BLOCKS, PIG_RADIUS, TNT_SIZE

#: The world every generated level (and every bundled episode level) lives in: 840 x 480 px at 40 px per unit.
WORLD = World(21.0, 12.0, 1.0)
SLING = Sling(3.0, 1.0)
#: x range (world units) a full-speed bird reaches on the ground from SLING (range about 13.5 units at 45 deg).
REACH = (8.5, 17.4)
#: the bird that suits each material best (``materials.DAMAGE_MULTIPLIER``)
BIRD_FOR = {"ice": "blue", "wood": "yellow", "stone": "black"}


def r6(v: float) -> float:
    """Coordinates are kept to 1e-6 (exact through the Science Birds export)."""
    return round(v, 6) + 0.0


def extent(shape: str, rotation: float = 0.0) -> tuple[float, float]:
    """(width, height) of a block's box at a rotation that is a multiple of 90 degrees."""
    s = BLOCKS[shape]
    return (s.height, s.width) if round(rotation) % 180 == 90 else (s.width, s.height)


@dataclass(frozen=True)
class Room:
    """A free rectangle (x0..x1, y0..y1) inside a structure where pigs may sit on the floor y0."""

    x0: float
    x1: float
    y0: float
    y1: float

    def fits(self, size: str) -> int:
        """How many pigs of this size fit side by side."""
        d = 2 * PIG_RADIUS[size]
        return int((self.x1 - self.x0 + 1e-9) // d) if self.y1 - self.y0 >= d - 1e-9 else 0


@dataclass
class Built:
    """What a structure method built: its extent, rooms for pigs and its flat top (x0, x1, y)."""

    x0: float
    x1: float
    top: float
    rooms: list[Room] = field(default_factory=list)
    roof: tuple[float, float, float] | None = None


@dataclass
class Builder:
    """Accumulates the parts of a level with exact coordinates; ``level()`` validates it."""

    blocks: list[Block] = field(default_factory=list)
    pigs: list[Pig] = field(default_factory=list)
    tnt: list[Tnt] = field(default_factory=list)
    platforms: list[Platform] = field(default_factory=list)
    hills: list[Hill] = field(default_factory=list)

    # -- single parts -------------------------------------------------------------

    def block(self, shape: str, material: str, x: float, bottom: float, rotation: float = 0.0) -> float:
        """A block centred on x standing on ``bottom``; returns its top."""
        _, h = extent(shape, rotation)
        self.blocks.append(Block(shape, material, r6(x), r6(bottom + h / 2), float(rotation)))
        return bottom + h

    def pig(self, size: str, x: float, bottom: float) -> float:
        self.pigs.append(Pig(size, r6(x), r6(bottom + PIG_RADIUS[size])))
        return bottom + 2 * PIG_RADIUS[size]

    def crate(self, x: float, bottom: float) -> float:
        """A TNT crate standing on ``bottom``."""
        self.tnt.append(Tnt(r6(x), r6(bottom + TNT_SIZE / 2)))
        return bottom + TNT_SIZE

    def platform(self, x: float, top: float, width: float, height: float = 0.3) -> float:
        """A static platform whose top is at ``top``; returns the top."""
        self.platforms.append(Platform(r6(x), r6(top - height / 2), r6(width), r6(height)))
        return top

    def hill(self, x0: float, x1: float, height: float, ground: float = WORLD.ground, flat: float = 0.4) -> None:
        """A trapezoid hill from x0 to x1 on the ground, its flat top ``flat`` of the width."""
        inset = (x1 - x0) * (1 - flat) / 2
        pts = ((x0, ground), (x1, ground), (x1 - inset, ground + height), (x0 + inset, ground + height))
        self.hills.append(Hill(tuple((r6(x), r6(y)) for x, y in pts)))

    def pigs_in(self, room: Room, sizes: list[str]) -> None:
        """Pigs side by side on the floor of a room, centred (the caller checks they fit)."""
        width = sum(2 * PIG_RADIUS[s] for s in sizes)
        x = (room.x0 + room.x1) / 2 - width / 2
        for s in sizes:
            self.pig(s, x + PIG_RADIUS[s], room.y0)
            x += 2 * PIG_RADIUS[s]

    # -- structures ---------------------------------------------------------------

    def shelter(
        self,
        x: float,
        bottom: float,
        material: str,
        roof: str = "RectMedium",
        post: str = "RectSmall",
        roof_material: str | None = None,
        middle: bool = False,
    ) -> Built:
        """Two upright posts under a roof beam (a middle post too if asked): one room per bay."""
        rw, _ = extent(roof)
        pw, ph = extent(post, 90)
        xs = [x - rw / 2 + pw / 2, x + rw / 2 - pw / 2] + ([x] if middle else [])
        for px in sorted(xs):
            self.block(post, material, px, bottom, 90)
        top = self.block(roof, roof_material or material, x, bottom + ph)
        inner = sorted(xs)
        rooms = [Room(a + pw / 2, b - pw / 2, bottom, bottom + ph) for a, b in zip(inner, inner[1:])]
        return Built(x - rw / 2, x + rw / 2, top, rooms, (x - rw / 2, x + rw / 2, top))

    def tower(self, x: float, bottom: float, floors: list[tuple[str, str, str]]) -> Built:
        """Shelters stacked on each other; ``floors`` are (material, roof, post) from the bottom up."""
        if not floors:
            raise ValueError("a tower needs at least one floor")
        rooms: list[Room] = []
        for material, roof, post in floors:
            built = self.shelter(x, bottom, material, roof, post)
            rooms += built.rooms
            bottom = built.top
        return Built(built.x0, built.x1, built.top, rooms, built.roof)

    def table(
        self, x: float, bottom: float, material: str, top: str = "RectBig", leg: str = "SquareSmall", legs: int = 1
    ) -> Built:
        """A plank on two legs of ``legs`` stacked blocks each; pigs go on top (or under, if tall enough)."""
        tw, _ = extent(top)
        lw, lh = extent(leg)
        for px in (x - tw / 2 + lw / 2, x + tw / 2 - lw / 2):
            y = bottom
            for _ in range(legs):
                y = self.block(leg, material, px, y)
        height = self.block(top, material, x, bottom + legs * lh)
        room = Room(x - tw / 2 + lw, x + tw / 2 - lw, bottom, bottom + legs * lh)
        return Built(x - tw / 2, x + tw / 2, height, [room], (x - tw / 2, x + tw / 2, height))

    def box(self, x: float, bottom: float, material: str, floor: str = "RectMedium", wall: str = "RectSmall") -> Built:
        """A hollow square: a floor plank, two walls and a roof closing a room."""
        _, fh = extent(floor)
        self.block(floor, material, x, bottom)
        built = self.shelter(x, bottom + fh, material, floor, wall)
        return Built(built.x0, built.x1, built.top, built.rooms, built.roof)

    def bunker(self, x: float, bottom: float, material: str, tall: bool = False) -> Built:
        """A heavy shelter: posts of upright RectFat (two high if ``tall``: a big pig fits)
        under a double RectBig roof. Of stone, a red or blue bird barely moves it."""
        rw, _ = extent("RectBig")
        pw, ph = extent("RectFat", 90)
        floors = 2 if tall else 1
        for px in (x - rw / 2 + pw / 2, x + rw / 2 - pw / 2):
            y = bottom
            for _ in range(floors):
                y = self.block("RectFat", material, px, y, 90)
        top = self.block("RectBig", material, x, bottom + floors * ph)
        top = self.block("RectBig", material, x, top)
        room = Room(x - rw / 2 + pw, x + rw / 2 - pw, bottom, bottom + floors * ph)
        return Built(x - rw / 2, x + rw / 2, top, [room], (x - rw / 2, x + rw / 2, top))

    def pyramid(self, x: float, bottom: float, material: str, rows: int, shape: str = "SquareSmall") -> Built:
        """A stepped pyramid: ``rows`` blocks at the base, one fewer on each row above, centred."""
        w, h = extent(shape)
        y = bottom
        for n in range(rows, 0, -1):
            for i in range(n):
                self.block(shape, material, x + (i - (n - 1) / 2) * w, y)
            y += h
        return Built(x - rows * w / 2, x + rows * w / 2, y, [], (x - w / 2, x + w / 2, y))

    def gable(self, x: float, bottom: float, material: str, shape: str = "Triangle") -> float:
        """Two triangles back to back (slopes outwards) standing on a flat top; returns their top."""
        w, h = extent(shape)
        self.block(shape, material, x - w / 2, bottom, 90)  # right angle bottom-right: slope faces left
        self.block(shape, material, x + w / 2, bottom, 0)  # right angle bottom-left: slope faces right
        return bottom + h

    def ball(self, x: float, bottom: float, material: str, shape: str = "Circle") -> float:
        """A round block resting on a flat surface at ``bottom`` (it rolls once pushed)."""
        return self.block(shape, material, x, bottom)

    # -- the level ----------------------------------------------------------------

    def level(
        self, name: str, birds: list[str], stars: tuple[int, ...] = (1,), world: World = WORLD, sling: Sling = SLING
    ) -> Level:
        """The validated level of everything built so far."""
        level = Level(
            name,
            world,
            sling,
            tuple(birds),
            tuple(stars),
            tuple(self.hills),
            tuple(self.platforms),
            tuple(self.blocks),
            tuple(self.pigs),
            tuple(self.tnt),
        )
        validate(level)
        return level


# ---------------------------------------------------------------------------
# checking


def rest_problem(level: Level, seconds: float = 10.0, tolerance_px: float = 1.0) -> str | None:
    """Why the level does not stay at rest for ``seconds`` (None if it does).

    At rest means: nothing destroyed, no score, and no point of any body (polygon
    vertices, a circle's centre and rim point) moved more than ``tolerance_px`` pixels.
    """
    world = game.World(level)

    def points(o):
        if o.vertices:
            return o.vertices
        return ((o.x, o.y), (o.x + o.radius * math.cos(o.angle), o.y + o.radius * math.sin(o.angle)))

    before = {o.id: points(o) for o in world.objects()}
    for _ in range(round(seconds / game.DT)):
        world.step()
    if world.destroyed or world.score:
        return f"{len(world.destroyed)} bodies destroyed and {world.score} points scored at rest"
    after = {o.id: points(o) for o in world.objects()}
    worst, which = 0.0, None
    for i, pts in before.items():
        d = max(math.dist(p, q) for p, q in zip(pts, after[i])) * world.camera.ppu
        if d > worst:
            worst, which = d, i
    if worst > tolerance_px:
        return f"body {which} moved {worst:.2f} px in {seconds:g} s at rest"
    return None


# ---------------------------------------------------------------------------
# the generator


@dataclass(frozen=True)
class Difficulty:
    """What a difficulty level 1..5 asks of the generator."""

    structures: tuple[int, int]  # how many, min..max, each in its own slot of the reachable range
    kinds: tuple[str, ...]  # structure kinds drawn from
    floors: int  # most floors of a tower
    pigs: tuple[int, int]
    spare_birds: int  # birds beyond one per structure
    hill: float  # probabilities
    platform: float
    tnt: float
    stone: float  # chance a structure is of stone
    mixed: float  # chance a tower's floor takes another material


DIFFICULTY = {
    1: Difficulty((1, 1), ("shelter", "table", "pyramid", "box"), 1, (1, 2), 2, 0.0, 0.0, 0.15, 0.0, 0.0),
    2: Difficulty((1, 2), ("shelter", "tower", "table", "box", "pyramid"), 2, (2, 3), 1, 0.2, 0.15, 0.2, 0.15, 0.0),
    3: Difficulty((2, 2), ("tower", "tower", "box", "table", "bunker"), 2, (3, 4), 1, 0.35, 0.3, 0.25, 0.3, 0.3),
    4: Difficulty((2, 3), ("tower", "tower", "box", "bunker", "pyramid"), 3, (3, 5), 1, 0.5, 0.4, 0.3, 0.35, 0.5),
    5: Difficulty((3, 3), ("tower", "tower", "bunker", "bunker", "box"), 3, (4, 6), 0, 0.6, 0.5, 0.35, 0.45, 0.6),
}
#: draws per (seed, difficulty, attempt) before giving up on one with every pig in reach
REACH_RETRIES = 50
GENERATED_NAME = re.compile(r"generated \d+ \(difficulty [1-5]\)")
ROOFS = ("RectMedium", "RectBig")
POSTS = ("RectSmall", "RectSmall", "RectFat", "RectMedium")  # stood upright
WIDTH = {"shelter": None, "tower": None, "table": None, "box": 1.68, "bunker": 2.06, "pyramid": 1.72}


def _material(rng: random.Random, d: Difficulty) -> str:
    return "stone" if rng.random() < d.stone else rng.choice(("wood", "ice"))


def _structure(
    b: Builder, rng: random.Random, d: Difficulty, kind: str, roof: str, x: float, bottom: float, material: str
) -> tuple[Built, list[str]]:
    """One structure of ``kind`` centred on x; returns it and the materials it used."""
    used = [material]
    if kind in ("tower", "shelter"):
        floors = []
        for _ in range(rng.randint(1, d.floors) if kind == "tower" else 1):
            m = _material(rng, d) if rng.random() < d.mixed else material
            used.append(m)
            floors.append((m, roof, rng.choice(POSTS)))
        built = b.tower(x, bottom, floors)
    elif kind == "table":
        built = b.table(
            x, bottom, material, roof, rng.choice(("SquareSmall", "RectTiny", "SquareTiny")), legs=rng.randint(1, 2)
        )
    elif kind == "box":
        built = b.box(x, bottom, material)
    elif kind == "bunker":
        built = b.bunker(x, bottom, material, tall=rng.random() < 0.4)
    elif rng.random() < 0.5:
        built = b.pyramid(x, bottom, material, 4)
    else:
        built = b.pyramid(x, bottom, material, 2, "SquareHole")
    return built, used


def _place_pigs(b: Builder, rng: random.Random, d: Difficulty, rooms: list[Room], roofs: list, want: int) -> int:
    """Pigs in rooms (a size that fits, at most two a room), then on flat roofs; TNT in a
    spare room. Returns how many pigs were placed."""
    rng.shuffle(rooms)
    placed = 0
    for room in rooms:
        sizes = [s for s in ("big", "medium", "small") if room.fits(s)]
        if placed < want and sizes:
            size = rng.choice(sizes)
            n = min(room.fits(size), want - placed, 2)
            b.pigs_in(room, [size] * n)
            placed += n
        elif not b.tnt and rng.random() < d.tnt and room.x1 - room.x0 >= TNT_SIZE and room.y1 - room.y0 >= TNT_SIZE:
            b.crate((room.x0 + room.x1) / 2, room.y0)
    for x0, x1, top in roofs:
        if placed < want:
            b.pig(rng.choice(("small", "medium")), (x0 + x1) / 2, top)
            placed += 1
    return placed


def generate(seed: int, difficulty: int, attempt: int = 0) -> Level:
    """A level from ``seed`` at ``difficulty`` 1..5 (``attempt`` picks another one for the
    same seed when a check rejects this one). Stars are placeholders until calibrated.

    Every pig is within the 2014 planner's full-speed reach (:mod:`sim.birds.reach`): a
    draw with a pig out of reach is rejected and the next draw of the same seed, difficulty
    and attempt is taken, up to ``REACH_RETRIES`` draws."""
    if difficulty not in DIFFICULTY:
        raise ValueError(f"difficulty must be 1..5, got {difficulty}")
    key = f"arena-birds:{seed}:{difficulty}:{attempt}"
    for retry in range(REACH_RETRIES):
        level = _draw(
            random.Random(f"{key}:{retry}" if retry else key), difficulty, f"generated {seed} (difficulty {difficulty})"
        )
        if not unreachable_pigs(level):
            return level
    raise LevelError(f"<{key}>", "pigs", f"a pig out of the planner's reach in each of {REACH_RETRIES} draws")


def is_generated(level: Level) -> bool:
    """Whether a level carries the name :func:`generate` gives it."""
    return GENERATED_NAME.fullmatch(level.name) is not None


def _draw(rng: random.Random, difficulty: int, name: str) -> Level:
    """One level drawn from ``rng`` (see :func:`generate`)."""
    d = DIFFICULTY[difficulty]
    b, ground = Builder(), WORLD.ground
    n = rng.randint(*d.structures)
    hill = rng.random() < d.hill
    lo = REACH[0] + (2.0 if hill else 0.0)
    slot = (REACH[1] - lo) / n  # each structure stays inside its own slot of the reachable range
    if hill:
        b.hill(lo - 3.4, lo - 0.3, rng.uniform(1.0, 2.4), flat=rng.uniform(0.2, 0.6))

    rooms: list[Room] = []
    roofs: list[tuple[float, float, float]] = []
    used: list[str] = []
    right = lo
    for i in range(n):
        kind, roof = rng.choice(d.kinds), rng.choice(ROOFS)
        width = WIDTH[kind] or extent(roof)[0]
        if width + 0.3 > slot:
            kind, roof, width = "shelter", "RectMedium", extent("RectMedium")[0]
        x0 = lo + i * slot + rng.uniform(0.15, slot - width - 0.15)
        cx, bottom = x0 + width / 2, ground
        if rng.random() < d.platform and not (hill and i == 0):
            bottom = b.platform(cx, ground + rng.uniform(1.4, 3.0 - 0.3 * i), width + 0.3)
        material = _material(rng, d)
        built, mats = _structure(b, rng, d, kind, roof, cx, bottom, material)
        used += mats
        rooms += built.rooms
        span = built.roof[1] - built.roof[0] if built.roof else 0.0
        if span >= 1.64 and rng.random() < 0.3:
            b.gable(cx, built.top, material, rng.choice(("Triangle", "TriangleHole")))
        elif span >= 0.8 and rng.random() < 0.2:
            b.ball(cx, built.top, material, rng.choice(("Circle", "CircleSmall")))
        elif built.roof:
            roofs.append(built.roof)
        right = cx + width / 2

    placed = _place_pigs(b, rng, d, rooms, roofs, rng.randint(*d.pigs))
    right += 0.05  # free ground right of the last structure
    if placed == 0:
        b.pig("small", right + PIG_RADIUS["small"], ground)
        right += 2 * PIG_RADIUS["small"] + 0.05
    if not b.tnt and rng.random() < d.tnt and right + TNT_SIZE < WORLD.width - 0.5:
        b.crate(right + TNT_SIZE / 2, ground)

    # birds: the right one for each material used, then spares; shuffled from difficulty 3 on
    birds = [BIRD_FOR[m] for m in dict.fromkeys(used)][:5]
    while len(birds) < min(5, max(2, n + d.spare_birds)):
        birds.append(rng.choice(("red", "red", "white", "yellow", "blue", "black")))
    if difficulty >= 3:
        rng.shuffle(birds)
    return b.level(name, birds)
