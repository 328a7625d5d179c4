"""Scoring arithmetic and outcomes (docs/level-format.md section 5, Science Birds conventions)."""

import pytest

from arena.sim.birds import LOST, PLAYING, WON, Shot, World
from tests.sim import model


def _lone_pig_level(birds):
    cam = World(model.level()).camera
    pig_y = 1.0 + 0.25  # a small pig resting on the ground
    px = model.descending_x(30, cam.sling_box, cam.to_screen(0, pig_y)[1])
    return model.level(pigs=[{"size": "small", "x": cam.to_world(px, 0)[0], "y": pig_y}], birds=birds)


def _shoot(world, release_deg):
    ref = world.camera.reference_point
    return world.shoot(Shot(ref[0], ref[1], *model.drag(release_deg, world.camera.scale)))


def test_killing_the_only_pig_with_the_first_of_three_birds():
    world = World(_lone_pig_level(["red", "red", "red"]))
    result = _shoot(world, 30)
    assert result.outcome == WON and result.pigs_left == 0 and result.birds_left == 2
    assert [d["kind"] for d in result.destroyed] == ["pig"]
    assert result.score == 5000 + 2 * 10_000  # pig + two unused birds, no blocks
    with pytest.raises(RuntimeError):
        world.shoot(Shot(*world.camera.reference_point, -50, 50))


def test_missing_with_the_last_bird_loses():
    world = World(_lone_pig_level(["red"]))
    result = _shoot(world, 80)  # almost straight up: lands near the sling
    assert result.outcome == LOST and result.pigs_left == 1 and result.birds_left == 0
    assert result.score == 0


def test_a_miss_with_birds_left_keeps_playing():
    world = World(_lone_pig_level(["red", "red"]))
    assert _shoot(world, 80).outcome == PLAYING
    assert _shoot(world, 30).outcome == WON
    assert world.score == 5000  # no unused bird is left to score


def test_points_for_destroyed_blocks_pigs_and_damage():
    blocks = [
        {"shape": "RectSmall", "material": "wood", "x": 12.0, "y": 1.11},
        {"shape": "RectSmall", "material": "stone", "x": 14.0, "y": 1.11},
    ]
    world = World(model.level(blocks=blocks, pigs=[{"size": "big", "x": 16.0, "y": 1.48}]))
    wood, stone, pig = (world.entities[i] for i in range(3))
    world.damage(stone, 12.4, cause="test")  # not destroyed: 10 * round(12.4)
    assert world.score == 120
    world.damage(stone, 0.9, cause="test")  # below the minimum: nothing
    assert world.score == 120
    world.damage(wood, 1000, cause="test")  # destroyed: 500, no damage points
    assert world.score == 120 + 500
    world.damage(pig, 1000, cause="test")
    assert world.score == 120 + 500 + 5000 and world.pigs_left == 0
    assert [d["kind"] for d in world.destroyed] == ["block", "pig"]
