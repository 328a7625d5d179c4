"""The renderer against the vision contract (docs/vision.md, section 3).

Every number here comes from the contract or the camera, not from the renderer: MBR
codes ``64*(R>>5) + 8*(G>>5) + (B>>5)``, 4-connected segments, the sling flood fill
and its enlarged box, the score region (632,21)-(832,53).
"""

from __future__ import annotations

import math
import statistics
import time
from types import SimpleNamespace

import cv2
import numpy as np
import pytest

from arena.sim.birds.camera import Camera
from arena.sim.birds.level_json import from_dict
from arena.sim.birds.objects import GameObject, bird_object, egg_object, level_objects
from arena.sim.birds.render import render, screenshot
from arena.vision import palette
from arena.vision.palette import mbr_code

SLING_CODES = (345, 418, 273, 281, 209, 346, 354, 282, 351)
# every code the contract gives an object (the background must use none of them)
OBJECT_CODES = set(SLING_CODES) | {
    64,
    376,
    250,
    385,
    488,
    501,
    238,
    497,
    288,
    490,
    508,
    510,
    0,
    481,
    408,
    417,
    311,
    247,
    183,
    365,
    410,
    457,
    511,
    366,
    438,
    447,
}
BIRD_CODES = {"red": 385, "blue": 238, "yellow": 497, "white": 490, "black": 0}
ALL_BIRDS = ["red", "blue", "yellow", "white", "black"]


def make_level(**extra):
    """A 21 x 12 world with a red bird and a small pig at x = 15; ``extra`` sets or replaces top-level fields."""
    data = {
        "version": 1,
        "world": {"width": 21, "height": 12, "ground": 1.0},
        "sling": {"x": 3, "y": 1},
        "birds": ["red"],
        "stars": [1],
        "pigs": [{"size": "small", "x": 15, "y": 1.25}],
    }
    data.update(extra)
    return from_dict(data)


def codes(img: np.ndarray) -> np.ndarray:
    c = img.astype(np.int32) >> 5
    return 64 * c[..., 0] + 8 * c[..., 1] + c[..., 2]


def bbox(mask: np.ndarray) -> tuple[int, int, int, int]:
    """(x0, y0, x1, y1) inclusive of a non-empty mask."""
    ys, xs = np.nonzero(mask)
    assert len(xs), "empty mask"
    return int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max())


def touching(a: np.ndarray, b: np.ndarray) -> bool:
    """Some pixel of ``b`` is one of ``a`` or 4-adjacent to one."""
    grown = cv2.dilate(a.astype(np.uint8), cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))).astype(bool)
    return bool((grown & b).any())


def palette_colours() -> set[tuple[int, int, int]]:
    out = set()
    for value in vars(palette).values():
        items = value.values() if isinstance(value, dict) else [value]
        out |= {v for v in items if isinstance(v, tuple) and len(v) == 3 and all(isinstance(c, int) for c in v)}
    return out


@pytest.fixture(scope="module")
def busy():
    """A level with every kind of thing in it, and its frame."""
    level = make_level(
        birds=ALL_BIRDS,
        blocks=[
            {"shape": "RectSmall", "material": m, "x": 10 + 1.0 * i, "y": 1.11}
            for i, m in enumerate(["wood", "ice", "stone"])
        ]
        + [
            {"shape": "SquareHole", "material": "ice", "x": 14, "y": 1.42},
            {"shape": "Circle", "material": "stone", "x": 17, "y": 1.4},
            {"shape": "TriangleHole", "material": "wood", "x": 19, "y": 3, "rotation": 30},
        ],
        pigs=[{"size": "small", "x": 15, "y": 1.25}, {"size": "big", "x": 12, "y": 4}],
        tnt=[{"x": 16, "y": 1.4}],
        hills=[{"vertices": [[5, 1], [7.5, 1], [6.5, 2.2]]}],
        platforms=[{"x": 12, "y": 3.3, "width": 2, "height": 0.3}],
    )
    flying = [bird_object(100 + i, c, 6 + 1.2 * i, 8, 0.3 * i) for i, c in enumerate(ALL_BIRDS)] + [
        egg_object(200, 13, 9)
    ]
    trajectory = [(3 + 0.05 * t, 2.5 + 0.06 * t - 0.0002 * t * t) for t in range(200)]
    objects = level_objects(level) + flying
    return level, objects, render(level, objects, ALL_BIRDS, 123450, trajectory)


