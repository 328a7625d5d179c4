"""pymunk shapes for terrain and objects, and the checks a level must pass (:func:`validate`).

Terrain is static: the ground is a thick box below ``world.ground`` that reaches past
both world edges, hills are split into convex pieces, platforms are boxes. Objects
become one dynamic body each with one or more convex shapes in body coordinates.
"""

from __future__ import annotations

import pymunk
import pymunk.autogeometry

from arena.sim.birds.camera import Camera
from arena.sim.birds.level import Level, LevelError
from arena.sim.birds.objects import GameObject, level_objects, terrain_objects
from arena.sim.birds.physics import ARENA, PHYSICS
from arena.sim.birds.shapes import TNT_SIZE

#: A penetration deeper than this between two bodies at the start is an overlap (world units).
OVERLAP_TOLERANCE = 0.01
GROUND_DEPTH = 2.0
_GROUND_MARGIN = 50.0


def _ccw(vertices) -> list[tuple[float, float]]:
    pts = [(float(x), float(y)) for x, y in vertices]
    signed = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]))
    return pts if signed > 0 else pts[::-1]


def hill_pieces(vertices) -> list[list[tuple[float, float]]]:
    """Convex pieces of a simple polygon (pymunk's convex decomposition)."""
    pts = _ccw(vertices)
    pieces = pymunk.autogeometry.convex_decomposition(pts + [pts[0]], 0.0)
    return [[(p.x, p.y) for p in piece[:-1]] for piece in pieces]


def _orient(a, b, c) -> float:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _segments_touch(p1, p2, q1, q2) -> bool:
    """Whether the closed segments p1p2 and q1q2 share a point."""
    d1, d2, d3, d4 = _orient(q1, q2, p1), _orient(q1, q2, p2), _orient(p1, p2, q1), _orient(p1, p2, q2)
    if d1 * d2 < 0 and d3 * d4 < 0:  # a proper crossing
        return True

    def on(a, b, c, d):  # c collinear with ab (d == 0) and within its box
        return d == 0 and min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])

    return on(q1, q2, p1, d1) or on(q1, q2, p2, d2) or on(p1, p2, q1, d3) or on(p1, p2, q2, d4)


def polygon_problem(vertices) -> str | None:
    """Why ``vertices`` is not a simple polygon with an area (None if it is one).

    >>> polygon_problem([(0, 0), (2, 0), (2, 2), (0, 2)]) is None    # a square
    True
    >>> polygon_problem([(0, 0), (2, 2), (2, 0), (0, 2)])            # a bow tie
    'edge 0 meets edge 2'
    >>> polygon_problem([(0, 0), (1, 0), (2, 0)])
    'it has no area'
    """
    pts = [tuple(map(float, v)) for v in vertices]
    n = len(pts)
    for i in range(n):
        for j in range(i + 2, n - (i == 0)):  # every pair of non-adjacent edges
            if _segments_touch(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n]):
                return f"edge {i} meets edge {j}"
    if abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]))) < 1e-9:
        return "it has no area"
    return None


def terrain_shapes(level: Level, body: pymunk.Body) -> list[pymunk.Shape]:
    """Static shapes of the ground, hills and platforms on ``body`` (a static body)."""
    w, g = level.world.width, level.world.ground
    ground = pymunk.Poly(
        body,
        [
            (-_GROUND_MARGIN, g - GROUND_DEPTH),
            (w + _GROUND_MARGIN, g - GROUND_DEPTH),
            (w + _GROUND_MARGIN, g),
            (-_GROUND_MARGIN, g),
        ],
    )
    ground.owner = "the ground"
    shapes: list[pymunk.Shape] = [ground]
    for obj in terrain_objects(level):
        if obj.kind == "hill":
            pieces = [pymunk.Poly(body, piece) for piece in hill_pieces(obj.vertices)]
            name = f"hills[{-1 - obj.id}]"
        else:
            pieces = [pymunk.Poly(body, list(obj.vertices))]
            name = f"platforms[{-1 - obj.id - len(level.hills)}]"
        for piece in pieces:
            piece.owner = name
        shapes.extend(pieces)
    return shapes


def object_shapes(obj: GameObject, body: pymunk.Body, physics: str = ARENA) -> list[pymunk.Shape]:
    """The shapes of one movable object as the ``physics`` profile builds it, in body
    coordinates (the body carries position and angle)."""
    if obj.kind in ("block", "pig"):
        profile = PHYSICS[physics]
        spec = profile.blocks[obj.shape] if obj.kind == "block" else profile.pigs[obj.type]
        pieces = spec.pieces()
        if not pieces:  # a disc
            return [pymunk.Circle(body, spec.radius)]
        return [pymunk.Poly(body, list(piece), radius=0.0) for piece in pieces]
    if obj.kind == "tnt":
        return [pymunk.Poly.create_box(body, (TNT_SIZE, TNT_SIZE))]
    return [pymunk.Circle(body, obj.radius)]


