"""Angry Birds simulator speed: wall time per shot and our overhead over bare pymunk.

For levels of about 20, 60 and 150 bodies (towers of wood / ice / stone with pigs),
several shots each (release angles 15..60 degrees, full stretch; the fastest of
``--repeat`` runs of each): the wall time from launch to settled, the real-time factor
(simulated / wall seconds), and our cost per step against bare ``pymunk.Space.step`` on the
same bodies (same shapes, materials, gravity, solver settings and launched bird, no damage, abilities or bookkeeping),
stepped as many times, in the same run.

    python benchmarks/sim_birds.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import pymunk

from arena.sim.birds import Shot, World, from_dict
from arena.sim.birds.geometry import object_shapes, terrain_shapes
from arena.sim.birds.materials import BIRD, MATERIALS, PIG, TERRAIN, TNT
from arena.sim.birds.world import DT, SETTLED_SPEED, SLEEP_TIME

ANGLES = (15, 25, 35, 45, 60)


def tower_level(towers: int, floors: int) -> dict:
    """``towers`` two-post towers of ``floors`` floors, a pig on each ground floor."""
    width = max(21.0, 12.0 + 1.9 * towers)
    blocks, pigs = [], []
    for t in range(towers):
        cx, y = 11.0 + 1.9 * t, 1.0
        for f in range(floors):
            material = ("wood", "ice", "stone")[(t + f) % 3]
            for dx in (-0.6, 0.6):
                blocks.append(
                    {"shape": "RectSmall", "material": material, "x": cx + dx, "y": y + 0.425, "rotation": 90}
                )
            blocks.append({"shape": "RectMedium", "material": "wood", "x": cx, "y": y + 0.96, "rotation": 0})
            if f == 0:
                pigs.append({"size": "small", "x": cx, "y": y + 0.25})
            y += 1.07
    return {
        "format": "arena-birds-level",
        "version": 1,
        "name": f"towers-{towers}x{floors}",
        "world": {"width": width, "height": width * 480 / 840, "ground": 1.0},
        "sling": {"x": 3.0, "y": 1.0},
        "birds": ["red", "red", "red"],
        "stars": [5000, 10000, 20000],
        "blocks": blocks,
        "pigs": pigs,
    }


def bare_space(world: World, bird_velocity) -> pymunk.Space:
    """The same bodies in a plain pymunk space: no handlers, no game logic."""
    space = pymunk.Space()
    space.gravity = world.space.gravity
    space.iterations = world.space.iterations
    space.collision_slop = world.space.collision_slop
    space.sleep_time_threshold = SLEEP_TIME
    space.idle_speed_threshold = SETTLED_SPEED
    for s in terrain_shapes(world.level, space.static_body):
        s.friction, s.elasticity = TERRAIN.friction, TERRAIN.elasticity
        space.add(s)
    for obj in world.objects():
        mat = {"block": MATERIALS.get(obj.type), "pig": PIG, "tnt": TNT, "bird": BIRD}[obj.kind]
        body = pymunk.Body()
        body.position, body.angle = (obj.x, obj.y), obj.angle
        if obj.kind == "bird":
            body.velocity = bird_velocity
        shapes = object_shapes(obj, body)
        for s in shapes:
            s.density, s.friction, s.elasticity = mat.density, mat.friction, mat.elasticity
        space.add(body, *shapes)
    return space


def shot_for(world: World, angle: float) -> Shot:
    cam = world.camera
    drag = 0.4 * cam.scale
    return Shot(*cam.reference_point, -drag * math.cos(math.radians(angle)), drag * math.sin(math.radians(angle)))


def measure(level_doc: dict, repeat: int) -> dict:
    """Each shot ``repeat`` times, ours and bare; the fastest of the repeats counts (least noise)."""
    level = from_dict(level_doc, level_doc["name"])
    walls, ours, bare, sims = [], [], [], []
    for angle in ANGLES:
        best_ours, best_bare = math.inf, math.inf
        for _ in range(repeat):
            world = World(level)
            shot = shot_for(world, angle)
            t0 = time.perf_counter()
            result = world.shoot(shot)
            best_ours = min(best_ours, time.perf_counter() - t0)
            steps = round(result.sim_seconds / DT)
            # the bare baseline: same level, same launched bird, same number of steps
            probe = World(level)
            bird = probe.launch(shot)
            space = bare_space(probe, bird.body.velocity)
            t0 = time.perf_counter()
            for _ in range(steps):
                space.step(DT)
            best_bare = min(best_bare, time.perf_counter() - t0)
        walls.append(best_ours)
        sims.append(result.sim_seconds)
        ours.append(best_ours / steps)
        bare.append(best_bare / steps)
    return {
        "name": level.name,
        "bodies": len(level.blocks) + len(level.pigs) + len(level.tnt),
        "wall_median": statistics.median(walls),
        "wall_max": max(walls),
        "realtime": sum(sims) / sum(walls),
        "ours_us": statistics.median(ours) * 1e6,
        "bare_us": statistics.median(bare) * 1e6,
        "ratio": sum(w for w in walls) / sum(b * round(s / DT) for b, s in zip(bare, sims)),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print(
        f"{'level':>16} {'bodies':>6} {'shot wall median':>16} {'max':>7} {'real-time x':>11} "
        f"{'ours us/step':>12} {'bare us/step':>12} {'ratio':>6}"
    )
    for towers, floors in ((2, 3), (4, 5), (10, 5)):
        m = measure(tower_level(towers, floors), args.repeat)
        print(
            f"{m['name']:>16} {m['bodies']:>6} {m['wall_median'] * 1000:>13.1f} ms {m['wall_max'] * 1000:>4.0f} ms "
            f"{m['realtime']:>11.0f} {m['ours_us']:>12.1f} {m['bare_us']:>12.1f} {m['ratio']:>6.2f}"
        )


if __name__ == "__main__":
    main()
