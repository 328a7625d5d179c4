"""Regions of a label image: the connected pieces objects are fitted to.

A region is found as an OpenCV outer contour (``CHAIN_APPROX_NONE``, holes from the
two-level hierarchy) of a mask of one or more classes. Contours are 8-connected, the
renderer's separation of touching blocks is 4-connected (an outline pixel between two
fills), so masks are first cut where two pixels touch only at a corner
(:func:`cut_corners`), and where two classes of a union meet (:func:`cut_between`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import cv2
import numpy as np

from arena.vision.fit import pixel_area

_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))


@dataclass(frozen=True)
class Region:
    """One region: its outer contour, pixel area (holes included), largest hole's
    pixel area, its class (the majority class for a union) and that class's share."""

    contour: np.ndarray
    area: float
    hole: float
    cls: int
    share: float = 1.0


def mask_of(labels: np.ndarray, classes: tuple[int, ...]) -> np.ndarray:
    """uint8 0/1 mask of the pixels of any of ``classes`` (the label image is segmented by
    class, never by colour): one comparison a class, or for a uint8 image one a run of
    consecutive classes (``lo <= k <= hi`` is ``(k - lo) mod 256 <= hi - lo``)."""
    runs = class_runs(classes) if labels.dtype == np.uint8 else tuple((k, k) for k in classes)
    mask = step = shifted = None
    for lo, hi in runs:
        if lo == hi:
            step = np.equal(labels, lo, out=step)
        else:
            shifted = np.subtract(labels, np.uint8(lo), out=shifted)
            step = np.less_equal(shifted, np.uint8(hi - lo), out=step)
        if mask is None:
            mask, step = step, None
        else:
            np.logical_or(mask, step, out=mask)
    assert mask is not None, "a mask of no class"
    return mask.view(np.uint8)


@functools.cache
def class_runs(classes: tuple[int, ...]) -> tuple[tuple[int, int], ...]:
    """The classes as runs of consecutive labels, ``(lo, hi)`` inclusive.

    >>> class_runs((22, 23, 24, 25, 21, 27, 28, 29))
    ((21, 25), (27, 29))
    """
    runs: list[list[int]] = []
    for k in sorted(set(classes)):
        if runs and runs[-1][1] == k - 1:
            runs[-1][1] = k
        else:
            runs.append([k, k])
    return tuple((lo, hi) for lo, hi in runs)


def bounding_box(mask: np.ndarray, margin: int = 1) -> tuple[slice, slice] | None:
    """Slices of the bounding box of a mask's pixels, ``margin`` pixels larger; None if empty."""
    x, y, w, h = cv2.boundingRect(mask)
    if w == 0:
        return None
    return slice(max(0, y - margin), y + h + margin), slice(max(0, x - margin), x + w + margin)


def cut_corners(mask: np.ndarray) -> None:
    """Where two mask pixels touch only at a corner, drop one (in place), so 8-connected
    contours follow 4-connected regions."""
    m = mask.view(bool)
    a, b, r, d = m[:-1, :-1], m[1:, 1:], m[:-1, 1:], m[1:, :-1]
    diag = a & b & ~r & ~d
    anti = r & d & ~a & ~b
    a[diag] = False
    r[anti] = False


def cut_between(mask: np.ndarray, labels: np.ndarray) -> None:
    """Drop mask pixels whose right or lower neighbour is a mask pixel of another class
    (in place): regions of a union never mix classes. ``labels`` is the label image
    under ``mask`` (same shape)."""
    m = mask.view(bool)
    right = m[:, :-1] & m[:, 1:] & (labels[:, :-1] != labels[:, 1:])
    m[:, :-1][right] = False
    down = m[:-1] & m[1:] & (labels[:-1] != labels[1:])
    m[:-1][down] = False


