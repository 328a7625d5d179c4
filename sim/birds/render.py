"""Screenshots: a level's state drawn as the 840 x 480 RGB frame an AIBIRDS agent sees.

Every pixel is exactly one colour of :mod:`vision.palette` (no antialiasing): the
original MBR vision classifies pixels by their 9-bit colour code and forms 4-connected
segments of one code (docs/vision.md, section 3). Shapes follow the camera
exactly: a pixel belongs to a shape when its centre ``(i + 0.5, j + 0.5)`` lies inside
the outline mapped by :meth:`Camera.to_screen` (half-planes for convex polygons, the
crossing-number rule for hills, distance for circles), computed with numpy on the
shape's bounding box. The canvas holds packed ``R | G << 8 | B << 16`` uint32 pixels
(a masked write of one integer is ~10x faster than of an RGB triple), unpacked to RGB
by OpenCV at the end. Outlined shapes get a 1-px edge: their pixels with a 4-neighbour
outside the shape, so touching blocks are always separate 4-connected segments.

Draw order: sky, ground, terrain, trajectory dots, blocks, TNT, pigs, birds in flight,
eggs, the waiting birds, the sling post with its fork, the score. The post comes after the birds
because the bird on the sling, centred on the reference point, overlaps the post's
top rows: drawn last, the post's pixels are always exactly ``camera.sling_drawn``.

>>> from arena.sim.birds.level_json import from_dict
>>> level = from_dict({"version": 1, "world": {"width": 21, "height": 12, "ground": 1.0},
...     "sling": {"x": 3, "y": 1}, "birds": ["red"], "stars": [1],
...     "pigs": [{"size": "small", "x": 15, "y": 1.25}]})
>>> frame = render(level, [], ["red"], 0)
>>> frame.shape, frame.dtype.name, tuple(frame[5, 5]) == palette.SKY
((480, 840, 3), 'uint8', True)
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Sequence

# This renderer draws with numpy and needs no display; should pygame be imported after it
# (the Ms. Pac-Man renderer), it starts headless.
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from arena.sim.birds.camera import SCREEN_HEIGHT as H  # noqa: E402
from arena.sim.birds.camera import SCREEN_WIDTH as W
from arena.sim.birds.camera import Camera
from arena.sim.birds.level import Level  # noqa: E402
from arena.sim.birds.objects import GameObject, terrain_objects  # noqa: E402
from arena.sim.birds.shapes import BIRD_RADIUS  # noqa: E402
from arena.vision import palette, sling_geometry  # noqa: E402

RGB = palette.RGB
Point = tuple[float, float]
Box = tuple[int, int, int, int]  # x0, y0, x1, y1 (exclusive), clipped to the frame

TOP_LEFT = (190, 55)  # the original vision ignores what lies inside (0,0)-(190,55)
SCORE_REGION = (632, 21, 832, 53)  # x0, y0, x1, y1 inclusive (docs/vision.md, section 1)
DOT_SPACING = 8.0  # px between trajectory dots: separate 4x4 blobs, 2 per 16 px (the 2014 real-shape
# vision follows the dots from its reference point only while each is within 30 px of the last)
SLING_BIRD_TOP = 382  # lowest top row of the bird on the sling (lifted to it, at most LIFT_MAX px)
LIFT_MAX = 5.0
QUEUE_DROP = 3  # rows from the sling bird's top row to the queued birds' top row
QUEUE_REACH = 52  # every queued bird reaches past column 50, where the 2014 real-shape vision's scan starts
QUEUE_MIN_SHRINK = 0.6  # queued birds are drawn down to this share of their size to reach it ...
QUEUE_MIN_RADIUS = 4.0  # ... but no smaller (the MBR black bird needs > 32 code-0 pixels)
_ORDER = {"block": 0, "tnt": 1, "pig": 2, "bird": 3, "egg": 4}


def _packed(rgb: RGB) -> int:
    """A colour as one canvas pixel (little-endian uint32 whose bytes are R, G, B, 0)."""
    return rgb[0] | rgb[1] << 8 | rgb[2] << 16


# --------------------------------------------------------------------------- rasterising


def _box(xmin: float, ymin: float, xmax: float, ymax: float) -> Box | None:
    """Integer pixel box around a shape's extent, 1 px of margin, clipped; None if empty."""
    x0, y0 = max(0, math.floor(xmin) - 1), max(0, math.floor(ymin) - 1)
    x1, y1 = min(W, math.ceil(xmax) + 2), min(H, math.ceil(ymax) + 2)
    return (x0, y0, x1, y1) if x0 < x1 and y0 < y1 else None


