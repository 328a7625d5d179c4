"""Our JSON level format: reading (validated) and writing.

A level file looks like this (``version`` is the format version)::

    {"format": "arena-birds-level", "version": 1, "name": "first steps",
     "world": {"width": 20, "height": 11.43, "ground": 1.0},
     "sling": {"x": 3.0, "y": 1.0},
     "birds": ["red", "red"], "stars": [20000, 30000, 40000],
     "hills": [{"vertices": [[8, 1], [11, 1], [11, 2]]}],
     "platforms": [{"x": 14, "y": 4, "width": 2, "height": 0.3, "rotation": 0}],
     "blocks": [{"shape": "RectSmall", "material": "wood", "x": 15, "y": 1.11, "rotation": 0}],
     "pigs": [{"size": "small", "x": 15, "y": 1.47}],
     "tnt": [{"x": 12, "y": 1.275, "rotation": 0}]}

``physics`` (optional, default ``"arena"``) names the level's physics profile
(:mod:`sim.birds.physics`); it is written only when it is not ``"arena"``. A pig's
``rotation`` (default 0) is written only when it is not 0. What the fields mean is
:mod:`sim.birds.level`; a file is always checked strictly (:func:`sim.birds.geometry.validate`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from arena.sim.birds.geometry import validate
from arena.sim.birds.level import (
    BIRDS,
    MATERIALS,
    PIG_SIZES,
    Block,
    Hill,
    Level,
    LevelError,
    Pig,
    Platform,
    Sling,
    Tnt,
    World,
)
from arena.sim.birds.physics import ARENA
from arena.sim.birds.shapes import BLOCKS

FORMAT = "arena-birds-level"
VERSION = 1


# ---------------------------------------------------------------------------
# reading


class _Reader:
    """Reads one JSON document, raising LevelError with the element path."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, element: str, problem: str) -> LevelError:
        return LevelError(self.source, element, problem)

    def obj(self, data: Any, path: str) -> dict:
        if not isinstance(data, dict):
            raise self.fail(path, f"expected an object, got {type(data).__name__}")
        return data

    def key(self, data: dict, name: str, path: str, default: Any = ...) -> Any:
        if name not in data:
            if default is ...:
                raise self.fail(f"{path}.{name}" if path else name, "missing")
            return default
        return data[name]

    def number(self, data: dict, name: str, path: str, default: Any = ..., signed: bool = False) -> float:
        return self.value(self.key(data, name, path, default), f"{path}.{name}" if path else name, signed)

    def value(self, value: Any, where: str, signed: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(where, f"expected a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise self.fail(where, f"not a finite number: {value}")
        if value < 0 and not signed:
            raise self.fail(where, f"negative: {value}")
        return value

    def choice(self, data: dict, name: str, path: str, allowed: tuple[str, ...], what: str) -> str:
        value = self.key(data, name, path)
        if value not in allowed:
            raise self.fail(f"{path}.{name}", f"unknown {what} {value!r} (one of {', '.join(allowed)})")
        return value

    def items(self, data: dict, name: str) -> list:
        value = data.get(name, [])
        if not isinstance(value, list):
            raise self.fail(name, f"expected a list, got {type(value).__name__}")
        return value

    def objects(self, data: dict, name: str) -> Iterator[tuple[dict, str]]:
        """Every object of the list ``name`` (none if it is absent) with its path ``name[i]``."""
        for i, value in enumerate(self.items(data, name)):
            path = f"{name}[{i}]"
            yield self.obj(value, path), path

    def placed(self, data: dict, path: str) -> tuple[float, float, float]:
        """An element's centre (x, y) and its rotation (degrees, default 0)."""
        return self.number(data, "x", path), self.number(data, "y", path), self.rotation(data, path)

    def rotation(self, data: dict, path: str) -> float:
        return self.number(data, "rotation", path, 0.0, signed=True)


def from_dict(data: Any, source: str = "<level>") -> Level:
    """Build and validate a Level from the JSON document ``data``."""
    r = _Reader(source)
    data = r.obj(data, "level")
    if data.get("format", FORMAT) != FORMAT:
        raise r.fail("format", f"not an arena level file: {data.get('format')!r}")
    version = data.get("version")
    if type(version) is not int or version != VERSION:
        raise r.fail("version", f"unsupported version {version!r} (this reader knows {VERSION})")
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str):
        raise r.fail("name", f"expected a string, got {name!r}")
    physics = data.get("physics", ARENA)  # checked by validate

    w = r.obj(r.key(data, "world", ""), "world")
    world = World(r.number(w, "width", "world"), r.number(w, "height", "world"), r.number(w, "ground", "world"))
    if "sling" not in data:
        raise r.fail("sling", "missing: a level needs a sling")
    s = r.obj(data["sling"], "sling")
    sling = Sling(r.number(s, "x", "sling"), r.number(s, "y", "sling"))

    birds = []
    for i, b in enumerate(r.items(data, "birds")):
        if b not in BIRDS:
            raise r.fail(f"birds[{i}]", f"unknown bird {b!r} (one of {', '.join(BIRDS)})")
        birds.append(b)
    stars = []
    for i, v in enumerate(r.items(data, "stars")):
        score = r.value(v, f"stars[{i}]")
        if score != int(score):
            raise r.fail(f"stars[{i}]", f"a score threshold must be a whole number, got {v!r}")
        stars.append(int(score))

    hills = []
    for h, p in r.objects(data, "hills"):
        verts = r.key(h, "vertices", p)
        if not isinstance(verts, list):
            raise r.fail(f"{p}.vertices", "expected a list of [x, y] points")
        pts = []
        for j, v in enumerate(verts):
            if not (isinstance(v, list) and len(v) == 2):
                raise r.fail(f"{p}.vertices[{j}]", f"expected [x, y], got {v!r}")
            pts.append((r.value(v[0], f"{p}.vertices[{j}][0]"), r.value(v[1], f"{p}.vertices[{j}][1]")))
        hills.append(Hill(tuple(pts)))

    platforms = tuple(
        Platform(
            r.number(o, "x", p),
            r.number(o, "y", p),
            r.number(o, "width", p),
            r.number(o, "height", p),
            r.rotation(o, p),
        )
        for o, p in r.objects(data, "platforms")
    )
    blocks = tuple(
        Block(
            r.choice(o, "shape", p, tuple(BLOCKS), "shape"),
            r.choice(o, "material", p, MATERIALS, "material"),
            *r.placed(o, p),
        )
        for o, p in r.objects(data, "blocks")
    )
    pigs = tuple(
        Pig(r.choice(o, "size", p, PIG_SIZES, "pig size"), *r.placed(o, p)) for o, p in r.objects(data, "pigs")
    )
    tnt = tuple(Tnt(*r.placed(o, p)) for o, p in r.objects(data, "tnt"))

    level = Level(
        name, world, sling, tuple(birds), tuple(stars), tuple(hills), platforms, blocks, pigs, tnt, source, physics
    )
    validate(level)
    return level


def load(path: str | Path) -> Level:
    """Load and validate a level file (our JSON format)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise LevelError(str(path), "file", f"cannot read: {e.strerror or e}") from e
    except UnicodeDecodeError as e:
        raise LevelError(str(path), "file", f"not UTF-8 text: {e.reason} at byte {e.start}") from e
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise LevelError(str(path), f"line {e.lineno} column {e.colno}", f"not valid JSON: {e.msg}") from e
    return from_dict(data, str(path))


# ---------------------------------------------------------------------------
# writing


def to_dict(level: Level) -> dict:
    """The JSON document of a level (``from_dict(to_dict(level)) == level``)."""

    def rot(d: dict, r: float) -> dict:
        return {**d, "rotation": r}

    profile = {} if level.physics == ARENA else {"physics": level.physics}
    return {
        "format": FORMAT,
        "version": VERSION,
        "name": level.name,
        **profile,
        "world": {"width": level.world.width, "height": level.world.height, "ground": level.world.ground},
        "sling": {"x": level.sling.x, "y": level.sling.y},
        "birds": list(level.birds),
        "stars": list(level.stars),
        "hills": [{"vertices": [list(v) for v in h.vertices]} for h in level.hills],
        "platforms": [
            rot({"x": p.x, "y": p.y, "width": p.width, "height": p.height}, p.rotation) for p in level.platforms
        ],
        "blocks": [
            rot({"shape": b.shape, "material": b.material, "x": b.x, "y": b.y}, b.rotation) for b in level.blocks
        ],
        "pigs": [
            rot({"size": p.size, "x": p.x, "y": p.y}, p.rotation)
            if p.rotation
            else {"size": p.size, "x": p.x, "y": p.y}
            for p in level.pigs
        ],
        "tnt": [rot({"x": t.x, "y": t.y}, t.rotation) for t in level.tnt],
    }


def save(level: Level, path: str | Path) -> None:
    """Write a level file; ``load(path) == level``."""
    Path(path).write_text(json.dumps(to_dict(level), indent=1) + "\n", encoding="utf-8")
