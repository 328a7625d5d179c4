"""The level solver: a beam search over shots, run on the simulator itself.

It plays with full knowledge of the simulator (no vision), to verify that levels can
be won, record winning shot sequences and calibrate star thresholds: a reference
player, not an agent.

Candidates for the bird on the sling (:func:`candidates`), in three stages:
A. release angles every ``GRID_STEP`` degrees over ``ANGLE_RANGE``, and the low and
   high angles whose parabola (docs/vision.md, section 6, exact in our world) passes through
   each pig and TNT crate, each with the bird's default tap time (:func:`tap_times`:
   blue and yellow shortly before the parabola first touches anything, black just
   after it or by its fuse, white with the egg above a pig or a crate);
B. the other tap times for the ``tap_angles`` best angles of stage A;
C. angles ``REFINE_DEG`` next to the ``refine`` best candidates so far.

Search (:func:`solve`): passes with growing beam widths (``Budget.beams``). A pass
expands every state of its beam with all candidates, keeps the ``beam`` best
children by (pigs killed, score), one per distinct outcome, and stops at the first
depth where a child wins: the best winning child is the solution (won with as few
birds as the beam finds, and among those with the best score). Results are cached,
so a wider pass pays only for the states it adds.

Speed: a state between shots is kept as ``World.to_bytes()`` and restored with
``World.from_bytes`` (what ``World.snapshot()`` does, without the copy in between;
``tests/arena/test_solver.py`` checks they play on alike), so no candidate replays
the level from the start; the candidates of a depth run in parallel processes
(:class:`Evaluator`), each with its own cache of states.
"""

from __future__ import annotations

import math
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from multiprocessing import get_context

import pymunk

from arena.jobs import leave_interrupts_to_the_parent
from arena.sim.birds import PLAYING, WON, Level, Shot, ShotResult, World
from arena.sim.birds.shapes import BIRD_RADIUS
from arena.sim.birds.world import DT
from arena.vision import planner_model

ANGLE_RANGE = (2.0, 80.0)  # release angles searched, degrees
GRID_STEP = 1.5
REFINE_DEG = (-0.6, -0.3, 0.3, 0.6)
CHUNK = 6  # candidate shots per task sent to a worker process
#: tap times relative to the parabola's first contact (s), default first; None: no tap
TAPS = {"blue": (-0.3, -0.5, -0.15), "yellow": (-0.2, -0.4, -0.1), "black": (0.05, None, -0.1)}


@dataclass(frozen=True)
class Budget:
    """How hard the solver tries (all counts are deterministic: no wall-clock limits)."""

    beams: tuple[int, ...] = (1, 3, 6)  # beam width of each pass, tried in turn until one wins
    max_shots: int = 6000  # distinct candidate shots simulated per level, over all passes
    tap_angles: int = 6  # best stage-A angles tried with every tap time
    refine: int = 3  # best candidates refined with nearby angles

    def __post_init__(self) -> None:
        if not self.beams:
            raise ValueError("a solver budget needs at least one beam width")


@dataclass(frozen=True)
class Outcome:
    """What a candidate shot led to (the game after it)."""

    score: int
    pigs_left: int
    state: str

    @classmethod
    def of(cls, result: ShotResult) -> Outcome:
        return cls(result.score, result.pigs_left, result.outcome)


@dataclass
class Solution:
    """A shot sequence for a level and where it ends (the ``solutions/<level>.json`` record)."""

    level: str
    seed: int
    shots: tuple[Shot, ...]
    score: int
    outcome: str
    evaluations: int = 0
    wall: float = 0.0

    @property
    def won(self) -> bool:
        return self.outcome == WON

    def record(self) -> dict:
        """The JSON document of ``solutions/<level>.json``."""
        return {
            "level": self.level,
            "seed": self.seed,
            "score": self.score,
            "outcome": self.outcome,
            "shots": [
                {"fx": int(s.fx), "fy": int(s.fy), "dx": int(s.dx), "dy": int(s.dy), "t1": s.t1, "t2": s.t2}
                for s in self.shots
            ],
        }

    @classmethod
    def from_record(cls, data: dict) -> Solution:
        shots = tuple(Shot(s["fx"], s["fy"], s["dx"], s["dy"], s.get("t1", 0), s.get("t2", 0)) for s in data["shots"])
        return cls(data["level"], data.get("seed", 0), shots, data["score"], data["outcome"])


