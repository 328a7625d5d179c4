"""Our JSON level format: every kind of bad input is refused with a named element; round trips."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from arena.sim.birds.geometry import validate
from arena.sim.birds.level import Block, Hill, Level, LevelError, Pig, Platform, Sling, Tnt, World
from arena.sim.birds.level_json import from_dict, load, save, to_dict
from arena.sim.birds.shapes import BIRD_RADIUS, BLOCKS, PIG_RADIUS
from tests.sim.docs import level_doc

# A small valid level: two RectSmall (0.22 high) stacked exactly on the ground at y = 1,
# a small pig (r 0.25) exactly on top of them, a hill, a platform and a TNT crate (0.55).
BASE = level_doc(
    name="base",
    world={"width": 20, "height": 11.43, "ground": 1.0},
    sling={"x": 3.0, "y": 1.0},
    birds=["red", "blue"],
    stars=[10000, 20000, 30000],
    hills=[{"vertices": [[8, 1], [11, 1], [11, 2]]}],
    platforms=[{"x": 14, "y": 4, "width": 2, "height": 0.3, "rotation": 0}],
    blocks=[
        {"shape": "RectSmall", "material": "wood", "x": 15, "y": 1.11, "rotation": 0},
        {"shape": "RectSmall", "material": "ice", "x": 15, "y": 1.33, "rotation": 0},
    ],
    pigs=[{"size": "small", "x": 15, "y": 1.69}],
    tnt=[{"x": 12.5, "y": 1.275, "rotation": 0}],
)


def doc(**changes) -> dict:
    """A deep copy of BASE with top-level keys replaced."""
    d = copy.deepcopy(BASE)
    d.update(copy.deepcopy(changes))
    return d


def write(tmp_path: Path, data, name: str = "level.json") -> Path:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data, indent=1), encoding="utf-8")
    return path


def refused(tmp_path: Path, data, element: str, *words: str) -> LevelError:
    """Load ``data`` from a file; assert it is refused naming the file, ``element`` and ``words``."""
    path = write(tmp_path, data)
    with pytest.raises(LevelError) as info:
        load(path)
    err = info.value
    assert err.element == element, str(err)
    assert err.source == str(path) and str(path) in str(err)
    for w in words:
        assert w in err.problem, str(err)
    return err


def test_base_level_is_valid(tmp_path):
    level = load(write(tmp_path, BASE))
    assert level.name == "base" and len(level.blocks) == 2 and level.pigs[0].size == "small"


@pytest.mark.parametrize(
    "collection, index, key, value, what",
    [
        ("blocks", 1, "material", "gold", "unknown material"),
        ("blocks", 0, "shape", "Hexagon", "unknown shape"),
        ("pigs", 0, "size", "huge", "unknown pig size"),
    ],
)
def test_unknown_name(tmp_path, collection, index, key, value, what):
    d = doc()
    d[collection][index][key] = value
    refused(tmp_path, d, f"{collection}[{index}].{key}", what, repr(value))


def test_unknown_bird(tmp_path):
    refused(tmp_path, doc(birds=["red", "green"]), "birds[1]", "unknown bird", "'green'")


def test_missing_sling(tmp_path):
    d = doc()
    del d["sling"]
    refused(tmp_path, d, "sling", "missing")


def test_no_pig(tmp_path):
    refused(tmp_path, doc(pigs=[]), "pigs", "no pig")


def test_no_bird(tmp_path):
    refused(tmp_path, doc(birds=[]), "birds", "no bird")


@pytest.mark.parametrize("value", [float("nan"), float("inf"), float("-inf")])
@pytest.mark.parametrize("where", ["blocks.0.x", "pigs.0.y", "platforms.0.rotation", "world.width"])
def test_non_finite_number(tmp_path, value, where):
    d = doc()
    *parents, last = where.split(".")
    target = d
    for p in parents:
        target = target[int(p)] if p.isdigit() else target[p]
    target[last] = value
    text = json.dumps(d, allow_nan=True)  # NaN / Infinity: accepted by Python's json, not by us
    assert "NaN" in text or "Infinity" in text
    element = where.replace(".0.", "[0].")
    refused(tmp_path, text, element, "not a finite number")


@pytest.mark.parametrize(
    "where, element",
    [
        (("blocks", 0, "x"), "blocks[0].x"),
        (("pigs", 0, "y"), "pigs[0].y"),
        (("platforms", 0, "width"), "platforms[0].width"),
        (("world", "height"), "world.height"),
        (("stars", 1), "stars[1]"),
    ],
)
def test_negative_number(tmp_path, where, element):
    d = doc()
    target = d
    for key in where[:-1]:
        target = target[key]
    target[where[-1]] = -2
    refused(tmp_path, d, element, "negative")


@pytest.mark.parametrize("version", [2, 0, None, "1"])
def test_wrong_version(tmp_path, version):
    d = doc(version=version)
    if version is None:
        del d["version"]
    refused(tmp_path, d, "version", "unsupported version")


def test_block_on_block_overlap(tmp_path):
    d = doc()
    d["blocks"][1]["y"] = 1.25  # 0.08 into the block below (its top is at 1.22)
    err = refused(tmp_path, d, "blocks[1]", "overlaps blocks[0]")
    assert "0.080" in err.problem


def test_block_into_the_ground(tmp_path):
    d = doc()
    d["blocks"][0]["y"] = 1.05  # bottom at 0.94, the ground is at 1.0
    refused(tmp_path, d, "blocks[0]", "overlaps the ground")


def test_pig_into_a_hill(tmp_path):
    d = doc()
    d["pigs"][0].update(x=10.5, y=1.5)  # the hill's slope is at y = 1.83 above x = 10.5
    refused(tmp_path, d, "pigs[0]", "overlaps hills[0]")


def test_object_outside_the_right_edge(tmp_path):
    d = doc()
    d["blocks"][0]["x"] = 19.8  # a RectSmall is 0.85 wide: it reaches x = 20.225 > 20
    refused(tmp_path, d, "blocks[0]", "outside the world")


def test_object_outside_the_top(tmp_path):
    d = doc()
    d["pigs"][0]["y"] = 11.3  # radius 0.25: the top is at 11.55 > 11.43
    refused(tmp_path, d, "pigs[0]", "outside the world")


def test_platform_outside_the_world(tmp_path):
    d = doc()
    d["platforms"][0]["x"] = 0.5  # 2 wide: from x = -0.5
    refused(tmp_path, d, "platforms[0]", "outside the world")


@pytest.mark.parametrize(
    "vertices, element, words",
    [
        ([[8, 1], [11, 2], [11, 1], [8, 2]], "hills[0]", ("not a simple polygon", "edge 0 meets edge 2")),  # a bow tie
        ([[8, 1], [11, 1], [11, 3], [10, 0.5]], "hills[0]", ("not a simple polygon",)),  # an edge crosses the base
        ([[8, 1], [9, 1], [10, 1]], "hills[0]", ("not a simple polygon", "no area")),  # collinear
        ([[8, 1], [11, 1]], "hills[0].vertices", ("3 or more",)),
        ([[8, 1], [11], [11, 2]], "hills[0].vertices[1]", ("expected [x, y]",)),
    ],
)
def test_bad_hill_polygon(tmp_path, vertices, element, words):
    refused(tmp_path, doc(hills=[{"vertices": vertices}]), element, *words)


@pytest.mark.parametrize("stars", [[30000, 20000, 40000], [], [1, 2, 3, 4], [0, 10, 20]])
def test_bad_stars(tmp_path, stars):
    refused(tmp_path, doc(stars=stars), "stars", "ascending")


def test_invalid_json_names_the_line(tmp_path):
    text = '{\n "version": 1,\n "world": {"width": 20,, "height": 11}\n}\n'
    # the second comma of line 3 is its 24th character
    err = refused(tmp_path, text, "line 3 column 24", "not valid JSON")
    assert "line 3" in str(err)


def test_missing_file(tmp_path):
    path = tmp_path / "nowhere.json"
    with pytest.raises(LevelError) as info:
        load(path)
    assert info.value.element == "file" and str(path) in str(info.value) and "cannot read" in info.value.problem


def test_directory_is_unreadable(tmp_path):
    with pytest.raises(LevelError) as info:
        load(tmp_path)
    assert info.value.element == "file" and str(tmp_path) in str(info.value) and "cannot read" in info.value.problem


def test_binary_file_is_unreadable(tmp_path):
    path = tmp_path / "level.json"
    path.write_bytes(b"\xff\xfe\x00\x89 binary")
    with pytest.raises(LevelError) as info:
        load(path)
    assert info.value.element == "file" and str(path) in str(info.value) and "not UTF-8" in info.value.problem


def test_touching_stacked_blocks_are_not_an_overlap(tmp_path):
    # Zero gaps: a block on the ground, two more exactly on top, the pig exactly on the last one.
    d = doc(
        blocks=[
            {"shape": "RectSmall", "material": "wood", "x": 15, "y": 1.11, "rotation": 0},
            {"shape": "RectSmall", "material": "stone", "x": 15, "y": 1.33, "rotation": 0},
            {"shape": "SquareSmall", "material": "ice", "x": 15, "y": 1.655, "rotation": 0},
            {"shape": "RectSmall", "material": "wood", "x": 15.85, "y": 1.11, "rotation": 0},
        ],
        pigs=[{"size": "small", "x": 15, "y": 2.12}],
    )
    level = load(write(tmp_path, d))
    assert [b.material for b in level.blocks] == ["wood", "stone", "ice", "wood"]


@pytest.mark.parametrize("circle_first", [True, False])
def test_a_circle_and_a_square_overlapping_in_either_order_are_caught(tmp_path, circle_first):
    # a Circle (radius 0.4) on the ground at x = 15; a SquareSmall (0.43) whose left face is 0.2 inside it
    circle = {"shape": "Circle", "material": "stone", "x": 15.0, "y": 1.4}
    square = {"shape": "SquareSmall", "material": "wood", "x": 15.0 + 0.4 - 0.2 + 0.215, "y": 1.215}
    d = doc(blocks=[circle, square] if circle_first else [square, circle])
    with pytest.raises(LevelError) as info:
        load(write(tmp_path, d))
    assert "overlaps" in info.value.problem and info.value.element in ("blocks[0]", "blocks[1]")


# ---------------------------------------------------------------------------
# round trips

_MATERIALS = ("wood", "ice", "stone")
_ROTATION = {"RectSmall": 90.0, "Circle": 45.0}  # a standing RectSmall is 0.85 high


def _full_level() -> Level:
    """Every kind of element: hills, a platform, all 12 block shapes, all pig sizes, TNT, all birds."""
    blocks = []
    for i, (name, shape) in enumerate(BLOCKS.items()):
        rot = _ROTATION.get(name, 0.0)
        half = (shape.width if rot == 90 else shape.height) / 2
        blocks.append(Block(name, _MATERIALS[i % 3], 6 + 2.5 * i, 1.0 + half, rot))
    level = Level(
        name="everything",
        world=World(40.0, 40 * 480 / 840, 1.0),
        sling=Sling(3.0, 1.0),
        birds=tuple(BIRD_RADIUS),
        stars=(30000, 50000, 70000),
        hills=(Hill(((35.0, 1.0), (38.0, 1.0), (38.0, 2.5), (36.0, 2.0))),),
        platforms=(Platform(20.0, 6.0, 6.0, 0.3, 0.0), Platform(30.0, 9.0, 2.0, 0.3, -10.0)),
        blocks=tuple(blocks),
        pigs=tuple(Pig(size, 18.0 + 2 * i, 6.15 + r) for i, (size, r) in enumerate(PIG_RADIUS.items())),
        tnt=(Tnt(39.5, 1.275, 0.0), Tnt(4.8, 1.34, 15.0)),
    )
    validate(level)
    return level


def test_full_level_covers_every_kind():
    level = _full_level()
    assert {b.shape for b in level.blocks} == set(BLOCKS)
    assert {p.size for p in level.pigs} == set(PIG_RADIUS)
    assert set(level.birds) == set(BIRD_RADIUS)
    assert level.hills and level.platforms and level.tnt


def test_save_load_round_trip(tmp_path):
    level = _full_level()
    path = tmp_path / "everything.json"
    save(level, path)
    again = load(path)
    assert again == level
    assert again.source == str(path)


def test_document_round_trip():
    full = to_dict(_full_level())
    rebuilt = json.loads(json.dumps(full))  # a document as it comes from a file
    assert to_dict(from_dict(rebuilt, "everything.json")) == rebuilt
    assert set(rebuilt) == {
        "format",
        "version",
        "name",
        "world",
        "sling",
        "birds",
        "stars",
        "hills",
        "platforms",
        "blocks",
        "pigs",
        "tnt",
    }


def test_document_round_trip_of_base():
    assert to_dict(from_dict(copy.deepcopy(BASE), "base.json")) == BASE
