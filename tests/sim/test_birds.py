"""Each bird's ability is observable, and explosions push what is near them."""

import math

import pytest

from arena.sim.birds import Shot, World
from arena.sim.birds.abilities import explode
from arena.sim.birds.materials import BLASTS
from arena.sim.birds.world import DT
from tests.sim import model


def launched(world, release_deg, tap_ms=0, stretch=1.0):
    """Launch with a tap ``tap_ms`` after the bird leaves the reference point (on the wire's
    clock that is the pull-back later)."""
    cam = world.camera
    ref = cam.reference_point
    t2 = tap_ms + model.pullback_ms(release_deg, stretch) if tap_ms else 0
    return world.launch(Shot(ref[0], ref[1], *model.drag(release_deg, cam.scale, stretch), 0, t2))


def steps(world, seconds):
    for _ in range(round(seconds / DT)):
        world.step()


def birds(world):
    return [e for e in world.entities.values() if e.kind == "bird"]


def test_blue_splits_into_three_spread_10_to_15_degrees():
    world = World(model.level(birds=["blue"]))
    launched(world, 40, tap_ms=500)
    steps(world, 0.45)
    assert len(birds(world)) == 1
    steps(world, 0.1)
    flock = birds(world)
    assert len(flock) == 3
    headings = sorted(math.degrees(math.atan2(b.body.velocity.y, b.body.velocity.x)) for b in flock)
    assert 10 <= headings[1] - headings[0] <= 15.5 and 10 <= headings[2] - headings[1] <= 15.5
    speeds = [b.body.velocity.length for b in flock]
    assert max(speeds) == pytest.approx(min(speeds), rel=0.02)


def test_yellow_doubles_its_speed_along_its_heading():
    world = World(model.level(birds=["yellow"]))
    bird = launched(world, 45, tap_ms=500)
    for _ in range(round(0.5 / DT) - 1):
        world.step()
    before = bird.body.velocity
    world.step()  # the tap falls in this step
    after = bird.body.velocity
    g = world.camera.gravity
    # one step of gravity changes the vertical speed by g * dt on top of the doubling
    assert after.x == pytest.approx(2 * before.x, rel=1e-6)
    assert after.y == pytest.approx(2 * before.y - g * DT, abs=2 * g * DT)


def test_white_drops_an_egg_and_rises():
    world = World(model.level(birds=["white"]))
    bird = launched(world, 40, tap_ms=600)
    steps(world, 0.6 + DT)
    eggs = [e for e in world.entities.values() if e.kind == "egg"]
    assert len(eggs) == 1
    egg = eggs[0]
    assert egg.body.position.y < bird.body.position.y
    assert egg.body.velocity.x == pytest.approx(0.0, abs=1e-9) and egg.body.velocity.y < 0
    assert bird.body.velocity.y > 0 and bird.body.velocity.x > 0
    y0, ybird = egg.body.position.y, bird.body.position.y
    steps(world, 0.2)
    assert egg.body.position.y < y0 and bird.body.position.y > ybird
    steps(world, 3.0)  # the egg hits the ground and explodes
    assert egg.id not in world.entities


def test_tap_after_first_impact_does_nothing():
    world = World(model.level(birds=["blue"]))
    launched(world, -20, tap_ms=1500)  # straight into the ground
    steps(world, 2.0)
    assert len(birds(world)) == 1


def _block_under_the_path(material, release_deg=20):
    """A level with one block on the ground right under the bird's path, 1 s in."""
    probe = World(model.level())
    launched(probe, release_deg)
    steps(probe, 1.0)
    x, y = probe.trajectory[-1]
    assert y > 1.0 + 0.43 + 0.6, "the path must clear the block"
    block = {"shape": "SquareSmall", "material": material, "x": x + 0.3, "y": 1.215}
    return model.level(blocks=[block], birds=["black"]), 1000


@pytest.mark.parametrize("material", ["wood", "stone"])
def test_black_bird_blast_pushes_nearby_blocks(material):
    level, tap = _block_under_the_path(material)
    quiet = World(level)
    launched(quiet, 20)  # no tap: the bird flies over the block
    steps(quiet, 1.0 + DT)
    world = World(level)
    launched(world, 20, tap_ms=tap)
    steps(world, 1.0 + DT)
    assert not birds(world), "the black bird is gone in its explosion"
    assert len(birds(quiet)) == 1 and 0 in quiet.entities
    if 0 in world.entities:
        moved = world.entities[0].body.velocity.length
        assert moved > 0.5 and quiet.entities[0].body.velocity.length < 1e-6
    else:
        assert world.destroyed[0]["cause"] == "black blast"


@pytest.mark.parametrize("kind, stone_factor", [("black blast", 4.0), ("tnt blast", 1.0)])
def test_blast_damage_falls_off_linearly_and_the_black_blast_is_strong_on_stone(kind, stone_factor):
    blast = BLASTS[kind]
    # a wood and a stone RectBig lying on the ground, their top faces 0.5 and 1.0 below the blast centre
    blocks = [
        {"shape": "RectBig", "material": "wood", "x": 8.0, "y": 1.11},
        {"shape": "RectBig", "material": "stone", "x": 14.0, "y": 1.11},
    ]
    world = World(model.level(blocks=blocks))
    wood, stone = world.entities[0], world.entities[1]
    hp_wood, hp_stone = wood.hit_points, stone.hit_points
    explode(world, (8.0, 1.22 + 0.5), kind)
    explode(world, (14.0, 1.22 + 1.0), kind)
    assert hp_wood - wood.hit_points == pytest.approx(blast.damage * (1 - 0.5 / blast.radius), rel=1e-6)
    assert hp_stone - stone.hit_points == pytest.approx(
        stone_factor * blast.damage * (1 - 1.0 / blast.radius), rel=1e-6
    )


def test_black_bird_explodes_by_itself_about_2_s_after_impact():
    world = World(model.level(birds=["black"]))
    launched(world, -20)
    steps(world, 0.6)
    assert birds(world) and birds(world)[0].collided
    steps(world, 1.1)
    assert birds(world)  # not before 1.8 s after the impact
    steps(world, 1.0)
    assert not birds(world)


def test_tnt_explodes_when_hit_and_pushes_its_neighbours():
    cam_level = model.level()
    box = World(cam_level).camera
    # the TNT crate's centre on the descending path of a 30 degree shot
    tnt_y = 1.0 + 0.275
    px = model.descending_x(30, box.sling_box, box.to_screen(0, tnt_y)[1])
    tx = box.to_world(px, 0)[0]
    neighbour = {"shape": "SquareSmall", "material": "wood", "x": tx + 0.275 + 0.6 + 0.215, "y": 1.215}
    level = model.level(tnt=[{"x": tx, "y": tnt_y}], blocks=[neighbour])
    world = World(level)
    launched(world, 30)
    for _ in range(round(6 / DT)):
        world.step()
        if world.destroyed:
            break
    assert world.destroyed[0]["kind"] == "tnt"
    world.step()
    block = world.entities.get(0)
    assert block is None or block.body.velocity.x > 0.5  # blown away from the crate (to the right)
