"""Vision accuracy and speed against the simulator's ground truth (issue 5).

Screenshots: every level of every bundled pack at rest, then random shot sequences
(1-3 shots each, at rest after each shot, plus one frame with the bird in flight),
round-robin over the levels until there are at least ``--screens`` of them. Each is
segmented clean and under each perturbation of :mod:`vision.perturb`; detections are
matched to the ground truth per kind (greedy by IoU, a match needs IoU >= 0.7 on the
outlines: rotated rectangles, circles, triangles, hill polygons). Reported per type:
precision, recall and F1; for matched objects the material (blocks) and colour (birds)
accuracy, the shape accuracy and the angle error of rectangles; the sling scale error;
and the median time per screenshot with the OpenCV thread count. Each time is also given
as a ratio to a plain OpenCV pass over the same frame, timed right after it (grey, a
threshold, every contour: ``plain_pass``), so that runs on a busy machine compare.

Targets (issue 27): clean F1 >= 0.98 for every type and sling scale error <= 1 px; F1 >= 0.95
under each perturbation; on one core a clean screenshot in a median <= 2 ms (p95 <= 3 ms), a
perturbed one in a median <= 5 ms. Times on a shared machine move; the ratios hold better.

    python benchmarks/vision_accuracy.py [--screens 300] [--seed 0] [--threads 1] [--json OUT]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from arena.sim.birds import Level, Shot, World, bundled_levels, bundled_packs, load
from arena.sim.birds.geometry import validate
from arena.sim.birds.level import World as LevelWorld
from arena.sim.birds.objects import GameObject, terrain_objects
from arena.sim.birds.render import bird_radius_px, queue_layout, screenshot
from arena.sim.birds.shapes import BLOCKS
from arena.vision import segment
from arena.vision.perturb import PERTURBATIONS
from arena.vision.scene import Scene, Shape

IOU = 0.7
ZOOMS = (30.0, 24.0)  # px per world unit of the zoomed-out variants (the bundled levels are at 40)
TYPES = ("wood", "ice", "stone", "pig", "tnt", "bird", "hill")
KIND_OF = {
    "wood": "block",
    "ice": "block",
    "stone": "block",
    "pig": "pig",
    "tnt": "tnt",
    "bird": "bird",
    "hill": "hill",
}


@dataclass
class Thing:
    """One outline to match: kind (block/pig/tnt/bird/hill), type (material, bird colour),
    shape kind, polygon (screen px), long-side angle and its period for rectangles."""

    kind: str
    type: str
    shape: str
    poly: np.ndarray
    angle: float | None = None
    period: float = math.pi
    convex: bool = True
    box: tuple[float, float, float, float] = field(init=False)

    def __post_init__(self) -> None:
        self.poly = np.asarray(self.poly, np.float32)
        self.box = (*self.poly.min(0), *self.poly.max(0))


@dataclass
class Truth:
    name: str
    things: list[Thing]
    sling_box: tuple[int, int, int, int]
    scale: int


def circle(cx: float, cy: float, r: float, n: int = 48) -> np.ndarray:
    t = np.arange(n) * 2 * math.pi / n
    return np.stack([cx + r * np.cos(t), cy + r * np.sin(t)], 1)


def truth_of(world: World, name: str) -> Truth:
    """The ground truth of the world's current frame, in screen pixels."""
    cam, things = world.camera, []
    for o in world.objects():
        cx, cy = cam.to_screen(o.x, o.y)
        if not (0 <= cx < 840 and 0 <= cy < 480):
            continue
        if o.kind == "block":
            kind = BLOCKS[o.shape].kind
            if kind == "circle":
                things.append(Thing("block", o.type, "circle", circle(cx, cy, o.radius * cam.ppu)))
                continue
            poly = [cam.to_screen(x, y) for x, y in o.vertices]
            things.append(Thing("block", o.type, kind, poly, *_long_angle(o) if kind == "rect" else (None,)))
        elif o.kind == "pig":
            things.append(Thing("pig", "pig", "circle", circle(cx, cy, max(3.0, o.radius * cam.ppu))))
        elif o.kind == "tnt":
            things.append(Thing("tnt", "tnt", "rect", [cam.to_screen(x, y) for x, y in o.vertices], *_long_angle(o)))
        elif o.kind == "bird":
            things.append(Thing("bird", o.type, "circle", circle(cx, cy, bird_radius_px(o.type, cam.ppu))))
    for colour, cx, cy, r in queue_layout(world.level, world.waiting, cam):
        things.append(Thing("bird", colour, "circle", circle(cx, cy, r)))
    for t in terrain_objects(world.level):
        poly = [cam.to_screen(x, y) for x, y in t.vertices]
        things.append(Thing("hill", "hill", "poly", poly, convex=t.kind == "platform"))
    return Truth(name, things, cam.sling_box, cam.scale)


