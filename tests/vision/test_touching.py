"""Blocks of one material that touch are separate objects: the renderer's 1-px outline
keeps their fills apart, and vision keeps them apart too."""

import math

import pytest

from arena.sim.birds.objects import block_object, pig_object
from arena.vision import segment
from tests.vision.frames import frame, level


def count(objects, material="wood"):
    scene = segment(frame(objects, level()))
    return sum(o.material == material for o in scene.objects), scene


@pytest.mark.parametrize("material", ["wood", "ice", "stone"])
def test_side_by_side_and_stacked(material):
    w, h = 0.85, 0.22  # RectSmall (docs/level-format.md, section 3)
    objs = [block_object(k, "RectSmall", material, 8.0 + w * k, 1.0 + h / 2, 0.0) for k in range(3)]
    objs += [block_object(3 + k, "RectSmall", material, 12.0, 1.0 + h / 2 + h * k, 0.0) for k in range(4)]
    n, scene = count(objs, material)
    assert n == 7
    for o in scene.objects:  # each is one RectSmall, 34 x 8.8 px
        assert sorted(o.size) == pytest.approx([h * 40, w * 40], abs=1.5)


def test_a_grid_of_touching_squares():
    s = 0.43  # SquareSmall
    objs = [
        block_object(3 * i + j, "SquareSmall", "stone", 9.0 + s * i, 1.0 + s / 2 + s * j, 0.0)
        for i in range(3)
        for j in range(3)
    ]
    assert count(objs, "stone")[0] == 9


def test_slightly_overlapping_and_rotated_neighbours():
    objs = [
        block_object(0, "RectMedium", "ice", 9.0, 2.0, math.radians(45)),
        block_object(
            1,
            "RectMedium",
            "ice",
            9.0 + 0.22 * math.sqrt(0.5) * 0.98,
            2.0 - 0.22 * math.sqrt(0.5) * 0.98,
            math.radians(45),
        ),
        block_object(2, "RectSmall", "ice", 14.0, 2.0, 0.0),
        block_object(3, "RectSmall", "ice", 14.0, 2.0 + 0.215, 0.0),
    ]
    assert count(objs, "ice")[0] == 4


def test_touching_pigs_and_a_pig_on_a_block():
    objs = [
        pig_object(0, "small", 9.0, 1.25),
        pig_object(1, "small", 9.5, 1.25),
        block_object(2, "RectSmall", "wood", 12.0, 1.11, 0.0),
        pig_object(3, "medium", 12.0, 1.22 + 0.35),
    ]
    scene = segment(frame(objs, level()))
    assert len(scene.pigs) == 3 and len(scene.blocks) == 1
