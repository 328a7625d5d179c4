"""Finding the sling post, to the pixel, and the box the original vision reports for it.

The post is a solid rectangle of the sling colour (with a dark band and a strap in a
shade of it inside, docs/vision.md section 10), drawn last, so nothing covers it. On a
clean screenshot its pixels give the drawn box exactly. On a perturbed one each side is
placed with sub-pixel precision: the mean membership of each pixel line across the side
(the pixel's projection between the colour just outside and the sling colour) crosses 1/2
at the side, which a symmetric blur, noise and JPEG leave in place. From the drawn box comes the MBR box of the
vision contract (:func:`vision.sling_geometry.mbr_sling_box`), hence the scale and the
reference point of docs/vision.md, section 5.
"""

from __future__ import annotations

import cv2
import numpy as np

from arena.vision import colours, palette
from arena.vision.regions import mask_of
from arena.vision.scene import Sling
from arena.vision.sling_geometry import Box, mbr_sling_box

MIN_WIDTH, MIN_HEIGHT = 6, 8  # docs/vision.md, section 5: at least 6 x 8 px
_SLING = np.array(palette.SLING, np.float32)


def find_sling(labels: np.ndarray, img: np.ndarray | None = None, refine: bool = False) -> Sling | None:
    """The sling in a label image (:func:`vision.colours.label_image`), or None.

    Candidates are regions of the sling colour taller than wide, at least 6 x 8 px and
    mostly solid; the largest wins. With ``refine`` (perturbed images) the sides are
    measured on ``img`` (RGB, brightness-normalised).

    >>> labels = np.zeros((480, 840), np.uint8)
    >>> labels[396:440, 114:126] = colours.SLING      # a 12 x 44 px post
    >>> sling = find_sling(labels)
    >>> sling.drawn, sling.bbox, sling.scale, sling.reference_point
    ((114, 396, 12, 44), (113, 382, 12, 57), 69, (119, 389))
    """
    mask = mask_of(labels, (colours.SLING, colours.SLING_SHADE))  # the post with its strap
    if refine:  # a blur or JPEG can take the dark band and the rows above it: bridge them
        bx, by, bw, bh = cv2.boundingRect(mask)
        if bw:
            box = (slice(max(0, by - 5), by + bh + 5), slice(bx, bx + bw))
            mask[box] = cv2.morphologyEx(mask[box], cv2.MORPH_CLOSE, np.ones((9, 1), np.uint8))
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    best, best_area = None, 0.0
    for c in contours:
        x, y, w, h = cv2.boundingRect(c)
        if w < MIN_WIDTH or h < MIN_HEIGHT or h <= w:
            continue
        area = cv2.contourArea(c)
        if area < 0.6 * w * h or area <= best_area:
            continue
        best, best_area = (x, y, w, h), area
    if best is None:
        return None
    if refine and img is not None:
        best = _solid_box(mask, best)
        best = refine_box(img, best)
    return Sling(mbr_sling_box(best), best)


def _solid_box(mask: np.ndarray, box: Box) -> Box:
    """Shrink a box to the rows and columns that are at least half sling-coloured
    (a speckle touching the post must not widen it)."""
    x, y, w, h = box
    roi = mask[y : y + h, x : x + w].astype(np.float32)
    cols = np.nonzero(roi.mean(0) >= 0.5)[0]
    rows = np.nonzero(roi.mean(1) >= 0.5)[0]
    if len(cols) < 2 or len(rows) < 2:
        return box
    return (x + int(cols[0]), y + int(rows[0]), int(cols[-1] - cols[0] + 1), int(rows[-1] - rows[0] + 1))


def _crossing(m: np.ndarray, lo: int) -> float | None:
    """Where a membership profile rising from outside (index 0) to inside crosses 1/2,
    in pixel-boundary coordinates (line ``lo + i`` covers [lo + i, lo + i + 1))."""
    above = np.nonzero(m >= 0.5)[0]
    if len(above) == 0 or above[0] == 0:
        return None
    i = int(above[0])
    a, b = float(m[i - 1]), float(m[i])
    return lo + i - 0.5 + (0.5 - a) / max(b - a, 1e-6)


