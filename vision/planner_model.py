"""The 2014 AIBIRDS trajectory planner's model, exactly as every original agent computes it
(docs/vision.md, section 6): one definition, imported by the simulator (which makes it true) and by
the agents (which plan with it). It lives beside the palette in ``vision`` because it is,
like the palette, a fact about what an agent sees: sim may import it, and the agents
never import sim.

Normalised coordinates (:func:`normalised`) ``x_n = (x - ref.x) / s``, ``y_n = -(y - ref.y) / s``
(``s`` the sling scale, ``ref`` its reference point). A bird flies the parabola
``y_n = a x_n^2 + b x_n``, ``a = -0.5 / ux^2``, ``b = uy / ux``, with
``(ux, uy) = v (cos phi, sin phi)``; one normalised time unit is 815 ms. The tap clock
starts at the release, :func:`pullback_ms` before the bird passes the reference point.

The three tables are **step functions** over the radian breakpoints ``L``:

- release -> flight angle: ``phi = theta_r - C[i-1]`` for the first ``i >= 1`` with
  ``L[i-1] < theta_r < L[i]`` (strict), else ``theta_r - C[12]``;
  flight -> release adds ``C[i-1]`` by the same search on the flight angle;
- speed, looked up by the **flight** angle: ``V[0]`` below ``L[0]``, else ``V[i-1]`` for
  the first ``i >= 1`` with ``phi < L[i]``, else ``V[12]``; times the scale factor.

>>> round(flight_angle(0.5), 6)                # 0.476 < 0.5 < 0.567: C[4] = 0.056
0.444
>>> round(release_angle(0.444), 6)             # 0.381 < 0.444 < 0.476: C[3] = 0.066, not back to 0.5
0.51
>>> flight_angle(0.130) == 0.130 - 0.025      # on a breakpoint: the last correction
True
>>> round(speed(0.4), 6), round(speed(0.1), 6), round(speed(1.3), 6)
(2.85219, 2.9145, 2.74365)
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import overload

import numpy as np

BREAKPOINTS = (0.130, 0.215, 0.296, 0.381, 0.476, 0.567, 0.657, 0.741, 0.832, 0.924, 1.014, 1.106, 1.197)  # L, rad
CORRECTIONS = (0.052, 0.057, 0.063, 0.066, 0.056, 0.054, 0.050, 0.053, 0.042, 0.038, 0.034, 0.029, 0.025)  # C, rad
SPEEDS = (2.900, 2.880, 2.866, 2.838, 2.810, 2.800, 2.790, 2.773, 2.763, 2.745, 2.740, 2.735, 2.730)  # V, normalised

SPEED_FACTOR = 1.005  # the planner's scale factor at start (refitted within +-10 %)
REACH_SPEED = SPEEDS[6]  # the constant speed of the closed-form first estimate (2.79)
STRETCH = 0.4  # full speed at a drag of STRETCH * s pixels; shorter drags are proportionally slower
TIME_UNIT_MS = 815.0  # milliseconds per normalised time unit
SEARCH_BOUND, SEARCH_STEP = 0.1, 0.001  # the launch search: +-0.1 rad around the estimate, 0.001 steps
HIGHEST = math.radians(75)  # the high solution only below 75 degrees
DRAG_HEIGHTS = 10  # original agents drag 10 sling-box heights (far past full stretch)

_L = np.array(BREAKPOINTS)
_C = np.array(CORRECTIONS)
_V = np.array(SPEEDS)


@overload
def normalised(x: float, y: float, reference: tuple[int, int], scale: float) -> tuple[float, float]: ...
@overload
def normalised(
    x: np.ndarray, y: np.ndarray, reference: tuple[int, int], scale: float
) -> tuple[np.ndarray, np.ndarray]: ...
def normalised(
    x: float | np.ndarray, y: float | np.ndarray, reference: tuple[int, int], scale: float
) -> tuple[float | np.ndarray, float | np.ndarray]:
    """Screen pixels (y down) -> the planner's normalised coordinates (y up):
    ``x_n = (x - ref.x) / s``, ``y_n = -(y - ref.y) / s``."""
    return (x - reference[0]) / scale, -(y - reference[1]) / scale


def _correction(theta: float | np.ndarray) -> float | np.ndarray:
    """``C[i-1]`` for the first ``i >= 1`` with ``L[i-1] < theta < L[i]``, else ``C[12]``
    (a number looked up in the tuples: a shot's launch asks for one, and numpy's
    per-call cost was a third of it)."""
    if not isinstance(theta, np.ndarray):
        i = bisect_right(BREAKPOINTS, theta)  # L[i-1] <= theta < L[i]
        inside = 1 <= i < len(BREAKPOINTS) and BREAKPOINTS[i - 1] != theta
        return CORRECTIONS[i - 1] if inside else CORRECTIONS[-1]
    k = np.searchsorted(_L, theta, side="right")  # L[k-1] <= theta < L[k]
    inside = (k >= 1) & (k < len(_L)) & (_L[np.clip(k - 1, 0, len(_L) - 1)] != theta)
    c = np.where(inside, _C[np.clip(k - 1, 0, len(_C) - 1)], _C[-1])
    return float(c) if np.ndim(c) == 0 else c


@overload
def flight_angle(release: float) -> float: ...
@overload
def flight_angle(release: np.ndarray) -> np.ndarray: ...
def flight_angle(release: float | np.ndarray) -> float | np.ndarray:
    """The 2014 ``launchToActual``: release angle -> flight angle (radians)."""
    return release - _correction(release)


@overload
def release_angle(flight: float) -> float: ...
@overload
def release_angle(flight: np.ndarray) -> np.ndarray: ...
def release_angle(flight: float | np.ndarray) -> float | np.ndarray:
    """The 2014 ``actualToLaunch``: flight angle -> release angle (radians). Not the exact
    inverse of :func:`flight_angle` where the corrected angle crosses a breakpoint."""
    return flight + _correction(flight)


@overload
def speed(flight: float, factor: float = SPEED_FACTOR) -> float: ...
@overload
def speed(flight: np.ndarray, factor: float = SPEED_FACTOR) -> np.ndarray: ...
def speed(flight: float | np.ndarray, factor: float = SPEED_FACTOR) -> float | np.ndarray:
    """The 2014 ``getVelocity``: normalised launch speed for a flight angle, times ``factor``."""
    if not isinstance(flight, np.ndarray):
        return SPEEDS[max(bisect_right(BREAKPOINTS, flight) - 1, 0)] * factor
    k = np.searchsorted(_L, flight, side="right")  # the first i with flight < L[i] is k
    v = _V[np.clip(k - 1, 0, len(_V) - 1)] * factor
    return float(v) if np.ndim(v) == 0 else v


def launch_speed(release: float, drag: float, scale: float, factor: float = SPEED_FACTOR) -> float:
    """Normalised speed of a shot: ``speed(flight_angle(release))``, scaled by
    ``drag / (STRETCH * scale)`` up to 1 (a full drag gives the planner's speed)."""
    return speed(flight_angle(release), factor) * min(1.0, drag / (STRETCH * scale))


def pullback_ms(v: float) -> float:
    """Milliseconds from release until the bird passes the reference point, as the 2014
    tap formula ``t = ((x - ref.x + 0.4 s cos phi) / s) / ux * 815`` has it: the bird
    starts ``0.4 s`` back along its flight, so it needs ``0.4 cos phi / ux = 0.4 / v``
    time units to reach the reference point (117 ms at full speed, v = 2.79)."""
    return STRETCH * TIME_UNIT_MS / v


def parabola(flight: float, v: float) -> tuple[float, float]:
    """``(a, b)`` of ``y_n = a x_n^2 + b x_n`` for a flight angle and normalised speed."""
    ux, uy = v * math.cos(flight), v * math.sin(flight)
    return -0.5 / (ux * ux), uy / ux


def discriminant(x: float, y: float, factor: float = SPEED_FACTOR) -> float:
    """``v^4 - (x^2 + 2 y v^2)`` with ``v = factor * 2.79``: negative when the normalised
    point (x, y) is beyond the full-speed envelope, where the 2014 planner finds no
    release point ("No Release Point Found")."""
    v2 = (factor * REACH_SPEED) ** 2
    return v2 * v2 - (x * x + 2 * y * v2)


def reachable(x: float, y: float, factor: float = SPEED_FACTOR) -> bool:
    """Whether the 2014 planner finds a release point for the normalised point (x, y)."""
    return x > 0 and discriminant(x, y, factor) >= 0


def _search(x: float, y: float, estimate: float, factor: float) -> float:
    """The flight angle in ``[estimate - 0.1, estimate + 0.1]`` (0.001 steps, accumulated as
    the 2014 loop accumulates them) whose parabola passes nearest (x, y); the first of
    equals wins (the loop keeps a strictly smaller error)."""
    thetas, theta = [], estimate - SEARCH_BOUND
    while theta <= estimate + SEARCH_BOUND:
        thetas.append(theta)
        theta += SEARCH_STEP
    t = np.array(thetas)
    v = speed(t, factor)
    ux, uy = v * np.cos(t), v * np.sin(t)
    error = np.abs(-0.5 / (ux * ux) * x * x + uy / ux * x - y)
    return float(t[int(np.argmin(error))])


def launch_angles(x: float, y: float, factor: float = SPEED_FACTOR) -> list[float]:
    """The 2014 ``estimateLaunchPoint`` as release angles (radians) for the normalised target
    (x, y): the low one, then the high one if it is below 75 degrees and differs; [] out
    of reach (or with the target not right of the reference point).

    First estimate with constant speed ``v = factor * 2.79``:
    ``tan(theta) = (v^2 -+ sqrt(v^4 - (x^2 + 2 y v^2))) / x``, made a release angle by
    :func:`release_angle`; then the search of :func:`_search` treats the angles around it
    as flight angles, and the best one is made a release angle again.
    """
    if not reachable(x, y, factor):
        return []
    v2 = (factor * REACH_SPEED) ** 2
    root = math.sqrt(discriminant(x, y, factor))
    low, high = (
        release_angle(_search(x, y, release_angle(math.atan((v2 + sign * root) / x)), factor)) for sign in (-1.0, 1.0)
    )
    return [low, high] if high < HIGHEST and high != low else [low]


def release_point(reference: tuple[int, int], sling_height: int, release: float) -> tuple[int, int]:
    """The 2014 ``findReleasePoint``: 10 sling heights back along the release angle, each
    coordinate truncated as Java's ``(int)`` truncates."""
    mag = DRAG_HEIGHTS * sling_height
    return (int(reference[0] - mag * math.cos(release)), int(reference[1] + mag * math.sin(release)))
