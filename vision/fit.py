"""Shape fitting: from the contour of a region of pixels to the outline that was drawn.

The renderer paints a pixel when its centre lies inside a shape; an outlined shape
(blocks, pigs, hills) keeps its material *fill* only on pixels whose four neighbours
are inside, so the fill region is the shape eroded by the four unit offsets: a side
with unit normal ``n`` moves in by ``max(|n_x|, |n_y|)`` (1 px for an axis-parallel side,
0.71 px at 45 degrees; 2*sqrt(2)/pi = 0.9003 px on average around a circle).

Every fit starts from an OpenCV contour (``CHAIN_APPROX_NONE``: boundary pixel centres)
and uses its *pixel area*, which by Pick's theorem is ``contour area + len/2 + 1``:
an unbiased estimate of the (eroded) shape's area. The polygon through the outermost
pixel centres is slightly smaller than the shape; each fit offsets it outward by the
one distance that restores the pixel area, then by the erosion inset.

>>> import numpy as np, cv2
>>> mask = np.zeros((40, 60), np.uint8); mask[10:20, 5:45] = 1   # a 40 x 10 px fill region
>>> c = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)[0][0]
>>> pixel_area(c)
400.0
>>> (cx, cy), (w, h), angle = fit_rect(c, inset=False)
>>> round(cx, 1), round(cy, 1), round(w, 1), round(h, 1), round(angle, 3)
(25.0, 15.0, 40.0, 10.0, 0.0)
"""

from __future__ import annotations

import math

import cv2
import numpy as np

Point = tuple[float, float]
MEAN_CIRCLE_INSET = 2 * math.sqrt(2) / math.pi  # mean of max(|cos|, |sin|) around a circle


def pixel_area(contour: np.ndarray) -> float:
    """Number of pixels of the region a contour bounds (holes included), by Pick's theorem."""
    return float(cv2.contourArea(contour)) + len(contour) / 2 + 1


def inset(normal_angle: float) -> float:
    """How far the fill of an outlined shape lies inside a side with this normal direction."""
    return max(abs(math.cos(normal_angle)), abs(math.sin(normal_angle)))


def fit_circle(contour: np.ndarray, inset: bool, occluded_ratio: float = 0.85) -> tuple[Point, float]:
    """Centre and radius of the disc whose (eroded) region the contour bounds.

    The radius comes from the pixel area (``r = sqrt(A / pi)``, plus the mean inset for
    an outlined disc); a region much smaller than its enclosing circle is a partly
    hidden disc, fitted with the enclosing circle instead.
    """
    area = pixel_area(contour)
    (ex, ey), er = cv2.minEnclosingCircle(contour)
    er += 0.5  # the enclosing circle passes through pixel centres
    r = math.sqrt(area / math.pi)
    if area < occluded_ratio * math.pi * er * er:
        cx, cy, r = ex + 0.5, ey + 0.5, er
    else:
        m = cv2.moments(contour)
        if m["m00"] > 0:
            cx, cy = m["m10"] / m["m00"] + 0.5, m["m01"] / m["m00"] + 0.5
        else:
            cx, cy = ex + 0.5, ey + 0.5
    return (cx, cy), r + (MEAN_CIRCLE_INSET if inset else 0.0)


def _area_offset(area_poly: float, perimeter: float, target: float, corners: float = 0.0) -> float:
    """The outward offset d with area_poly + perimeter d + corners d^2 = target."""
    if corners > 1e-9:
        disc = perimeter * perimeter + 4 * corners * (target - area_poly)
        if disc >= 0:
            return (-perimeter + math.sqrt(disc)) / (2 * corners)
    return (target - area_poly) / perimeter if perimeter > 0 else 0.0


def fit_rect(contour: np.ndarray, inset: bool) -> tuple[Point, tuple[float, float], float]:
    """Centre, (width >= height) and angle in [0, pi) (ccw, y up) of the rectangle drawn.

    The minimum-area rectangle of the boundary pixel centres gives centre and angle;
    its sides grow by the offset that restores the pixel area, then by the inset.
    """
    (cx, cy), _, _ = box = cv2.minAreaRect(contour)
    p = cv2.boxPoints(box)
    u, v = p[1] - p[0], p[2] - p[1]
    lu, lv = float(np.hypot(*u)), float(np.hypot(*v))
    d = _area_offset(lu * lv, 2 * (lu + lv), pixel_area(contour), 4.0)
    if lu < lv:
        u, lu, lv = v, lv, lu
    angle = math.atan2(-float(u[1]), float(u[0])) % math.pi
    grow = 2 * d + (2 * _inset_of(angle) if inset else 0.0)
    w, h = lu + grow, lv + grow
    if angle > math.pi - 1e-6:
        angle = 0.0
    return (cx + 0.5, cy + 0.5), (w, h), angle