_XC = np.arange(W, dtype=float)[None, :] + 0.5  # pixel-centre coordinates
_YC = np.arange(H, dtype=float)[:, None] + 0.5
_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))


def _centres(box: Box) -> tuple[np.ndarray, np.ndarray]:
    """Pixel-centre coordinates of a box: xs with shape (1, w), ys with shape (h, 1)."""
    x0, y0, x1, y1 = box
    return _XC[:, x0:x1], _YC[y0:y1]


def _poly_mask(pts: Sequence[Point], box: Box, convex: bool = False) -> np.ndarray:
    """Pixels of ``box`` whose centres lie inside the simple polygon ``pts``.

    Convex polygons (every block, TNT and platform) are the intersection of their edges'
    half-planes, evaluated for all edges at once; any other (a hill) uses the
    crossing-number rule.
    """
    xs, ys = _centres(box)
    if convex:
        n = len(pts)
        area2 = sum(pts[i - 1][0] * pts[i][1] - pts[i][0] * pts[i - 1][1] for i in range(n))
        s = 1.0 if area2 >= 0 else -1.0
        # edge (a -> b): s * cross(b - a, p - a) >= 0 inside, i.e. u * x + v * y + c >= 0
        uvc = np.array(
            [
                (
                    s * (pts[i - 1][1] - pts[i][1]),
                    s * (pts[i][0] - pts[i - 1][0]),
                    s * (pts[i - 1][0] * pts[i][1] - pts[i][0] * pts[i - 1][1]),
                )
                for i in range(n)
            ]
        )
        u, v, c = uvc[:, 0, None, None], uvc[:, 1, None, None], uvc[:, 2, None, None]
        return (u * xs + (v * ys + c)).min(axis=0) >= 0
    inside = np.zeros((ys.shape[0], xs.shape[1]), bool)
    for (ax, ay), (bx, by) in zip(pts, list(pts[-1:]) + list(pts[:-1])):
        if ay != by:
            inside ^= ((ay > ys) != (by > ys)) & (xs < ax + (ys - ay) * ((bx - ax) / (by - ay)))
    return inside


def _disc_mask(cx: float, cy: float, r: float, box: Box) -> np.ndarray:
    xs, ys = _centres(box)
    return (xs - cx) ** 2 + (ys - cy) ** 2 <= r * r


def _paint(img: np.ndarray, box: Box, mask: np.ndarray, fill: RGB, edge: RGB | None = None) -> None:
    """Paint ``mask`` in ``fill``; with ``edge``, its 4-connected boundary in ``edge``."""
    x0, y0, x1, y1 = box
    view = img[y0:y1, x0:x1]
    if edge is None:
        view[mask] = _packed(fill)
        return
    inner = cv2.erode(mask.view(np.uint8), _CROSS).view(bool)  # pixels whose 4 neighbours are inside
    view[mask] = _packed(edge)
    view[inner] = _packed(fill)


def _polygon(img: np.ndarray, pts: Sequence[Point], fill: RGB, edge: RGB | None = None, convex: bool = True) -> None:
    """Fill a screen-space polygon (at least one pixel, the one under its centroid)."""
    box = _box(min(p[0] for p in pts), min(p[1] for p in pts), max(p[0] for p in pts), max(p[1] for p in pts))
    if box is None:
        return
    mask = _poly_mask(pts, box, convex)
    if not mask.any():
        _dot(img, sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts), fill)
        return
    _paint(img, box, mask, fill, edge)


def _disc(img: np.ndarray, cx: float, cy: float, r: float, fill: RGB, edge: RGB | None = None) -> None:
    """Fill a screen-space circle; a radius below 0.71 px still paints the pixel under its centre."""
    box = _box(cx - r, cy - r, cx + r, cy + r)
    if box is None:
        return
    if r < 0.71:
        _dot(img, cx, cy, fill)
        return
    _paint(img, box, _disc_mask(cx, cy, r, box), fill, edge)


def _dot(img: np.ndarray, x: float, y: float, colour: RGB, size: int = 1) -> None:
    """A size x size square of pixels around (x, y), clipped to the frame."""
    i, j = math.floor(x - (size - 1) / 2), math.floor(y - (size - 1) / 2)
    img[max(0, j) : max(0, j + size), max(0, i) : max(0, i + size)] = _packed(colour)


