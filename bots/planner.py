"""The AIBIRDS trajectory planner: from a target point to a shot, and back (docs/vision.md, section 6).

The model every original agent assumes is ``vision.planner_model`` (the 2014 planner's
step tables, exactly; the simulator makes it true): normalised coordinates
``x_n = (x - ref.x) / s``, ``y_n = -(y - ref.y) / s`` with ``s`` the sling scale and
``ref`` its reference point; the bird flies the parabola ``y_n = a x_n^2 + b x_n``
(unit gravity) at the flight angle and speed the tables give the release angle, times
the planner's speed factor (1.005, refitted from observed paths within 10 %); a drag
shorter than ``0.4 s`` gives proportionally less speed. One time unit is 815 ms.

Better than the original where it is free to be. The 2014 launch search treats the
angles it tries as flight angles, so where a corrected angle crosses a breakpoint the
release angle it returns flies a few pixels off its own target. Here the 2014 angle is
the start of a fine search of release angles through the model itself (what the bird
will really fly), and the release point is the whole-pixel drag (the wire's) whose own
angle puts the path nearest the target. ``TrajectoryPlanner(original=True)`` returns
the 2014 planner's release points instead, to the pixel. :meth:`TrajectoryPlanner.first_hit`
finds the first object of a :class:`Scene` the bird would touch, which is what the
thesis' feasibility check (ch. 7.3.3) needs. The agents' aiming helpers live here too:
:func:`shootable` (the only releases they shoot), :func:`reachable_aim` and
:func:`farthest_reachable` (where to aim when no pig is in reach).

>>> from arena.vision.scene import Sling
>>> sling = Sling((113, 382, 12, 57))          # scale 69, reference point (119, 389)
>>> planner = TrajectoryPlanner()
>>> low, high = planner.release_points(sling, (600, 420))
>>> low.angle < high.angle, round(abs(planner.y_at(sling, low, 600) - 420), 1) <= 0.5
(True, True)
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from arena.server.protocol import shot_out_of_bounds
from arena.vision import planner_model as model
from arena.vision.planner_model import HIGHEST, SPEED_FACTOR, STRETCH, TIME_UNIT_MS
from arena.vision.scene import Point, Scene, SceneObject, Shape, Sling

AIM_BOUND, AIM_STEP = 0.03, 0.0005  # release angles tried around the 2014 angle, through the model
REFIT_RANGE = 0.10  # the speed factor is refitted within +-10 % of SPEED_FACTOR
MISS_PX = 2.0  # a best release whose path misses the target by more is no solution
BISECTIONS = 16  # steps of the search for the farthest reachable point


@dataclass(frozen=True)
class Release:
    """A release point: the integer drag ``(dx, dy)`` from the reference point (screen
    pixels, as on the wire), its release angle, and the flight angle and normalised
    launch speed (speed factor and stretch included) the model gives it."""

    drag: tuple[int, int]
    angle: float
    flight_angle: float
    speed: float

    @property
    def ux(self) -> float:
        return self.speed * math.cos(self.flight_angle)

    @property
    def uy(self) -> float:
        return self.speed * math.sin(self.flight_angle)

    def point(self, sling: Sling) -> tuple[int, int]:
        """The release point on the screen: reference point plus drag."""
        rx, ry = sling.reference_point
        return (rx + self.drag[0], ry + self.drag[1])

    def shot(self, sling: Sling, tap_ms: int = 0) -> tuple[int, int, int, int, int, int]:
        """``(fx, fy, dx, dy, t1, t2)`` for the wire: press at the reference point, drag, tap."""
        rx, ry = sling.reference_point
        return (rx, ry, self.drag[0], self.drag[1], 0, int(tap_ms))


@dataclass(frozen=True)
class Hit:
    """The first object a predicted path touches, where (screen px), and after how many ms."""

    object: SceneObject
    point: Point
    ms: float


@dataclass(frozen=True)
class TrajectoryPlanner:
    """The planner of docs/vision.md, section 6, with its current ``speed_factor``; ``drag`` is the
    length of the drag in sling-box heights (original agents drag 10 heights; any drag
    of at least 0.4 s gives full speed); ``original`` makes :meth:`release_points` the
    2014 planner's, to the pixel."""

    speed_factor: float = SPEED_FACTOR
    drag: float = model.DRAG_HEIGHTS
    original: bool = False

    # -- the model ----------------------------------------------------------------------

    def release(self, sling: Sling, dx: int, dy: int) -> Release:
        """The model's view of a drag: its release angle, flight angle and speed."""
        theta = math.atan2(dy, -dx)
        phi = model.flight_angle(theta)
        stretch = min(1.0, math.hypot(dx, dy) / (STRETCH * sling.scale))
        return Release((int(dx), int(dy)), theta, phi, model.speed(phi, self.speed_factor) * stretch)

    def y_at(self, sling: Sling, release: Release, x: float) -> float:
        """Screen y of the predicted path at screen x."""
        (rx, ry), s = sling.reference_point, sling.scale
        xn = (x - rx) / s
        return ry - s * (-0.5 / release.ux**2 * xn * xn + release.uy / release.ux * xn)

    def path(self, sling: Sling, release: Release, x_max: float = 840.0, step: float = 1.0) -> list[Point]:
        """Predicted screen points from the reference point to ``x_max``, every ``step`` px of x."""
        rx = sling.reference_point[0]
        xs = np.arange(rx, x_max + 1e-9, step)
        return [(float(x), self.y_at(sling, release, float(x))) for x in xs]

    def time_at_x(self, sling: Sling, release: Release, x: float) -> float:
        """Milliseconds after release until the bird reaches screen x, the 2014 tap formula
        ``((x - ref.x + 0.4 s cos phi) / s) / ux * 815`` (``phi`` the flight angle): the
        bird starts 0.4 s back along its flight, ``pullback_ms`` before the reference point.
        Our simulator taps by this clock."""
        s = sling.scale
        d = x - sling.reference_point[0] + s * STRETCH * math.cos(release.flight_angle)
        return d / s / release.ux * TIME_UNIT_MS

    def tap_time(self, sling: Sling, release: Release, target: Point, fraction: float) -> int:
        """The original agents' tap time (ms) for a tap at ``fraction`` of the way from the
        sling to the target (docs/vision.md, section 6): ``tap_x = sling.x + p (target.x - sling.x)``,
        truncated to a pixel as the 2014 agent's ``Point`` truncates it."""
        sx = sling.bbox[0]
        return self.tap_time_at_x(sling, release, int((int(target[0]) - sx) * fraction + sx))

    def tap_time_at_x(self, sling: Sling, release: Release, x: float) -> int:
        """:meth:`time_at_x` in whole milliseconds, as the 2014 planner returns it."""
        return int(self.time_at_x(sling, release, x))

    # -- aiming -------------------------------------------------------------------------

    def release_angles(self, sling: Sling, target: Point) -> list[float]:
        """The 2014 planner's low and high release angles (radians) for a target point
        (screen px): :func:`vision.planner_model.launch_angles`; [] out of reach."""
        x, y = model.normalised(*target, sling.reference_point, sling.scale)
        return model.launch_angles(x, y, self.speed_factor)

    def release_points(self, sling: Sling, target: Point) -> list[Release]:
        """The low and the high release for a target point (screen px), none when it is
        out of reach; the high one only below 75 degrees and when it differs.

        ``original``: the 2014 ``findReleasePoint`` of each 2014 angle (10 sling heights
        back, truncated). Otherwise: the release angle within ``AIM_BOUND`` of the 2014
        one whose path, through the model, passes nearest the target, then the whole-pixel
        drag whose own path passes nearest; a release missing by more than ``MISS_PX`` is
        dropped. The answers are remembered (a pure function of the planner, the sling and the
        target: the agents ask again for the same points, e.g. a level's pigs after a restart)."""
        return list(_remembered_releases(self, sling, (target[0], target[1])))

    def computed_release_points(self, sling: Sling, target: Point) -> list[Release]:
        """:meth:`release_points`, computed afresh."""
        angles = self.release_angles(sling, target)
        if self.original:
            rx, ry = sling.reference_point
            drags = (model.release_point((rx, ry), sling.bbox[3], theta) for theta in angles)
            return [self.release(sling, px - rx, py - ry) for px, py in drags]
        out: list[Release] = []
        for k, theta in enumerate(angles):
            r = self._integer_drag(sling, target, self._aim(sling, target, theta))
            if abs(self.y_at(sling, r, target[0]) - target[1]) > MISS_PX:
                continue
            if k == 1 and (r.angle >= HIGHEST or (out and r.drag == out[0].drag)):
                continue
            out.append(r)
        return out

    def low(self, sling: Sling, target: Point) -> Release | None:
        points = self.release_points(sling, target)
        return points[0] if points else None

    def high(self, sling: Sling, target: Point) -> Release | None:
        points = self.release_points(sling, target)
        return points[1] if len(points) > 1 else None

    def _aim(self, sling: Sling, target: Point, theta0: float) -> float:
        """The release angle near ``theta0`` whose modelled path passes nearest the target."""
        x, y = model.normalised(*target, sling.reference_point, sling.scale)
        thetas = theta0 + np.arange(-AIM_BOUND, AIM_BOUND + AIM_STEP / 2, AIM_STEP)
        phi = model.flight_angle(thetas)
        v = model.speed(phi, self.speed_factor)
        ux, uy = v * np.cos(phi), v * np.sin(phi)
        err = np.abs(-0.5 / ux**2 * x * x + uy / ux * x - y)
        return float(thetas[int(err.argmin())])

    def _integer_drag(self, sling: Sling, target: Point, theta: float) -> Release:
        length = self.drag * sling.bbox[3]
        fx, fy = -length * math.cos(theta), length * math.sin(theta)
        candidates = [
            self.release(sling, dx, dy)
            for dx in (math.floor(fx), math.ceil(fx))
            for dy in (math.floor(fy), math.ceil(fy))
        ]
        return min(candidates, key=lambda r: abs(self.y_at(sling, r, target[0]) - target[1]))

    # -- what the path meets ------------------------------------------------------------

    def first_hit(
        self, scene: Scene, release: Release, radius: float | None = None, objects: Iterable[SceneObject] | None = None
    ) -> Hit | None:
        """The first object (of ``objects``, default the scene's objects and hills) the
        bird, a disc of ``radius`` px (default: the sling bird's), touches on the predicted
        path; None if the path reaches the ground or leaves the frame first."""
        if scene.sling is None:
            return None
        sling = scene.sling
        r = radius if radius is not None else (scene.sling_bird.radius if scene.sling_bird else 0.0)
        pts = _path_points(sling, release, r, scene.ground if scene.ground is not None else 480)
        best: tuple[int, SceneObject] | None = None
        for o in objects if objects is not None else (*scene.objects, *scene.hills):
            i = _first_touch(pts, o, r)
            if i is not None and (best is None or i < best[0]):
                best = (i, o)
        if best is None:
            return None
        i, o = best
        x, y = float(pts[i, 0]), float(pts[i, 1])
        return Hit(o, (x, y), self.time_at_x(sling, release, x))

    # -- learning from what was seen ----------------------------------------------------

    def refit(self, sling: Sling, release: Release, points: Sequence[Point]) -> TrajectoryPlanner:
        """A planner whose speed factor fits observed path points (e.g. the trajectory dots
        of the last shot), by least squares on ``y_n - b x_n = -x_n^2 / (2 (v cos phi)^2) / f^2``
        after dropping points more than 3 px off (bounces); clamped to +-10 %. Too few
        points leave the factor as it is."""
        (rx, ry), s = sling.reference_point, sling.scale
        pts = np.array([p for p in points if p[0] > rx + 5], float).reshape(-1, 2)
        if len(pts) < 3:
            return self
        xn, yn = model.normalised(pts[:, 0], pts[:, 1], (rx, ry), s)
        v = release.speed / self.speed_factor  # the speed without the factor
        b = math.tan(release.flight_angle)
        c = -0.5 * xn**2 / (v * math.cos(release.flight_angle)) ** 2
        d = yn - b * xn
        keep = np.ones(len(xn), bool)
        k = 1.0 / self.speed_factor**2
        for _ in range(3):
            if keep.sum() < 3:
                break
            k = float((c[keep] * d[keep]).sum() / max((c[keep] ** 2).sum(), 1e-12))
            keep = np.abs(c * k - d) * s <= 3.0
        if k <= 0:
            return self
        lo, hi = SPEED_FACTOR * (1 - REFIT_RANGE), SPEED_FACTOR * (1 + REFIT_RANGE)
        return dataclasses.replace(self, speed_factor=min(hi, max(lo, 1.0 / math.sqrt(k))))


