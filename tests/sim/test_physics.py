"""Physics profiles (sim/birds/physics.py): Science Birds' bodies and friction for imported
levels, ours for our own.

Expected behaviour follows from mechanics: a body on a slope of angle a holds when the
pair's friction is at least tan a; a body stands on a support while its centre of mass
is over it; a disc on a slope rolls, a flat-sided body whose centre of mass stays over
its flat bottom does not. Science Birds' numbers are its own (its physics materials and
its colliders): wood and stone friction 4, ice 0.74, the rest 0.4, mixed as sqrt(a b);
a BasicSmall 0.45 high, a CircleSmall 0.41 high with a flat bottom 0.17 wide.
"""

from __future__ import annotations

import math
from dataclasses import replace

import pymunk
import pytest

from arena.server.ground_truth import ground_truth
from arena.sim.birds import World, bundled_levels, bundled_packs, load, to_dict
from arena.sim.birds.contacts import ROLLING_DAMPING
from arena.sim.birds.level import LevelError
from arena.sim.birds.level_json import from_dict
from arena.sim.birds.objects import block_object, pig_object
from arena.sim.birds.physics import ARENA, PHYSICS, SCIENCE_BIRDS
from arena.sim.birds.science_birds import parse_science_birds, to_science_birds
from arena.sim.birds.shapes import PIG_RADIUS, polygon_area
from arena.vision import ABType, Shape, segment
from tests.vision.frames import frame, screen
from tests.vision.frames import level as empty_level

SB = PHYSICS[SCIENCE_BIRDS]


def sb_file(objects: str) -> bytes:
    """A plain Science Birds file (no Arena extension): camera (0, -1), 20 wide, a pig on the ground."""
    return (
        '<?xml version="1.0" encoding="utf-16"?><Level><Camera x="0" y="-1" minWidth="20" maxWidth="20"/>'
        '<Birds><Bird type="BirdRed"/></Birds><Slingshot x="-7" y="-2.5"/><GameObjects>'
        + objects
        + '<Pig type="BasicSmall" x="7" y="-3.275" rotation="0"/></GameObjects></Level>'
    ).encode("ascii")


def on_slope(degrees: float, body: str, half_height: float) -> str:
    """A 5.12 x 0.32 platform turned ``degrees`` at (0, -1.5) and ``body`` (a Block or Pig
    element missing x, y and rotation) lying on it, its centre ``half_height`` above its bottom."""
    a = math.radians(degrees)
    d = 0.16 + half_height  # platform centre to body centre, along the slope's normal
    x, y = -d * math.sin(a), -1.5 + d * math.cos(a)
    return (
        f'<Platform type="Platform" material="" x="0" y="-1.5" rotation="{degrees}" scaleX="8" scaleY="0.5"/>'
        f'{body} x="{x:.6f}" y="{y:.6f}" rotation="{degrees}"/>'
    )


def moved(level, body: int, seconds: float) -> tuple[float, float]:
    """(distance, turn in degrees) body ``body`` moves in ``seconds`` of play."""
    world = World(level)
    start, angle = world.entities[body].body.position, world.entities[body].body.angle
    for _ in range(round(seconds * 60)):
        world.step()
    b = world.entities[body].body
    return (b.position - start).length, math.degrees(abs(b.angle - angle))


# --- friction ---------------------------------------------------------------------------------


def test_friction_tables_mix_as_their_engines_do():
    # Science Birds: sqrt(a b) per pair, so each shape carries sqrt of its coefficient
    assert SB.friction["ice"] * SB.friction["terrain"] == pytest.approx(math.sqrt(0.74 * 0.4))
    assert SB.friction["wood"] * SB.friction["stone"] == pytest.approx(4.0)
    assert SB.friction["pig"] ** 2 == pytest.approx(0.4) and set(SB.elasticity.values()) == {0.0}
    # ours: the materials table, multiplied
    assert PHYSICS[ARENA].friction["ice"] * PHYSICS[ARENA].friction["terrain"] == pytest.approx(0.3 * 0.9)


def test_an_ice_block_holds_on_a_slope_under_science_birds_friction_and_slides_under_ours():
    # tan 25.75 deg = 0.482: sqrt(0.74 * 0.4) = 0.544 holds it; ours 0.3 * 0.9 = 0.27 does not
    assert math.sqrt(0.74 * 0.4) >= math.tan(math.radians(25.75)) > 0.3 * 0.9
    xml = sb_file(on_slope(25.75, '<Block type="RectSmall" material="ice"', 0.11))
    level = parse_science_birds(xml, "slope.xml", strict=True)  # exactly as written: it touches, no overlap
    assert level.physics == SCIENCE_BIRDS
    distance, turn = moved(level, 0, 2.0)
    assert distance < 0.01 and turn < 0.5
    distance, _ = moved(replace(level, physics=ARENA), 0, 2.0)
    assert distance > 0.5  # accelerating down at g (sin a - 0.27 cos a) = 0.5 units/s^2 (g = 2.6): 1.0 in 2 s