def _offset(cx: float, cy: float, angle: float, dx: float, dy: float) -> Point:
    """Screen point of a body-frame offset (dx right, dy up) rotated by ``angle`` (radians, ccw)."""
    c, s = math.cos(angle), math.sin(angle)
    return cx + c * dx - s * dy, cy - (s * dx + c * dy)


# --------------------------------------------------------------------------- objects


def _draw_block(img: np.ndarray, cam: Camera, o: GameObject) -> None:
    """Material fill, 1-px material edge; the hole of a hollow block in sky colour."""
    fill, edge = palette.BLOCK[o.type], palette.BLOCK_EDGE[o.type]
    if o.radius:  # round: a disc, also over a flat-sided collider (sim.birds.physics)
        cx, cy = cam.to_screen(o.x, o.y)
        _disc(img, cx, cy, o.radius * cam.ppu, fill, edge)
        return
    pts = [cam.to_screen(x, y) for x, y in o.vertices]
    box = _box(min(p[0] for p in pts), min(p[1] for p in pts), max(p[0] for p in pts), max(p[1] for p in pts))
    if box is None:
        return
    mask = _poly_mask(pts, box, convex=True)
    if o.hole:
        hx, hy = cam.to_screen(*o.hole_centre)
        hole = mask & _disc_mask(hx, hy, o.hole * cam.ppu / 2, box)
        mask &= ~hole
        _paint(img, box, hole, palette.SKY)
    _paint(img, box, mask, fill, edge)


def _draw_tnt(img: np.ndarray, cam: Camera, o: GameObject) -> None:
    """A TNT crate: 410 fill, a 457 band across it and three 511 'letters' on the band."""
    _polygon(img, [cam.to_screen(x, y) for x, y in o.vertices], palette.TNT)
    h = math.dist(o.vertices[0], o.vertices[1]) / 2  # half side, world units

    def rect(x: float, y: float, a: float, b: float, colour: RGB) -> None:
        corners = ((x - a, y - b), (x + a, y - b), (x + a, y + b), (x - a, y + b))
        c, s = math.cos(o.angle), math.sin(o.angle)
        _polygon(img, [cam.to_screen(o.x + c * u - s * v, o.y + s * u + c * v) for u, v in corners], colour)

    rect(0.0, 0.0, 0.8 * h, 0.34 * h, palette.TNT_RED)
    for u in (-0.45 * h, 0.0, 0.45 * h):
        rect(u, 0.0, 0.12 * h, 0.2 * h, palette.TNT_WHITE)


def _draw_pig(img: np.ndarray, cam: Camera, o: GameObject) -> None:
    """A 376 disc with a dark green code-80 edge, a 250 snout inside and two dark eyes."""
    cx, cy = cam.to_screen(o.x, o.y)
    r = max(3.0, o.radius * cam.ppu)
    _disc(img, cx, cy, r, palette.PIG, palette.PIG_EDGE)
    _disc(img, *_offset(cx, cy, o.angle, 0.0, -0.1 * r), max(1.2, 0.32 * r), palette.PIG_SNOUT)
    for dx in (-0.42 * r, 0.42 * r):
        _disc(img, *_offset(cx, cy, o.angle, dx, 0.42 * r), max(0.8, 0.13 * r), palette.PIG_EYE)


def _fuse(r: float) -> float:
    """Height (px) of the black bird's fuse above its body."""
    return max(2.0, 0.4 * r)


def bird_radius_px(colour: str, ppu: float) -> float:
    """The drawn radius of a bird: its body's (at least 3 px), a blue bird's palette.BLUE_BIRD_RADIUS_PX."""
    return palette.BLUE_BIRD_RADIUS_PX if colour == "blue" else max(3.0, BIRD_RADIUS[colour] * ppu)


def _top_row(colour: str, cy: float, r: float) -> int:
    """The first pixel row of a bird drawn at centre height ``cy`` (its fuse for a black bird)."""
    return math.ceil(cy - r - (_fuse(r) if colour == "black" else 0.0) - 0.5)


