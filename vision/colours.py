"""Pixel classes: every screenshot pixel labelled with the palette colour it shows.

Our renderer paints exact :mod:`vision.palette` colours, so a clean screenshot is
labelled by one lookup per pixel: the nearest palette colour of its 15-bit colour code
``(r>>3, g>>3, b>>3)`` (no two palette colours share a code; the nearest colour of an
exact palette pixel is itself). :func:`measure` tells a clean frame from a perturbed
one and finds the brightness gain on the sky, the colour most pixels show.

A perturbed frame (JPEG, noise, blur) mixes colours at every boundary, and a mixture
can be nearest to a third class (a blurred ice outline is the blue bird's colour), so
:func:`robust_labels` keeps only *core* pixels, near their colour and agreeing with
their neighbours, and grows regions back by *unmixing* their border pixels into the
region's colour, its outline colour and the colour beyond.

>>> from arena.vision import palette
>>> int(label_image(np.array([[palette.WOOD, palette.SKY]], np.uint8))[0, 0]) == WOOD
True
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from arena.vision import palette

# class ids (uint8 labels); SKY first so an all-zero label image is empty sky
CLASSES: tuple[tuple[str, palette.RGB], ...] = (
    ("sky", palette.SKY),
    ("ground", palette.GROUND),
    ("terrain", palette.TERRAIN),
    ("terrain_edge", palette.TERRAIN_EDGE),
    ("sling", palette.SLING),
    ("sling_mark", palette.SLING_MARK),
    ("sling_edge", palette.SLING_FORK),
    ("sling_shade", palette.SLING_SHADE),
    ("wood", palette.WOOD),
    ("wood_edge", palette.WOOD_EDGE),
    ("ice", palette.ICE),
    ("ice_edge", palette.ICE_EDGE),
    ("stone", palette.STONE),
    ("stone_edge", palette.STONE_EDGE),
    ("pig", palette.PIG),
    ("pig_snout", palette.PIG_SNOUT),
    ("pig_edge", palette.PIG_EDGE),
    ("pig_eye", palette.PIG_EYE),
    ("tnt", palette.TNT),
    ("tnt_red", palette.TNT_RED),
    ("white", palette.TNT_WHITE),
    ("beak", palette.BEAK),
    ("red", palette.BIRD["red"]),
    ("blue", palette.BIRD["blue"]),
    ("yellow", palette.BIRD["yellow"]),
    ("white_bird", palette.BIRD["white"]),
    ("black", palette.BIRD["black"]),
    ("yellow_mark", palette.YELLOW_MARK),
    ("white_mark_a", palette.WHITE_MARK_A),
    ("white_mark_b", palette.WHITE_MARK_B),
    ("egg", palette.EGG),
    ("trajectory", palette.TRAJECTORY),
    ("black_core", palette.BLACK_CORE),
    ("trajectory_rim", palette.TRAJECTORY_RIM),
)
NAMES = tuple(name for name, _ in CLASSES)
COLOURS = np.array([rgb for _, rgb in CLASSES], np.float32)
(
    SKY,
    GROUND,
    TERRAIN,
    TERRAIN_EDGE,
    SLING,
    SLING_MARK,
    SLING_EDGE,
    SLING_SHADE,
    WOOD,
    WOOD_EDGE,
    ICE,
    ICE_EDGE,
    STONE,
    STONE_EDGE,
    PIG,
    PIG_SNOUT,
    PIG_EDGE,
    PIG_EYE,
    TNT,
    TNT_RED,
    WHITE,
    BEAK,
    RED,
    BLUE,
    YELLOW,
    WHITE_BIRD,
    BLACK,
    YELLOW_MARK,
    WHITE_MARK_A,
    WHITE_MARK_B,
    EGG,
    TRAJECTORY,
    BLACK_CORE,
    TRAJECTORY_RIM,
) = range(len(CLASSES))
BIRD_CLASSES = {"red": RED, "blue": BLUE, "yellow": YELLOW, "white": WHITE_BIRD, "black": BLACK}
MATERIAL_CLASSES = {"wood": WOOD, "ice": ICE, "stone": STONE}


VOID = 255  # label of a pixel no class claims (perturbed images: a boundary or an outlier)


def _tables() -> tuple[np.ndarray, np.ndarray]:
    """For every 15-bit code: the nearest palette class and the distance to it (cell centre)."""
    q = np.arange(32768)
    centres = np.stack([(q >> 10) & 31, (q >> 5) & 31, q & 31], 1).astype(np.float32) * 8 + 3.5
    d = ((centres[:, None, :] - COLOURS[None, :, :]) ** 2).sum(2)
    table = d.argmin(1).astype(np.uint8)
    dist = np.sqrt(d.min(1))
    for k, (_, (r, g, b)) in enumerate(CLASSES):  # exact colours always map to themselves
        code = (r >> 3) << 10 | (g >> 3) << 5 | b >> 3
        table[code], dist[code] = k, 0.0
    return table, np.minimum(dist, 255).astype(np.uint8)


TABLE, DISTANCE = _tables()
REGION = np.zeros(256, bool)  # classes of objects and of the features drawn on them (not sky, ground, outlines)
REGION[[k for k, name in enumerate(NAMES) if name not in ("sky", "ground") and not name.endswith("_edge")]] = True
_REGION_LUT = REGION.astype(np.uint8)
NEAR = 32  # robust labelling: max colour distance of a core pixel
GROW_STEPS = 2  # rows a region may grow back from its core
JOIN = 0.62  # share of a region's colour a pixel needs to join it (a blurred 1-px outline between two
# fills of one material is 0.55 fill, the blurred border row of a fill 0.73)
_EDGE_OF = {WOOD: WOOD_EDGE, ICE: ICE_EDGE, STONE: STONE_EDGE, PIG: PIG_EDGE, TERRAIN: TERRAIN_EDGE}
_LAMBDA = 200.0  # weight of the sum-to-one row of the unmixing


def _unmixing_table() -> tuple[np.ndarray, np.ndarray]:
    """float32 (n+1, n+1, 3, 4): for a region class k and an outside class o (n = none),
    the matrix taking ``(r, g, b, LAMBDA)`` to the weights of (k's colour, k's outline
    colour, o's colour) in the least-squares mixture whose weights sum to one; and
    float32 (n+1, n+1, 3, 3) the three colours (zero where a member is absent)."""
    n = len(CLASSES)
    colours = np.zeros((n + 1, n + 1, 3, 3), np.float64)
    present = np.zeros((n + 1, n + 1, 3), bool)
    for k in range(n):
        for o in range(n + 1):
            colours[k, o, 0], present[k, o, 0] = COLOURS[k], True
            if k in _EDGE_OF:
                colours[k, o, 1], present[k, o, 1] = COLOURS[_EDGE_OF[k]], True
            if o < n and o != k and o != _EDGE_OF.get(k):
                colours[k, o, 2], present[k, o, 2] = COLOURS[o], True
    # columns (r, g, b, LAMBDA) of the present members; an absent member's column is zero
    a = np.concatenate([colours, np.full((n + 1, n + 1, 3, 1), _LAMBDA)], 3) * present[..., None]
    table = np.linalg.pinv(np.swapaxes(a, 2, 3))  # (.., 3, 4): the zero columns get zero rows
    return table.astype(np.float32), colours.astype(np.float32)


UNMIX, MEMBERS = _unmixing_table()
RESIDUAL = 24.0  # a pixel further than this from its best mixture is no mixture of those colours


def codes(img: np.ndarray) -> np.ndarray:
    """The 15-bit colour code of every pixel (any shape ending in 3 channels), uint16: one
    OpenCV conversion to BGR555, whose 16-bit word is ``r >> 3 << 10 | g >> 3 << 5 | b >> 3``."""
    shape = img.shape[:-1]
    if not img.size:
        return np.zeros(shape, np.uint16)
    rows = np.ascontiguousarray(img).reshape(-1, shape[-1] if shape else 1, 3)  # OpenCV converts row by row
    return cv2.cvtColor(rows, cv2.COLOR_RGB2BGR555).view("<u2").reshape(shape)


FAR_BIT = 0x80  # set in a _TABLE15 entry whose colour is further than NEAR from its class
_TABLE15 = TABLE | np.where(DISTANCE > NEAR, np.uint8(FAR_BIT), np.uint8(0))


def label_image(img: np.ndarray) -> np.ndarray:
    """uint8 (h, w): the palette class of every pixel (nearest colour), one lookup a pixel."""
    return np.take(TABLE, codes(img))


def robust_labels(img: np.ndarray) -> np.ndarray:
    """Labels of a perturbed frame (JPEG, noise, blur), VOID where no class claims a pixel.

    *Core* pixels are near a palette colour and agree with their four neighbours'
    nearest colour; that leaves out every boundary, where blur and JPEG mix colours
    (a blurred ice outline is nearest to the blue bird's colour, a blurred stone one
    to stone). Object regions then grow back ``GROW_STEPS`` rows: a pixel next to a
    region of class k joins it when, unmixed into k's colour, k's outline colour and
    the colour two pixels further out, it is at least JOIN k and that mixture is within
    ``RESIDUAL + 2 noise`` of the pixel, where noise is the 90th percentile of the
    colour distance of object cores (0 for a blur, which leaves interiors exact, about
    15 for JPEG or sensor noise). Outline pixels are not, so touching blocks of one
    material stay apart.
    """
    c = codes(img)
    looked = np.take(_TABLE15, c)
    core = looked < FAR_BIT
    nearest = looked & ~np.uint8(FAR_BIT)
    seen = _unthin(nearest)
    void = seen == VOID
    core &= ~void
    same = seen[1:] == seen[:-1]  # vertical neighbours agree
    core[1:] &= same | void[:-1]
    core[:-1] &= same | void[1:]
    same = seen[:, 1:] == seen[:, :-1]
    core[:, 1:] &= same | void[:, :-1]
    core[:, :-1] &= same | void[:, 1:]
    sample = (slice(None, None, 3), slice(None, None, 3))
    dist = np.take(DISTANCE, c[sample][core[sample] & (nearest[sample] > GROUND)])
    counts = np.cumsum(np.bincount(dist, minlength=256))
    noise = float(np.searchsorted(counts, 0.9 * counts[-1])) if len(dist) else 0.0
    h, w = nearest.shape
    pad = np.full((h + 2, w + 2), VOID, np.uint8)  # labels with a VOID frame, so neighbours always exist
    labels = pad[1:-1, 1:-1]
    np.copyto(labels, nearest, where=core)
    beside = cv2.dilate(cv2.LUT(pad, _REGION_LUT), _CROSS)[1:-1, 1:-1].view(bool)  # next to a region core
    ys, xs = np.divmod(np.flatnonzero(beside & ~core), w)
    pixels = img.reshape(-1, 3)
    for _ in range(GROW_STEPS):
        if not len(ys):
            break
        ys, xs = _grow_step(pad, nearest, pixels, ys + 1, xs + 1, RESIDUAL + 2 * noise)
    return labels.copy()


_SQUARE = np.ones((3, 3), np.uint8)
_WIDE = np.ones((4, 4), np.uint8)
_ALONG = (np.ones((1, 7), np.uint8), np.ones((7, 1), np.uint8))  # 7-px runs across and down
_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))


def _unthin(nearest: np.ndarray) -> np.ndarray:
    """``nearest`` with the lines no bird is set VOID: lines thinner than 3 px of the bird
    colours and the black bird's mark, and straight runs (7 px or longer) thinner than 4 px
    of the blue bird's colour and the mark. A blurred ice outline with the fill's border
    row beside it is a 3-px line nearest to the blue bird's colour (blue (112, 176, 208) is
    2/3 ice, 1/3 its outline), a blurred sling prong beside the black bird on the sling a
    3-px line of its mark's; the blue bird is drawn 5 x 5 (docs/vision.md, section 3).
    A VOID neighbour does not stop a pixel from being core."""
    # the five bird colours are consecutive classes
    mask = (((nearest >= RED) & (nearest <= BLACK)) | (nearest == SLING_MARK)).view(np.uint8)
    x, y, w, h = cv2.boundingRect(mask)
    if w == 0:
        return nearest
    box = (slice(max(0, y - 2), y + h + 2), slice(max(0, x - 2), x + w + 2))
    thin = mask[box] > cv2.morphologyEx(mask[box], cv2.MORPH_OPEN, _SQUARE)
    for k in (BLUE, SLING_MARK):
        one = (nearest[box] == k).view(np.uint8)
        straight = np.zeros(one.shape, bool)
        for run in _ALONG:
            straight |= cv2.morphologyEx(one, cv2.MORPH_OPEN, run) > 0
        thin |= (one > cv2.morphologyEx(one, cv2.MORPH_OPEN, _WIDE)) & straight
    if not thin.any():
        return nearest
    out = nearest.copy()
    out[box][thin] = VOID
    return out


_STEPS = np.array([(-1, 0), (1, 0), (0, -1), (0, 1)])  # (dy, dx) to the four neighbours


def _grow_step(
    pad: np.ndarray, nearest: np.ndarray, pixels: np.ndarray, ys: np.ndarray, xs: np.ndarray, residual_max: float
) -> tuple[np.ndarray, np.ndarray]:
    """One synchronous growth step of :func:`robust_labels` on the VOID pixels (ys, xs)
    of the padded label image (in place); returns the next frontier (unpadded)."""
    h, w = nearest.shape
    nb = np.stack([pad[ys - 1, xs], pad[ys + 1, xs], pad[ys, xs - 1], pad[ys, xs + 1]], 1)  # (n, 4)
    px = pixels[(ys - 1) * w + xs - 1].astype(np.float32)
    diff = REGION_COLOUR[nb] - px[:, None, :]
    d = np.einsum("nkc,nkc->nk", diff, diff)  # over _FAR for a neighbour of no region
    side = d.argmin(1)  # the neighbour region whose colour is nearest
    rows = np.arange(len(ys))
    k = nb[rows, side]
    oy = np.clip(ys - 1 - 2 * _STEPS[side, 0], 0, h - 1)  # two pixels past this one, away from the region
    ox = np.clip(xs - 1 - 2 * _STEPS[side, 1], 0, w - 1)
    o = nearest[oy, ox]
    weights = np.einsum("nij,nj->ni", UNMIX[k, o], np.concatenate([px, np.full((len(px), 1), _LAMBDA, np.float32)], 1))
    miss = np.einsum("ni,nic->nc", weights, MEMBERS[k, o]) - px
    residual = np.einsum("nc,nc->n", miss, miss)
    ok = (weights[:, 0] >= JOIN) & (residual <= residual_max**2) & (d[rows, side] < _FAR)
    ys, xs = ys[ok], xs[ok]
    pad[ys, xs] = k[ok]
    ny = np.concatenate([ys - 1, ys + 1, ys, ys])
    nx = np.concatenate([xs, xs, xs - 1, xs + 1])
    inside = (ny >= 1) & (ny <= h) & (nx >= 1) & (nx <= w)
    ny, nx = ny[inside], nx[inside]
    free = pad[ny, nx] == VOID
    flat = np.unique(ny[free] * (w + 2) + nx[free])
    return flat // (w + 2) - 1, flat % (w + 2) - 1


REGION_COLOUR = np.full((256, 3), 1e4, np.float32)  # per label its colour; far from everything unless REGION
REGION_COLOUR[np.flatnonzero(REGION)] = COLOURS[np.flatnonzero(REGION)]
_FAR = 1e8  # a squared distance to REGION_COLOUR beyond this is to a label of no region


@dataclass(frozen=True)
class Photometry:
    """How a screenshot's colours relate to the palette.

    ``clean``: (nearly) every sampled pixel is an exact palette colour; ``gain``: the
    brightness factor measured on the sky (1 for a clean image); ``sky``: the fraction
    of sampled pixels near the sky colour after the gain, ``matched`` the fraction
    near some palette colour (both low for an image that is not our screenshot).
    """

    clean: bool
    gain: float
    sky: float
    matched: float


_SKY = np.array(palette.SKY, np.float32)
_PACKED = np.array([r | g << 8 | b << 16 | 255 << 24 for _, (r, g, b) in CLASSES], np.uint32)  # exact RGBA, as words


def measure(img: np.ndarray, step: int = 6) -> Photometry:
    """Sample every ``step``-th pixel and measure cleanliness, gain, sky and palette fit."""
    sample = np.ascontiguousarray(img[::step, ::step]).reshape(-1, 3)
    c = codes(sample)
    cls = np.take(TABLE, c)
    packed = cv2.cvtColor(sample.reshape(1, -1, 3), cv2.COLOR_RGB2RGBA).view("<u4").reshape(-1)
    exact = _PACKED[cls] == packed  # an exact colour is its class's
    if len(sample) and exact.mean() > 0.998:
        return Photometry(True, 1.0, float((exact & (cls == SKY)).mean()), 1.0)
    coarse = (sample[:, 0] >> 4).astype(np.int32) << 8 | (sample[:, 1] >> 4).astype(np.int32) << 4 | sample[:, 2] >> 4
    mode = np.bincount(coarse, minlength=4096).argmax()
    centre = np.array([(mode >> 8) & 15, (mode >> 4) & 15, mode & 15], np.float32) * 16 + 7.5
    px = sample.astype(np.float32)
    off = px - centre
    near = px[np.einsum("nc,nc->n", off, off) < 30.0**2]
    gain = 1.0
    if len(near):
        m = near.mean(0)
        ok = m < 250  # a channel pushed to 255 tells nothing about the gain
        ratios = m[ok] / _SKY[ok]
        if ok.any() and ratios.max() - ratios.min() < 0.08 and 0.6 < ratios.mean() < 1.4:
            gain = float(ratios.mean())
    if abs(gain - 1.0) > 0.01:
        c = codes(np.clip(px / gain + 0.5, 0, 255).astype(np.uint8))
    near_palette = DISTANCE[c] < 30
    return Photometry(False, gain, float((near_palette & (TABLE[c] == SKY)).mean()), float(near_palette.mean()))


def normalise(img: np.ndarray, gain: float) -> np.ndarray:
    """Undo a brightness factor ``gain`` (no copy when it is 1)."""
    if abs(gain - 1.0) <= 0.01:
        return img
    return cv2.convertScaleAbs(img, alpha=1.0 / gain)