def test_frame_shape_dtype_and_palette(busy):
    level, _, img = busy
    assert img.shape == (480, 840, 3) and img.dtype == np.uint8
    packed = np.unique((img[..., 0].astype(np.int32) << 16) | (img[..., 1].astype(np.int32) << 8) | img[..., 2])
    used = {(int(p) >> 16, (int(p) >> 8) & 255, int(p) & 255) for p in packed}
    assert used <= palette_colours(), f"non-palette colours: {used - palette_colours()}"


def test_deterministic(busy):
    level, objects, img = busy
    trajectory = [(3 + 0.05 * t, 2.5 + 0.06 * t - 0.0002 * t * t) for t in range(200)]
    assert render(level, objects, ALL_BIRDS, 123450, trajectory).tobytes() == img.tobytes()


@pytest.mark.parametrize("material, code", [("wood", 481), ("ice", 311), ("stone", 365)])
def test_block_centre_has_its_material_code(material, code):
    level = make_level(blocks=[{"shape": "RectSmall", "material": material, "x": 10, "y": 1.11}])
    img = render(level, level_objects(level), ["red"], 0)
    px, py = Camera.of(level).to_screen(10, 1.11)
    assert codes(img)[int(py), int(px)] == code


def test_block_geometry_follows_the_camera():
    # RectSmall 0.85 x 0.22 at (10, 1.11), ppu 40: x 383..417, y 431.2..440 in pixels; a pixel
    # is inside when its centre is, so columns 383..416 and rows 431..439
    level = make_level(blocks=[{"shape": "RectSmall", "material": "wood", "x": 10, "y": 1.11}])
    c = codes(render(level, level_objects(level), ["red"], 0))
    assert bbox(np.isin(c, (481, mbr_code(palette.WOOD_EDGE)))) == (383, 431, 416, 439)


def sling_region(img: np.ndarray):
    """The contract's flood fill: seeded at the first code-345 pixel in reading order."""
    c = codes(img)
    seeds = np.argwhere(c == 345)
    assert len(seeds), "no sling pixel"
    y, x = seeds[0]
    _, labels = cv2.connectedComponents(np.isin(c, SLING_CODES).astype(np.uint8), connectivity=4)
    region = labels == labels[y, x]
    x0, y0, x1, y1 = bbox(region)
    return c, region, (x0, y0, x1 - x0 + 1, y1 - y0 + 1)


@pytest.mark.parametrize("on_sling", ALL_BIRDS)
def test_sling_is_found_with_the_cameras_box(busy, on_sling):
    level, objects, _ = busy
    cam = Camera.of(level)
    img = render(level, objects, [on_sling, "red"], 0)
    c, region, (x, y, w, h) = sling_region(img)
    assert (x, y, w, h) == cam.sling_drawn
    assert h > w and w >= 6 and h >= 8
    box = c[y : y + h, x : x + w]
    assert int(((box == 345) & region[y : y + h, x : x + w]).sum()) > max(32, 0.1 * w * h)
    assert (box == 64).any(), "no dark marker inside the sling box"
    # the MBR vision grows a java.awt.Rectangle point by point (max - min: one pixel short), then
    # adds (x - w/10, y - h/3, w/10*12, h/3*4) in integer arithmetic (vision contract)
    jw, jh = w - 1, h - 1
    ex, ey, ew, eh = x - jw // 10, y - jh // 3, jw // 10 * 12, jh // 3 * 4
    x1, y1, x2, y2 = min(x, ex), min(y, ey), max(x + jw, ex + ew), max(y + jh, ey + eh)
    assert (x1, y1, x2 - x1, y2 - y1) == cam.sling_box


