"""Our frames fall inside the filters of BamBirds' vision (docs/vision.md, section 10): its
real-shape pigs, its trajectory reader and its newer sling detector, re-implemented here in
a few lines with their published numbers; the Java code itself is never run."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from arena.sim.birds import World, load_bundled
from arena.sim.birds.launch import Shot
from arena.sim.birds.render import render, screenshot
from arena.vision import palette
from arena.vision.sling_geometry import bambirds_box, bambirds_pivot

# real/ImageSegmenter.java: the training colours near green, by class (nearest one wins)
GREENS = {
    "pig": [(104, 224, 72), (160, 232, 0), (88, 176, 32), (110, 176, 12), (56, 104, 8)],
    "background": [(64, 176, 40), (80, 152, 8), (48, 56, 16), (40, 40, 8)],
    "ground": [(48, 104, 16), (24, 48, 11)],
    "watermelon": [(128, 168, 24), (88, 112, 16), (56, 88, 16)],
}
PIG_MIN_AREA = 30
# VisionHelper.calculateScalingFactor and VisionTraj.java
TRAJ_GREY, TRAJ_SPAN, TRAJ_MIN, TRAJ_TURN = 242, 4, 6, 0.4
# VisionSling.java: (hue byte range, minimum pixels, largest fill of the box)
COARSE, FINE = ((11, 17), 60, 0.4), ((11, 59), 130, 0.6)
RATIO = 201 / 65  # ScreenScale.SLINGSHOT, height / width
TOUCHING = ["episode-1/04-timber", "episode-1/11-ice-and-timber", "episode-1/17-cellar", "episode-2/03-quarry"]
TOUCHING += ["episode-2/04-hilltop", "episode-2/20-citadel", "episode-2/21-poached-eggs"]


def pig_class(rgb: tuple[int, int, int]) -> bool:
    q = np.array([v >> 3 << 3 for v in rgb])  # the 15-bit colour it classifies
    return min(GREENS.items(), key=lambda kv: min(np.abs(q - np.array(c)).sum() for c in kv[1]))[0] == "pig"


@pytest.mark.parametrize("name", TOUCHING)
def test_touching_pigs_are_separate_components(name):
    world = World(load_bundled(*name.split("/")))
    img = screenshot(world)
    assert not pig_class(palette.PIG_EDGE) and pig_class(palette.PIG) and pig_class(palette.PIG_SNOUT)
    mask = (img == palette.PIG).all(2) | (img == palette.PIG_SNOUT).all(2)
    n, _, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=4)
    assert sum(1 for s in stats[1:] if s[4] >= PIG_MIN_AREA) == world.pigs_left


def java_box(xs: np.ndarray, ys: np.ndarray) -> tuple[int, int, int, int]:
    """A java.awt.Rectangle grown point by point: width and height one less than the span."""
    return int(xs.min()), int(ys.min()), int(xs.max() - xs.min()), int(ys.max() - ys.min())


def blobs(mask: np.ndarray) -> list[tuple[tuple[int, int, int, int], int, tuple[float, float]]]:
    """(box, pixels, mean point) of every 8-connected blob (VisionHelper.fill)."""
    n, lab = cv2.connectedComponents(mask.astype(np.uint8), connectivity=8)
    out = []
    for k in range(1, n):
        ys, xs = np.nonzero(lab == k)
        out.append((java_box(xs, ys), len(xs), (float(xs.mean()), float(ys.mean()))))
    return out


def test_the_dots_after_a_shot_calibrate_the_launch():
    world = World(load_bundled("episode-1", "01-knock-knock"))
    world.shoot(Shot(119, 389, -516, 240))  # a low shot at the first pig (docs/vision.md, section 8)
    img = screenshot(world)
    sling = bambirds_box(world.camera.sling_box)
    grey = (img[..., 0] == img[..., 1]) & (img[..., 1] == img[..., 2]) & (img[..., 0] >= TRAJ_GREY)
    grey[:, : sling[0] + sling[2]] = False  # points left of the sling's right edge are ignored
    dots = sorted(c for (x, y, w, h), _, c in blobs(grey) if w < TRAJ_SPAN and h < TRAJ_SPAN)
    kept, last, angle = [], bambirds_pivot(sling), math.atan2(240, 516)  # from the pivot at the drag's angle
    for p in dots:  # filteredTrajectory: near the last dot and turning little
        heading = math.atan2(last[1] - p[1], p[0] - last[0])
        turn = abs(angle - heading)
        if math.dist(p, last) < 3 * sling[2] and (turn < TRAJ_TURN or turn > math.pi - TRAJ_TURN):
            kept.append(p)
            last, angle = p, heading
    assert len(dots) >= 20 and len(kept) >= TRAJ_MIN


def hue_bytes(img: np.ndarray) -> np.ndarray:
    """VisionSling.rgb2hsv's hue: degrees scaled to a byte, 0 for greys."""
    hsv = cv2.cvtColor(img.astype(np.float32) / 255, cv2.COLOR_RGB2HSV_FULL)  # hue in degrees
    return (hsv[..., 0] / 360 * 255).astype(np.int32)


def sling_search(hue: np.ndarray, crop: tuple[int, int, int, int], stage) -> list[tuple[int, int, int, int]]:
    (lo, hi), least, fill = stage
    x, y, w, h = crop
    mask = np.zeros(hue.shape, bool)
    mask[y : y + h, x : x + w] = (hue[y : y + h, x : x + w] >= lo) & (hue[y : y + h, x : x + w] <= hi)
    found = [b for b, n, _ in blobs(mask) if n > least and n / ((b[2] + 1) * (b[3] + 1)) < fill and b[3] > 2 * b[2]]
    return sorted(found, key=lambda b: -b[3])


def new_sling(img: np.ndarray) -> tuple[int, int, int, int] | None:
    """VisionSling.findSlingshot: a coarse pass, a fine one around its leftmost find, the height reset."""
    hue = hue_bytes(img)
    coarse = [b for b in sling_search(hue, (0, 0, 840 - 840 // 3, 480), COARSE) if b[0] > 20]
    if not coarse:
        return None
    x, y, w, h = min(coarse, key=lambda b: b[0])
    fine = sling_search(hue, (x - 10, y - 2, 10 + max(h // 2, w * 3), h + 2), FINE)
    if not fine:
        return None
    x, y, w, h = fine[0]
    return (x, y, w, h if abs(h - RATIO * w) <= 7 else round(RATIO * w))


@pytest.mark.parametrize("bird", ["red", "blue", "black", None])
def test_the_new_sling_detector_finds_our_sling_where_the_2014_box_puts_it(bird):
    level = load_bundled("episode-1", "01-knock-knock")
    cam = World(level).camera
    found = new_sling(render(level, [], [bird] if bird else [], 0))
    assert found == bambirds_box(cam.sling_box) == (110, 380, 17, 53)
    assert math.dist(bambirds_pivot(found), cam.reference_point) < 1.0  # 0.52 px right, 0.18 px down
    assert abs(found[2] + found[3] - cam.scale) <= 1


@pytest.mark.parametrize("bird", ["yellow", "white"])
def test_a_yellow_or_white_bird_on_the_sling_leaves_the_2014_box(bird):
    """These birds' colours join the sling's blob and overfill its box: BamBirds falls back."""
    level = load_bundled("episode-1", "01-knock-knock")
    assert new_sling(render(level, [], [bird], 0)) is None