def _long_angle(o: GameObject) -> tuple[float, float]:
    """Angle of the long side (ccw, y up) and its period (pi/2 for squares)."""
    (x0, y0), (x1, y1), (x2, y2) = o.vertices[:3]
    a, b = math.hypot(x1 - x0, y1 - y0), math.hypot(x2 - x1, y2 - y1)
    period = math.pi / 2 if abs(a - b) < 1e-6 else math.pi
    ux, uy = (x1 - x0, y1 - y0) if a >= b else (x2 - x1, y2 - y1)
    return math.atan2(uy, ux) % period, period


def detected(scene: Scene) -> list[Thing]:
    out = []
    for o in (*scene.objects, *scene.birds, *scene.hills):
        kind = o.kind
        typ = o.material or o.colour or kind
        shape = o.shape.value if kind == "block" else ("rect" if kind == "tnt" else o.shape.value)
        if kind == "hill":
            shape = "poly"
        poly = np.array(o.outline(48), float)
        angle = o.angle if o.shape is Shape.RECT else None
        out.append(Thing(kind, typ, shape, poly, angle, convex=kind != "hill"))
    return out


def iou(a: Thing, b: Thing) -> float:
    ax0, ay0, ax1, ay1 = a.box
    bx0, by0, bx1, by1 = b.box
    if ax1 < bx0 or bx1 < ax0 or ay1 < by0 or by1 < ay0:
        return 0.0
    if a.convex and b.convex:
        pa, pb = _ccw(a.poly), _ccw(b.poly)
        inter, _ = cv2.intersectConvexConvex(pa, pb)
        union = abs(cv2.contourArea(pa)) + abs(cv2.contourArea(pb)) - inter
        return float(inter / union) if union > 0 else 0.0
    x0, y0 = math.floor(min(ax0, bx0)), math.floor(min(ay0, by0))
    w, h = math.ceil(max(ax1, bx1)) - x0 + 1, math.ceil(max(ay1, by1)) - y0 + 1
    k = 4  # 1/4-px raster
    ma, mb = np.zeros((h * k, w * k), np.uint8), np.zeros((h * k, w * k), np.uint8)
    cv2.fillPoly(ma, [np.round((a.poly - (x0, y0)) * k).astype(np.int32)], 1)
    cv2.fillPoly(mb, [np.round((b.poly - (x0, y0)) * k).astype(np.int32)], 1)
    union = np.count_nonzero(ma | mb)
    return float(np.count_nonzero(ma & mb) / union) if union else 0.0


def _ccw(p: np.ndarray) -> np.ndarray:
    return cv2.convexHull(p.astype(np.float32))


# --------------------------------------------------------------------------- screenshots


def random_shot(world: World, rng: np.random.Generator) -> Shot:
    rx, ry = world.camera.reference_point
    theta = math.radians(rng.uniform(8, 72))
    drag = 10 * world.camera.sling_box[3] if rng.random() < 0.7 else rng.uniform(0.5, 1.0) * 0.4 * world.camera.scale
    tap = int(rng.uniform(400, 1600)) if rng.random() < 0.6 else 0
    return Shot(rx, ry, -drag * math.cos(theta), drag * math.sin(theta), 0, tap)


def zoomed(level: Level, ppu: float) -> Level | None:
    """The level in a bigger (smaller ppu) world: same objects, the camera zoomed out."""
    w = level.world
    world = LevelWorld(840 / ppu, 480 / ppu, w.ground)
    if world.width < w.width or world.height < w.height:
        return None
    out = dataclasses.replace(level, world=world, name=f"{level.name} @{ppu:g}")
    validate(out)
    return out


