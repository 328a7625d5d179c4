"""AngryBER's tap timing (thesis Sec. 7.3.5): when, after release, to tap the bird in flight.

The tap comes right before the estimated collision point, by bird:

- red and black: no tap (0);
- blue: at 65-80 % of the way to the first collision;
- yellow: at 90-95 % of the way on a high shot (release angle above 45 degrees),
  85-90 % on a direct one;
- white: above the target, when the bird's x is the target's centre x, so the egg
  (which our simulator drops straight down) falls onto it.

"Of the way" is measured as the 2014 tap formula measures it: along x, from the sling's
left edge (``sling.bbox[0]``) to the first collision point (the first object the
predicted path touches, :meth:`TrajectoryPlanner.first_hit`; the target point when the
path touches nothing): ``tap_x = sling.x + u (hit.x - sling.x)``, ``u`` drawn uniformly
from the bird's range with the caller's seeded generator.

From tap x to milliseconds we use :meth:`TrajectoryPlanner.time_at_x`, the 2014 tap
formula, by whose clock our simulator taps (the bird starts 0.4 s back along its flight).

>>> import random
>>> from arena.bots.planner import TrajectoryPlanner
>>> from arena.vision.scene import Sling
>>> sling, planner = Sling((113, 382, 12, 57)), TrajectoryPlanner()
>>> release = planner.low(sling, (600, 420))
>>> tap_time("red", planner, sling, release, (600, 420), (590, 410), random.Random(0))
0
"""

from __future__ import annotations

import math
from typing import Protocol

from arena.bots.planner import Release, TrajectoryPlanner
from arena.vision.scene import Point, Sling

BLUE = (0.65, 0.80)
YELLOW_HIGH = (0.90, 0.95)  # release angle above HIGH_SHOT
YELLOW_DIRECT = (0.85, 0.90)
HIGH_SHOT = math.radians(45)
NO_TAP = ("red", "black")


class Uniform(Protocol):
    """A seeded generator: ``random.Random`` or ``numpy.random.Generator``."""

    def uniform(self, low: float, high: float) -> float: ...


def tap_fraction(bird: str, release: Release, rng: Uniform) -> float:
    """The fraction of the way to the first collision at which a blue or yellow bird is
    tapped (drawn from ``rng``), 0 for a bird tapped otherwise or not at all."""
    if bird == "blue":
        return rng.uniform(*BLUE)
    if bird == "yellow":
        return rng.uniform(*(YELLOW_HIGH if release.angle > HIGH_SHOT else YELLOW_DIRECT))
    return 0.0


def tap_time(
    bird: str,
    planner: TrajectoryPlanner,
    sling: Sling,
    release: Release,
    target_point: Point,
    first_hit_point: Point | None,
    rng: Uniform,
) -> int:
    """The tap time (ms after release, 0 = no tap) for ``bird`` (a colour: 'red', 'blue',
    'yellow', 'white', 'black') shot with ``release`` at ``target_point``, its path first
    touching something at ``first_hit_point`` (None: nothing before the ground)."""
    if bird in NO_TAP:
        return 0
    if bird == "white":
        return _ms(planner, sling, release, target_point[0])
    if bird not in ("blue", "yellow"):
        raise ValueError(f"no tap timing for a {bird!r} bird (red, blue, yellow, white or black)")
    hit = first_hit_point if first_hit_point is not None else target_point
    sx = sling.bbox[0]
    return _ms(planner, sling, release, sx + tap_fraction(bird, release, rng) * (hit[0] - sx))


def _ms(planner: TrajectoryPlanner, sling: Sling, release: Release, x: float) -> int:
    """Whole ms until the bird reaches screen x; at least 1, since 0 means no tap."""
    return max(1, round(planner.time_at_x(sling, release, x)))
