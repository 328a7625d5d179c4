"""Science Birds files as real packs write them: start overlaps, sunk bodies, every attribute seen.

The shapes below are our own files written the way the measured public files are:
overlaps of 0.010-0.169 world units between pigs, blocks and platforms, bodies sunk
0.25-0.78 units into the ground, rotated and scaled platforms, ``width ="..."``,
``Score highScore``, ``material=""``, unclosed ``Camera``, novelty objects.

Expected numbers come from docs/level-format.md and the mapping (sim/birds/science_birds.py):
camera (0, -1) with maxWidth 20 gives W = 20, H = 20 * 480 / 840, so ours = SB + (10, H/2 + 1)
and the ground top at -3.5 maps to H/2 - 2.5. Sizes: RectSmall 0.85 x 0.22 (docs/level-format.md, section 3); an
imported level plays with Science Birds' bodies (``sim.birds.physics``): a BasicSmall is
0.45 high, a BasicMedium 0.76, a CircleSmall 0.41 (its colliders); the TNT box from
``sim.birds.shapes``.
"""

from __future__ import annotations

import pytest

from arena.sim.birds.generator import rest_problem
from arena.sim.birds.geometry import OVERLAP_TOLERANCE, validate
from arena.sim.birds.level import LevelError
from arena.sim.birds.science_birds import parse_science_birds
from arena.sim.birds.settle import SETTLE_SECONDS
from arena.sim.birds.shapes import TNT_SIZE
from arena.sim.birds.world import World

H = 20 * 480 / 840
GROUND = H / 2 - 2.5  # SB y = -3.5 in our coordinates, camera centre y = -1
SLACK = 0.01  # world units a settled body may sit off the exact resting place (solver slop)
HALF_HEIGHT = {"small": 0.45 / 2, "medium": 0.76 / 2}  # Science Birds' pigs, centre to flat bottom


def level_xml(objects: str, birds: str = '<Bird type="BirdRed"/>', head: str = "") -> bytes:
    """A real-pack-shaped file: utf-16 declared, Camera and Slingshot unclosed."""
    return f"""<?xml version="1.0" encoding="utf-16"?>
<Level width ="2">
<Camera x="0" y="-1" minWidth="20" maxWidth="20">
{head}<Birds>{birds}</Birds>
<Slingshot x="-7" y="-2.5">
<GameObjects>
{objects}
</GameObjects>
</Level>
""".encode("ascii")


def load(objects: str, **kw):
    return parse_science_birds(level_xml(objects, **kw), "pack/real.xml")


def strict_refusal(objects: str) -> LevelError:
    with pytest.raises(LevelError) as info:
        parse_science_birds(level_xml(objects), "pack/real.xml", strict=True)
    return info.value


# RectSmall lying flat on the ground: centre at -3.5 + 0.11 = -3.39.
FLOOR = '<Block type="RectSmall" material="wood" x="2" y="-3.39" rotation="0"/>'


@pytest.mark.parametrize("overlap", [0.010, 0.025, 0.169])
def test_a_block_stacked_into_another_loads_settles_apart_and_stands(overlap):
    # the top RectSmall belongs at -3.39 + 0.22 = -3.17; written `overlap` lower
    top = f'<Block type="RectSmall" material="stone" x="2" y="{-3.17 - overlap:.3f}" rotation="0"/>'
    pig = '<Pig type="BasicSmall" x="5" y="-3.25" rotation="0"/>'
    if overlap > OVERLAP_TOLERANCE:
        err = strict_refusal(FLOOR + top + pig)
        assert err.element == "GameObjects/Block[1]" and "overlaps GameObjects/Block[0]" in err.problem
    level = load(FLOOR + top + pig)
    below, above = level.blocks
    assert abs((above.y - below.y) - 0.22) < SLACK  # resting on it, no longer inside it
    assert abs(above.x - 12.0) < SLACK and abs(above.rotation) < 0.5
    validate(level, strict=True)  # the settled level is overlap-free
    assert rest_problem(level, seconds=10, tolerance_px=2) is None