def test_nothing_else_is_sling_coloured(busy):
    level, _, img = busy
    x, y, w, h = Camera.of(level).sling_drawn
    sling = np.isin(codes(img), SLING_CODES)
    assert (sling | (codes(img) == 64))[y : y + h, x : x + w].all()  # the post and its dark marker
    sling[y : y + h, x : x + w] = False
    assert not sling.any()


def test_background_uses_no_object_code(busy):
    assert mbr_code(palette.SKY) not in OBJECT_CODES and mbr_code(palette.GROUND) not in OBJECT_CODES
    assert mbr_code(palette.TERRAIN) not in OBJECT_CODES and mbr_code(palette.TERRAIN_EDGE) not in OBJECT_CODES
    level, _, img = busy
    c = codes(img)
    assert set(np.unique(c[:20, :630])) == {mbr_code(palette.SKY)}
    assert set(np.unique(c[441:])) == {mbr_code(palette.GROUND)}  # the ground: below y = 1.0 -> row 440


def test_pig_has_overlapping_snout():
    level = make_level()
    c = codes(render(level, level_objects(level), ["red"], 0))
    px, py = Camera.of(level).to_screen(15, 1.25)
    r = 0.25 * 40
    patch = c[int(py - 2 * r) : int(py + 2 * r), int(px - 2 * r) : int(px + 2 * r)]
    pig, snout = patch == 376, patch == 250
    assert pig.sum() > 0.5 * math.pi * r * r
    x0, y0, x1, y1 = bbox(pig)
    assert snout[y0 : y1 + 1, x0 : x1 + 1].any() and touching(pig, snout)


def check_bird(patch: np.ndarray, colour: str) -> None:
    """The contract's feature of each bird type, in a patch holding one bird."""
    body = patch == BIRD_CODES[colour]
    assert body.sum() > 0, f"no {colour} body"
    x0, y0, x1, y1 = bbox(body)
    inside = (slice(y0, y1 + 1), slice(x0, x1 + 1))
    if colour in ("red", "blue"):
        assert touching(body, patch == 488), "no beak touching the body"
        if colour == "blue":
            assert x1 - x0 + 1 > 3
    elif colour == "yellow":
        assert (patch[inside] == 288).any()
    elif colour == "white":
        assert (patch[inside] == 508).any() and (patch[inside] == 510).any()
    else:
        fuse = patch == 488
        assert fuse.any() and bbox(fuse)[1] < y0, "the fuse must start in an earlier row than the body"
        bx0, by0, bx1, by1 = bbox(body | fuse | (patch == 64))
        box = patch[by0 : by1 + 1, bx0 : bx1 + 1]
        assert (box == 64).any() and not (patch == 385).any()
        assert int((box == 0).sum()) > max(32, 0.1 * box.size)


@pytest.mark.parametrize("colour", ALL_BIRDS)
def test_flying_bird_features(colour):
    level = make_level()
    bird = bird_object(50, colour, 10, 7, 0.7)
    c = codes(render(level, [bird], [], 0))
    px, py = Camera.of(level).to_screen(10, 7)
    d = int(2 * bird.radius * 40) + 4
    check_bird(c[int(py) - d : int(py) + d, int(px) - d : int(px) + d], colour)


@pytest.mark.parametrize("colour", ALL_BIRDS)
def test_sling_bird_features(colour):
    level = make_level()
    cam = Camera.of(level)
    c = codes(render(level, [], [colour], 0))
    rx, ry = cam.reference_point
    d = int(2 * 0.3 * 40)
    patch = c[int(ry) - d : int(ry) + d, int(rx) - d : int(rx) + d]
    check_bird(patch, colour)
    if colour == "white":  # the contract keeps white birds in box y 60..385
        assert 60 <= bbox(patch == 490)[1] + int(ry) - d - 2 <= 385


