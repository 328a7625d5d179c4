"""Angry Birds simulator speed: time per shot and our overhead over bare pymunk.

For levels of about 20, 60 and 150 bodies (towers of wood / ice / stone with pigs),
several shots each (release angles 15..60 degrees, full stretch; the fastest of
``--repeat`` runs of each): the time from launch to settled, the real-time factor
(simulated / measured seconds), and our cost per step against two baselines measured in
the same run, each stepped as many times. Times are this thread's CPU time
(``time.thread_time``): on a machine shared with other work, the time spent waiting for
a core is not counted.

- ``bare``: ``pymunk.Space.step`` on the same bodies (same shapes, materials, gravity,
  solver settings and launched bird), with no damage, abilities or bookkeeping. Nothing
  breaks there, so after the first impact it plays a different, mostly calmer, scene.
- ``same shot``: pymunk alone playing our shot: our world's own space with its contact
  callback off, the bodies our shot removed taken out after the same steps and the debris
  damping set at the same step. It plays the same scene as ours bit for bit (checked on
  every run; these levels have red birds and no TNT, whose pushes it would not repeat),
  so the ratio to it is what damage, abilities and bookkeeping cost.

    python benchmarks/sim_birds.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import pymunk

from arena.sim.birds import Level, Shot, World, from_dict
from arena.sim.birds.geometry import object_shapes, terrain_shapes
from arena.sim.birds.materials import BIRD, MATERIALS, PIG, TERRAIN, TNT
from arena.sim.birds.world import DT, SETTLED_SPEED, SLEEP_TIME

ANGLES = (15, 25, 35, 45, 60)
clock = time.thread_time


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


Plan = list[tuple[int, float, list[int]]]  # (steps, damping during them, entity ids removed after them)


def recorded_shot(level: Level, shot: Shot) -> tuple[Plan, dict[int, tuple[float, float, float]]]:
    """Our shot, step by step: what the same-shot baseline must repeat (a plan), and where
    every body ends up (x, y, angle by entity id, as the last step left them)."""
    world = World(level)
    world.begin_shot(shot)
    plan: Plan = []
    alive, destroyed = list(world.entities), 0
    done = False
    while not done:
        done = world.advance()
        gone = [d["id"] for d in world.destroyed[destroyed:]]
        gone += [i for i in alive if i not in world.entities and i not in gone]
        damping = world.space.damping if not done else plan[-1][1]  # (a shot that is over has left its space)
        if plan and plan[-1][1] == damping and not plan[-1][2]:
            plan[-1] = (plan[-1][0] + 1, damping, gone if not done else [])
        else:
            plan.append((1, damping, gone if not done else []))
        alive, destroyed = list(world.entities), len(world.destroyed)
    final = {e.id: (e.body.position.x, e.body.position.y, e.body.angle) for e in world.entities.values()}
    return plan, final


def same_shot(level: Level, shot: Shot, plan: Plan) -> tuple[float, dict[int, tuple[float, float, float]]]:
    """pymunk alone playing ``plan`` on our world's own space: (seconds, where the bodies end up)."""
    world = World(level)
    world.launch(shot)
    space = world.space
    space.on_collision(begin=pymunk.empty_callback)  # no damage, no abilities: pymunk's steps only
    parts = {e.id: (e.body, *e.shapes, *e.constraints) for e in world.entities.values()}
    t0 = clock()
    for steps, damping, gone in plan:
        space.damping = damping
        for _ in range(steps):
            space.step(DT)
        for i in gone:
            space.remove(*parts[i])
    seconds = clock() - t0
    bodies = {i: p[0] for i, p in parts.items() if p[0].space is not None}
    return seconds, {i: (b.position.x, b.position.y, b.angle) for i, b in bodies.items()}


def measure(level_doc: dict, repeat: int) -> dict:
    """Each shot ``repeat`` times, ours and both baselines; the fastest of the repeats counts (least noise)."""
    level = from_dict(level_doc, level_doc["name"])
    times, ours, bare, sims, same = [], [], [], [], []
    for angle in ANGLES:
        best_ours, best_bare, best_same = math.inf, math.inf, math.inf
        plan, final = recorded_shot(level, shot_for(World(level), angle))
        for _ in range(repeat):
            world = World(level)
            shot = shot_for(world, angle)
            t0 = clock()
            result = world.shoot(shot)
            best_ours = min(best_ours, clock() - t0)
            steps = round(result.sim_seconds / DT)
            # the bare baseline: same level, same launched bird, same number of steps
            probe = World(level)
            bird = probe.launch(shot)
            space = bare_space(probe, bird.body.velocity)
            t0 = clock()
            for _ in range(steps):
                space.step(DT)
            best_bare = min(best_bare, clock() - t0)
            seconds, where = same_shot(level, shot, plan)
            if {i: where.get(i) for i in final} != final:  # (the bird the shot's end takes away is left here)
                raise RuntimeError(f"{level.name} at {angle} degrees: the same-shot baseline played another scene")
            best_same = min(best_same, seconds)
        assert sum(p[0] for p in plan) == steps
        same.append(best_same / steps)
        times.append(best_ours)
        sims.append(result.sim_seconds)
        ours.append(best_ours / steps)
        bare.append(best_bare / steps)
    return {
        "name": level.name,
        "bodies": len(level.blocks) + len(level.pigs) + len(level.tnt),
        "time_median": statistics.median(times),
        "time_max": max(times),
        "realtime": sum(sims) / sum(times),
        "ours_us": statistics.median(ours) * 1e6,
        "bare_us": statistics.median(bare) * 1e6,
        "same_us": statistics.median(same) * 1e6,
        "ratio": sum(times) / sum(b * round(s / DT) for b, s in zip(bare, sims)),
        "same_ratio": sum(times) / sum(b * round(s / DT) for b, s in zip(same, sims)),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print(
        f"{'level':>16} {'bodies':>6} {'shot CPU median':>16} {'max':>7} {'real-time x':>11} "
        f"{'ours us/step':>12} {'bare us/step':>12} {'ratio':>6} {'same shot us/step':>17} {'ratio':>6}"
    )
    for towers, floors in ((2, 3), (4, 5), (10, 5)):
        m = measure(tower_level(towers, floors), args.repeat)
        print(
            f"{m['name']:>16} {m['bodies']:>6} {m['time_median'] * 1000:>13.1f} ms {m['time_max'] * 1000:>4.0f} ms "
            f"{m['realtime']:>11.0f} {m['ours_us']:>12.1f} {m['bare_us']:>12.1f} {m['ratio']:>6.2f}"
            f" {m['same_us']:>17.1f} {m['same_ratio']:>6.2f}"
        )


if __name__ == "__main__":
    main()
