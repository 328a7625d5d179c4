"""Every bundled level is valid, stays at rest, keeps every pig within the 2014
planner's reach, and is won by its recorded solution; the two episodes have the
make-up issue 4 asks for."""

import json
import math
import statistics
from collections import Counter

import pytest

from arena.sim.birds import Shot, World, bundled_levels, bundled_packs, load
from arena.sim.birds.reach import unreachable_pigs
from arena.sim.birds.shapes import BLOCKS
from arena.sim.birds.world import DT

LEVELS = [p for pack in bundled_packs() for p in bundled_levels(pack)]
EPISODES = ("episode-1", "episode-2")


def _id(path):
    return f"{path.parent.name}/{path.stem}"


def _points(obj):
    return obj.vertices or (
        (obj.x, obj.y),
        (obj.x + obj.radius * math.cos(obj.angle), obj.y + obj.radius * math.sin(obj.angle)),
    )


def _solution(path) -> dict:
    return json.loads((path.parent / "solutions" / path.name).read_text())


def test_the_packs_ship_as_package_data():
    assert {"tutorial", *EPISODES} <= set(bundled_packs())
    assert [len(bundled_levels(p)) for p in EPISODES] == [21, 21]


def test_every_pig_of_every_bundled_level_is_within_the_planners_full_speed_reach():
    # otherwise a 2014 agent finds no release point for it and never shoots (docs/vision.md, section 6)
    assert len(LEVELS) == 49
    out = [f"{_id(path)}: {r.describe()}" for path in LEVELS for r in unreachable_pigs(load(path))]
    assert out == []


@pytest.mark.parametrize("path", LEVELS, ids=_id)
def test_at_rest_for_10_s_nothing_moves_a_pixel_and_nothing_breaks(path):
    world = World(load(path))
    before = {o.id: _points(o) for o in world.objects()}
    for _ in range(round(10 / DT)):
        world.step()
    after = {o.id: _points(o) for o in world.objects()}
    assert after.keys() == before.keys() and not world.destroyed and world.score == 0
    worst = max(math.dist(p, q) for i in before for p, q in zip(before[i], after[i])) * world.camera.ppu
    assert worst <= 1.0, f"a body moved {worst:.2f} px"


@pytest.mark.parametrize("path", LEVELS, ids=_id)
def test_level_is_won_by_its_recorded_solution_with_its_recorded_score(path):
    solution = _solution(path)
    level = load(path)
    assert solution["level"] == path.stem and solution["outcome"] == "WON"
    assert 1 <= len(solution["shots"]) <= len(level.birds)
    world = World(level, seed=solution["seed"])
    for s in solution["shots"]:
        result = world.shoot(Shot(s["fx"], s["fy"], s["dx"], s["dy"], s["t1"], s["t2"]))
    assert result.outcome == "WON" and result.score == solution["score"]
    assert level.stars[0] <= result.score  # the solution earns at least one star


@pytest.mark.parametrize("path", LEVELS, ids=_id)
def test_stars_are_calibrated_on_the_solvers_best(path):
    # one star for any win (5000 per pig), two at 75 % and three at 90 % of the recorded best, to 1000
    level, best = load(path), _solution(path)["score"]
    one, two, three = level.stars
    assert one == 5000 * len(level.pigs)
    assert two == max(round(0.75 * best, -3), one + 1000)
    assert three == max(round(0.9 * best, -3), two + 1000)


def test_the_tutorial_covers_every_bird_tnt_and_hills():
    levels = [load(p) for p in bundled_levels("tutorial")]
    assert len(levels) >= 6
    assert {b for lv in levels for b in lv.birds} == {"red", "blue", "yellow", "black", "white"}
    assert any(lv.tnt for lv in levels) and any(lv.hills for lv in levels)


@pytest.mark.parametrize("pack", EPISODES)
def test_episode_make_up(pack):
    levels = [load(p) for p in bundled_levels(pack)]
    assert len({lv.name for lv in levels}) == 21 and all(lv.name for lv in levels)
    assert all(2 <= len(lv.birds) <= 5 for lv in levels)
    assert {b for lv in levels for b in lv.birds} == {"red", "blue", "yellow", "black", "white"}
    assert {p.size for lv in levels for p in lv.pigs} == {"small", "medium", "big"}
    assert {b.material for lv in levels for b in lv.blocks} == {"wood", "ice", "stone"}
    shapes = {b.shape for lv in levels for b in lv.blocks}
    assert {"Circle", "Triangle", "SquareSmall", "RectFat", "RectBig"} <= shapes  # rollers, gables, pyramids, bunkers
    assert sum(bool(lv.hills) for lv in levels) >= 3 and sum(bool(lv.platforms) for lv in levels) >= 3
    assert 4 <= sum(bool(lv.tnt) for lv in levels) <= 7  # about a quarter of 21


def test_the_episodes_use_the_whole_science_birds_block_set():
    shapes = {b.shape for pack in EPISODES for p in bundled_levels(pack) for b in load(p).blocks}
    assert shapes == set(BLOCKS)  # the 12 types of docs/level-format.md, section 3


def test_the_right_bird_for_the_material_is_in_the_queue():
    # every level whose blocks are mostly of one material carries that material's bird
    right = {"ice": "blue", "wood": "yellow", "stone": "black"}
    checked = 0
    for pack in EPISODES:
        for path in bundled_levels(pack):
            level = load(path)
            material, n = Counter(b.material for b in level.blocks).most_common(1)[0]
            if n >= 0.75 * len(level.blocks) and len(level.blocks) >= 6 and "red" not in level.birds[:1]:
                checked += 1
                assert right[material] in level.birds, path.stem
    assert checked >= 10


def test_episode_2_is_harder_than_episode_1_on_average():
    def stats(pack):
        levels = [(load(p), _solution(p)) for p in bundled_levels(pack)]
        return {
            "pigs": statistics.mean(len(lv.pigs) for lv, _ in levels),
            "blocks": statistics.mean(len(lv.blocks) for lv, _ in levels),
            "shots": statistics.mean(len(s["shots"]) for _, s in levels),
            "stone": sum(b.material == "stone" for lv, _ in levels for b in lv.blocks),
        }

    one, two = stats("episode-1"), stats("episode-2")
    assert all(two[k] > one[k] for k in one), (one, two)


@pytest.mark.parametrize("pack", EPISODES)
def test_difficulty_rises_through_each_episode(pack):
    # the second half of an episode has more pigs and needs at least as many solver shots as the first
    rows = [(len(load(p).pigs), len(_solution(p)["shots"])) for p in bundled_levels(pack)]
    first, second = rows[:10], rows[11:]
    assert statistics.mean(r[0] for r in second) > statistics.mean(r[0] for r in first)
    assert statistics.mean(r[1] for r in second) >= statistics.mean(r[1] for r in first)
