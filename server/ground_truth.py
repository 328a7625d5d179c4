"""The ground truth of a running game as Science Birds sends it (docs/protocol.md,
section 8): one GeoJSON-like FeatureCollection, in screenshot pixels (origin top-left, y down).

Features, in the game's order: Ground (``yindex``: the first pixel row of the ground),
Slingshot (the sling box the original vision reports, as a 4-corner polygon),
Trajectory (the dots of the last shot, a MultiPoint; only after a shot), then pigs,
birds (on the sling, waiting and in flight), round, triangular and hollow blocks,
rectangular blocks, TNT, and terrain (platforms and hills). Every object is a Polygon
of its collider outline, one open contour of whole-pixel vertices; a round body's
collider is drawn as a CIRCLE_VERTICES-gon. An object all of whose vertices lie past
one edge of the frame (or below the ground line) is left out.

Ids are strings, stable for an object's life: Ground "-1", Slingshot "-2", Trajectory
"-3", terrain "-4", "-5", ..., the level's k-th bird "-1000-k" (waiting and in flight),
every other body its world id ("0", "1", ...). Labels are "Object" but for Ground,
Slingshot and Trajectory; with ``dev`` they are the Science Birds sprite names
(``wood_rect_big_1``, ``pig_basic_small_1``, ``bird_red_1``, "TNT", "Platform"; the
last number is the damage stage, 1 intact to 4) and every object but Trajectory has
``currentLife`` (its hit points; 3.402823e38 for the unbreakable). ``colormap`` is, as in
the real game, its sprite's colour map (vision.colour_maps: the main colours of the real
game's sprite, as 8-bit RRRGGGBB codes, docs/vision.md section 9), not the colours our frame
draws it in; [] for Ground, Slingshot and Trajectory and for an egg (no sprite map).

Noise (``rng`` given): every pig, block and TNT is shifted by one seeded random whole
offset in {-1, 0, 1} px per axis, and its colour shares are multiplied by 1 + N(0, 0.1)
(at least 0) and renormalised.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from arena.sim.birds.camera import SCREEN_WIDTH, Camera
from arena.sim.birds.materials import PIG_HIT_POINTS, block_hit_points
from arena.sim.birds.objects import GameObject, bird_object, terrain_objects
from arena.sim.birds.render import queue_layout, trajectory_dots
from arena.sim.birds.shapes import BLOCKS
from arena.sim.birds.world import World
from arena.vision.colour_maps import sprite_colour_map

CIRCLE_VERTICES = 16
UNBREAKABLE = 3.402823e38  # C#'s float.MaxValue as the game prints it
COLOUR_NOISE = 0.1
SHAPE_LABELS = {
    "RectBig": "rect_big",
    "RectFat": "rect_fat",
    "RectMedium": "rect_medium",
    "RectSmall": "rect_small",
    "RectTiny": "rect_tiny",
    "SquareHole": "square_hole",
    "SquareSmall": "square_small",
    "SquareTiny": "square_tiny",
    "Circle": "circle",
    "CircleSmall": "circle_small",
    "Triangle": "triang",
    "TriangleHole": "triang_hole",
}
LEVEL_BIRD_ID = -1000  # the level's k-th bird is LEVEL_BIRD_ID - k


def feature(fid: str, label: str, geometry: dict, **properties) -> dict:
    """A Feature; ``properties`` after ``id`` and ``label``, in the game's order."""
    return {"type": "Feature", "geometry": geometry, "properties": {"id": fid, "label": label, **properties}}


def polygon(contour: list[list[int]]) -> dict:
    return {"type": "Polygon", "coordinates": [contour]}