def test_sling_bird_is_topmost_and_the_queue_waits_beside_it():
    level = make_level(sling={"x": 6, "y": 1})
    cam = Camera.of(level)
    waiting = ["red", "blue", "yellow", "white", "black"]
    c = codes(render(level, [], waiting, 0))
    c[:, cam.sling_drawn[0] :] = -1  # look at the birds only: everything else lies right of the sling
    birdish = np.isin(c, list(BIRD_CODES.values()) + [488, 288, 508, 510, 64])
    top = bbox(c == 385)[1]  # the red bird on the sling
    assert bbox(birdish)[1] == top
    for colour in waiting[1:]:
        x0, y0, x1, y1 = bbox(c == BIRD_CODES[colour])
        assert y0 > top and x1 < cam.sling_box[0] and x0 > 0
        assert y1 < cam.to_screen(0, 1.0)[1] + 1  # above the ground, not in it
        assert not (x0 < 190 and y0 < 55)


def test_same_coloured_queue_birds_stay_apart():
    level = make_level(sling={"x": 6, "y": 1})
    c = codes(render(level, [], ["red"] * 5, 0))
    n, _, stats, _ = cv2.connectedComponentsWithStats((c == 385).astype(np.uint8), connectivity=4)
    assert sum(1 for s in stats[1:] if s[cv2.CC_STAT_AREA] > 20) == 5


@pytest.mark.parametrize("x, at_least", [(0.5, 0), (1.2, 1), (2.0, 2)])
def test_queue_near_the_left_edge_stays_whole_inside_the_frame(x, at_least):
    level = make_level(sling={"x": x, "y": 1})
    cam = Camera.of(level)
    img = render(level, [], ["red"] * 6, 0)
    n, _, stats, _ = cv2.connectedComponentsWithStats((codes(img) == 385).astype(np.uint8), connectivity=4)
    r = 0.22 * 40
    queued = [s for s in stats[1:] if s[cv2.CC_STAT_LEFT] + s[cv2.CC_STAT_WIDTH] <= cam.reference_point[0] - r]
    assert at_least <= len(queued) <= 5
    for s in queued:
        assert s[cv2.CC_STAT_LEFT] > 0, "a bird is cut by the frame edge"
        assert s[cv2.CC_STAT_AREA] > 0.6 * math.pi * (0.6 * r) ** 2  # drawn at least 0.6 of its size, whole
    assert sling_region(img)[2] == cam.sling_drawn


def test_touching_wood_blocks_are_separate_segments():
    level = make_level(
        blocks=[
            {"shape": "RectSmall", "material": "wood", "x": 10, "y": 1.11},
            {"shape": "RectSmall", "material": "wood", "x": 10, "y": 1.33},  # on top of the first
            {"shape": "RectSmall", "material": "wood", "x": 12, "y": 1.11},
            {"shape": "RectSmall", "material": "wood", "x": 12.85, "y": 1.11},  # beside the third
        ]
    )
    c = codes(render(level, level_objects(level), ["red"], 0))
    n, _, stats, _ = cv2.connectedComponentsWithStats((c == 481).astype(np.uint8), connectivity=4)
    assert n - 1 == 4 and all(s[cv2.CC_STAT_AREA] > 10 for s in stats[1:])


def test_tilted_touching_blocks_are_separate_segments():
    objects = [
        GameObject(i, "block", "wood", "RectSmall", 0, 0, 0.0, 0.0, v)
        for i, v in enumerate(
            [
                ((9.5, 3.0), (10.5, 3.1), (10.48, 3.3), (9.48, 3.2)),
                ((9.48, 3.2), (10.48, 3.3), (10.46, 3.5), (9.46, 3.4)),  # sharing the tilted edge
            ]
        )
    ]
    c = codes(render(make_level(), objects, [], 0))
    assert cv2.connectedComponents((c == 481).astype(np.uint8), connectivity=4)[0] - 1 == 2


@pytest.mark.parametrize("shape, w, h", [("RectFat", 0.85, 0.43), ("RectSmall", 0.85, 0.22)])
def test_rotated_block_covers_its_area(shape, w, h):
    level = make_level(blocks=[{"shape": shape, "material": "wood", "x": 10, "y": 4, "rotation": 45}])
    c = codes(render(level, level_objects(level), ["red"], 0))
    count = int(np.isin(c, (481, mbr_code(palette.WOOD_EDGE))).sum())
    assert abs(count - w * h * 40**2) <= 0.1 * w * h * 40**2