@functools.lru_cache(maxsize=4096)
def _remembered_releases(planner: TrajectoryPlanner, sling: Sling, target: Point) -> tuple[Release, ...]:
    """:meth:`TrajectoryPlanner.release_points`, remembered."""
    return tuple(planner.computed_release_points(sling, target))


@functools.lru_cache(maxsize=1024)
def _path_points(sling: Sling, release: Release, r: float, ground: int) -> np.ndarray:
    """The predicted path (screen px, every half pixel of x from the reference point) up to
    where the disc of radius ``r`` reaches the ground or the frame's right edge; read-only,
    remembered (:meth:`TrajectoryPlanner.first_hit` asks it once per object in the way)."""
    (rx, ry), s = sling.reference_point, sling.scale
    xs = np.arange(rx, 840.0, 0.5)
    xn = (xs - rx) / s
    ys = ry - s * (-0.5 / release.ux**2 * xn**2 + release.uy / release.ux * xn)
    below = np.nonzero(ys + r >= ground)[0]
    end = int(below[0]) + 1 if len(below) else len(xs)
    pts = np.stack([xs[:end], ys[:end]], 1)
    pts.flags.writeable = False
    return pts


# -- aiming helpers of the agents ----------------------------------------------------


def farthest_reachable(planner: TrajectoryPlanner, sling: Sling, toward: Point) -> tuple[Point, list[Release]] | None:
    """The farthest point the planner can reach on the ray from the reference point
    through ``toward``, with its release points; None if ``toward`` is not right of the
    reference point (no drag pulling left reaches it).

    The planner's reach (the safety parabola of docs/vision.md, section 6) is convex and holds the
    points just right of the reference point, so the ray's reachable part is one segment
    from the reference point: its far end is found by doubling, then bisection."""
    (rx, ry), (tx, ty) = sling.reference_point, toward
    if tx <= rx:
        return None

    def at(t: float) -> Point:
        return (rx + t * (tx - rx), ry + t * (ty - ry))

    lo, found = 0.0, None
    hi = 1.0
    while releases := planner.release_points(sling, at(hi)):  # bounded: the reach is
        lo, found, hi = hi, releases, 2 * hi  # a few screens wide at most
    for _ in range(BISECTIONS):
        mid = (lo + hi) / 2
        releases = planner.release_points(sling, at(mid))
        if releases:
            lo, found = mid, releases
        else:
            hi = mid
    return (at(lo), found) if found else None


