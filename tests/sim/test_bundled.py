"""Every bundled level is valid, at rest stays at rest, and (tutorial) is winnable."""

import json
import math

import pytest

from sim.birds import Shot, World, bundled_levels, bundled_packs, load
from sim.birds.world import DT

LEVELS = [p for pack in bundled_packs() for p in bundled_levels(pack)]


def _points(obj):
    return obj.vertices or ((obj.x, obj.y), (obj.x + obj.radius * math.cos(obj.angle), obj.y + obj.radius * math.sin(obj.angle)))


@pytest.mark.parametrize("path", LEVELS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_at_rest_for_10_s_nothing_moves_a_pixel_and_nothing_breaks(path):
    world = World(load(path))
    before = {o.id: _points(o) for o in world.objects()}
    for _ in range(round(10 / DT)):
        world.step()
    after = {o.id: _points(o) for o in world.objects()}
    assert after.keys() == before.keys() and not world.destroyed and world.score == 0
    worst = max(math.dist(p, q) for i in before for p, q in zip(before[i], after[i])) * world.camera.ppu
    assert worst <= 1.0, f"a body moved {worst:.2f} px"


def test_the_tutorial_covers_every_bird_tnt_and_hills():
    levels = [load(p) for p in bundled_levels("tutorial")]
    assert len(levels) >= 6
    assert {b for lv in levels for b in lv.birds} == {"red", "blue", "yellow", "black", "white"}
    assert any(lv.tnt for lv in levels) and any(lv.hills for lv in levels)


@pytest.mark.parametrize("path", bundled_levels("tutorial"), ids=lambda p: p.stem)
def test_tutorial_level_is_won_by_its_recorded_solution(path):
    solution = json.loads((path.parent / "solutions" / path.name).read_text())
    level = load(path)
    world = World(level, seed=solution["seed"])
    for s in solution["shots"]:
        result = world.shoot(Shot(s["fx"], s["fy"], s["dx"], s["dy"], s["t1"], s["t2"]))
    assert result.outcome == "WON" and result.score == solution["score"]
    assert level.stars[0] <= result.score  # the solution earns at least one star