def test_hollow_block_shows_sky_through_its_hole():
    level = make_level(blocks=[{"shape": "SquareHole", "material": "stone", "x": 10, "y": 1.42}])
    (block,) = [o for o in level_objects(level) if o.kind == "block"]
    img = render(level, [block], ["red"], 0)
    hx, hy = Camera.of(level).to_screen(*block.hole_centre)
    assert tuple(img[int(hy), int(hx)]) == palette.SKY
    assert codes(img)[int(hy), int(hx - 0.36 * 40)] == 365  # the frame around the hole


def test_tnt_has_red_and_white_inside():
    level = make_level(tnt=[{"x": 10, "y": 1.45, "rotation": 15}])
    c = codes(render(level, level_objects(level), ["red"], 0))
    x0, y0, x1, y1 = bbox(c == 410)
    inside = c[y0 : y1 + 1, x0 : x1 + 1]
    assert (inside == 457).any() and (inside == 511).any()


def test_trajectory_dots_are_small_blobs():
    level = make_level()
    points = [(3 + 0.01 * t, 3 + 0.012 * t) for t in range(600)]  # dense, as the simulator records them
    c = codes(render(level, [], [], 0, points))
    n, _, stats, _ = cv2.connectedComponentsWithStats((c == 438).astype(np.uint8), connectivity=8)
    assert n - 1 > 10
    assert all(s[cv2.CC_STAT_WIDTH] <= 6 and s[cv2.CC_STAT_HEIGHT] <= 6 for s in stats[1:])


def score_region(img: np.ndarray) -> np.ndarray:
    return img[21:54, 632:833]


@pytest.mark.parametrize("score", [0, 7, 1234567, 99999999999])
def test_score_is_white_digits_in_the_top_right(score):
    img = render(make_level(), [], ["red"], score)
    region = score_region(img)
    white = (region == 255).all(axis=2)
    sky = (region == palette.SKY).all(axis=2)
    assert (white | sky).all() and white.any()
    assert ((img == 255).all(axis=2)).sum() == white.sum(), "white digits outside the region"


def test_different_scores_look_different_and_align_right():
    frames = {s: score_region(render(make_level(), [], ["red"], s)) for s in (0, 1, 8, 10, 1234567, 7654321)}
    assert len({f.tobytes() for f in frames.values()}) == len(frames)
    right = {s: bbox((f == 255).all(axis=2))[2] for s, f in frames.items() if s != 1}
    assert len(set(right.values())) == 1


def test_screenshot_reads_the_world():
    level = make_level()
    objects = level_objects(level)
    world = SimpleNamespace(
        level=level, objects=lambda: objects, waiting=["blue", "red"], score=42, trajectory=[(4, 3), (5, 3.5)]
    )
    assert screenshot(world).tobytes() == render(level, objects, ["blue", "red"], 42, [(4, 3), (5, 3.5)]).tobytes()


def test_render_is_fast():
    blocks = [
        {
            "shape": "RectSmall",
            "material": ["wood", "ice", "stone"][(i + j) % 3],
            "x": 9 + 0.9 * i,
            "y": 1.11 + 0.22 * j,
        }
        for i in range(8)
        for j in range(6)
    ]
    blocks += [
        {"shape": s, "material": "wood", "x": 9.5 + 1.5 * i, "y": 3.5, "rotation": 10 * i}
        for i, s in enumerate(["SquareHole", "Circle", "TriangleHole", "Triangle", "CircleSmall", "RectFat"])
    ]
    level = make_level(blocks=blocks, pigs=[{"size": "medium", "x": 9.3 + 1.6 * i, "y": 5} for i in range(6)])
    objects = level_objects(level)
    assert len(objects) == 60
    times = []
    for _ in range(15):
        t = time.perf_counter()
        render(level, objects, ALL_BIRDS, 1000)
        times.append(time.perf_counter() - t)
    assert statistics.median(times) < 0.025  # ~3 ms measured; a loose bound against regressions