def test_a_pig_overlapping_a_rotated_scaled_platform_settles_on_it():
    # Platform 0.64 * 3 wide, 0.64 * 0.5 high, turned half a turn (the same box); top at 0 + 0.16.
    platform = '<Platform type="Platform" material="" x="4" y="0" rotation="180" scaleX="3" scaleY="0.5"/>'
    pig = f'<Pig type="BasicMedium" material="" x="4" y="{0.16 + HALF_HEIGHT["medium"] - 0.169:.4f}" rotation="0"/>'
    pigs = '<Pig type="BasicSmall" x="7" y="-3.25"/>'
    assert "overlaps GameObjects/Platform[0] by 0.169" in strict_refusal(platform + pig + pigs).problem
    level = load(platform + pig + pigs)
    (p,) = level.platforms
    assert (p.width, p.height, p.rotation) == (round(0.64 * 3, 6), round(0.64 * 0.5, 6), 180.0)
    assert abs(level.pigs[0].y - (0.16 + HALF_HEIGHT["medium"] + H / 2 + 1)) < SLACK
    assert rest_problem(level, seconds=10, tolerance_px=2) is None


def test_a_ball_near_the_end_of_a_turned_platform_stays_on_it():
    # Science Birds' platform collider is 0.64 a side: scaleX 1, scaleY 10 turned a quarter
    # turn is a bar 6.4 long and 0.64 thick, its ends at x = +-3.2, its top at 0.32. A
    # CircleSmall (0.41 high, its flat bottom 0.17 wide) set on it 0.08 from the end has its
    # centre over the bar (with 0.62 a side the end would be at 3.1, left of the centre: it
    # would tip off).
    platform = '<Platform type="Platform" material="" x="0" y="0" rotation="90" scaleX="1" scaleY="10"/>'
    ball = '<Block type="CircleSmall" material="stone" x="3.12" y="0.525" rotation="0"/>'
    pig = '<Pig type="BasicSmall" x="5" y="-3.25"/>'
    level = load(platform + ball + pig)
    (bar,) = level.platforms
    assert (bar.width, bar.height, bar.rotation) == (0.64, 6.4, 90.0)
    (settled,) = level.blocks
    assert abs(settled.x - (3.12 + 10)) < SLACK and abs(settled.y - (0.525 + H / 2 + 1)) < SLACK
    assert rest_problem(level, seconds=10, tolerance_px=2) is None


@pytest.mark.parametrize("depth", [0.25, 0.5, 0.78])
def test_bodies_sunk_into_the_ground_are_lifted_onto_it(depth):
    pig_y = -3.5 + HALF_HEIGHT["small"] - depth
    tnt_y = -3.5 + TNT_SIZE / 2 - depth
    objects = f'<Pig type="BasicSmall" x="3" y="{pig_y:.4f}"/><TNT type="" x="0" y="{tnt_y:.4f}" rotation="0"/>' + FLOOR
    assert "overlaps the ground" in strict_refusal(objects).problem
    level = load(objects)
    assert abs(level.pigs[0].y - (GROUND + HALF_HEIGHT["small"])) < SLACK
    assert abs(level.tnt[0].y - (GROUND + TNT_SIZE / 2)) < SLACK
    assert abs(level.blocks[0].y - (GROUND + 0.11)) < SLACK  # the block that stood right stays
    assert rest_problem(level, seconds=10, tolerance_px=2) is None