def collect(screens: int, seed: int, zooms: tuple[float, ...] = ZOOMS) -> list[tuple[np.ndarray, Truth]]:
    """At least ``screens`` (screenshot, truth) pairs at the levels' own zoom, plus for
    every level and every zoom in ``zooms`` the level at rest and after one random shot;
    see the module doc."""
    rng = np.random.default_rng(seed)
    levels = [(f"{pack}/{path.stem}", load(path)) for pack in bundled_packs() for path in bundled_levels(pack)]
    out = []
    for name, level in levels:
        world = World(level, seed=0)
        out.append((screenshot(world), truth_of(world, f"{name}@rest")))
    round_ = 0
    while len(out) < screens:
        for name, level in levels:
            if len(out) >= screens:
                break
            out.extend(
                _sequence(
                    World(level, seed=int(rng.integers(1 << 30))), f"{name}#{round_}", int(rng.integers(1, 4)), rng
                )
            )
        round_ += 1
    for ppu in zooms:
        for name, level in levels:
            z = zoomed(level, ppu)
            if z is None:
                continue
            world = World(z, seed=0)
            out.append((screenshot(world), truth_of(world, f"{name}@rest/zoom{ppu:g}")))
            out.extend(
                (img, dataclasses.replace(t, name=t.name + f"/zoom{ppu:g}"))
                for img, t in _sequence(World(z, seed=int(rng.integers(1 << 30))), name, 1, rng, flight=False)
            )
    return out


def _sequence(
    world: World, name: str, shots: int, rng: np.random.Generator, flight: bool = True
) -> list[tuple[np.ndarray, Truth]]:
    """Screenshots after each of up to ``shots`` random shots (and one in flight)."""
    out = []
    for k in range(shots):
        if world.state != "PLAYING":
            break
        world.begin_shot(random_shot(world, rng))
        at = int(rng.integers(10, 50)) if k == 0 and flight else -1
        steps = 0
        while not world.advance():
            steps += 1
            if steps == at:
                out.append((screenshot(world), truth_of(world, f"{name}.{k}@flight")))
        out.append((screenshot(world), truth_of(world, f"{name}.{k}")))
    return out


# --------------------------------------------------------------------------- scoring


def plain_pass(frame: np.ndarray) -> int:
    """The time baseline: one grey conversion, one threshold and all contours of the frame."""
    grey = cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
    _, mask = cv2.threshold(grey, 128, 255, cv2.THRESH_BINARY)
    return len(cv2.findContours(mask, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_NONE)[0])


@dataclass
class Tally:
    tp: dict[str, int] = field(default_factory=lambda: dict.fromkeys(TYPES, 0))
    fp: dict[str, int] = field(default_factory=lambda: dict.fromkeys(TYPES, 0))
    fn: dict[str, int] = field(default_factory=lambda: dict.fromkeys(TYPES, 0))
    material: list[bool] = field(default_factory=list)
    colour: list[bool] = field(default_factory=list)
    shape: list[bool] = field(default_factory=list)
    angle: list[float] = field(default_factory=list)
    scale: list[float] = field(default_factory=list)
    no_sling: int = 0
    seconds: list[float] = field(default_factory=list)
    baseline: list[float] = field(default_factory=list)  # plain_pass on the same frames
    failures: list[str] = field(default_factory=list)


def _row(t: Thing) -> str:
    return t.type if t.kind == "block" else t.kind


def score(scene: Scene, truth: Truth, tally: Tally) -> None:
    det, gt = detected(scene), truth.things
    bad = []
    for kind in ("block", "pig", "tnt", "bird", "hill"):
        g = [t for t in gt if t.kind == kind]
        d = [t for t in det if t.kind == kind]
        pairs = sorted(((iou(a, b), i, j) for i, a in enumerate(g) for j, b in enumerate(d)), reverse=True)
        used_g, used_d = set(), set()
        for v, i, j in pairs:
            if v < IOU:
                break
            if i in used_g or j in used_d:
                continue
            used_g.add(i), used_d.add(j)
            a, b = g[i], d[j]
            if kind == "block":
                tally.material.append(a.type == b.type)
                tally.shape.append(a.shape == b.shape)
            if kind == "bird":
                tally.colour.append(a.type == b.type)
            if a.type == b.type or kind != "block":
                tally.tp[_row(a)] += 1
            else:
                tally.fn[_row(a)] += 1
                tally.fp[_row(b)] += 1
                bad.append(f"{a.type} seen as {b.type}")
            if a.angle is not None and b.angle is not None:
                e = (b.angle - a.angle) % a.period
                tally.angle.append(math.degrees(min(e, a.period - e)))
        for i, a in enumerate(g):
            if i not in used_g:
                tally.fn[_row(a)] += 1
                bad.append(f"missed {a.type} {a.shape} at {a.poly.mean(0).round().tolist()}")
        for j, b in enumerate(d):
            if j not in used_d:
                tally.fp[_row(b)] += 1
                bad.append(f"spurious {b.type} {b.shape} at {b.poly.mean(0).round().tolist()}")
    if scene.sling is None:
        tally.no_sling += 1
        bad.append("no sling")
    else:
        tally.scale.append(abs(scene.sling.scale - truth.scale))
    if bad:
        tally.failures.append(f"{truth.name}: " + "; ".join(bad[:4]))


