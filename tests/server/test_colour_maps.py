"""The ground truth's colour maps type every object as the real game's do (docs/vision.md,
section 9): a nearest-histogram classifier that knows nothing but the table of the real
game's colour maps in docs/vision.md reads the noisy ground truth of every bundled level."""

from __future__ import annotations

import pathlib
import re
from dataclasses import replace

import numpy as np
import pytest

from arena.server.ground_truth import ground_truth
from arena.sim.birds import World, load_bundled
from arena.sim.birds.level_files import bundled_levels

DOCS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "vision.md"
TYPES = {"pig", "bird_red", "bird_blue", "bird_yellow", "bird_black", "bird_white", "wood", "ice", "stone"}
TYPES |= {"TNT", "platform"}


def documented_maps() -> list[tuple[str, np.ndarray]]:
    """(type, 256-bin histogram) of each row of the real game's colour-map table."""
    section = DOCS.read_text().split("## 9.")[1]
    rows = re.findall(r"^\| (\w+) \| `(\w+)` \| ([0-9: .,]+) \|", section, re.M)
    out = []
    for kind, _sprite, colours in rows:
        hist = np.zeros(256)
        for code, share in re.findall(r"(\d+): ([0-9.]+)", colours):
            hist[int(code)] = float(share)
        out.append((kind, hist))
    return out


NEAR = 0.5  # L1 distance of a map to its type's (two maps with no colour in common are 2 apart)


def classify(colormap: list[dict], prototypes: list[tuple[str, np.ndarray]]) -> str | None:
    """The type whose documented histogram is nearest (L1) to ``colormap``; None if none is
    within NEAR (a map that is not the real game's, such as our old white bird's, mostly a
    wood colour, is more than 1.6 from every type)."""
    hist = np.zeros(256)
    for entry in colormap:
        hist[entry["color"]] += entry["percent"]
    distance, kind = min((float(np.abs(p[1] - hist).sum()), p[0]) for p in prototypes)
    return kind if distance < NEAR else None


def true_type(label: str) -> str:
    """The type a dev-mode label names (docs/protocol.md, section 8)."""
    if label.startswith("pig_"):
        return "pig"
    if label.startswith("bird_"):
        return label.rsplit("_", 1)[0]
    if label == "Platform":
        return "platform"
    return label.split("_")[0]


def test_the_documented_table_covers_every_type():
    assert {kind for kind, _ in documented_maps()} == TYPES


def test_every_object_of_every_level_is_typed_by_its_colour_map():
    prototypes = documented_maps()
    rng = np.random.default_rng(62)
    seen: dict[str, int] = {}
    for pack, path in [(p, f) for p in ("tutorial", "episode-1", "episode-2") for f in bundled_levels(p)]:
        name = path.stem
        world = World(load_bundled(pack, name), seed=0)
        (collection,) = ground_truth(world, {}, dev=True, rng=rng)
        for f in collection["features"]:
            label, colormap = f["properties"]["label"], f["properties"]["colormap"]
            if label in ("Ground", "Slingshot", "Trajectory"):
                assert colormap == []  # the real game sends none for these; a reader takes them by label
                continue
            kind = true_type(label)
            assert classify(colormap, prototypes) == kind, (pack, name, label, colormap)
            seen[kind] = seen.get(kind, 0) + 1
    assert set(seen) == TYPES, seen  # every type was met
    assert seen["bird_white"] >= 4


@pytest.mark.parametrize("colour", ["red", "blue", "yellow", "black", "white"])
def test_a_bird_is_never_read_as_a_block(colour):
    """The old map of a white bird (mostly code 245, a wood colour) read as wood."""
    prototypes = documented_maps()
    level = load_bundled("tutorial", "01-first-shot")
    world = World(replace(level, birds=(colour,)), seed=0)
    (collection,) = ground_truth(world, {}, dev=True)
    (bird,) = [f for f in collection["features"] if f["properties"]["label"].startswith("bird_")]
    assert classify(bird["properties"]["colormap"], prototypes) == f"bird_{colour}"