def ground_truth(
    world: World | None, level_birds: dict[int, int], dev: bool = False, rng: np.random.Generator | None = None
) -> list[dict]:
    """The FeatureCollection (in its one-element list) of ``world``; ``level_birds`` maps the
    world id of a launched bird to its index in the level's birds; ``rng`` adds the noise."""
    if world is None:
        return [{"type": "FeatureCollection", "features": []}]
    cam, level = world.camera, world.level
    ground = math.ceil(cam.to_screen(0.0, level.world.ground)[1] - 0.5)
    life = {"currentLife": UNBREAKABLE} if dev else {}
    x, y, w, h = cam.sling_box
    features = [
        feature("-1", "Ground", {}, yindex=ground, colormap=[]),
        feature("-2", "Slingshot", polygon([[x, y], [x, y + h], [x + w, y + h], [x + w, y]]), colormap=[], **life),
    ]
    if world.trajectory:
        dots = [[round(px), round(py)] for px, py in trajectory_dots(cam, world.trajectory)]
        features.append(feature("-3", "Trajectory", {"type": "MultiPoint", "coordinates": dots}, colormap=[]))
    objects = sorted(world.objects(), key=_order)
    bodies = [(o, _object_id(o, level_birds), world.entities[o.id].hit_points) for o in objects if o.kind != "bird"]
    birds = [(o, _object_id(o, level_birds), math.inf) for o in objects if o.kind == "bird"]
    birds.extend(_waiting_birds(world, cam))
    pigs = [b for b in bodies if b[0].kind == "pig"]
    others = [b for b in bodies if b[0].kind != "pig"]
    terrain = [(t, str(t.id - 3), math.inf) for t in terrain_objects(level)]
    for o, fid, hp in pigs + birds + others + terrain:
        noisy = rng if o.kind in ("pig", "block", "tnt") else None  # the noise moves bodies only
        shift = (0, 0) if noisy is None else tuple(int(v) for v in noisy.integers(-1, 2, size=2))
        contour = [[round(px) + shift[0], round(py) + shift[1]] for px, py in _outline(o, cam)]
        if _off_screen(contour, ground):
            continue
        colours = list(sprite_colour_map(o.kind, o.type))
        if noisy is not None:
            colours = _perturbed(colours, noisy)
        extra = {"currentLife": UNBREAKABLE if math.isinf(hp) else float(hp)} if dev else {}
        features.append(
            feature(
                fid,
                _label(o, hp) if dev else "Object",
                polygon(contour),
                colormap=[{"color": c, "percent": share} for c, share in colours],
                **extra,
            )
        )
    return [{"type": "FeatureCollection", "features": features}]


_KIND_ORDER = {"pig": 0, "bird": 1, "egg": 1, "block": 2, "tnt": 4}


def _order(o: GameObject) -> tuple[int, int]:
    """pigs, birds, non-rectangular blocks, rectangles, TNT; then by id."""
    rank = _KIND_ORDER[o.kind]
    if o.kind == "block" and BLOCKS[o.shape].kind == "rect" and not o.hole:
        rank = 3
    return rank, o.id


def _object_id(o: GameObject, level_birds: dict[int, int]) -> str:
    return str(LEVEL_BIRD_ID - level_birds[o.id]) if o.id in level_birds else str(o.id)


def _waiting_birds(world: World, cam: Camera) -> list[tuple[GameObject, str, float]]:
    """The birds on the sling and in the queue, where they are drawn; the k-th of the
    level's birds has id LEVEL_BIRD_ID - k."""
    first = len(world.level.birds) - len(world.waiting)  # level index of waiting[0]
    out, k = [], 0
    for colour, cx, cy, r in queue_layout(world.level, world.waiting, cam):
        while world.waiting[k] != colour:  # the queue skips birds it cannot draw
            k += 1
        bx, by = cam.to_world(cx, cy)
        bird = replace(bird_object(0, colour, bx, by), radius=r / cam.ppu)  # as drawn in the queue
        out.append((bird, str(LEVEL_BIRD_ID - first - k), math.inf))
        k += 1
    return out


def _outline(o: GameObject, cam: Camera) -> list[tuple[float, float]]:
    if o.vertices:
        return [cam.to_screen(x, y) for x, y in o.vertices]
    cx, cy = cam.to_screen(o.x, o.y)
    r = o.radius * cam.ppu
    return [
        (cx + r * math.cos(2 * math.pi * k / CIRCLE_VERTICES), cy - r * math.sin(2 * math.pi * k / CIRCLE_VERTICES))
        for k in range(CIRCLE_VERTICES)
    ]


def _off_screen(contour: list[list[int]], ground: int) -> bool:
    xs, ys = [p[0] for p in contour], [p[1] for p in contour]
    return max(xs) < 0 or min(xs) > SCREEN_WIDTH or max(ys) < 0 or min(ys) > ground


def _label(o: GameObject, hp: float) -> str:
    """The Science Birds sprite name; the last number is the damage stage (1 intact .. 4)."""
    if o.kind in ("hill", "platform"):
        return "Platform"
    if o.kind == "tnt":
        return "TNT"
    if o.kind == "egg":
        return "unknown"
    if o.kind == "bird":
        return f"bird_{o.type}_1"
    full = PIG_HIT_POINTS[o.type] if o.kind == "pig" else block_hit_points(o.shape, o.type)
    stage = 1 + min(3, int(4 * (1 - hp / full)))
    if o.kind == "pig":
        return f"pig_basic_{o.type}_{stage}"
    return f"{o.type}_{SHAPE_LABELS[o.shape]}_{stage}"


def _perturbed(colours: list[tuple[int, float]], rng: np.random.Generator) -> list[tuple[int, float]]:
    if not colours:
        return colours
    shares = np.maximum(0.0, np.array([s for _, s in colours]) * (1 + rng.normal(0.0, COLOUR_NOISE, len(colours))))
    total = shares.sum() or 1.0
    return [(c, round(float(s / total), 4)) for (c, _), s in zip(colours, shares)]
