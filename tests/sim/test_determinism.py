"""Same level, seed and shots: same score, outcome and final positions, in and across processes."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pymunk
import pytest

from arena.sim.birds import Shot, World, from_dict
from arena.sim.birds import world as world_module
from arena.sim.birds.entity import Entity
from arena.sim.birds.objects import block_object
from tests.sim.docs import level_doc

ROOT = Path(__file__).resolve().parents[2]

# two towers, TNT between them, a blue bird (its split angle comes from the seed) and a black one
LEVEL = level_doc(
    name="determinism",
    birds=["blue", "black", "red"],
    stars=[5000, 10000, 20000],
    blocks=[
        {"shape": "RectSmall", "material": m, "x": x + dx, "y": 1.425 + 1.07 * f, "rotation": 90}
        for x, m in ((11.0, "ice"), (14.0, "wood"))
        for f in range(3)
        for dx in (-0.6, 0.6)
    ]
    + [
        {"shape": "RectMedium", "material": "stone", "x": x, "y": 1.96 + 1.07 * f}
        for x in (11.0, 14.0)
        for f in range(3)
    ],
    pigs=[{"size": "small", "x": 11.0, "y": 1.25}, {"size": "medium", "x": 14.0, "y": 1.35}],
    tnt=[{"x": 12.5, "y": 1.275}],
)
SHOTS = [(-40, 20, 1300), (-45, 20, 1500), (-35, 35, 0)]  # three shots, the game is lost


def play(seed: int, shots=SHOTS) -> dict:
    world = World(from_dict(LEVEL), seed=seed)
    ref = world.camera.reference_point
    results = []
    for dx, dy, tap in shots:
        if world.state != "PLAYING":
            break
        r = world.shoot(Shot(ref[0], ref[1], dx, dy, 0, tap))
        results.append([r.score, r.outcome, len(r.destroyed)])
    positions = sorted((o.id, o.x, o.y, o.angle) for o in world.objects())
    return {"results": results, "score": world.score, "state": world.state, "positions": positions}


def _in_subprocess(seed: int, hashseed: str) -> dict:
    code = f"import json; from tests.sim.test_determinism import play; print(json.dumps(play({seed})))"
    env = {**os.environ, "PYTHONHASHSEED": hashseed}
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def test_twice_in_one_process():
    assert play(7) == play(7)


def test_across_processes():
    here = json.loads(json.dumps(play(7)))  # same float -> text conversion as the subprocesses
    assert _in_subprocess(7, "1") == here
    assert _in_subprocess(7, "2") == here


def test_the_seed_matters_where_chance_does():
    # the blue bird's split angle is drawn from the seed: some seed must change the game
    shots = [(-40, 20, 600)]  # the blue bird splits in mid-air
    base = play(0, shots)
    assert any(play(seed, shots) != base for seed in range(1, 6))


def test_a_snapshot_plays_on_exactly_like_the_original():
    world = World(from_dict(LEVEL), seed=3)
    ref = world.camera.reference_point
    world.shoot(Shot(ref[0], ref[1], *SHOTS[0][:2], 0, SHOTS[0][2]))
    copy, stored = world.snapshot(), World.from_bytes(world.to_bytes())
    shot = Shot(ref[0], ref[1], *SHOTS[1][:2], 0, SHOTS[1][2])
    a, b, c = world.shoot(shot), copy.shoot(shot), stored.shoot(shot)
    assert (a.score, a.outcome, a.destroyed) == (b.score, b.outcome, b.destroyed) == (c.score, c.outcome, c.destroyed)
    final = sorted((o.id, o.x, o.y) for o in world.objects())
    assert (
        final == sorted((o.id, o.x, o.y) for o in copy.objects()) == sorted((o.id, o.x, o.y) for o in stored.objects())
    )


# the bird starts 0.03 from an ice block on a platform: it hits it in its first step
POINT_BLANK = level_doc(
    name="point-blank",
    birds=["red", "blue"],
    blocks=[{"shape": "RectSmall", "material": "ice", "x": 3.335, "y": 2.30, "rotation": 90}],
    platforms=[{"x": 3.4, "y": 1.725, "width": 0.6, "height": 0.3}],
    pigs=[{"size": "small", "x": 15, "y": 1.25}],
)


def _counting_contacts(monkeypatch) -> list[int]:
    calls = [0]
    on_begin = world_module._on_begin

    def counted(arbiter, space, world):
        calls[0] += 1
        on_begin(arbiter, space, world)

    monkeypatch.setattr(world_module, "_on_begin", counted)
    return calls


@pytest.mark.parametrize("doc", [LEVEL, POINT_BLANK], ids=["towers", "point-blank"])
def test_the_quiet_first_steps_deal_the_same_impacts_as_looking_at_every_contact(doc, monkeypatch):
    # a fresh space begins every resting contact anew; while only the bird can make an impact,
    # only its contacts are looked at (world.QUIET_STEPS): the game must not notice
    def game(quiet_steps: int):
        monkeypatch.setattr(world_module, "QUIET_STEPS", quiet_steps)
        calls = _counting_contacts(monkeypatch)
        world = World(from_dict(doc), seed=5)
        ref = world.camera.reference_point
        first_step_score, results = None, []
        for dx, dy, tap in SHOTS[: len(doc["birds"])]:
            if world.state != "PLAYING":
                break
            world.begin_shot(Shot(ref[0], ref[1], dx, dy, 0, tap))
            world.advance()
            first_step_score = world.score if first_step_score is None else first_step_score
            assert world.advance(world_module.MAX_SHOT_STEPS)
            r = world.last_result
            results.append((r.score, r.outcome, r.destroyed, r.trajectory, r.sim_seconds))
        positions = sorted((o.id, o.x, o.y, o.angle) for o in world.objects())
        return (first_step_score, results, positions), calls[0]

    (quiet, quiet_calls), (plain, plain_calls) = game(world_module.QUIET_STEPS), game(0)
    assert quiet == plain
    assert quiet_calls < plain_calls
    if doc is POINT_BLANK:
        assert quiet[0] > 0  # the impact came in the first, quiet step


@pytest.mark.parametrize("batch_from", [0, 10**6], ids=["batch-read", "each-body"])
def test_the_settle_check_ends_each_shot_where_looking_at_every_body_does(batch_from, monkeypatch):
    # the settle check asks the bodies that may be moving, named by a batch read or all of
    # them (``World._calm``): each shot must end at the same step as with its definition
    monkeypatch.setattr(world_module, "BATCH_CALM", batch_from)

    def calm_by_definition(world):
        if world._blasts or world._fuses or world._tap_at is not None:
            return False
        flying = world._flying
        if flying is not None and flying.alive and flying.body.velocity.length > world_module.SETTLED_SPEED:
            return False
        return not any(_moving_by_definition(e.body) for e in world.entities.values())

    def shots():
        out = []
        for dx, dy, tap in SHOTS:  # each from the start: the towers fall differently
            world = World(from_dict(LEVEL), seed=5)
            ref = world.camera.reference_point
            r = world.shoot(Shot(ref[0], ref[1], dx, dy, 0, tap))
            positions = sorted((o.id, o.x, o.y, o.angle) for o in world.objects())
            out.append((r.score, r.destroyed, r.trajectory, r.sim_seconds, positions))
        return out

    fast = shots()
    monkeypatch.setattr(World, "_calm", calm_by_definition)
    assert shots() == fast


def _moving_by_definition(body) -> bool:
    return not body.is_sleeping and (
        body.velocity.length > world_module.SETTLED_SPEED or abs(body.angular_velocity) > world_module.SETTLED_SPIN
    )


def test_the_settle_checks_energy_bound_tells_what_its_definition_does():
    # ``_moving`` answers "still" from the kinetic energy m |v|^2 + I w^2 alone when it is below
    # both m SETTLED_SPEED^2 and I SETTLED_SPIN^2: speeds and spins a few ulps either side of
    # the limits, on light and heavy, long and round bodies, must get the definition's answer
    rng = np.random.default_rng(11)
    speed, spin = world_module.SETTLED_SPEED, world_module.SETTLED_SPIN
    near = [1 - 1e-6, 1 - 1e-12, 1 - 2**-52, 1.0, 1 + 2**-52, 1 + 1e-12, 1 + 1e-6]
    checked = 0
    for mass, moment in ((0.05, 0.0004), (1.0, 1.0), (40.0, 0.5), (3.0, 300.0)):
        for v_scale in [0.0, 0.3, *near]:
            for w_scale in [0.0, 0.5, *near]:
                heading = rng.uniform(0, 2 * math.pi)
                body = pymunk.Body(mass, moment)
                body.velocity = (speed * v_scale * math.cos(heading), speed * v_scale * math.sin(heading))
                body.angular_velocity = spin * w_scale * rng.choice([-1, 1])
                entity = Entity(block_object(0, "SquareSmall", "wood", 0.0, 0.0, 0.0), body, [], 1.0)
                assert world_module._moving(entity) == _moving_by_definition(body), (mass, moment, v_scale, w_scale)
                checked += 1
    assert checked == 4 * 9 * 9


def test_advancing_several_steps_at_a_time_plays_the_shot_step_by_step():
    def played(steps: int):
        world = World(from_dict(LEVEL), seed=2)
        ref = world.camera.reference_point
        world.begin_shot(Shot(ref[0], ref[1], -40, 20, 0, 1300))
        calls = 1
        while not world.advance(steps):
            calls += 1
        r = world.last_result
        return (r.score, r.destroyed, r.trajectory, r.sim_seconds, world.time), calls

    (one, one_calls), (seven, seven_calls) = played(1), played(7)
    assert one == seven
    assert seven_calls == math.ceil(one_calls / 7)  # the last call ends the shot within its 7 steps
