"""A shot in the wire's terms (docs/vision.md, section 6), and what it did.

A shot presses at (fx, fy) and drags by (dx, dy) screenshot pixels. The release angle
is the angle of the drag vector, ``theta_r = atan2(dy, -dx)`` (pixels, y down, so a
drag down-left launches up-right). How the bird then flies, the 2014 planner's flight
angle and speed, is ``vision.planner_model``, which the simulator makes true
(``World.launch``).

>>> shot = Shot(192, 326, -100, 60, 0, 1200)   # 100 px left and 60 px down
>>> round(math.degrees(shot.release_angle), 2), round(shot.drag, 2)   # atan(60 / 100)
(30.96, 116.62)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Shot:
    """A shot as on the wire: press point, drag, and times in ms (t1 before release, t2 tap)."""

    fx: float
    fy: float
    dx: float
    dy: float
    t1: int = 0
    t2: int = 0

    @property
    def release_angle(self) -> float:
        """theta_r = atan2(release.y - ref.y, ref.x - release.x), radians (docs/vision.md, section 6)."""
        return math.atan2(self.dy, -self.dx)

    @property
    def drag(self) -> float:
        return math.hypot(self.dx, self.dy)


@dataclass
class ShotResult:
    """What one shot did. Positions in screenshot pixels."""

    score: int  # the game's score after the shot
    shot_score: int
    outcome: str
    pigs_left: int
    birds_left: int
    destroyed: list[dict] = field(default_factory=list)
    trajectory: list[tuple[float, float]] = field(default_factory=list)
    sim_seconds: float = 0.0