def _bird(img: np.ndarray, colour: str, cx: float, cy: float, r: float, angle: float = 0.0) -> None:
    """A bird of radius ``r`` px centred at (cx, cy) with the feature its colour needs."""
    _disc(img, cx, cy, r, palette.BIRD[colour])
    if colour == "red":  # a 488 beak on its front, inside (so the body stays one segment)
        b = max(1.2, 0.32 * r)
        _disc(img, *_offset(cx, cy, angle, max(0.0, r - 1.5 - b), -0.1 * r), b, palette.BEAK)
    elif colour == "blue":  # the tiny blue bird: a 1-2 px beak just in front (inside, it would blur to grey)
        _disc(img, *_offset(cx, cy, angle, r + 0.5, 0.0), 0.75, palette.BEAK)
    elif colour == "yellow":  # a 288 mark inside
        _disc(img, *_offset(cx, cy, angle, 0.45 * r, 0.0), max(1.0, 0.25 * r), palette.YELLOW_MARK)
    elif colour == "white":  # 508 belly and 510 eye inside
        _disc(img, *_offset(cx, cy, angle, 0.0, -0.35 * r), max(1.0, 0.38 * r), palette.WHITE_MARK_A)
        _disc(img, *_offset(cx, cy, angle, 0.35 * r, 0.3 * r), max(1.0, 0.2 * r), palette.WHITE_MARK_B)
    elif colour == "black":  # a 488 fuse on top (never rotated: it must start above the body), 64 eyes
        fw = max(1.0, 0.12 * r)
        _polygon(
            img,
            [(cx - fw, cy - r - _fuse(r)), (cx + fw, cy - r - _fuse(r)), (cx + fw, cy - r + 2), (cx - fw, cy - r + 2)],
            palette.BEAK,
        )
        _disc(img, cx, cy, 0.55 * r, palette.BLACK_CORE)  # 30 % of the body: code 0 keeps the majority
        _disc(img, *_offset(cx, cy, angle, 0.38 * r, 0.15 * r), max(1.0, 0.15 * r), palette.BLACK_MARK)


def _draw_bird(img: np.ndarray, cam: Camera, o: GameObject) -> None:
    cx, cy = cam.to_screen(o.x, o.y)
    _bird(img, o.type, cx, cy, bird_radius_px(o.type, cam.ppu), o.angle)


def _draw_egg(img: np.ndarray, cam: Camera, o: GameObject) -> None:
    cx, cy = cam.to_screen(o.x, o.y)
    _disc(img, cx, cy, max(2.0, o.radius * cam.ppu), palette.EGG)


def _draw_terrain(img: np.ndarray, cam: Camera, o: GameObject) -> None:
    """A hill (any simple polygon) or a platform (convex) in the terrain colours."""
    pts = [cam.to_screen(x, y) for x, y in o.vertices]
    _polygon(img, pts, palette.TERRAIN, palette.TERRAIN_EDGE, convex=o.kind == "platform")


_DRAW = {"block": _draw_block, "tnt": _draw_tnt, "pig": _draw_pig, "bird": _draw_bird, "egg": _draw_egg}

# --------------------------------------------------------------------------- sling, queue, overlays


def queue_layout(
    level: Level, waiting: Sequence[str], cam: Camera | None = None
) -> list[tuple[str, float, float, float]]:
    """Where the waiting birds are drawn: ``(colour, cx, cy, r)`` in px, the sling bird first.

    ``waiting[0]`` sits centred on the reference point, lifted (by at most LIFT_MAX px)
    so that its top row is at most SLING_BIRD_TOP. The others wait in the air left of the
    sling, nearest first, their top rows QUEUE_DROP below the sling bird's: so the sling
    bird is the topmost bird, and the 2014 MBR vision, which drops a white bird whose box
    (2 px above it) starts below row 385, sees every queued bird.
    Spacing is ``max(6, 0.15 ppu)`` px (so the original vision never merges neighbours);
    when the farthest bird would not reach column QUEUE_REACH, 2 px and the queued birds
    shrunk (at most to QUEUE_MIN_SHRINK of their size); birds that still do not reach it
    (or, left of a sling too near the frame's edge for that, would leave the frame) or
    touch the top-left rectangle are not drawn.
    """
    if not waiting:
        return []
    cam = cam or Camera.of(level)
    radius = [bird_radius_px(c, cam.ppu) for c in waiting]
    rx, ry = cam.reference_point
    cy0 = ry - min(LIFT_MAX, max(0, _top_row(waiting[0], ry, radius[0]) - SLING_BIRD_TOP))
    out: list[tuple[str, float, float, float]] = [(waiting[0], rx, cy0, radius[0])]
    top = _top_row(waiting[0], cy0, radius[0]) + QUEUE_DROP
    right = min(cam.sling_box[0], rx - radius[0])  # right end of the queue

    def sizes(shrink: float) -> list[float]:
        return [r if c == "blue" else max(QUEUE_MIN_RADIUS, shrink * r) for c, r in zip(waiting[1:], radius[1:])]

    def reach(rs: list[float], gap: float) -> float:  # right edge of the farthest bird
        return right - sum(2 * r + gap for r in rs) + 2 * rs[-1] if rs else right

    # a sling too near the frame's left edge leaves no room for that: keep sky left of each bird
    goal = QUEUE_REACH if right - 2 - 2 * QUEUE_MIN_RADIUS >= QUEUE_REACH else 1.0
    gap, queued = max(6.0, round(0.15 * cam.ppu)), sizes(1.0)
    if reach(queued, gap) < goal:
        gap = 2.0
        shrink = 1.0
        while shrink > QUEUE_MIN_SHRINK and reach(sizes(shrink), gap) < goal:
            shrink -= 0.02
        queued = sizes(shrink)
    x = right - gap
    for colour, r in zip(waiting[1:], queued):
        cx = x - r
        if cx + r < goal or cx - r < 1:
            break
        fuse = _fuse(r) if colour == "black" else 0.0
        cy = min(top + fuse + r, H - r)  # top row exactly ``top``
        x = cx - r - gap
        if cx - r < TOP_LEFT[0] and cy - r - fuse < TOP_LEFT[1]:
            continue
        out.append((colour, cx, cy, r))
    return out