def _describe(level: Level, index: int) -> str:
    nb, np_ = len(level.blocks), len(level.pigs)
    if index < nb:
        return f"blocks[{index}]"
    if index < nb + np_:
        return f"pigs[{index - nb}]"
    return f"tnt[{index - nb - np_}]"


def validate(level: Level, strict: bool = True) -> None:
    """Check a level completely; raise LevelError on the first problem found.

    ``strict`` (the default, and always for our own format) also refuses bodies that
    overlap each other or the terrain at the start (:func:`check_layout`); an
    imported level whose overlaps are resolved by settling (``sim.birds.settle``) is
    checked without it."""
    src = level.source
    w = level.world
    if not isinstance(level.physics, str) or level.physics not in PHYSICS:
        raise LevelError(src, "physics", f"unknown physics profile {level.physics!r} (one of {', '.join(PHYSICS)})")
    if w.width <= 0 or w.height <= 0:
        raise LevelError(src, "world", f"size must be positive, got {w.width} x {w.height}")
    if not 0 <= w.ground < w.height:
        raise LevelError(src, "world.ground", f"{w.ground} is outside the world height {w.height}")
    if not level.pigs:
        raise LevelError(src, "pigs", "no pig: a level needs at least one")
    if not level.birds:
        raise LevelError(src, "birds", "no bird: a level needs at least one")
    if not 1 <= len(level.stars) <= 3 or list(level.stars) != sorted(level.stars) or min(level.stars) <= 0:
        raise LevelError(src, "stars", f"expected 1-3 positive ascending score thresholds, got {list(level.stars)}")
    for i, h in enumerate(level.hills):
        if len(h.vertices) < 3:
            raise LevelError(src, f"hills[{i}].vertices", f"a polygon needs 3 or more points, got {len(h.vertices)}")
    for i, p in enumerate(level.platforms):
        if p.width <= 0 or p.height <= 0:
            raise LevelError(src, f"platforms[{i}]", f"size must be positive, got {p.width} x {p.height}")
    check_layout(level, strict)


def check_layout(level: Level, strict: bool = True) -> None:
    """Objects inside the world, the sling usable and (``strict``) no overlaps at the start."""
    src, w = level.source, level.world
    if not (0 <= level.sling.x <= w.width and w.ground - 1e-9 <= level.sling.y <= w.height):
        raise LevelError(src, "sling", f"({level.sling.x}, {level.sling.y}) is outside the world above the ground")
    cam = Camera.of(level)
    bx, by, bw, bh = cam.sling_box
    rx, ry = cam.reference_point
    if bx >= 300 or rx > 600 - 1:
        raise LevelError(src, "sling", f"too far right: its box starts at x = {bx} px (must be < 300)")
    if by < 60 or ry < 100:
        raise LevelError(src, "sling", f"too high: its box starts at y = {by} px (must be >= 60)")

    for i, h in enumerate(level.hills):
        try:  # pymunk's decomposition silently "repairs" crossing edges: check first
            problem = polygon_problem(h.vertices)
            hill_pieces(h.vertices)
        except (AssertionError, ValueError) as e:
            problem = str(e)
        if problem:
            raise LevelError(src, f"hills[{i}]", f"not a simple polygon: {problem}")

    for obj in level_objects(level) + terrain_objects(level):
        x0, y0, x1, y1 = obj.bounds()
        if x0 < -1e-9 or y0 < -1e-9 or x1 > w.width + 1e-9 or y1 > w.height + 1e-9:
            name = (
                _describe(level, obj.id)
                if obj.id >= 0
                else (f"hills[{-1 - obj.id}]" if obj.kind == "hill" else f"platforms[{-1 - obj.id - len(level.hills)}]")
            )
            raise LevelError(
                src,
                name,
                f"outside the world: spans x {x0:.3f}..{x1:.3f}, y {y0:.3f}..{y1:.3f} of {w.width} x {w.height}",
            )
    if strict:
        check_overlaps(level)


def check_overlaps(level: Level) -> None:
    """No body penetrates another body or the terrain by more than ``OVERLAP_TOLERANCE``."""
    src, objects = level.source, level_objects(level)
    space = pymunk.Space()
    space.add(*terrain_shapes(level, space.static_body))
    for obj in objects:
        body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        body.position, body.angle = (obj.x, obj.y), obj.angle
        shapes = object_shapes(obj, body, level.physics)
        for s in shapes:
            s.owner = _describe(level, obj.id)
        for s in shapes:
            for hit in space.shape_query(s):
                # pymunk signs the distance by the query's shape order: its size is the depth
                depth = max((abs(p.distance) for p in hit.contact_point_set.points), default=0.0)
                if depth > OVERLAP_TOLERANCE:
                    raise LevelError(
                        src, s.owner, f"overlaps {hit.shape.owner} by {depth:.3f} world units at the start"
                    )
        space.add(body, *shapes)
