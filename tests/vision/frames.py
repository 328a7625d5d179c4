"""Hand-built screenshots for the vision tests: objects placed in world units, drawn by
the renderer, with their screen geometry from the camera rule ``px = x ppu``,
``py = 480 - y ppu`` (sim.birds.camera)."""

from __future__ import annotations

import math

import numpy as np

from arena.sim.birds.camera import Camera
from arena.sim.birds.level import Level
from arena.sim.birds.level_json import from_dict
from arena.sim.birds.objects import GameObject, bird_object, block_object, pig_object, tnt_object
from arena.sim.birds.render import render


def level(width: float = 21.0, height: float = 12.0, hills=(), platforms=(), birds=("red",)) -> Level:
    """An empty level (its one pig, far right, is only there to make it valid; frames
    draw the objects they are given instead)."""
    return from_dict(
        {
            "version": 1,
            "world": {"width": width, "height": height, "ground": 1.0},
            "sling": {"x": 3.0, "y": 1.0},
            "birds": list(birds),
            "stars": [1],
            "pigs": [{"size": "small", "x": width - 0.5, "y": 1.25}],
            "hills": [dict(h) for h in hills],
            "platforms": [dict(p) for p in platforms],
        }
    )


def frame(objects: list[GameObject], lvl: Level | None = None, waiting=("red",), trajectory=()) -> np.ndarray:
    lvl = lvl or level()
    return render(lvl, objects, list(waiting), 0, trajectory)


def screen(lvl: Level, x: float, y: float) -> tuple[float, float]:
    ppu = Camera.of(lvl).ppu
    return x * ppu, 480 - y * ppu


CATALOGUE = [  # (shape, material, x, y, rotation degrees): every block shape, all materials, some rotated
    ("RectSmall", "wood", 7.0, 8.0, 0),
    ("RectMedium", "ice", 9.5, 8.0, 0),
    ("RectBig", "stone", 13.0, 8.0, 0),
    ("RectFat", "wood", 16.5, 8.0, 0),
    ("SquareSmall", "ice", 18.5, 8.0, 0),
    ("SquareTiny", "stone", 19.8, 8.0, 0),
    ("RectTiny", "stone", 7.0, 6.0, 0),
    ("SquareHole", "wood", 9.0, 6.0, 0),
    ("Circle", "wood", 11.0, 6.0, 0),
    ("CircleSmall", "stone", 12.8, 6.0, 0),
    ("Triangle", "ice", 14.6, 6.0, 0),
    ("TriangleHole", "wood", 16.6, 6.0, 0),
    ("RectSmall", "stone", 18.8, 6.0, 90),
    ("RectMedium", "wood", 8.0, 4.0, 30),
    ("RectSmall", "ice", 11.0, 4.0, 45),
    ("RectFat", "stone", 13.5, 4.0, -20),
    ("Triangle", "wood", 16.0, 4.0, 90),
    ("RectBig", "ice", 17.0, 2.0, 7),
]
PIGS = [("small", 8.0, 2.0), ("medium", 10.0, 2.0), ("big", 12.0, 2.0)]
TNTS = [(14.5, 2.0, 0)]


def catalogue() -> tuple[Level, list[GameObject]]:
    objs: list[GameObject] = []
    for shape, material, x, y, rot in CATALOGUE:
        objs.append(block_object(len(objs), shape, material, x, y, math.radians(rot)))
    for size, x, y in PIGS:
        objs.append(pig_object(len(objs), size, x, y))
    for x, y, rot in TNTS:
        objs.append(tnt_object(len(objs), x, y, math.radians(rot)))
    return level(), objs


def bird(colour: str, x: float, y: float) -> GameObject:
    return bird_object(900, colour, x, y)
