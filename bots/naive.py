"""The naive agent: the AIBIRDS competition baseline (docs/agents.md, section 2).

Per shot it picks a random pig; if the pig's centre is within 10 px of the previous
target, the aim moves 10 px in a random direction (so a pig that survived a shot is not
missed the same way twice). On the first shot of a level it takes the high trajectory,
later the high one with probability 1/6, else the low one. It taps at a fraction of the
way from the sling to the target by the bird on the sling (red 0, yellow 65-89 %,
white 50-69 %, black 0, blue 65-84 %, any other 60 %; whole percents, as the 2014 agent
draws them) with the 2014 tap formula (:meth:`TrajectoryPlanner.tap_time`), and shoots
only a drag that pulls left (dx < 0). After a shot, the trajectory dots on the next
screenshot refit the planner's speed factor, as the 2014 agent does.

One flaw of the 2014 agent is not copied: when the planner finds no release point for
the chosen pig it retried for ever. Here the other pigs are tried (in random order), and
if none is reachable the agent shoots :func:`bots.planner.farthest_reachable`: the farthest point the
planner reaches on the ray from the sling's reference point through the pigs' centroid.

>>> agent = NaiveAgent(seed=1)
>>> agent.name, agent.first_shot
('naive', True)
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence

from arena.bots.agent import Decision, Observation, Outcome
from arena.bots.planner import Release, TrajectoryPlanner, reachable_aim
from arena.vision.scene import Point, Sling

TAP_PERCENT = {"red": (0, 0), "yellow": (65, 89), "white": (50, 69), "black": (0, 0), "blue": (65, 84)}
OTHER_PERCENT = 60  # a bird of no known colour (e.g. none seen on the sling)
NUDGE_PX = 10  # a target this close to the previous one moves this far
HIGH_ODDS = 6  # after the first shot, the high trajectory one shot in HIGH_ODDS


def tap_percent(colour: str, rng: random.Random) -> int:
    """The 2014 naive agent's tap point, in whole percents of the way to the target."""
    lo, hi = TAP_PERCENT.get(colour, (OTHER_PERCENT, OTHER_PERCENT))
    return lo if lo == hi else rng.randint(lo, hi)


class NaiveAgent:
    """The competition baseline (module docstring); ``seed`` fixes its random choices,
    ``planner`` its trajectory planner (default: ours; ``TrajectoryPlanner(original=True)``
    for the 2014 release points)."""

    name = "naive"
    observes = False  # it learns nothing from a shot's score (observe below)
    looks_at = frozenset({"pigs", "trajectory"})  # with the sling and its bird, all the 2014 agent's vision finds

    def __init__(self, seed: int | None = 0, planner: TrajectoryPlanner | None = None):
        self.rng = random.Random(seed)
        self.planner = planner or TrajectoryPlanner()
        self.previous_target: Point | None = None
        self.first_shot = True
        self._last: tuple[Sling, Release] | None = None  # the last shot, for the refit

    def level_started(self, level: int) -> None:
        self.first_shot, self.previous_target, self._last = True, None, None

    def observe(self, outcome: Outcome) -> None:
        """The naive agent does not learn from scores."""

    def act(self, observation: Observation) -> Decision | None:
        scene = observation.scene
        sling = scene.sling
        if sling is None:
            return None
        if self._last is not None and scene.trajectory:
            self.planner = self.planner.refit(*self._last, scene.trajectory)
            self._last = None
        aim = self._aim(sling, [p.centre for p in scene.pigs])
        if aim is None:
            return None
        target, releases, what = aim
        high = len(releases) > 1 and (self.first_shot or self.rng.randrange(HIGH_ODDS) == 0)
        release = releases[1] if high else releases[0]
        colour = scene.sling_bird.colour if scene.sling_bird else ""
        percent = tap_percent(colour, self.rng)
        tap_ms = self.planner.tap_time(sling, release, target, percent / 100) if percent else 0
        self.first_shot, self.previous_target, self._last = False, target, (sling, release)
        note = (
            f"{what} at ({target[0]:.0f}, {target[1]:.0f}), {'high' if high else 'low'}, "
            f"{colour or 'unknown'} tap {percent} % = {tap_ms} ms"
        )
        return Decision(release.shot(sling, tap_ms), target, note)

    def _aim(self, sling: Sling, pigs: Sequence[Point]) -> tuple[Point, list[Release], str] | None:
        """A target, its release points (each pulling left) and what it is: a random pig,
        else another reachable pig, else the farthest reachable point towards the pigs."""
        order = list(pigs)
        self.rng.shuffle(order)
        found = reachable_aim(self.planner, sling, (self._nudged(p) for p in order), pigs)
        if found is None:
            return None
        target, releases, at_pig = found
        return target, releases, "pig" if at_pig else "farthest reachable point towards the pigs"

    def _nudged(self, point: Point) -> Point:
        """The 2014 agent's nudge: within 10 px of the previous target, 10 px in a random
        direction (each offset truncated to a pixel, as its ``(int)`` casts do)."""
        prev = self.previous_target
        if prev is None or math.dist(prev, point) >= NUDGE_PX:
            return point
        a = self.rng.random() * 2 * math.pi
        return (point[0] + int(math.cos(a) * NUDGE_PX), point[1] + int(math.sin(a) * NUDGE_PX))
