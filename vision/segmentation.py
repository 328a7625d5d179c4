"""``segment(screenshot) -> Scene``: from the pixels of an 840 x 480 frame to typed objects.

The pipeline (each step a small function below):

1. photometry (:func:`vision.colours.measure`): is the frame clean (exact palette
   colours), what brightness gain does its sky show, is it our renderer's at all;
2. labels: every pixel's palette class, through one lookup table on its colour for a
   clean frame, by cores and unmixing for a perturbed one (:mod:`vision.colours`);
3. the sling (:mod:`vision.sling`): its post to the pixel, the MBR box, scale and
   reference point (docs/vision.md, sections 3 and 5);
4. regions (:mod:`vision.regions`): blocks, pigs and terrain are outlined in a darker
   colour of their own, 1 px wide, so the fills of touching blocks of one material are
   separate 4-connected regions; TNT and birds are plain, with features drawn on them;
5. shapes (:mod:`vision.fit`): blocks as rectangles, circles (rolling wood / stone) or
   triangles by how they fill their enclosing rectangle, circle and triangle; pigs and
   birds as circles; hills as polygons; a block with a large hole is hollow;
6. birds: the one on the reference point is on the sling, those left of the post are
   the queue, the rest are in flight; trajectory dots are the small light-grey blobs.

The sling and the birds are always looked for; the other :data:`PARTS` only if asked
(``segment(frame, parts)``): an agent that reads the pigs alone, as the 2014 naive agent's
vision finds only the sling, the pigs and the bird on the sling, is spared the rest. A part
not asked for is empty in the scene; the parts asked for are what the whole scene has.

A perturbed frame also has colour mixtures that look like some class (a JPEG halo
around a red bird is ice-coloured): there regions must be solid, outlined where the
class is outlined, and of a size the zoom allows.

It never raises on an array: a frame that is not a screenshot of ours (black, random,
wrong shape) gives an empty :class:`Scene` whose ``reason`` says why.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator, Set
from dataclasses import dataclass, field

import cv2
import numpy as np

from arena.vision import colours as C
from arena.vision import palette
from arena.vision.fit import circle_fill, fill_ratios, fit_circle, fit_polygon, fit_rect, pixel_area
from arena.vision.regions import Region, bounding_box, find_regions, mask_of, ring, ring_luma, solid
from arena.vision.scene import BIRD_TYPES, MATERIAL_TYPES, ABType, Scene, SceneObject, Shape, Sling
from arena.vision.sling import find_sling

SCORE_REGION = (632, 21, 832, 53)  # x0, y0, x1, y1 inclusive: the score digits (docs/vision.md, section 1)
POST_HEIGHT = 1.1  # world units: the renderer's sling post (sim.birds.camera.SLING_HEIGHT)
DEFAULT_ZOOM = 40.0  # px per world unit when there is no sling to measure (the bundled levels')
MATERIAL_OF = {C.WOOD: MATERIAL_TYPES["wood"], C.ICE: MATERIAL_TYPES["ice"], C.STONE: MATERIAL_TYPES["stone"]}
BIRD_OF = {cls: BIRD_TYPES[colour] for colour, cls in C.BIRD_CLASSES.items()}
BIRD_OF[C.BLACK_CORE] = BIRD_TYPES["black"]  # the black bird's core (for the real-shape vision)
# features drawn on bird bodies; the black bird's fuse (beak colour) stands above its body, so it is kept apart
BIRD_FEATURES = {
    (C.RED, C.BLUE, C.YELLOW, C.WHITE_BIRD): (C.BEAK, C.YELLOW_MARK, C.WHITE_MARK_A, C.WHITE_MARK_B),
    (C.BLACK, C.BLACK_CORE): (C.SLING_MARK,),
}
# On a perturbed frame the black bird's body (0, 0, 0) and core (64, 64, 64) are mixed by JPEG into
# the other dark classes and pixels no class claims: those join it as features, gaps of 3 px closed.
DARK_FEATURES = (C.PIG_EYE, C.TERRAIN_EDGE)
DARK_CLOSE = 3
WINDOW = 32  # px around the object pixels the finders work in: more than any closing reaches
ICE_AROUND = 0.3  # a perturbed blue bird with more of its ring ice than this is blurred ice outlines
_LUMA = np.array([0.299, 0.587, 0.114]) @ C.COLOURS.T  # luma of every class colour
#: What a scene holds besides the sling and the birds, each found only if asked for.
PARTS = frozenset({"pigs", "blocks", "tnt", "hills", "ground", "trajectory"})


def segment(screenshot: np.ndarray, parts: Set[str] = PARTS) -> Scene:
    """The :class:`Scene` of a screenshot ((h, w, 3) uint8 RGB, normally 480 x 840): its sling,
    its birds and the ``parts`` of :data:`PARTS` (the others empty).

    >>> segment(np.zeros((480, 840, 3), np.uint8)).reason
    'no sky: not a screenshot of the arena renderer'
    """
    if not parts <= PARTS:
        raise ValueError(f"no such parts of a scene: {sorted(parts - PARTS)} (parts: {sorted(PARTS)})")
    start = time.perf_counter()
    img, reason = _check(screenshot)
    if img is None:
        return Scene(reason=reason, seconds=time.perf_counter() - start)
    photo = C.measure(img)
    if photo.matched < 0.6:
        return Scene(
            reason=f"only {photo.matched:.0%} of the pixels show palette colours: "
            "not a screenshot of the arena renderer",
            seconds=time.perf_counter() - start,
        )
    if photo.sky < 0.05:
        return Scene(reason="no sky: not a screenshot of the arena renderer", seconds=time.perf_counter() - start)
    img = C.normalise(img, photo.gain)
    labels = C.label_image(img) if photo.clean else C.robust_labels(img)
    x0, y0, x1, y1 = SCORE_REGION
    labels[y0 : y1 + 1, x0 : x1 + 1] = C.SKY
    sling = find_sling(labels, img, refine=not photo.clean)
    f = _Frame(labels, photo.clean, img, zoom(sling), bounding_box((labels > C.GROUND).view(np.uint8), WINDOW))
    birds = list(_birds(f))
    found = (("blocks", _blocks), ("pigs", _pigs), ("tnt", _tnt))
    objects = [o for part, finder in found if part in parts for o in finder(f)]
    if not photo.clean:  # colour mixtures inside a bird (JPEG) are not objects behind it
        objects = [o for o in objects if not any(math.dist(o.centre, b.centre) < b.radius for b in birds)]
    objects.sort(key=lambda o: (o.centre[0], o.centre[1]))
    sling_bird, queue, flying = assign_birds(birds, sling)
    ground = _ground(labels, None if photo.clean else img) if "ground" in parts else None
    return Scene(
        sling,
        ground,
        tuple(_terrain(f)) if "hills" in parts else (),
        tuple(objects),
        sling_bird,
        queue,
        flying,
        tuple(_trajectory(f)) if "trajectory" in parts else (),
        "" if sling else "no sling found",
        seconds=time.perf_counter() - start,
    )


def _check(screenshot: object) -> tuple[np.ndarray | None, str]:
    """The frame as contiguous uint8 RGB, or None and why not."""
    if not isinstance(screenshot, np.ndarray):
        return None, f"not an image array: {type(screenshot).__name__}"
    img = screenshot
    if img.ndim != 3 or img.shape[2] not in (3, 4) or img.shape[0] < 16 or img.shape[1] < 16:
        return None, f"not an RGB image: shape {img.shape}"
    if img.dtype != np.uint8:
        if not np.issubdtype(img.dtype, np.number) or not np.isfinite(img).all():
            return None, f"not an 8-bit image: dtype {img.dtype}"
        img = np.clip(img, 0, 255).astype(np.uint8)
    return np.ascontiguousarray(img[..., :3]), ""


def zoom(sling: Sling | None) -> float:
    """Pixels per world unit, from the height of the sling post as drawn."""
    if sling is None or sling.drawn is None or sling.drawn[3] <= 12:  # the post is at least 12 px
        return DEFAULT_ZOOM
    return sling.drawn[3] / POST_HEIGHT


@dataclass
class _Frame:
    """What the object finders share: labels, whether the frame is clean, the
    (normalised) image and the zoom that scales the size thresholds of perturbed frames."""

    labels: np.ndarray
    clean: bool
    img: np.ndarray
    ppu: float
    box: tuple[slice, slice] | None = None  # the window of every object pixel (not sky, not ground)
    _luma: np.ndarray | None = field(default=None, repr=False)

    @property
    def luma(self) -> np.ndarray:
        if self._luma is None:
            self._luma = cv2.cvtColor(self.img, cv2.COLOR_RGB2GRAY)
        return self._luma

    def min_area(self, clean: float, world_side: float, share: float = 0.6) -> float:
        """Smallest region kept: ``clean`` px on a clean frame, else ``share`` of a square
        of ``world_side`` world units less its outline (at least ``clean``)."""
        if self.clean:
            return clean
        return max(clean, share * max(0.0, world_side * self.ppu - 2.0) ** 2)


# --------------------------------------------------------------------------- terrain


def _ground(labels: np.ndarray, img: np.ndarray | None = None) -> int | None:
    """Screen y of the ground surface: the top of the bottom run of mostly-ground rows.

    With ``img`` (a perturbed frame) the rows just above are checked too: a row whose
    median colour is at least half ground, unmixed with the sky, is ground.
    """
    ground = np.equal(labels, C.GROUND).view(np.uint8)
    rows = cv2.reduce(ground, 1, cv2.REDUCE_SUM, dtype=cv2.CV_32S)[:, 0] >= 0.5 * labels.shape[1]
    if not rows[-1]:
        return None
    above = np.nonzero(~rows)[0]
    top = int(above[-1] + 1) if len(above) else 0
    if img is not None:
        sky, ground = C.COLOURS[C.SKY], C.COLOURS[C.GROUND]
        d = ground - sky
        while top > 0:
            t = float((np.median(img[top - 1], axis=0) - sky) @ d / (d @ d))
            if t < 0.5:
                break
            top -= 1
    return top


def _terrain(f: _Frame) -> Iterator[SceneObject]:
    """Hills and platforms: outlined terrain regions as polygons (rectangles if they are)."""
    for r in find_regions(f.labels, (C.TERRAIN,), f.min_area(4, 0.3), within=f.box):
        if not f.clean and not solid(r, 3.0, 0.5):
            continue
        if fill_ratios(r.contour, rect_only=True)[0] > 0.95 and len(cv2.approxPolyDP(r.contour, 1.5, True)) == 4:
            centre, size, angle = fit_rect(r.contour, inset=True)
            yield SceneObject(ABType.HILL, Shape.RECT, centre, size, angle)
        else:
            yield polygon_object(ABType.HILL, Shape.POLY, fit_polygon(r.contour, inset=True, epsilon=1.0))


def polygon_object(kind: ABType, shape: Shape, pts: np.ndarray, hollow: bool = False) -> SceneObject:
    """A SceneObject from its outline (float (n, 2) screen px)."""
    xs, ys = pts[:, 0], pts[:, 1]
    m = cv2.moments(pts.astype(np.float32))
    centre = (m["m10"] / m["m00"], m["m01"] / m["m00"]) if m["m00"] else (float(xs.mean()), float(ys.mean()))
    return SceneObject(
        kind,
        shape,
        (float(centre[0]), float(centre[1])),
        (float(xs.max() - xs.min()), float(ys.max() - ys.min())),
        vertices=tuple((float(x), float(y)) for x, y in pts),
        hollow=hollow,
    )


# --------------------------------------------------------------------------- blocks, pigs, TNT


def _blocks(f: _Frame) -> Iterator[SceneObject]:
    """Every block: one region per fill (wood, ice, stone), its shape by fill ratios.

    In a perturbed frame a region must also be solid and outlined (the ring around it
    darker than its fill): colour mixtures around other objects (JPEG halos, blurred
    beaks) can look like a material, but are not framed by its outline.
    """
    for r in find_regions(f.labels, tuple(MATERIAL_OF), f.min_area(2, 0.22, 0.3), separate=True, within=f.box):
        if not f.clean and not (solid(r, 2.0, 0.6) and ring_luma(f.luma, r) <= _LUMA[r.cls] - 15):
            continue
        yield block_shape(MATERIAL_OF[r.cls], r)


def block_shape(kind: ABType, r: Region) -> SceneObject:
    """Rectangle, circle or triangle, whichever the region fills like (see ``fill_ratios``)."""
    c = r.contour
    hollow = r.hole >= max(6.0, 0.08 * r.area)
    rect, circle, triangle = fill_ratios(c, rect_only=True)
    if rect < 0.91:
        rect, circle, triangle = fill_ratios(c)
    if len(c) >= 8 and circle > 0.84 and rect < (0.91 if r.area >= 60 else 0.88):  # a blur rounds small squares
        centre, radius = fit_circle(c, inset=True)
        return SceneObject(kind, Shape.CIRCLE, centre, (2 * radius, 2 * radius), radius=radius, hollow=hollow)
    if len(c) >= 8 and triangle > 0.85 and rect < 0.75:
        return polygon_object(kind, Shape.TRIANGLE, fit_polygon(c, inset=True, vertices=3), hollow)
    centre, size, angle = fit_rect(c, inset=True)
    return SceneObject(kind, Shape.RECT, centre, size, angle, hollow=hollow)


def _pigs(f: _Frame) -> Iterator[SceneObject]:
    """Pigs: the pig colour with the snout and eyes drawn on it, as outlined circles."""
    for r in find_regions(f.labels, (C.PIG, C.PIG_SNOUT, C.PIG_EYE), f.min_area(4, 0.3), body=(C.PIG,), within=f.box):
        if not f.clean and not solid(r):
            continue
        centre, radius = fit_circle(r.contour, inset=True)
        yield SceneObject(ABType.PIG, Shape.CIRCLE, centre, (2 * radius, 2 * radius), radius=radius)


def _tnt(f: _Frame) -> Iterator[SceneObject]:
    """TNT crates: the crate colour with its red band and white letters drawn on it."""
    close = 0 if f.clean else max(3, round(0.1 * f.ppu)) * 2 + 1  # JPEG can wipe out the band: bridge it
    for r in find_regions(
        f.labels, (C.TNT, C.TNT_RED, C.WHITE), f.min_area(4, 0.3), body=(C.TNT,), close=close, within=f.box
    ):
        if not f.clean and not solid(r, 3.0):
            continue
        centre, size, angle = fit_rect(r.contour, inset=False)
        yield SceneObject(ABType.TNT, Shape.RECT, centre, size, angle)


# --------------------------------------------------------------------------- birds, dots


def _birds(f: _Frame) -> Iterator[SceneObject]:
    """Birds: round regions of a bird colour with the features drawn on it (beak, marks)."""
    blue_area = f.min_area(8, 2 * palette.BLUE_BIRD_RADIUS_PX / f.ppu)  # blue birds are drawn tiny
    min_area = f.min_area(8, 0.3)
    for bodies, features in BIRD_FEATURES.items():
        close = 0
        if not f.clean and C.BLACK in bodies:  # JPEG turns the dark rim into VOID and other dark classes
            features, close = (*features, *DARK_FEATURES), DARK_CLOSE
        for r in find_regions(f.labels, (*bodies, *features), blue_area, body=bodies, close=close, within=f.box):
            if r.cls != C.BLUE and r.area < min_area:
                continue
            if circle_fill(r.contour) < 0.4:  # the post may hide half of the sling bird
                continue
            if not f.clean and (r.hole > 0.3 * r.area or not solid(r, 2.5, 0.8)):
                continue
            if not f.clean and r.cls == C.BLUE and np.mean(ring(f.labels, r) == C.ICE) > ICE_AROUND:
                continue  # where blurred ice outlines meet they are of the blue bird's colour
            centre, radius = fit_circle(_body_contour(f.labels, r, bodies), inset=False)
            yield SceneObject(BIRD_OF[r.cls], Shape.CIRCLE, centre, (2 * radius, 2 * radius), radius=radius)


def _body_contour(labels: np.ndarray, r: Region, bodies: tuple[int, ...]) -> np.ndarray:
    """The outline of a bird region's body pixels (the blue bird's beak sits outside its body)."""
    x, y, w, h = cv2.boundingRect(r.contour)
    inside = np.zeros((h, w), np.uint8)
    cv2.drawContours(inside, [r.contour], -1, 1, -1, offset=(-x, -y))
    body = inside & mask_of(labels[y : y + h, x : x + w], bodies)
    contours, _ = cv2.findContours(body, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE, offset=(x, y))
    return max(contours, key=cv2.contourArea) if contours else r.contour


def assign_birds(
    birds: list[SceneObject], sling: Sling | None
) -> tuple[SceneObject | None, tuple[SceneObject, ...], tuple[SceneObject, ...]]:
    """(on the sling, the queue, in flight): the sling bird sits on the reference point,
    the queue stands left of the post, lower than the sling bird's top (nearest first)."""
    if sling is None:
        return None, (), tuple(sorted(birds, key=lambda b: b.centre[0]))
    ref = sling.reference_point
    near = [b for b in birds if math.dist(b.centre, ref) <= max(b.radius, 4.0) + 2.0]
    on = min(near, key=lambda b: math.dist(b.centre, ref)) if near else None
    left = sling.drawn[0] if sling.drawn else sling.bbox[0]
    top = on.centre[1] - on.radius if on else ref[1] - sling.scale / 4  # the largest bird's top
    queue: list[SceneObject] = []
    flying: list[SceneObject] = []
    for b in birds:
        if b is on:
            continue
        (queue if b.centre[0] + b.radius <= left + 1 and b.centre[1] >= top else flying).append(b)
    queue.sort(key=lambda b: -b.centre[0])
    flying.sort(key=lambda b: b.centre[0])
    return on, tuple(queue), tuple(flying)


def _trajectory(f: _Frame) -> Iterator[tuple[float, float]]:
    """Centres of the trajectory dots: light-grey blobs (a core and its lighter rim) of at
    most 6 x 6 px (docs/vision.md, section 3), looked for in the window of the object pixels."""
    if f.box is None:  # no pixel but sky and ground
        return
    dots = mask_of(f.labels[f.box], (C.TRAJECTORY, C.TRAJECTORY_RIM))
    offset = (f.box[1].start or 0, f.box[0].start or 0)
    contours, _ = cv2.findContours(dots, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE, offset=offset)
    found = []
    for c in contours:
        x, y, w, h = cv2.boundingRect(c)
        if w <= 6 and h <= 6 and pixel_area(c) >= (2 if f.clean else 3):
            found.append((x + w / 2, y + h / 2))
    yield from sorted(found)
