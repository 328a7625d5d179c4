"""Scene types: the sling box rule, scale and reference point of
docs/vision.md section 5, ABType ids of its section 4, measures, and the JSON round trip."""

import json
import math

import pytest

from arena.vision.scene import ABType, Scene, SceneObject, Shape, Sling, polygon_area, rect_vertices
from arena.vision.sling_geometry import mbr_sling_box


def test_abtype_ids_of_the_original_vision():
    assert [(t.name, t.value) for t in ABType] == [
        ("UNKNOWN", 0),
        ("GROUND", 1),
        ("HILL", 2),
        ("SLING", 3),
        ("RED_BIRD", 4),
        ("YELLOW_BIRD", 5),
        ("BLUE_BIRD", 6),
        ("BLACK_BIRD", 7),
        ("WHITE_BIRD", 8),
        ("PIG", 9),
        ("ICE", 10),
        ("WOOD", 11),
        ("STONE", 12),
        ("TNT", 18),
    ]


@pytest.mark.parametrize("w0, h0", [(12, 44), (11, 12), (11, 33), (13, 57), (20, 75)])
def test_mbr_box_is_the_contract_enlargement_of_the_flood_fill_box(w0, h0):
    x, y = 100, 300
    w, h = w0 - 1, h0 - 1  # a Rectangle grown by points spans max - min
    ex, ey, ew, eh = x - w // 10, y - h // 3, w // 10 * 12, h // 3 * 4
    x1, y1, x2, y2 = min(x, ex), min(y, ey), max(x + w, ex + ew), max(y + h, ey + eh)
    assert mbr_sling_box((x, y, w0, h0)) == (x1, y1, x2 - x1, y2 - y1)


def test_scale_and_reference_point_of_spec_section_2():
    sling = Sling((113, 382, 12, 57))
    assert sling.scale == 12 + 57
    assert sling.reference_point == (int(113 + 0.5 * 12), int(382 + 0.65 * 12)) == (119, 389)


def test_rect_measures():
    o = SceneObject(ABType.WOOD, Shape.RECT, (100.0, 50.0), (40.0, 10.0), angle=math.pi / 2)
    assert o.area == pytest.approx(400.0)
    assert o.bbox == (95, 30, 10, 40)  # standing upright: 10 wide, 40 tall
    assert (o.kind, o.material, o.target_class) == ("block", "wood", "wood")


def test_rect_vertices_turn_counter_clockwise_with_y_up():
    (x0, y0), (x1, y1), *_ = rect_vertices((0.0, 0.0), (2.0, 1.0), math.radians(90))
    # the width side (first edge) points up on the screen: y decreases
    assert x1 - x0 == pytest.approx(0.0, abs=1e-9) and y1 - y0 == pytest.approx(-2.0)
    assert polygon_area(rect_vertices((5.0, 5.0), (3.0, 2.0), 0.3)) == pytest.approx(6.0)


def test_circle_measures_and_thesis_classes():
    stone = SceneObject(ABType.STONE, Shape.CIRCLE, (10.0, 10.0), (8.0, 8.0), radius=4.0)
    assert stone.area == pytest.approx(math.pi * 16) and stone.bbox == (6, 6, 8, 8)
    assert stone.target_class == "rolling_stone"
    assert SceneObject(ABType.PIG, Shape.CIRCLE, (0.0, 0.0), (2.0, 2.0), radius=1.0).target_class == "pig"
    assert SceneObject(ABType.BLUE_BIRD, Shape.CIRCLE, (0.0, 0.0), (2.0, 2.0), radius=1.0).colour == "blue"


def test_json_round_trip():
    scene = Scene(
        Sling((113, 382, 12, 57), (114, 396, 12, 44)),
        440,
        (
            SceneObject(
                ABType.HILL, Shape.POLY, (5.0, 5.0), (10.0, 10.0), vertices=((0.0, 0.0), (10.0, 0.0), (5.0, 10.0))
            ),
        ),
        (SceneObject(ABType.ICE, Shape.RECT, (300.0, 400.0), (34.0, 8.0), 0.5, hollow=True),),
        SceneObject(ABType.RED_BIRD, Shape.CIRCLE, (119.0, 389.0), (17.0, 17.0), radius=8.5),
        trajectory=((130.0, 380.0), (140.0, 372.0)),
    )
    text = scene.to_json()
    d = json.loads(text)
    assert (
        d["objects"][0]["type"] == "ice" and d["objects"][0]["ab_type"] == 10 and len(d["objects"][0]["vertices"]) == 4
    )
    again = Scene.from_dict(d)
    assert again.sling == scene.sling and again.ground == 440 and again.sling_bird.radius == pytest.approx(8.5)
    assert again.objects[0].centre == scene.objects[0].centre and again.objects[0].hollow
    assert Scene.from_dict(json.loads(Scene(reason="no sky").to_json())).reason == "no sky"