def replay(level: Level, solution: Solution) -> Outcome:
    """Play a recorded solution from the start in a fresh world."""
    world = World(level, solution.seed)
    result = None
    for shot in solution.shots:
        result = world.shoot(shot)
    return Outcome.of(result) if result else Outcome(0, world.pigs_left, world.state)


def calibrated_stars(pigs: int, best: int) -> tuple[int, int, int]:
    """Star thresholds from the solver's best score: one star for any win (5000 per pig),
    two at 75 %, three at 90 % of the best, to the nearest 1000, strictly ascending."""
    out = [5000 * pigs, round(0.75 * best, -3), round(0.9 * best, -3)]
    for k in (1, 2):
        out[k] = max(int(out[k]), out[k - 1] + 1000)
    return tuple(out)  # type: ignore[return-value]


# ---------------------------------------------------------------------------
# states and their evaluation


class States:
    """Worlds after shot prefixes, kept as pickles (an LRU cache of ``size`` entries)."""

    def __init__(self, level: Level, seed: int, size: int = 256):
        self.level, self.seed, self.size = level, seed, size
        self.blobs: OrderedDict[tuple[Shot, ...], bytes] = OrderedDict()

    def world(self, prefix: tuple[Shot, ...]) -> World:
        """A fresh copy of the game after the shots of ``prefix``."""
        if not prefix:
            return World(self.level, self.seed)
        blob = self.blobs.get(prefix)
        if blob is None:
            world = self.world(prefix[:-1])
            world.shoot(prefix[-1])
            blob = self.blobs[prefix] = world.to_bytes()
            if len(self.blobs) > self.size:
                self.blobs.popitem(last=False)
            return world
        self.blobs.move_to_end(prefix)
        return World.from_bytes(blob)

    def run(self, prefix: tuple[Shot, ...], shots: list[Shot]) -> list[Outcome]:
        return [Outcome.of(self.world(prefix).shoot(shot)) for shot in shots]


_WORKER: States | None = None


def _init_worker(level: Level, seed: int) -> None:
    global _WORKER
    leave_interrupts_to_the_parent()
    _WORKER = States(level, seed)


def _run_chunk(prefix: tuple[Shot, ...], shots: list[Shot]) -> list[Outcome]:
    if _WORKER is None:
        raise RuntimeError("_run_chunk runs in a worker process started with _init_worker")
    return _WORKER.run(prefix, shots)


class Evaluator:
    """Runs candidate shots from the states after given prefixes, in ``workers`` forked processes
    (in this process for ``workers <= 1``); every result is cached. Left by an exception
    (Ctrl-C, SIGTERM), the workers are stopped at once, their chunks unfinished."""

    def __init__(self, level: Level, seed: int = 0, workers: int = 1):
        self.states = States(level, seed)
        self.cache: dict[tuple[tuple[Shot, ...], Shot], Outcome] = {}
        self.pool = (
            get_context("fork").Pool(workers, initializer=_init_worker, initargs=(level, seed)) if workers > 1 else None
        )

    def __enter__(self) -> Evaluator:
        return self

    def __exit__(self, kind: type | None, *exc: object) -> None:
        if self.pool is not None:
            if kind is None:
                self.pool.close()
            else:
                self.pool.terminate()
            self.pool.join()

    def run(self, jobs: list[tuple[tuple[Shot, ...], Shot]]) -> list[Outcome]:
        todo = list(dict.fromkeys(j for j in jobs if j not in self.cache))
        if self.pool is None:
            for prefix, shot in todo:
                self.cache[prefix, shot] = self.states.run(prefix, [shot])[0]
        else:
            groups: dict[tuple[Shot, ...], list[Shot]] = {}
            for prefix, shot in todo:
                groups.setdefault(prefix, []).append(shot)
            futures = [
                (prefix, shots[i : i + CHUNK], self.pool.apply_async(_run_chunk, (prefix, shots[i : i + CHUNK])))
                for prefix, shots in groups.items()
                for i in range(0, len(shots), CHUNK)
            ]
            for prefix, shots, future in futures:
                for shot, outcome in zip(shots, future.get()):
                    self.cache[prefix, shot] = outcome
        return [self.cache[j] for j in jobs]


# ---------------------------------------------------------------------------
# candidates


