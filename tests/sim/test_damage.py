"""Materials, damage from impacts and falls, the bird x material table, terrain."""

import math

import pytest

from arena.sim.birds import Shot, World
from arena.sim.birds.materials import MATERIALS
from arena.sim.birds.world import DT
from tests.sim import model


def test_ice_is_weakest_and_stone_strongest():
    hp = {m: MATERIALS[m].hit_points for m in MATERIALS}
    assert hp["ice"] < hp["wood"] < hp["stone"]
    density = {m: MATERIALS[m].density for m in MATERIALS}
    assert density["ice"] < density["wood"] < density["stone"]


@pytest.mark.parametrize("size", ["small", "medium", "big"])
def test_a_pig_dies_from_a_fall_but_not_from_resting(size):
    resting = World(
        model.level(pigs=[{"size": size, "x": 12.0, "y": 1.0 + {"small": 0.25, "medium": 0.35, "big": 0.48}[size]}])
    )
    falling = World(model.level(pigs=[{"size": size, "x": 12.0, "y": 4.0}]))  # about 2.5 units up
    for world in (resting, falling):
        for _ in range(round(3 / DT)):
            world.step()
    assert resting.pigs_left == 1 and not resting.destroyed
    assert falling.pigs_left == 0 and falling.destroyed[0]["cause"] == "impact"


def test_a_short_drop_does_not_kill_a_pig():
    world = World(model.level(pigs=[{"size": "medium", "x": 12.0, "y": 1.35 + 0.05}]))
    for _ in range(round(2 / DT)):
        world.step()
    assert world.pigs_left == 1


def _first_damage(material, bird):
    """Damage the first hit of ``bird`` deals to a square block of ``material`` on its path."""
    cam = World(model.level()).camera
    centre_y = 1.0 + 0.42
    px = model.descending_x(25, cam.sling_box, cam.to_screen(0, centre_y)[1])
    block = {"shape": "SquareHole", "material": material, "x": cam.to_world(px, 0)[0] + 0.3, "y": centre_y}
    world = World(model.level(blocks=[block], birds=[bird]))
    target = world.entities[0]
    full = target.hit_points
    ref = cam.reference_point
    world.launch(Shot(ref[0], ref[1], *model.drag(25, cam.scale)))
    for _ in range(round(4 / DT)):
        world.step()
        if target.hit_points < full:
            return full - target.hit_points
    raise AssertionError("the bird never hit the block")


@pytest.mark.parametrize(
    "bird, strong, weak, factor",
    [
        ("blue", "ice", "wood", 5.0),  # table: 4.0 vs 0.4
        ("yellow", "wood", "ice", 3.0),  # table: 3.0 vs 0.6
        ("yellow", "wood", "stone", 3.0),  # table: 3.0 vs 0.4
    ],
)
def test_birds_are_strong_on_their_material(bird, strong, weak, factor):
    # same block, same shot: the impulses differ only by the blocks' densities
    assert _first_damage(strong, bird) > factor * _first_damage(weak, bird)


def test_red_is_neutral():
    wood, ice = _first_damage("wood", "red"), _first_damage("ice", "red")
    assert 0.5 < wood / ice < 2.0


def test_terrain_never_moves():
    hill = {"vertices": [[10.0, 1.0], [13.0, 1.0], [11.5, 2.5]]}
    platform = {"x": 15.0, "y": 3.0, "width": 2.0, "height": 0.3, "rotation": 0}
    level = model.level(tnt=[{"x": 13.6, "y": 1.275}], hills=[hill], platforms=[platform])
    world = World(level)
    static = [tuple(s.get_vertices()) for s in world.space.static_body.shapes]
    world.damage(world.entities[1], 100, cause="test")  # blow up the TNT beside the hill
    for _ in range(round(2 / DT)):
        world.step()
    assert world.destroyed[0]["kind"] == "tnt"
    assert [tuple(s.get_vertices()) for s in world.space.static_body.shapes] == static
    assert world.space.static_body.position == (0, 0) and world.space.static_body.angle == 0
    assert math.isclose(world.space.static_body.velocity.length, 0.0)