def shootable(sling: Sling, release: Release) -> bool:
    """Whether the agents shoot ``release``: its drag pulls left (dx < 0) and its release point
    lies inside the server's bounds (a steep downward shot's does not: docs/protocol.md, section 7)."""
    return release.drag[0] < 0 and shot_out_of_bounds(*sling.reference_point, *release.drag) is None


def reachable_aim(
    planner: TrajectoryPlanner, sling: Sling, aims: Iterable[Point], pigs: Sequence[Point]
) -> tuple[Point, list[Release], bool] | None:
    """The first of ``aims`` (taken one at a time) with a :func:`shootable` release, else the
    farthest reachable point towards the pigs' centroid (:func:`farthest_reachable`): the
    point, its shootable releases, and whether it is one of ``aims``; None if no pig."""
    for aim in aims:
        releases = [r for r in planner.release_points(sling, aim) if shootable(sling, r)]
        if releases:
            return aim, releases, True
    if not pigs:
        return None
    centroid = (sum(p[0] for p in pigs) / len(pigs), sum(p[1] for p in pigs) / len(pigs))
    far = farthest_reachable(planner, sling, centroid)
    if far is None:
        return None
    releases = [r for r in far[1] if shootable(sling, r)]
    return (far[0], releases, False) if releases else None