def f1(tp: int, fp: int, fn: int) -> tuple[float, float, float]:
    p = tp / (tp + fp) if tp + fp else 1.0
    r = tp / (tp + fn) if tp + fn else 1.0
    return p, r, (2 * p * r / (p + r) if p + r else 0.0)


def run(screens: int, seed: int, threads: int, verbose: int, only: list[str] | None = None) -> dict:
    cv2.setNumThreads(threads)
    t0 = time.perf_counter()
    data = collect(screens, seed)
    made = time.perf_counter() - t0
    conditions = {"clean": lambda img, s: img, **PERTURBATIONS}
    if only:
        conditions = {k: v for k, v in conditions.items() if k in only}
    report: dict = {"screens": len(data), "threads": cv2.getNumThreads(), "conditions": {}}
    zoom_of = lambda t: t.name.split("/zoom")[1] if "/zoom" in t.name else "40"  # noqa: E731
    levels = len({t.name.split("#")[0].split("@")[0].split(".")[0] for _, t in data})
    zooms = sorted({zoom_of(t) for _, t in data}, key=float, reverse=True)
    native = [t for _, t in data if zoom_of(t) == "40"]
    print(
        f"vision accuracy: {len(native)} screenshots of the {levels} bundled levels at their own zoom (40 px/unit): "
        f"{sum('@rest' in t.name for t in native)} at rest, {sum(t.name.endswith('@flight') for t in native)} "
        f"with a bird in flight, the rest mid-game after 1-3 random shots; plus "
        + ", ".join(f"{sum(zoom_of(t) == z for _, t in data)} zoomed out to {z} px/unit" for z in zooms if z != "40")
        + f" (at rest and after a shot). Made in {made:.1f} s; IoU >= {IOU}; OpenCV {cv2.__version__}, "
        f"{cv2.getNumThreads()} thread(s). Tables: the bundled zoom; 'zoomed out' lines: beyond the targets."
    )
    for name, perturb in conditions.items():
        by_zoom = {z: Tally() for z in zooms}
        for k, (img, truth) in enumerate(data):
            frame = perturb(img, k)
            start = time.perf_counter()
            scene = segment(frame)
            t = by_zoom[zoom_of(truth)]
            t.seconds.append(time.perf_counter() - start)
            start = time.perf_counter()
            plain_pass(frame)
            t.baseline.append(time.perf_counter() - start)
            score(scene, truth, t)
        report["conditions"][name] = summarise(name, by_zoom["40"])
        report["conditions"][name]["zooms"] = {}
        for z, t in by_zoom.items():
            if z == "40":
                continue
            rows = {typ: f1(t.tp[typ], t.fp[typ], t.fn[typ])[2] for typ in TYPES}
            report["conditions"][name]["zooms"][z] = {"f1": rows, "sling_max": max(t.scale) if t.scale else None}
            print(
                f"{'':{len(name) + 3}} zoomed out to {z} px/unit ({len(t.seconds)} screenshots): F1 "
                + " ".join(f"{typ} {v:.3f}" for typ, v in rows.items())
                + f"; sling scale error max {max(t.scale) if t.scale else None} px"
            )
        for line in by_zoom["40"].failures[:verbose]:
            print("    ", line)
    return report