# --- shapes -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "body, half_heights",
    [
        ('<Block type="CircleSmall" material="stone"', {SCIENCE_BIRDS: 0.41 / 2, ARENA: 0.45 / 2}),
        ('<Pig type="BasicSmall" material=""', {SCIENCE_BIRDS: 0.45 / 2, ARENA: PIG_RADIUS["small"]}),
    ],
)
def test_a_flat_sided_round_body_rests_on_a_gentle_slope_where_a_disc_rolls(body, half_heights):
    # 10 deg: tan 10 = 0.18 is below the flat bottom's half width over the centre's height
    # (CircleSmall 0.085 / 0.205, BasicSmall 0.19 / 0.225) and below its friction on the
    # platform (stone sqrt(4 * 0.4) = 1.26, pig 0.4): it stays. A disc on any slope rolls.
    def run(physics: str) -> tuple[float, float]:
        level = parse_science_birds(sb_file(on_slope(10, body, half_heights[physics])), "gentle.xml", strict=True)
        return moved(replace(level, physics=physics), 0, 3.0)  # body 0: the block, or the first pig

    distance, turn = run(SCIENCE_BIRDS)
    assert distance < 0.01 and turn < 0.5
    # a disc with our rolling resistance rolls on at g sin a / (1.5 ROLLING_DAMPING), 0.12 units/s
    terminal = (
        World(parse_science_birds(sb_file(""), "g.xml")).camera.gravity
        * math.sin(math.radians(10))
        / (1.5 * ROLLING_DAMPING)
    )
    distance, _ = run(ARENA)
    assert distance > 0.5 * terminal * 3.0


@pytest.mark.parametrize("physics, stands", [(SCIENCE_BIRDS, True), (ARENA, False)])
def test_a_triangle_hole_on_a_column_stands_when_isosceles(physics, stands):
    # A column 0.22 wide (a RectSmall on end) under the middle of a TriangleHole's base. The
    # isosceles one has its centre of mass over the middle (x = 0): it stands. Our right
    # triangle's is a third of the half width left of it, -0.41 / 3 = -0.137, past the
    # column's edge at -0.11: it tips over.
    shape = PHYSICS[physics].blocks["TriangleHole"]
    centroid_x = sum(v[0] for v in shape.outline()) / 3
    assert (abs(centroid_x) < 0.11) == stands
    column_top = 1.0 + 0.85
    level = from_dict(
        {
            "version": 1,
            "physics": physics,
            "world": {"width": 20, "height": 11.428571, "ground": 1.0},
            "sling": {"x": 3, "y": 1},
            "birds": ["red"],
            "stars": [5000],
            "blocks": [
                {"shape": "RectSmall", "material": "wood", "x": 10, "y": 1.425, "rotation": 90},
                {
                    "shape": "TriangleHole",
                    "material": "wood",
                    "x": 10,
                    "y": column_top + shape.height / 2,
                    "rotation": 0,
                },
            ],
            "pigs": [{"size": "small", "x": 16, "y": 1 + PHYSICS[physics].pigs["small"].height / 2}],
        }
    )
    _, turn = moved(level, 1, 3.0)
    assert (turn < 0.5) == stands and (turn > 20) == (not stands)


def test_science_birds_round_bodies_are_octagons_of_its_collider_boxes():
    # Science Birds' collider boxes and flat bottoms (width, height, bottom)
    for shape, (w, h, bottom) in (
        (SB.blocks["Circle"], (0.76, 0.75, 0.34)),
        (SB.blocks["CircleSmall"], (0.41, 0.41, 0.17)),
        (SB.pigs["small"], (0.47, 0.45, 0.38)),
        (SB.pigs["big"], (0.99, 0.97, 0.49)),
    ):
        outline = shape.outline()
        xs, ys = [v[0] for v in outline], [v[1] for v in outline]
        assert (max(xs) - min(xs), max(ys) - min(ys)) == (pytest.approx(w), pytest.approx(h))
        assert outline[1][0] - outline[0][0] == pytest.approx(bottom) and outline[0][1] == pytest.approx(-h / 2)
        assert shape.radius == pytest.approx(h / 2)  # drawn as the disc of its height
        assert shape.area == pytest.approx(w * h - 2 * ((w - bottom) / 2) ** 2)  # four corners cut off
        assert polygon_area(outline) == pytest.approx(shape.area)


# --- our levels keep their physics --------------------------------------------------------------


