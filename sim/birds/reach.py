"""Which pigs a plain full-speed shot of the 2014 planner can reach (docs/vision.md, section 6).

The planner works in normalised coordinates, ``x_n = (x - ref.x) / s`` and
``y_n = -(y - ref.y) / s`` (screen pixels, up positive), with ``s`` the scene scale
and ``ref`` the reference point of the sling box (:class:`~sim.birds.camera.Camera`).
Its first, closed-form estimate of the launch angle,
``tan(theta) = (v^2 -+ sqrt(v^4 - (x^2 + 2 y v^2))) / x`` with the constant speed
``v = 1.005 * 2.79``, has no solution when the discriminant
``v^4 - (x_n^2 + 2 y_n v^2)`` is negative: the 2014 naive agent then prints "No Release
Point Found" and never shoots. A target at ``x_n <= 0`` (at or behind the sling) has no
forward shot either. So a level with such a pig stalls every 2014 agent.

>>> from arena.sim.birds.level import Pig, Sling, World
>>> from arena.sim.birds.camera import Camera
>>> cam = Camera.fit(World(21.0, 12.0, 1.0), Sling(3.0, 1.0))   # s = 69, ref = (119, 389)
>>> r = pig_reach(0, Pig("small", 9.95, 2.775), cam)           # centre at (398, 369) px
>>> round(r.x_n, 4), round(r.y_n, 4), r.reachable
(4.0435, 0.2899, True)
"""

from __future__ import annotations

from dataclasses import dataclass

from arena.sim.birds.camera import Camera
from arena.sim.birds.level import Level, Pig
from arena.vision import planner_model
from arena.vision.planner_model import discriminant

#: The planner's constant speed of its first estimate, normalised units (``v = 1.005 * 2.79``).
ENVELOPE_SPEED = planner_model.SPEED_FACTOR * planner_model.REACH_SPEED


@dataclass(frozen=True)
class PigReach:
    """One pig's place relative to the planner's envelope."""

    index: int  # in ``level.pigs``
    pig: Pig
    screen: tuple[float, float]  # its centre, screen pixels
    x_n: float
    y_n: float
    discriminant: float

    @property
    def reachable(self) -> bool:
        return planner_model.reachable(self.x_n, self.y_n)

    def describe(self) -> str:
        """One line naming the pig and the numbers, e.g. for ``arena levels validate``."""
        px, py = self.screen
        why = "behind the sling" if self.x_n <= 0 else "outside the full-speed envelope"
        return (
            f"pigs[{self.index}] ({self.pig.size}) at ({self.pig.x:g}, {self.pig.y:g}) = ({px:.0f}, {py:.0f}) px "
            f"is {why} of the 2014 planner: x_n {self.x_n:.4f}, y_n {self.y_n:.4f}, "
            f"v^4 - (x_n^2 + 2 y_n v^2) = {self.discriminant:.4f} (v = {ENVELOPE_SPEED:.5f})"
        )


def pig_reach(index: int, pig: Pig, camera: Camera) -> PigReach:
    """Where ``pig`` lies in the planner's normalised coordinates, seen through ``camera``."""
    px, py = camera.to_screen(pig.x, pig.y)
    x_n, y_n = planner_model.normalised(px, py, camera.reference_point, camera.scale)
    return PigReach(index, pig, (px, py), x_n, y_n, discriminant(x_n, y_n))


def unreachable_pigs(level: Level) -> list[PigReach]:
    """The pigs of ``level`` no full-speed shot of the 2014 planner reaches (in level order)."""
    camera = Camera.of(level)
    return [r for r in (pig_reach(i, p, camera) for i, p in enumerate(level.pigs)) if not r.reachable]