def summarise(name: str, t: Tally) -> dict:
    rows = {}
    print(f"\n[{name}]  {'type':6} {'truth':>6} {'found':>6} {'prec':>7} {'recall':>7} {'F1':>7}")
    for typ in TYPES:
        tp, fp, fn = t.tp[typ], t.fp[typ], t.fn[typ]
        p, r, f = f1(tp, fp, fn)
        rows[typ] = {"truth": tp + fn, "found": tp + fp, "precision": p, "recall": r, "f1": f}
        print(f"{'':{len(name) + 3}} {typ:6} {tp + fn:6d} {tp + fp:6d} {p:7.4f} {r:7.4f} {f:7.4f}")
    pct = lambda xs: 100 * sum(xs) / len(xs) if xs else float("nan")  # noqa: E731
    ang = sorted(t.angle)
    out = {
        "types": rows,
        "min_f1": min(r["f1"] for r in rows.values()),
        "material_accuracy": pct(t.material),
        "bird_colour_accuracy": pct(t.colour),
        "shape_accuracy": pct(t.shape),
        "angle_error_deg": {
            "median": statistics.median(ang) if ang else None,
            "p95": ang[int(0.95 * (len(ang) - 1))] if ang else None,
            "max": ang[-1] if ang else None,
        },
        "sling_scale_error_px": {
            "max": max(t.scale) if t.scale else None,
            "mean": statistics.fmean(t.scale) if t.scale else None,
            "missing": t.no_sling,
        },
        "ms_median": 1000 * statistics.median(t.seconds),
        "ms_p95": 1000 * sorted(t.seconds)[int(0.95 * (len(t.seconds) - 1))],
        "plain_ms_median": 1000 * statistics.median(t.baseline),
    }
    out["ratio_median"] = out["ms_median"] / out["plain_ms_median"]
    a = out["angle_error_deg"]
    s = out["sling_scale_error_px"]
    print(
        f"{'':{len(name) + 3}} min F1 {out['min_f1']:.4f}; material {out['material_accuracy']:.2f} %, "
        f"bird colour {out['bird_colour_accuracy']:.2f} %, shape {out['shape_accuracy']:.2f} %; "
        f"rectangle angle error median {a['median']:.2f} deg, p95 {a['p95']:.2f}, max {a['max']:.2f}; "
        f"sling scale error max {s['max']} px, mean {s['mean']:.3f} px, missing {s['missing']}; "
        f"time median {out['ms_median']:.2f} ms, p95 {out['ms_p95']:.2f} ms; "
        f"plain OpenCV pass median {out['plain_ms_median']:.3f} ms, ratio {out['ratio_median']:.1f}"
    )
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--screens", type=int, default=300, help="at least this many screenshots (default 300)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=1, help="OpenCV threads (default 1: the single-core figure)")
    ap.add_argument("--verbose", type=int, default=0, help="print up to this many failing screenshots per condition")
    ap.add_argument("--json", help="also write the report as JSON here")
    ap.add_argument(
        "--only",
        nargs="+",
        metavar="CONDITION",
        help="run only these conditions (clean, " + ", ".join(PERTURBATIONS) + ")",
    )
    args = ap.parse_args(argv)
    report = run(args.screens, args.seed, args.threads, args.verbose, args.only)
    c = report["conditions"]
    if set(c) != {"clean", *PERTURBATIONS}:
        return 0
    clean_ok = c["clean"]["min_f1"] >= 0.98 and (c["clean"]["sling_scale_error_px"]["max"] or 0) <= 1
    perturbed_ok = all(v["min_f1"] >= 0.95 for k, v in c.items() if k != "clean")
    fast = c["clean"]["ms_median"] <= 2.0 and c["clean"]["ms_p95"] <= 3.0
    fast_perturbed = all(v["ms_median"] <= 5.0 for k, v in c.items() if k != "clean")
    print(
        f"\ntargets (bundled zoom): clean F1 >= 0.98 and sling <= 1 px: {'met' if clean_ok else 'NOT met'}; "
        f"perturbed F1 >= 0.95: {'met' if perturbed_ok else 'NOT met'}; "
        f"clean median <= 2 ms, p95 <= 3 ms ({report['threads']} thread): {'met' if fast else 'NOT met'}; "
        f"perturbed median <= 5 ms: {'met' if fast_perturbed else 'NOT met'}"
    )
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    return 0 if clean_ok and perturbed_ok and fast and fast_perturbed else 1


if __name__ == "__main__":
    sys.exit(main())
