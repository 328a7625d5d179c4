"""From a shot in the wire's terms to the bird's launch velocity (spec section 3).

A shot presses at (fx, fy) and drags by (dx, dy) screenshot pixels. The release angle
is the angle of the drag vector, ``theta_r = atan2(dy, -dx)`` (pixels, y down, so a
drag down-left launches up-right). The bird flies at the planner's flight angle
``theta_r - correction(theta_r)`` with the planner's tabulated speed ``v(theta_r)``
times 1.005, in normalised units; a drag shorter than ``0.4 * s`` gives
proportionally less speed. Both tables are interpolated linearly between the
tabulated release angles and held constant beyond 10 and 70 degrees.

>>> round(flight_angle(math.radians(45)), 4) == round(math.radians(45) - 0.053, 4)
True
>>> round(normalised_speed(math.radians(45), drag=1000, scale=80), 4)
2.7869
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

RELEASE_DEG = np.arange(10.0, 71.0, 5.0)
CORRECTION = np.array([0.052, 0.057, 0.063, 0.066, 0.056, 0.054, 0.050, 0.053, 0.042, 0.038, 0.034, 0.029, 0.025])
SPEED = np.array([2.900, 2.880, 2.866, 2.838, 2.810, 2.800, 2.790, 2.773, 2.763, 2.745, 2.740, 2.735, 2.730])
SPEED_FACTOR = 1.005
STRETCH = 0.4  # full speed at a drag of STRETCH * s pixels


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
        """theta_r = atan2(release.y - ref.y, ref.x - release.x), radians (spec section 3)."""
        return math.atan2(self.dy, -self.dx)

    @property
    def drag(self) -> float:
        return math.hypot(self.dx, self.dy)


def flight_angle(release_angle: float) -> float:
    """The planner's flight angle: release angle minus the tabulated correction (radians)."""
    deg = math.degrees(release_angle)
    return release_angle - float(np.interp(deg, RELEASE_DEG, CORRECTION))


def normalised_speed(release_angle: float, drag: float, scale: float) -> float:
    """Launch speed in normalised units: v(theta_r) * 1.005, scaled by drag / (0.4 s) up to 1."""
    v = float(np.interp(math.degrees(release_angle), RELEASE_DEG, SPEED)) * SPEED_FACTOR
    return v * min(1.0, drag / (STRETCH * scale))
