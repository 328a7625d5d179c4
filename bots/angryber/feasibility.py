"""Which tree nodes can be targets (thesis Sec. 7.3.3), and with which shot.

A node is feasible when a trajectory of the planner aimed at it touches it first (or at
the same moment as another object, at a corner where they meet):

- The aim point is the node's centre (the centre of its extent). The low (direct) path
  to it reaches a node's left face, the high one its top. A node wider than it is tall
  is also aimed at a quarter of its width from its left end, at mid-height: a plank
  whose middle carries posts is still open at its ends.
- Low releases are tried first, to every aim point, and win when they work (the direct
  shot has priority); then the high ones. "Touches it first" is what
  :meth:`TrajectoryPlanner.first_hit` says, the bird a disc of the sling bird's radius:
  it touches one of the node's member objects no later than any other obstacle.
- A pig is feasible behind material shelters. A trajectory that reaches it with nothing
  in the way is taken first (the low, then the high); when none does, only the hills
  (terrain) count as obstacles, so a pig is infeasible exactly when a hill is met before
  it on every trajectory.
- The white bird is tested with its egg instead. The drop point is ``EGG_DROP_RADII``
  bird radii (at least 1 px each) above the node's top, at its centre x; the bird, shot
  through it (low release first, then high), must reach that x before touching
  anything, and the first outline below the drop point on the vertical line through it
  (the egg falls straight down) must be the node's. For pigs, again, only hills
  obstruct, both the flight and the fall.
- Nodes entirely right of the rightmost pig, rolling stone or rolling wood (their left
  edge at or past its right edge) are infeasible whatever the paths.

Speed: ``first_hit`` is asked where the path meets the node, then only about the
obstacles the path's disc may meet before that point. A path is a parabola in x, so
those obstacles follow at once (vectorised) from the path's y-range over each
obstacle's x-range; they are asked about one at a time from the left, until the rest
start right of the first touch found.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from arena.bots.angryber.tree import Node, SceneTree
from arena.bots.planner import Hit, Release, TrajectoryPlanner, shootable
from arena.vision.scene import Point, Scene, SceneObject, Shape, Sling

ROLLING_LIMIT = ("pig", "rolling_stone", "rolling_wood")  # nothing right of the rightmost of these
EGG_DROP_RADII = 3.0  # the white bird passes this many of its radii above the node's top


@dataclass(frozen=True)
class Target:
    """A feasible node and the shot that reaches it: ``trajectory`` 'low' or 'high',
    ``aim`` the point the release is aimed at (the node's centre; with ``egg`` the white
    bird's drop point above the node)."""

    node: Node
    release: Release
    trajectory: str
    aim: Point
    egg: bool = False


def feasible_targets(
    tree: SceneTree,
    scene: Scene,
    planner: TrajectoryPlanner | None = None,
    bird: str | None = None,
    radius: float | None = None,
) -> list[Target]:
    """The feasible nodes of ``tree`` (built from ``scene.objects``) for ``bird`` (a colour,
    default the sling bird's), in node order, each with its shot. ``radius`` is the bird's
    (default the sling bird's). No sling, no targets."""
    if scene.sling is None or not len(tree):
        return []
    planner = planner or TrajectoryPlanner()
    bird = bird or (scene.sling_bird.colour if scene.sling_bird else "red")
    r = radius if radius is not None else (scene.sling_bird.radius if scene.sling_bird else 0.0)
    limit = max((n.extent[2] for n in tree if n.target_class in ROLLING_LIMIT), default=math.inf)
    test = _egg_target if bird == "white" else _direct_target
    out = []
    for node in tree:
        if node.extent[0] >= limit:
            continue
        target = _reached(partial(test, planner, scene, node, r=r), scene, node)
        if target is not None:
            out.append(target)
    return out


def _reached(test: Callable[[Sequence[SceneObject]], Target | None], scene: Scene, node: Node) -> Target | None:
    """``test`` with every object and hill in the way; for a pig sheltered by blocks (not by
    hills), with the hills and its own shelter's members only: still a target (Sec. 7.3.3)."""
    target = test((*scene.objects, *scene.hills))
    if target is None and node.target_class == "pig":
        target = test((*scene.hills, *node.members))
    return target


def _sling(scene: Scene) -> Sling:
    """The scene's sling (``feasible_targets`` finds no targets without one)."""
    if scene.sling is None:
        raise ValueError("feasibility: the scene has no sling")
    return scene.sling


def other_trajectory(
    target: Target, scene: Scene, planner: TrajectoryPlanner | None = None, radius: float | None = None
) -> Target | None:
    """``target``'s node by the trajectory it was not given (high for low, low for high), tested as
    :func:`feasible_targets` tests it (a pig's shelters do not count); None if that one does not
    reach it, and for an egg drop."""
    if target.egg or scene.sling is None:
        return None
    planner = planner or TrajectoryPlanner()
    r = radius if radius is not None else (scene.sling_bird.radius if scene.sling_bird else 0.0)
    kind = ("high",) if target.trajectory == "low" else ("low",)
    return _reached(partial(_direct_target, planner, scene, target.node, r=r, kinds=kind), scene, target.node)


def _direct_target(
    planner: TrajectoryPlanner,
    scene: Scene,
    node: Node,
    obstacles: Sequence[SceneObject],
    r: float,
    kinds: tuple[str, ...] = ("low", "high"),
) -> Target | None:
    """The node's first aim point and trajectory (in the order ``kinds``) that reaches it."""
    x0, y0, x1, y1 = node.extent
    aims = [node.centre] + ([(x0 + (x1 - x0) / 4, (y0 + y1) / 2)] if x1 - x0 > y1 - y0 else [])
    sling = _sling(scene)
    releases: dict[int, list[Release]] = {}
    for kind in kinds:
        k = ("low", "high").index(kind)
        for i, aim in enumerate(aims):
            if i not in releases:
                releases[i] = planner.release_points(sling, aim)
            if len(releases[i]) <= k or not shootable(sling, releases[i][k]):
                continue
            if _reaches(planner, scene, releases[i][k], node, obstacles, r):
                return Target(node, releases[i][k], kind, aim)
    return None


def _reaches(
    planner: TrajectoryPlanner, scene: Scene, release: Release, node: Node, obstacles: Sequence[SceneObject], r: float
) -> bool:
    """Whether the path touches one of the node's members no later than any other obstacle
    (a bird touching two objects at once, at a corner, touches the node)."""
    own = _first_hit(planner, scene, release, node.members, r)
    if own is None:
        return False
    others = [
        o
        for o in _on_the_way(planner, scene, release, obstacles, own.point[0], r)
        if not any(o is m for m in node.members)
    ]
    first = _first_hit(planner, scene, release, others, r, until=own.point[0])
    return first is None or first.point[0] >= own.point[0]


def _first_hit(
    planner: TrajectoryPlanner,
    scene: Scene,
    release: Release,
    objects: Sequence[SceneObject],
    r: float,
    until: float = math.inf,
) -> Hit | None:
    """``planner.first_hit`` among ``objects`` (None: none of them is touched before the
    bird's centre passes ``until``), asked one object at a time from the left: the disc
    cannot touch an object before its centre is within ``r`` of the object's left edge,
    so objects starting right of the first touch found need no asking."""
    best = None
    for o in sorted(objects, key=lambda o: o.extent[0]):
        if o.extent[0] - r > min(until, best.point[0] if best else math.inf):
            break
        hit = planner.first_hit(scene, release, r, (o,))
        if hit is not None and (best is None or hit.point[0] < best.point[0]):
            best = hit
    return best


def _egg_target(
    planner: TrajectoryPlanner, scene: Scene, node: Node, obstacles: Sequence[SceneObject], r: float
) -> Target | None:
    x = node.centre[0]
    drop = (x, node.extent[1] - EGG_DROP_RADII * max(r, 1.0))
    if not _egg_lands_on(node, obstacles, drop):
        return None
    sling = _sling(scene)
    for kind, release in zip(("low", "high"), planner.release_points(sling, drop)):
        if not shootable(sling, release):
            continue
        hit = _first_hit(planner, scene, release, _on_the_way(planner, scene, release, obstacles, x, r), r, until=x)
        if hit is None or hit.point[0] >= x:
            return Target(node, release, kind, drop, egg=True)
    return None


def _egg_lands_on(node: Node, obstacles: Sequence[SceneObject], drop: Point) -> bool:
    """Whether the first outline below ``drop`` on the vertical through it is the node's."""
    best, first = math.inf, None
    for o in obstacles:
        span = vertical_span(o, drop[0])
        if span is not None and span[1] > drop[1] and max(span[0], drop[1]) < best:
            best, first = max(span[0], drop[1]), o
    return first is not None and any(first is m for m in node.members)


def vertical_span(o: SceneObject, x: float) -> tuple[float, float] | None:
    """(top, bottom) screen y where the vertical line at ``x`` crosses ``o``'s outline, None if it misses."""
    if o.shape is Shape.CIRCLE:
        dx = x - o.centre[0]
        if abs(dx) > o.radius:
            return None
        h = math.sqrt(o.radius**2 - dx * dx)
        return (o.centre[1] - h, o.centre[1] + h)
    ys = []
    v = o.vertices
    for (ax, ay), (bx, by) in zip(v, v[1:] + v[:1]):
        if min(ax, bx) <= x <= max(ax, bx) and ax != bx:
            ys.append(ay + (x - ax) * (by - ay) / (bx - ax))
    return (min(ys), max(ys)) if ys else None


def _on_the_way(
    planner: TrajectoryPlanner, scene: Scene, release: Release, objects: Sequence[SceneObject], x_limit: float, r: float
) -> list[SceneObject]:
    """The objects a path's disc of radius ``r`` may touch while its centre is left of
    ``x_limit``: those whose extent, grown by ``r``, the path's y-range over the grown
    extent's x-range (cut at ``x_limit``) meets."""
    if not objects:
        return []
    ext = np.array([o.extent for o in objects], float)
    x0, x1 = ext[:, 0] - r, np.minimum(ext[:, 2] + r, x_limit)
    sling = _sling(scene)
    rx = sling.reference_point[0]
    x0 = np.maximum(x0, rx)
    ya, yb = planner.y_at(sling, release, x0), planner.y_at(sling, release, x1)
    apex_x = rx + sling.scale * release.ux * release.uy  # where the path is highest: x_n = ux uy (unit gravity)
    apex_y = planner.y_at(sling, release, apex_x)
    top = np.where((x0 <= apex_x) & (apex_x <= x1), apex_y, np.minimum(ya, yb))
    bottom = np.maximum(ya, yb)
    keep = (x0 <= x1) & (top <= ext[:, 3] + r) & (bottom >= ext[:, 1] - r)
    return [o for o, k in zip(objects, keep) if k]