def shot_at(world: World, release_deg: float, tap_ms: int = 0) -> Shot:
    """A full-stretch shot with this release angle, pressed at the reference point,
    in whole pixels as on the wire."""
    cam = world.camera
    drag = 10 * cam.sling_box[3]  # as the original agents drag: far past full stretch
    t = math.radians(release_deg)
    rx, ry = cam.reference_point
    return Shot(rx, ry, round(-drag * math.cos(t)), round(drag * math.sin(t)), 0, tap_ms)


@dataclass(frozen=True)
class Flight:
    """The launch parabola of a full-stretch shot from the reference point, world units
    (the bird follows it exactly until it touches something: ``World.launch``)."""

    x0: float
    y0: float
    vx: float
    vy: float
    g: float

    @classmethod
    def of(cls, world: World, release_angle: float, drag: float) -> Flight:
        cam = world.camera
        phi = planner_model.flight_angle(release_angle)
        v = cam.world_speed(planner_model.launch_speed(release_angle, drag, cam.scale))
        x0, y0 = cam.to_world(*cam.reference_point)
        return cls(x0, y0, v * math.cos(phi), v * math.sin(phi), cam.gravity)

    def at(self, t: float) -> tuple[float, float]:
        return (self.x0 + self.vx * t, self.y0 + self.vy * t - self.g * t * t / 2)

    def time_at(self, x: float) -> float:
        return (x - self.x0) / self.vx if self.vx > 1e-9 else math.inf


def first_hit(world: World, shot: Shot) -> float | None:
    """Seconds after release when the next bird's parabola first touches a body or the
    terrain (None if it leaves the world first)."""
    flight = Flight.of(world, shot.release_angle, shot.drag)
    radius = BIRD_RADIUS[world.waiting[0]]
    width, ground = world.level.world.width, world.level.world.ground
    everything = pymunk.ShapeFilter()
    for k in range(1, 1200):
        x, y = flight.at(k * DT)
        if x > width + 1 or x < -1 or y < ground - 1:
            return None
        if world.space.point_query_nearest((x, y), radius, everything) is not None:
            return k * DT
    return None


def aim(world: World, target: tuple[float, float]) -> list[float]:
    """Release angles (degrees, low trajectory first) whose parabola passes through ``target``."""
    drag = 10 * world.camera.sling_box[3]
    tx, ty = target

    def miss(deg: float) -> float:
        f = Flight.of(world, math.radians(deg), drag)
        t = f.time_at(tx)
        return f.at(t)[1] - ty if t < math.inf and t > 0 else -math.inf

    lo, hi = ANGLE_RANGE
    grid = [lo + 0.5 * i for i in range(int((hi - lo) / 0.5) + 1)]
    out = []
    for a, b in zip(grid, grid[1:]):
        above = miss(a) > 0
        if -math.inf not in (miss(a), miss(b)) and above != (miss(b) > 0):
            for _ in range(30):  # bisection on the sign change
                a, b = ((a + b) / 2, b) if (miss((a + b) / 2) > 0) == above else (a, (a + b) / 2)
            out.append((a + b) / 2)
    return out


def targets(world: World) -> list[tuple[float, float]]:
    """What the solver aims at: the pigs and the TNT crates, in id order."""
    return [(o.x, o.y) for o in world.objects() if o.kind in ("pig", "tnt")]


def tap_times(world: World, shot: Shot) -> list[int]:
    """Tap times (ms after release, the wire's clock: ``pullback_ms`` more than the flight
    time from the reference point) worth trying for the next bird, the default first."""
    bird = world.waiting[0]
    if bird == "red":
        return [0]
    pullback = planner_model.pullback_ms(planner_model.launch_speed(shot.release_angle, shot.drag, world.camera.scale))
    hit = first_hit(world, shot) or 2.0
    if bird == "white":  # the egg falls straight down: drop it above a target met before the hit
        flight = Flight.of(world, shot.release_angle, shot.drag)
        times = sorted(t for t in (flight.time_at(x) for x, _ in targets(world)) if 0.1 < t < hit + 0.05)[:3]
        times.append(hit - 0.1)
    else:  # black: 0 is no tap, its fuse lights on the impact
        times = [0.0 if d is None else hit + d for d in TAPS[bird]]
    return list(dict.fromkeys(0 if t == 0.0 else max(50, round(t * 1000 + pullback)) for t in times))