def _draw_sling(img: np.ndarray, cam: Camera) -> None:
    """The post, exactly ``cam.sling_drawn``, with a dark rubber band (code 64) inside it,
    and the fork BamBirds' newer detector reads (:func:`_draw_fork`).

    The band leaves sling-coloured pixels on every side, so the flood fill of the
    original vision still covers the whole post box.
    """
    x, y, w, h = cam.sling_drawn
    img[max(0, y) : max(0, y + h), max(0, x) : max(0, x + w)] = _packed(palette.SLING)
    bx = max(1, w // 4)
    by = y + max(1, h // 10)
    img[max(0, by) : max(0, by + max(2, h // 12)), max(0, x + bx) : max(0, x + w - bx)] = _packed(palette.SLING_MARK)
    _draw_fork(img, cam, bx, by)


def _draw_fork(img: np.ndarray, cam: Camera, bx: int, by: int) -> None:
    """Two prongs beside the post, the left one joined by a bar across the post to a strap
    down it (a U of two legs): the hue-20-degree outline of the real sling that BamBirds'
    newer detector looks for (docs/vision.md, section 10).

    The detector takes the box of the left prong, bar and strap, and searches from 10 px
    left of it and 2 px above it down to the row above the strap's foot for the sling:
    prongs, bars and post down to there. Their box must be ``sling_geometry.bambirds_box``'s
    (x from the left prong to the right one, y the prongs' top) and so low that the
    detector resizes it (more than 7 px under 201/65 of its width): then its pivot is our
    reference point and its scale ours within 1. The strap is code 345 and the prongs
    and bars outside the post code 336, so the 2014 visions see the post as before. Not
    drawn where the sling is too small for that (BamBirds then takes the 2014 box).
    """
    x, y, w, h = cam.sling_drawn
    fx, fy, fw, _ = sling_geometry.bambirds_box(cam.sling_box)
    low = math.ceil(sling_geometry.BAMBIRDS_RATIO * fw - 7) - 1  # the searched height: resized
    bar = y + max(2, h // 4) - 2  # the prongs' foot, above the rows our vision measures the post's sides on
    legs = (x + bx, x + w - bx - 1)
    foot = fy + low + 1  # the strap's bottom row: the search stops one row above it
    if not (0 < fx < x - 1 and fx + fw > x + w and fy > 0 and by + 2 < bar and 2 * fw < low and foot < y + h - 1):
        return
    fork, shade = _packed(palette.SLING_FORK), _packed(palette.SLING_SHADE)
    img[fy : bar + 1, fx] = fork
    img[fy : bar + 1, fx + fw] = fork
    img[bar, fx + 1 : x] = fork
    img[bar, x + w : fx + fw] = fork
    img[bar, x : legs[0]] = shade
    img[bar : foot + 1, legs[0]] = shade
    img[bar : foot + 1, legs[1]] = shade
    img[foot, legs[0] : legs[1] + 1] = shade


def trajectory_dots(cam: Camera, points: Iterable[Point]) -> list[Point]:
    """The screen points of a trajectory's dots: world ``points`` at least DOT_SPACING px apart."""
    dots: list[Point] = []
    for x, y in points:
        sx, sy = x * cam.ppu, H - y * cam.ppu  # cam.to_screen, inlined: trajectories are long
        if not dots or (sx - dots[-1][0]) ** 2 + (sy - dots[-1][1]) ** 2 >= DOT_SPACING**2:
            dots.append((sx, sy))
    return dots


def _draw_trajectory(img: np.ndarray, cam: Camera, points: Iterable[Point]) -> None:
    """4 x 4 dots (blobs of at most 6 x 6 px): a TRAJECTORY_RIM ring (the 2014 real-shape
    vision's trajectory class; 4-connected, 12 px) around a 2 x 2 TRAJECTORY core (the MBR vision's)."""
    for sx, sy in trajectory_dots(cam, points):
        _dot(img, sx, sy, palette.TRAJECTORY_RIM, 4)
        _dot(img, sx, sy, palette.TRAJECTORY, 2)


# Seven-segment digits, 13 x 24 px, strokes 3 px: segments as (x0, y0, x1, y1) boxes.
_DW, _DH, _DT, _ADVANCE = 13, 24, 3, 17
_SEGMENTS = {
    "a": (0, 0, _DW, _DT),
    "b": (_DW - _DT, 0, _DW, 13),
    "c": (_DW - _DT, 10, _DW, _DH),
    "d": (0, _DH - _DT, _DW, _DH),
    "e": (0, 10, _DT, _DH),
    "f": (0, 0, _DT, 13),
    "g": (0, 10, _DW, 13),
}
_DIGITS = {
    "0": "abcdef",
    "1": "bc",
    "2": "abged",
    "3": "abgcd",
    "4": "fgbc",
    "5": "afgcd",
    "6": "afgedc",
    "7": "abc",
    "8": "abcdefg",
    "9": "abcdfg",
}


def _draw_score(img: np.ndarray, score: int) -> None:
    """Right-aligned white digits at x <= 829, y 25..48, on a cleared patch of sky."""
    text = str(max(0, int(score)))[-((SCORE_REGION[2] - SCORE_REGION[0]) // _ADVANCE) :]
    right, top = SCORE_REGION[2] - 3, SCORE_REGION[1] + 4
    left = right - len(text) * _ADVANCE + (_ADVANCE - _DW)
    img[top - 2 : top + _DH + 2, max(SCORE_REGION[0], left - 2) : right + 2] = _packed(palette.SKY)
    for k, ch in enumerate(text):
        x = left + k * _ADVANCE
        for seg in _DIGITS[ch]:
            x0, y0, x1, y1 = _SEGMENTS[seg]
            img[top + y0 : top + y1, x + x0 : x + x1] = _packed(palette.SCORE)


# --------------------------------------------------------------------------- public


def render(
    level: Level, objects: Iterable[GameObject], waiting: Sequence[str], score: int, trajectory: Iterable[Point] = ()
) -> np.ndarray:
    """The screenshot: (480, 840, 3) uint8 RGB, origin top-left, every pixel a palette colour.

    ``objects`` are the movable objects now (world units); terrain comes from the level;
    ``waiting`` are the birds not yet shot (``waiting[0]`` on the sling); ``trajectory``
    the world points of the last shot.
    """
    cam = Camera.of(level)
    img = np.full((H, W), _packed(palette.SKY), "<u4")
    img[max(0, math.ceil(cam.to_screen(0.0, level.world.ground)[1] - 0.5)) :] = _packed(palette.GROUND)
    for t in terrain_objects(level):
        _draw_terrain(img, cam, t)
    _draw_trajectory(img, cam, trajectory)
    for o in sorted((o for o in objects if o.kind in _DRAW), key=lambda o: _ORDER[o.kind]):
        _DRAW[o.kind](img, cam, o)
    for colour, cx, cy, r in reversed(queue_layout(level, waiting, cam)):
        _bird(img, colour, cx, cy, r)
    _draw_sling(img, cam)
    _draw_score(img, score)
    return cv2.cvtColor(img.view(np.uint8).reshape(H, W, 4), cv2.COLOR_RGBA2RGB)


def screenshot(world) -> np.ndarray:
    """The current frame of a running ``sim.birds.world.World``."""
    return render(world.level, world.objects(), world.waiting, world.score, world.trajectory)


def menu_frame() -> np.ndarray:
    """A frame with no level: the sky only (the server's level-selection screen)."""
    img = np.empty((H, W, 3), np.uint8)
    img[:] = palette.SKY
    return img
