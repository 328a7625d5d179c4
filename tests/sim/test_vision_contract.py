"""Our frames fall inside the filters of the 2014 AIBIRDS visions (docs/vision.md, section 3).

Each test renders a frame and checks it with the published numbers of one filter of the
2014 MBR vision (9-bit codes ``64 (R >> 5) + 8 (G >> 5) + (B >> 5)``, segment boxes) or
of its real-shape vision (15-bit colours ``(R >> 3, G >> 3, B >> 3)``, per-class blob
areas), re-implemented here in a few lines; the Java code itself is never run.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from arena.sim.birds import World, load_bundled
from arena.sim.birds.camera import Camera
from arena.sim.birds.objects import bird_object, level_objects
from arena.sim.birds.render import queue_layout, render
from arena.vision import palette
from tests.sim.test_render import make_level

# the 2014 MBR vision
WHITE_BOX_ROWS = (60, 385)  # findWhiteBirdsMBRs drops a box whose y lies outside
DILATED = {"white": 2, "yellow": 2, "black": 2, "red": 0, "blue": 0}  # box growth of each bird filter
BIRD_CODES = {"red": 385, "blue": 238, "yellow": 497, "white": 490, "black": 0}
TRAJECTORY_CODES = (365, 366, 438)  # findTrajPoints: 8-connected blobs of these ...
TRAJECTORY_BOX_AREA = 25  # ... whose box (width and height counted from 0) covers at most 25
# the 2014 real-shape vision
BLUE_BLOB = (2, 30)  # ImageSegmenter: a blue-bird blob (8-connected) has 2..30 pixels
TRAJECTORY_BLOB = (1, 60)  # a trajectory blob (4-connected) 1..60 pixels ...
TAP_SIZE = 20  # ... and one above 20 pixels ends the trajectory (taken for the tap point)
SQUARE = 3  # findTrajectory: |width - height| of a dot at most 3
CHAIN = 30  # each dot within 30 px of the previous one, from the reference point
REF_OFFSET = (0.188, 0.156)  # reference point: sling box corner + these shares of its height
SCAN_LEFT = 50  # findComponents seeds no blob left of column 50

FAR_PIG = [{"size": "small", "x": 18, "y": 1.25}]  # the small pig of these tests' levels


def codes(img: np.ndarray) -> np.ndarray:
    i = img.astype(np.int32) >> 5
    return 64 * i[..., 0] + 8 * i[..., 1] + i[..., 2]


def grey15(img: np.ndarray) -> np.ndarray:
    """The real-shape vision's grey value of each pixel (8-bit, from 15-bit colour), -1 if not grey."""
    q = (img.astype(np.int32) >> 3) << 3
    return np.where((q[..., 0] == q[..., 1]) & (q[..., 1] == q[..., 2]), q[..., 0], -1)


def blobs(mask: np.ndarray, connectivity: int) -> list[tuple[int, int, int, int, int]]:
    """(x, y, w, h, area) of each connected blob of ``mask``."""
    n, _, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=connectivity)
    return [tuple(int(v) for v in s) for s in stats[1:]]


def bird_boxes(img: np.ndarray, level) -> list[tuple[str, int, int]]:
    """(colour, box y as the MBR filter reports it, x centre) of every drawn waiting bird."""
    c = codes(img)
    out = []
    for colour, cx, cy, r in queue_layout(level, tuple(w for w in level.birds)):
        x0, x1 = max(0, int(cx - r - 1)), int(cx + r + 2)
        y0, y1 = max(0, int(cy - 2 * r - 2)), int(cy + r + 2)
        patch = c[y0:y1, x0:x1]
        rows = np.nonzero((patch == BIRD_CODES[colour]) | ((patch == 488) & (colour == "black")))[0]
        out.append((colour, y0 + int(rows.min()) - DILATED[colour], round(cx)))
    return out


@pytest.mark.parametrize("name", ["tutorial/05-white-eggs", "episode-2/21-poached-eggs", "episode-1/03-glass-house"])
def test_every_waiting_bird_box_within_the_white_bird_rows_and_the_sling_bird_topmost(name):
    level = load_bundled(*name.split("/"))
    boxes = bird_boxes(render(level, [], level.birds, 0), level)
    assert len(boxes) == len(level.birds)  # all of them drawn
    for colour, y, _ in boxes:
        assert WHITE_BOX_ROWS[0] <= y <= WHITE_BOX_ROWS[1], (colour, y)
    sling_y = boxes[0][1]
    assert all(y > sling_y for _, y, _ in boxes[1:])  # the agent takes the bird with the smallest y