def candidates(world: World) -> list[tuple[Shot, list[int]]]:
    """Stage-A shots (default tap) with their other tap times, distinct on the wire: the
    angle grid, then the angles aimed at each target."""
    lo, hi = ANGLE_RANGE
    grid = [lo + GRID_STEP * i for i in range(int((hi - lo) / GRID_STEP) + 1)]
    seen, out = set(), []
    for deg in grid + [a for t in targets(world) for a in aim(world, t)]:
        base = shot_at(world, deg)
        if (base.dx, base.dy) not in seen:
            seen.add((base.dx, base.dy))
            taps = tap_times(world, base)
            out.append((Shot(base.fx, base.fy, base.dx, base.dy, 0, taps[0]), taps[1:]))
    return out


# ---------------------------------------------------------------------------
# the search


@dataclass
class Node:
    """A state of the search: the shots so far and where they led."""

    prefix: tuple[Shot, ...]
    outcome: Outcome
    children: list[Node] = field(default_factory=list)

    @property
    def value(self) -> tuple[int, int]:
        return (-self.outcome.pigs_left, self.outcome.score)


def _best(nodes: list[Node], n: int) -> list[Node]:
    """The n best nodes by value, one per distinct outcome (stable: earlier nodes win ties)."""
    out, seen = [], set()
    for node in sorted(nodes, key=lambda c: c.value, reverse=True):
        key = (node.outcome.pigs_left, node.outcome.score)
        if key not in seen:
            seen.add(key)
            out.append(node)
            if len(out) == n:
                break
    return out


class _Search:
    """The passes of one solve, sharing an evaluator (and its cache) and a budget."""

    def __init__(self, level: Level, evaluator: Evaluator, budget: Budget):
        self.level, self.ev, self.budget = level, evaluator, budget

    @property
    def spent(self) -> bool:
        return len(self.ev.cache) >= self.budget.max_shots

    def _run(self, jobs: list[tuple[Node, Shot]]) -> None:
        for (node, shot), outcome in zip(jobs, self.ev.run([(node.prefix, shot) for node, shot in jobs])):
            node.children.append(Node(node.prefix + (shot,), outcome))

    def expand(self, nodes: list[Node]) -> list[Node]:
        """All children of ``nodes``: stages A, B and C of the candidates, one batch each."""
        stage_a, alternatives = [], {}
        for node in nodes:
            world = self.ev.states.world(node.prefix)
            for shot, taps in candidates(world):
                stage_a.append((node, shot))
                alternatives[node.prefix, shot] = taps
        self._run(stage_a)
        stage_b = []
        for node in nodes:
            for child in _best(node.children, self.budget.tap_angles):
                shot = child.prefix[-1]
                stage_b += [
                    (node, Shot(shot.fx, shot.fy, shot.dx, shot.dy, 0, t))
                    for t in alternatives.get((node.prefix, shot), [])
                ]
        if stage_b and not self.spent:
            self._run(stage_b)
        stage_c = []
        for node in nodes:
            world = self.ev.states.world(node.prefix)
            stage_c += [
                (node, shot_at(world, math.degrees(c.prefix[-1].release_angle) + d, c.prefix[-1].t2))
                for c in _best(node.children, self.budget.refine)
                for d in REFINE_DEG
            ]
        if stage_c and not self.spent:
            self._run(stage_c)
        return [c for node in nodes for c in node.children]

    def beam(self, width: int) -> Node:
        """One pass of beam search; the best winning node, else the best node reached."""
        root = Node((), Outcome(0, len(self.level.pigs), PLAYING))
        nodes, best = [root], root
        for _ in range(len(self.level.birds)):
            children = self.expand(nodes)
            wins = [c for c in children if c.outcome.state == WON]
            if wins:
                return _best(wins, 1)[0]
            best = max([best] + children, key=lambda c: c.value)
            nodes = _best([c for c in children if c.outcome.state == PLAYING], width)
            if not nodes or self.spent:
                break
        return best


def solve(
    level: Level, seed: int = 0, budget: Budget = Budget(), workers: int = 1, name: str | None = None
) -> Solution:
    """Search a winning shot sequence for ``level`` (see the module docstring)."""
    start = time.perf_counter()
    with Evaluator(level, seed, workers) as ev:
        search = _Search(level, ev, budget)
        best = search.beam(budget.beams[0])
        for width in budget.beams[1:]:
            if best.outcome.state == WON or search.spent:
                break
            node = search.beam(width)
            if node.value > best.value:
                best = node
        evaluations = len(ev.cache)
    return Solution(
        name or level.name,
        seed,
        best.prefix,
        best.outcome.score,
        best.outcome.state,
        evaluations,
        time.perf_counter() - start,
    )