def _inset_of(angle: float) -> float:
    return max(abs(math.cos(angle)), abs(math.sin(angle)))


def offset_polygon(vertices: np.ndarray, distances: np.ndarray) -> np.ndarray:
    """Move every edge of a simple polygon outward by its distance; vertices where the
    offset edges meet. Vertex order may be either orientation."""
    pts = np.asarray(vertices, float)
    n = len(pts)
    area2 = float(np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1]))
    sign = 1.0 if area2 > 0 else -1.0
    edges = np.roll(pts, -1, 0) - pts  # edge i: pts[i] -> pts[i+1]
    lengths = np.maximum(np.hypot(edges[:, 0], edges[:, 1]), 1e-9)
    normals = sign * np.stack([edges[:, 1], -edges[:, 0]], 1) / lengths[:, None]  # outward
    out = np.empty_like(pts)
    for i in range(n):
        j = i - 1  # edges j (into vertex i) and i (out of it)
        a0, da = pts[j] + normals[j] * distances[j], edges[j]
        b0, db = pts[i] + normals[i] * distances[i], edges[i]
        cross = da[0] * db[1] - da[1] * db[0]
        if abs(cross) < 1e-6 * lengths[j] * lengths[i]:
            out[i] = pts[i] + normals[i] * distances[i]
            continue
        t = ((b0[0] - a0[0]) * db[1] - (b0[1] - a0[1]) * db[0]) / cross
        out[i] = a0 + t * da
    return out


def _edge_insets(pts: np.ndarray) -> np.ndarray:
    edges = np.roll(pts, -1, 0) - pts
    return np.maximum(np.abs(edges[:, 0]), np.abs(edges[:, 1])) / np.maximum(np.hypot(edges[:, 0], edges[:, 1]), 1e-9)


def fit_polygon(contour: np.ndarray, inset: bool, vertices: int | None = None, epsilon: float = 1.0) -> np.ndarray:
    """The polygon drawn (float (n, 2), pixel coordinates): a simplified boundary offset
    outward to restore the pixel area, then by each side's inset.

    With ``vertices=3`` the convex hull's minimum enclosing triangle is used; otherwise
    the contour simplified to ``epsilon`` px (convex hull for convex shapes first).
    """
    if vertices == 3:
        hull = cv2.convexHull(contour)
        _, tri = cv2.minEnclosingTriangle(hull.astype(np.float32))
        pts = tri.reshape(-1, 2).astype(float)
    else:
        pts = cv2.approxPolyDP(contour, epsilon, True).reshape(-1, 2).astype(float)
    if len(pts) < 3:
        x, y, w, h = cv2.boundingRect(contour)
        pts = np.array([(x, y), (x + w - 1, y), (x + w - 1, y + h - 1), (x, y + h - 1)], float)
    a = abs(float(cv2.contourArea(pts.astype(np.float32))))
    perim = float(np.sum(np.hypot(*(np.roll(pts, -1, 0) - pts).T)))
    d = _area_offset(a, perim, pixel_area(contour))
    dist = d + (_edge_insets(pts) if inset else 0.0)
    return offset_polygon(pts, np.broadcast_to(dist, (len(pts),)).astype(float)) + 0.5


def fill_ratios(contour: np.ndarray, rect_only: bool = False) -> tuple[float, float, float]:
    """How well the region fills its minimum-area rectangle, enclosing circle and
    enclosing triangle (hull areas, pixel-centre polygons): about (1, pi/4, 0.5) for a
    rectangle, (pi/4, 1, ~0.6) for a disc, (0.5, ~0.4, 1) for a right triangle.
    ``rect_only`` skips the other two (0)."""
    hull = cv2.convexHull(contour)
    a = float(cv2.contourArea(hull))
    if a <= 0:
        return 1.0, 0.0, 0.0
    (_, (w, h), _) = cv2.minAreaRect(hull)
    rect = a / max(w * h, 1e-9)
    if rect_only:
        return rect, 0.0, 0.0
    tri_area, _ = cv2.minEnclosingTriangle(hull.astype(np.float32))
    return rect, _circle_fill(hull, a), a / max(float(tri_area), 1e-9)


def circle_fill(contour: np.ndarray) -> float:
    """The enclosing-circle ratio of :func:`fill_ratios` alone (about 1 for a disc, 2/pi for a square)."""
    hull = cv2.convexHull(contour)
    a = float(cv2.contourArea(hull))
    return _circle_fill(hull, a) if a > 0 else 0.0


def _circle_fill(hull: np.ndarray, area: float) -> float:
    _, r = cv2.minEnclosingCircle(hull)
    return area / max(math.pi * r * r, 1e-9)