def find_regions(
    labels: np.ndarray,
    classes: tuple[int, ...],
    min_area: float,
    body: tuple[int, ...] = (),
    close: int = 0,
    separate: bool = False,
    within: tuple[slice, slice] | None = None,
) -> list[Region]:
    """The regions of the union of ``classes`` with at least ``min_area`` pixels.

    ``body``: the classes an object is made of (the others are features drawn on it,
    a pig's snout, a bird's beak); a region's class is its majority body class, and a
    region less than half body is dropped (a red bird's beak is no blue bird). Without
    ``body`` every class is a body class and the region's class is read at one of its
    pixels (``separate`` keeps classes apart). ``close`` > 0 closes gaps narrower than
    that many pixels first. ``within``: a window of the labels holding every pixel of
    ``classes`` at least ``close`` + 1 pixels inside its sides (or on the frame's).
    """
    window = labels if within is None else labels[within]
    full = mask_of(window, classes)  # a new array: cut in place
    box = bounding_box(full, max(1, close))  # all the work in the bounding box of the union, one pixel wider
    if box is None:
        return []
    mask = full[box]
    if separate:
        cut_between(mask, window[box])
    if close:
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (close, close))
        mask[:] = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, kernel)
    cut_corners(mask)
    y0, x0 = (within[0].start or 0, within[1].start or 0) if within else (0, 0)
    offset = (x0 + box[1].start, y0 + box[0].start)
    contours, hierarchy = cv2.findContours(mask, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_NONE, offset=offset)
    if hierarchy is None:
        return []
    h = hierarchy[0]
    holes: dict[int, float] = {}
    for i, c in enumerate(contours):
        parent = h[i][3]
        if parent >= 0:  # a hole's contour runs through the region's pixels around it
            holes[parent] = max(holes.get(parent, 0.0), float(cv2.contourArea(c)) - len(c) / 2 + 1)
    out = []
    for i, c in enumerate(contours):
        if h[i][3] >= 0:
            continue
        area = pixel_area(c)
        if area < min_area:
            continue
        if body:
            cls, share = _majority(labels, c, body)
            if share < 0.5:
                continue
        else:
            x, y = c[0, 0]
            cls, share = int(labels[y, x]), 1.0
        out.append(Region(c, area, holes.get(i, 0.0), cls, share))
    return out


def _majority(labels: np.ndarray, c: np.ndarray, body: tuple[int, ...]) -> tuple[int, float]:
    """The most frequent ``body`` class inside a contour and the share of the pixels that
    are of a body class."""
    x, y, w, h = cv2.boundingRect(c)
    inside = np.zeros((h, w), np.uint8)
    cv2.drawContours(inside, [c], -1, 1, -1, offset=(-x, -y))
    values = labels[y : y + h, x : x + w][inside.view(bool)]
    counts = np.bincount(values, minlength=256)
    best = max(body, key=lambda k: counts[k])
    return best, float(counts[list(body)].sum()) / max(1, len(values))


def solid(r: Region, thickness: float = 2.0, solidity: float = 0.75) -> bool:
    """At least ``thickness`` px thick on average (2 area / boundary length) and filling
    its convex hull well: slivers along other objects' borders (colour mixtures) are
    neither."""
    if 2 * r.area / max(len(r.contour), 1) < thickness:
        return False
    return r.area >= solidity * pixel_area(cv2.convexHull(r.contour))


def ring(image: np.ndarray, r: Region, width: int = 2) -> np.ndarray:
    """The values of ``image`` on the ring of pixels within ``width`` 4-steps outside a region."""
    x, y, w, h = cv2.boundingRect(r.contour)
    H, W = image.shape[:2]
    x0, y0, x1, y1 = max(0, x - width), max(0, y - width), min(W, x + w + width), min(H, y + h + width)
    inside = np.zeros((y1 - y0, x1 - x0), np.uint8)
    cv2.drawContours(inside, [r.contour], -1, 1, -1, offset=(-x0, -y0))
    around = cv2.dilate(inside, _CROSS, iterations=width) > inside
    return image[y0:y1, x0:x1][around]


def ring_luma(luma: np.ndarray, r: Region, width: int = 2, percentile: float = 25.0) -> float:
    """A low percentile of the luma of the ring of pixels within ``width`` 4-steps outside a
    region: the outline's, if the region is outlined (the outline is one of the ring's
    two pixel layers)."""
    values = ring(luma, r, width)
    if not len(values):
        return 0.0
    k = int(percentile / 100 * (len(values) - 1))
    return float(np.partition(values, k)[k])