def test_our_packs_play_with_our_physics_and_write_no_profile():
    for pack in bundled_packs():
        for path in bundled_levels(pack):
            level = load(path)
            assert level.physics == ARENA and "physics" not in to_dict(level), path
            assert all(p.rotation == 0 and "rotation" not in d for p, d in zip(level.pigs, to_dict(level)["pigs"]))
    world = World(load(bundled_levels("tutorial")[0]))
    pig = next(e for e in world.entities.values() if e.kind == "pig")
    (shape,) = pig.shapes
    assert isinstance(shape, pymunk.Circle) and shape.radius == PIG_RADIUS[pig.type] and shape.friction == 0.8
    assert pig.rolls  # a disc keeps its rolling resistance


def test_an_export_of_our_level_reads_back_with_our_physics():
    level = load(bundled_levels("episode-1")[0])
    back = parse_science_birds(to_science_birds(level).encode(), "export.xml")
    assert back.physics == ARENA and back == level


def test_the_profile_survives_our_json_and_our_science_birds_export():
    level = parse_science_birds(
        sb_file('<Block type="Circle" material="wood" x="0" y="-3.125" rotation="0"/>'), "imported.xml", strict=True
    )
    turned = replace(level.pigs[0], y=level.pigs[0].y + 0.1, rotation=12.5)  # lifted clear of the ground
    level = replace(level, pigs=(turned,))
    data = to_dict(level)
    assert data["physics"] == SCIENCE_BIRDS and data["pigs"][0]["rotation"] == 12.5
    assert from_dict(data) == level
    assert 'physics="science-birds"' in to_science_birds(level)
    assert parse_science_birds(to_science_birds(level).encode(), "again.xml") == level


def test_an_unknown_profile_is_a_clear_error():
    data = to_dict(load(bundled_levels("tutorial")[0]))
    with pytest.raises(LevelError) as info:
        from_dict({**data, "physics": "box2d"}, "odd.json")
    assert info.value.element == "physics" and "unknown physics profile 'box2d'" in info.value.problem
    with pytest.raises(LevelError) as info:
        from_dict({**data, "physics": ["arena"]}, "odd.json")
    assert info.value.element == "physics" and info.value.source == "odd.json"
    xml = to_science_birds(load(bundled_levels("tutorial")[0])).replace("<Arena ", '<Arena physics="box2d" ')
    with pytest.raises(LevelError) as info:
        parse_science_birds(xml.encode(), "odd.xml")
    assert info.value.element == "Arena.physics"


# --- what is drawn, seen and reported ----------------------------------------------------------


def test_flat_sided_bodies_are_drawn_as_discs_that_vision_sees_as_circles():
    lvl = empty_level()
    ppu = 40.0  # 21 x 12 world units in 840 x 480
    objs = [
        block_object(0, "Circle", "wood", 6.0, 6.0, 0.0, SCIENCE_BIRDS),
        block_object(1, "CircleSmall", "stone", 9.0, 6.0, 0.3, SCIENCE_BIRDS),
        pig_object(2, "medium", 12.0, 6.0, 0.2, SCIENCE_BIRDS),
        block_object(3, "TriangleHole", "ice", 15.0, 6.0, 0.0, SCIENCE_BIRDS),
    ]
    scene = segment(frame(objs, lvl))
    for o, radius in zip(objs[:3], (0.375, 0.205, 0.38)):
        sx, sy = screen(lvl, o.x, o.y)
        seen = min(scene.objects, key=lambda s: math.dist(s.centre, (sx, sy)))
        assert seen.shape is Shape.CIRCLE and math.dist(seen.centre, (sx, sy)) < 0.8
        assert seen.radius == pytest.approx(radius * ppu, abs=1.0)
    assert [s.type for s in scene.objects].count(ABType.PIG) == 1
    triangle = min(scene.objects, key=lambda s: math.dist(s.centre, screen(lvl, 15.0, 6.0 - 0.84 / 6)))
    assert triangle.shape is Shape.TRIANGLE
    for corner in ((-0.42, -0.42), (0.42, -0.42), (0.0, 0.42)):  # the apex over the middle
        c = screen(lvl, 15.0 + corner[0], 6.0 + corner[1])
        assert min(math.dist(c, v) for v in triangle.vertices) < 2.5


def test_the_ground_truth_reports_the_flat_sided_colliders():
    # a CircleSmall on the ground (0.41 high) and the file's BasicSmall
    level = parse_science_birds(
        sb_file('<Block type="CircleSmall" material="stone" x="0" y="-3.295" rotation="0"/>'), "gt.xml", strict=True
    )
    (collection,) = ground_truth(World(level), {})
    contours = {
        f["properties"]["id"]: f["geometry"]["coordinates"][0]
        for f in collection["features"]
        if f["geometry"].get("type") == "Polygon"
    }
    assert len(contours["0"]) == 8 and len(contours["1"]) == 8  # the ball and the pig: octagons
    (ours,) = ground_truth(World(replace(level, physics=ARENA)), {})
    (pig,) = [f for f in ours["features"] if f["properties"]["id"] == "1"]
    assert len(pig["geometry"]["coordinates"][0]) == 16  # our disc: a CIRCLE_VERTICES-gon