def _top(f: np.ndarray, cols: np.ndarray, start: int, stop: int) -> float | None:
    """The top of the post: going up the columns beside the dark band from row ``start``
    (inside), the last row that is at least half sling colour when unmixed with the
    colour two rows above it (the bird on the sling or the sky), and near that mixture;
    the median over columns."""
    if not len(cols) or start <= stop:
        return None
    tops = []
    for x in cols:
        col = f[stop - 2 : start + 1, x]  # rows stop-2 .. start
        top = None
        for i in range(len(col) - 1, 1, -1):
            o = col[i - 2]
            d = _SLING - o
            dd = float(d @ d)
            if dd < 40.0**2:  # two rows up is still sling: inside
                top = i
                continue
            t = min(1.0, max(0.0, float((col[i] - o) @ d) / dd))
            miss = col[i] - o - t * d  # a pixel that is no mixture of the two is not the post
            if t < 0.5 or float(miss @ miss) > 48.0**2:
                break
            top = i
        if top is not None:
            tops.append(stop - 2 + top)
    return float(np.median(tops)) if tops else None


def refine_box(img: np.ndarray, box: Box, reach: int = 3) -> Box:
    """Place each side of the post on ``img`` (see the module doc); keep a side that
    cannot be measured. Works on a float copy of the post's surroundings only."""
    x, y, w, h = box
    m = reach + h // 4 + 4
    ox, oy = max(0, x - m), max(0, y - m)
    roi = img[oy : y + h + m, ox : x + w + m].astype(np.float32)
    rx, ry, rw, rh = _refine(roi, (x - ox, y - oy, w, h), reach)
    return (rx + ox, ry + oy, rw, rh)


def _refine(f: np.ndarray, box: Box, reach: int) -> Box:
    H, W = f.shape[:2]
    x, y, w, h = box
    x0, y0, x1, y1 = float(x), float(y), float(x + w), float(y + h)
    rows = slice(y + max(2, h // 4), y + h - 2)  # below the band and the bird, above the ground
    cols = slice(x + 2, x + w - 2)
    band = max(1, w // 4)  # the dark band spans columns [x + band, x + w - band)
    top_cols = np.r_[x + 1 : x + band, x + w - band : x + w - 1]

    def profile(lines: np.ndarray, outside: np.ndarray) -> np.ndarray:
        # lines: (n, k, 3) pixels along n lines from outside in; outside: (k, 3)
        d = _SLING[None, :] - outside  # (k, 3)
        t = ((lines - outside[None]) * d[None]).sum(2) / np.maximum((d * d).sum(1), 1.0)[None]
        return np.clip(t, 0, 1).mean(1)

    if x - reach - 1 >= 0 and rows.start < rows.stop:
        lines = f[rows, x - reach : x + reach].transpose(1, 0, 2)
        c = _crossing(profile(lines, f[rows, x - reach - 1]), x - reach)
        x0 = c if c is not None else x0
    if x + w + reach < W and rows.start < rows.stop:
        lines = f[rows, x + w - reach : x + w + reach][:, ::-1].transpose(1, 0, 2)
        c = _crossing(profile(lines, f[rows, x + w + reach]), 0)
        x1 = x + w + reach - c if c is not None else x1
    top = _top(f, top_cols, y + 2, max(2, y - h // 4 - reach))
    y0 = top if top is not None else y0
    if y + h + reach < H and cols.start < cols.stop:
        lines = f[y + h - reach : y + h + reach, cols][::-1]
        c = _crossing(profile(lines, f[y + h + reach, cols]), 0)
        y1 = y + h + reach - c if c is not None else y1
    nx0, ny0, nx1, ny1 = round(x0), round(y0), round(x1), round(y1)
    if nx1 - nx0 < MIN_WIDTH or ny1 - ny0 < MIN_HEIGHT:
        return box
    return (nx0, ny0, nx1 - nx0, ny1 - ny0)
