"""Same level, seed and shots: same score, outcome and final positions, in and across processes."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from arena.sim.birds import Shot, World, from_dict
from arena.sim.birds import world as world_module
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
            while not world.advance():
                pass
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
        return not any(world_module._moving(e.body) for e in world.entities.values())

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