def test_queued_birds_reach_the_real_shape_scan():
    level = load_bundled("episode-2", "21-poached-eggs")  # five birds, the largest last
    for colour, cx, cy, r in queue_layout(level, level.birds):
        assert cx + r >= SCAN_LEFT + 1, colour


@pytest.mark.parametrize("dx, dy", [(0.0, 0.0), (0.5, 0.5), (0.25, 0.75), (0.9, 0.1)])
def test_blue_bird_is_a_tiny_blob_with_a_beak(dx, dy):
    level = make_level(pigs=FAR_PIG)
    bird = bird_object(9, "blue", 10 + dx / 40, 7 + dy / 40, 0.0)
    img = render(level, [bird], [], 0)
    body = (img == palette.BIRD["blue"]).all(2)
    ((x, y, w, h, area),) = blobs(body, 8)
    assert BLUE_BLOB[0] <= area <= BLUE_BLOB[1]
    assert w > 3  # findBlueBirdsMBRs: box wider than 3 px
    beak = codes(img)[y - h // 2 - 1 : y + h + h // 2 + 1, x - 1 : x + w + 1] == 488  # inside the dilated box
    assert beak.any()


def test_blue_birds_of_a_level_all_within_the_blob_size():
    world = World(load_bundled("episode-1", "03-glass-house"))  # three blue birds
    img = render(world.level, [], world.waiting, 0)
    sizes = [a for *_, a in blobs((img == palette.BIRD["blue"]).all(2), 8)]
    assert len(sizes) == 3 and all(BLUE_BLOB[0] <= a <= BLUE_BLOB[1] for a in sizes)


@pytest.mark.parametrize(
    "material, codes_of_material", [("wood", (481, 408, 417)), ("ice", (311, 247, 183)), ("stone", (365,))]
)
def test_touching_blocks_are_split_by_an_outline_of_no_class_colour(material, codes_of_material):
    level = make_level(
        pigs=FAR_PIG,
        blocks=[
            {"shape": "RectSmall", "material": material, "x": 10, "y": 1.11},
            {"shape": "RectSmall", "material": material, "x": 10, "y": 1.33},
            {"shape": "RectSmall", "material": material, "x": 12, "y": 1.11},
            {"shape": "RectSmall", "material": material, "x": 12.85, "y": 1.11},
        ],
    )
    img = render(level, level_objects(level), ["red"], 0)
    edge = palette.BLOCK_EDGE[material]
    assert palette.mbr_code(edge) not in codes_of_material + (238,)  # 238: blue bird, which ice absorbs
    r, g, b = (v >> 3 << 3 for v in edge)
    assert not (r == g == b and 88 <= r <= 208)  # the real-shape vision's grey rule: stone
    fill = (img == palette.BLOCK[material]).all(2)
    assert len([s for s in blobs(fill, 4) if s[4] >= 15]) == 4  # four blobs above the minimum area


def test_trajectory_dots_for_both_visions():
    level = make_level(pigs=FAR_PIG)
    cam = Camera.of(level)
    x0, y0 = cam.to_world(*cam.reference_point)
    path = [(x0 + 0.05 * k, y0 + 0.05 * k - 0.0003 * k * k) for k in range(160)]  # up at 45 degrees
    img = render(level, [], ["white"], 0, path)  # the largest bird on the sling hides the first dots
    c = codes(img)
    mbr = blobs(np.isin(c, TRAJECTORY_CODES), 8)
    mbr = [s for s in mbr if (s[2] - 1) * (s[3] - 1) <= TRAJECTORY_BOX_AREA]
    assert len(mbr) >= 20
    light = grey15(img) > 232
    light[:48] = False  # the score; findTrajectory scans rows below 48 only
    dots = sorted(
        s
        for s in blobs(light, 4)
        if TRAJECTORY_BLOB[0] <= s[4] <= min(TRAJECTORY_BLOB[1], TAP_SIZE) and abs(s[2] - s[3]) <= SQUARE
    )
    sx, sy, _, sh = cam.sling_drawn
    prev, chain = (sx + sh * REF_OFFSET[0], sy + sh * REF_OFFSET[1]), 0
    for x, y, w, h, _ in dots:
        p = (x + w / 2, y + h / 2)
        if p[0] > sx and math.dist(prev, p) < CHAIN:
            prev, chain = p, chain + 1
    assert chain >= 20