def _first_touch(pts: np.ndarray, o: SceneObject, r: float) -> int | None:
    """Index of the first path point (in increasing x, as :func:`_path_points` has them) within
    ``r`` px of an object's outline (or inside it)."""
    x0, y0, x1, y1 = o.extent
    xs = pts[:, 0]
    lo, hi = int(np.searchsorted(xs, x0 - r, "left")), int(np.searchsorted(xs, x1 + r, "right"))
    ys = pts[lo:hi, 1]
    near = lo + np.nonzero((ys >= y0 - r) & (ys <= y1 + r))[0]
    if not len(near):
        return None
    p = pts[near]
    if o.shape is Shape.CIRCLE:
        d = np.hypot(p[:, 0] - o.centre[0], p[:, 1] - o.centre[1]) - o.radius
    else:
        d = _polygon_distance(p, np.asarray(o.vertices, float))
    hit = np.nonzero(d <= r)[0]
    return int(near[hit[0]]) if len(hit) else None


def _polygon_distance(p: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Distance from points (m, 2) to a simple polygon (n, 2); 0 inside (the even-odd rule)."""
    px, py = p[:, :1], p[:, 1:]  # (m, 1): against every edge at once
    ax, ay = v[:, 0], v[:, 1]
    by = np.concatenate((ay[1:], ay[:1]))  # each edge from a to b, the next vertex
    abx, aby = np.concatenate((ax[1:], ax[:1])) - ax, by - ay
    t = np.minimum(np.maximum(((px - ax) * abx + (py - ay) * aby) / np.maximum(abx * abx + aby * aby, 1e-12), 0), 1)
    d = np.hypot(px - (ax + t * abx), py - (ay + t * aby)).min(1)
    crosses = ((ay > py) != (by > py)) & (px < ax + (py - ay) * abx / np.where(aby == 0, 1e-12, aby))
    return np.where(crosses.sum(1) % 2 == 1, 0.0, d)