def test_settling_deals_no_damage_and_scores_nothing():
    # a pig and a stone block dropped from 3 units: falling as written, the landing scores
    objects = (
        '<Pig type="BasicSmall" x="3" y="-0.25"/><Block type="SquareSmall" material="stone" x="0" y="0" rotation="0"/>'
    )
    as_written = parse_science_birds(level_xml(objects), "pack/drop.xml", strict=True)
    world = World(as_written)
    for _ in range(120):
        world.step()
    assert world.score > 0  # the drop does damage in play
    level = load(objects)
    assert abs(level.pigs[0].y - (GROUND + HALF_HEIGHT["small"])) < SLACK
    assert abs(level.blocks[0].y - (GROUND + 0.43 / 2)) < SLACK
    assert rest_problem(level, seconds=10, tolerance_px=2) is None


def test_world_settle_runs_no_clock_and_stops_when_calm():
    objects = '<Pig type="BasicSmall" x="3" y="-0.25"/>'
    world = World(parse_science_birds(level_xml(objects), "pack/drop.xml", strict=True))
    seconds = world.settle(SETTLE_SECONDS)
    assert 0 < seconds < SETTLE_SECONDS  # a pig dropped 3 units is calm well before the cap
    assert world.time == 0 and world.score == 0 and not world.destroyed
    assert abs(world.entities[0].body.position.y - (GROUND + HALF_HEIGHT["small"])) < SLACK


def test_every_attribute_variant_of_real_files_is_read():
    plain = '<Pig type="BasicSmall" x="3" y="-3.275" rotation="1.21353"/>' + FLOOR
    head = '<Score highScore ="49110">\n'
    variants = (
        '<Pig type="BasicSmall" material="" x="3" y="-3.275" rotation="1.21353"/>'
        '<Block type="RectSmall" material="wood" x="2" y="-3.39" rotation="0" scaleX="1" scaleY="1"/>'
        '<Trigger type="Trigger" x="-3.13" y="3.51" /><Horizontal type="Horizontal" x="0" y="0" bool="True" />'
    )
    assert load(variants, head=head) == load(plain)
    as_written = parse_science_birds(level_xml(variants, head=head), "pack/real.xml", strict=True)
    assert as_written.pigs[0].rotation == 1.21353  # a pig's rotation is read, as Science Birds does
    big = load(
        '<Pig type="BasicBig" x="3" y="-3.015"/><Pig type="BasicMedium" x="5" y="-3.12"/>'
        '<Pig type="BasicSmall" x="7" y="-3.275"/>'
    )
    assert [p.size for p in big.pigs] == ["big", "medium", "small"]
    turned = load(
        plain + '<Platform type="Platform" material="" x="6" y="1" rotation="275.89" scaleX="2" scaleY="-1"/>'
    )
    assert turned.platforms[0].rotation == 275.89
    assert (turned.platforms[0].width, turned.platforms[0].height) == (1.28, 0.64)  # a negative scale mirrors


@pytest.mark.parametrize(
    "where, objects, birds",
    [
        ("GameObjects/Block[0].type", '<Block type="novel_object_0" material="wood" x="2" y="-3.39"/>', None),
        ("GameObjects/Pig[0].type", '<Pig type="novel_object_2" material="" x="3" y="-3.25"/>', None),
        ("Birds/Bird[1].type", "", '<Bird type="BirdRed"/><Bird type="novel_object_1"/>'),
    ],
)
def test_novelty_objects_are_a_clear_error(where, objects, birds):
    pig = '<Pig type="BasicSmall" x="5" y="-3.25"/>'
    with pytest.raises(LevelError) as info:
        load(objects + pig, **({"birds": birds} if birds else {}))
    err = info.value
    assert err.source == "pack/real.xml" and err.element == where
    assert "novel_object_" in err.problem and "novelty objects are not supported" in err.problem


def test_a_bad_block_scale_names_the_file_the_element_and_the_value():
    with pytest.raises(LevelError) as info:
        load(
            '<Pig type="BasicSmall" x="5" y="-3.25"/>'
            '<Block type="RectSmall" material="wood" x="2" y="-3.39" scaleX="wide"/>'
        )
    assert str(info.value) == "pack/real.xml: GameObjects/Block[0].scaleX: not a number: 'wide'"
