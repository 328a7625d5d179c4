"""The level generator and its structures: exact stacking, determinism, validity, rest,
every pig within the planner's reach, and the Science Birds round trip of what it builds."""

from __future__ import annotations

import math
import random

import pytest

from arena.sim.birds import World, from_dict, to_dict
from arena.sim.birds.generator import DIFFICULTY, REACH, Builder, _draw, generate, is_generated, rest_problem
from arena.sim.birds.reach import unreachable_pigs
from arena.sim.birds.science_birds import parse_science_birds, round_trip_problems, to_science_birds
from arena.sim.birds.shapes import BLOCKS

G = 1.0  # the generator's ground


def test_a_shelter_stands_exactly_on_its_base():
    b = Builder()
    built = b.shelter(12.5, G, "wood")
    left, right, roof = b.blocks
    # RectSmall upright is 0.22 x 0.85: posts centred 0.11 inside the RectMedium (1.68) ends, 0.425 up
    assert (left.x, left.y, left.rotation) == (pytest.approx(12.5 - 0.84 + 0.11), pytest.approx(G + 0.425), 90.0)
    assert (right.x, right.y) == pytest.approx((12.5 + 0.84 - 0.11, G + 0.425))
    assert (roof.shape, roof.x, roof.y) == ("RectMedium", 12.5, pytest.approx(G + 0.85 + 0.11))
    assert all(round(v, 6) == v for blk in b.blocks for v in (blk.x, blk.y))  # kept to 1e-6
    assert built.top == pytest.approx(G + 0.85 + 0.22)
    (room,) = built.rooms
    assert (room.x0, room.x1, room.y0, room.y1) == pytest.approx((12.5 - 0.62, 12.5 + 0.62, G, G + 0.85))
    assert room.fits("medium") == 1 and room.fits("small") == 2 and room.fits("big") == 0  # 1.24 x 0.85


def test_a_bunker_room_fits_a_big_pig_only_when_tall():
    b = Builder()
    low, tall = b.bunker(10.0, G, "stone"), b.bunker(15.0, G, "stone", tall=True)
    # RectFat upright 0.43 x 0.85 under a RectBig (2.06): a 1.2 wide room, 0.85 or 1.7 high
    assert low.rooms[0].fits("big") == 0 and tall.rooms[0].fits("big") == 1
    assert low.top == pytest.approx(G + 0.85 + 2 * 0.22) and tall.top == pytest.approx(G + 1.7 + 0.44)


def test_a_pyramid_steps_by_half_a_block():
    b = Builder()
    built = b.pyramid(13.0, G, "stone", 3)
    rows = sorted({blk.y for blk in b.blocks})
    assert rows == pytest.approx([G + 0.215, G + 0.645, G + 1.075])  # SquareSmall is 0.43
    assert [blk.x for blk in b.blocks if blk.y == rows[1]] == pytest.approx([13.0 - 0.215, 13.0 + 0.215])
    assert built.top == pytest.approx(G + 1.29)


def test_structures_built_by_hand_stand_still():
    b = Builder()
    t = b.tower(11.0, G, [("wood", "RectMedium", "RectSmall"), ("ice", "RectBig", "RectFat")])
    for room in t.rooms:
        b.pigs_in(room, ["small"])
    b.gable(11.0, t.top, "stone")
    x = b.box(14.0, G, "ice")
    b.pigs_in(x.rooms[0], ["medium"])
    b.ball(14.0, x.top, "stone")
    level = b.level("by hand", ["red"])
    assert rest_problem(level) is None


def test_rest_problem_reports_falling_and_rolling():
    b = Builder()
    b.block("RectSmall", "wood", 12.0, G + 2.0)  # in the air: it falls and takes damage
    b.pig("small", 15.0, G)
    assert "at rest" in rest_problem(b.level("falling", ["red"]))
    b = Builder()
    b.block("SquareSmall", "wood", 12.0, G)  # corner at (12.215, G + 0.43)
    # a Circle (r 0.4) touching only that corner, 30 degrees off the vertical: it rolls off
    b.ball(12.215 + 0.4 * math.sin(math.pi / 6), G + 0.43 + 0.4 * math.cos(math.pi / 6) - 0.4, "stone")
    b.pig("small", 15.0, G)
    assert rest_problem(b.level("rolling", ["red"])) is not None


def test_the_same_seed_gives_the_same_level():
    assert generate(11, 3) == generate(11, 3)
    assert generate(11, 3) != generate(12, 3) and generate(11, 3) != generate(11, 3, attempt=1)


def test_generated_levels_keep_every_pig_within_the_planners_reach():
    rejected = 0
    for difficulty in sorted(DIFFICULTY):
        for seed in range(30):
            level = generate(seed, difficulty)
            assert unreachable_pigs(level) == [], (seed, difficulty)
            assert is_generated(level) and generate(seed, difficulty) == level  # redrawn deterministically
            first = _draw(random.Random(f"arena-birds:{seed}:{difficulty}:0"), difficulty, level.name)
            if unreachable_pigs(first):
                rejected += 1
                assert first != level
            else:
                assert first == level  # a first draw in reach is kept as it was
    assert rejected >= 10  # the check is exercised: high and far structures often miss the envelope


def test_a_bad_difficulty_is_refused():
    with pytest.raises(ValueError, match="1..5"):
        generate(0, 6)


@pytest.mark.parametrize("difficulty", sorted(DIFFICULTY))
def test_generated_levels_validate_and_stay_in_reach(difficulty):
    for seed in range(8):
        level = generate(seed, difficulty)
        assert from_dict(to_dict(level)) == level  # validates, and survives our JSON
        assert 2 <= len(level.birds) <= 5 and 1 <= len(level.pigs) <= DIFFICULTY[difficulty].pigs[1]
        assert all(REACH[0] - 4.0 <= p.x <= REACH[1] + 1.5 for p in level.pigs)
        assert round_trip_problems(level) == []
        assert parse_science_birds(to_science_birds(level).encode(), "gen.xml") == level


def test_generated_levels_stand_still():
    for difficulty in sorted(DIFFICULTY):
        for seed in range(3):
            assert rest_problem(generate(seed, difficulty)) is None, (seed, difficulty)


def test_difficulty_brings_more_structures_pigs_and_stone():
    def mean(difficulty, measure):
        return sum(measure(generate(s, difficulty)) for s in range(10)) / 10

    assert mean(5, lambda lv: len(lv.pigs)) > mean(1, lambda lv: len(lv.pigs))
    assert mean(5, lambda lv: len(lv.blocks)) > mean(1, lambda lv: len(lv.blocks))
    assert mean(1, lambda lv: sum(b.material == "stone" for b in lv.blocks)) == 0
    assert mean(5, lambda lv: sum(b.material == "stone" for b in lv.blocks)) > 0
    assert mean(1, lambda lv: len(lv.hills)) == 0 and mean(5, lambda lv: len(lv.hills)) > 0


def test_the_generator_uses_the_whole_science_birds_block_set():
    shapes = {b.shape for d in DIFFICULTY for seed in range(20) for b in generate(seed, d).blocks}
    assert shapes == set(BLOCKS)


def test_the_bird_queue_matches_the_materials():
    right = {"ice": "blue", "wood": "yellow", "stone": "black"}
    for seed in range(10):
        level = generate(seed, 4)
        for material in {b.material for b in level.blocks}:
            if any(b.material == material for b in level.blocks[:4]):  # a structure's main material
                assert right[material] in level.birds or len(level.birds) == 5


def test_a_generated_world_starts_playing():
    world = World(generate(3, 2))
    assert world.state == "PLAYING" and world.waiting == list(generate(3, 2).birds)
