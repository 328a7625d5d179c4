"""How exactly the simulator flies the 2014 planner's parabola (issue 10, part 1), and how
far each planner's aim lands from its target.

1. Release angles 2..80 degrees in 0.25-degree steps, at full drag (10 sling heights, as
   original agents drag) and at half drag (0.2 s): the largest vertical distance (px)
   between the simulated path, up to its first contact, and the 2014 parabola
   (``tests/sim/model.py``, the step tables written out from docs/vision.md, section 6). Median,
   90th percentile and worst over the sweep, and how many angles exceed 1 px and 5 px.
2. Random targets within reach on an open level: the vertical miss (px) at the
   target's x of the bird shot with the 2014 planner's own release point
   (``TrajectoryPlanner(original=True)``) and with ours.

    python benchmarks/planner_deviation.py [--targets 300] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from arena.bots.planner import TrajectoryPlanner
from arena.sim.birds import Shot, World
from arena.sim.birds.camera import Camera
from arena.vision.scene import Sling

# the 2014 parabola (docs/vision.md, section 6) as tests/sim/model.py writes it out, independently of the code
sys.path.append(str(Path(__file__).resolve().parents[1]))
from tests.sim.test_flight import SWEEP, deviation, drag_at, open_level  # noqa: E402


def sweep(half: bool) -> dict:
    level = open_level(21.0)
    cam = Camera.of(level)
    s, ref, h = cam.scale, cam.reference_point, cam.sling_box[3]
    length = 0.2 * s if half else 10 * h
    dev = np.array([deviation(World(level), Shot(ref[0], ref[1], *drag_at(t, length)), s, ref)[0] for t in SWEEP])
    return {
        "drag": "half" if half else "full",
        "median_px": float(np.median(dev)),
        "p90_px": float(np.percentile(dev, 90)),
        "max_px": float(dev.max()),
        "worst_deg": float(math.degrees(SWEEP[int(dev.argmax())])),
        "over_1px": int((dev > 1).sum()),
        "over_5px": int((dev > 5).sum()),
        "angles": len(dev),
    }


def miss_at(world: World, shot: Shot, tx: float) -> float:
    """Vertical distance (px) of the simulated path from the target's screen y at its x."""
    world.launch(shot)
    cam = world.camera
    while cam.to_screen(*world.trajectory[-1])[0] < tx and len(world.trajectory) < 2000:
        n = len(world.trajectory)
        world.step()
        if len(world.trajectory) == n:
            break
    pts = np.array([cam.to_screen(*p) for p in world.trajectory])
    return float(np.interp(tx, pts[:, 0], pts[:, 1]))


def aims(n: int) -> dict:
    level = open_level(21.0)
    cam = Camera.of(level)
    sling = Sling(cam.sling_box)
    rng = np.random.default_rng(0)
    out = {"original": [], "ours": []}
    while len(out["ours"]) < n:
        tx, ty = rng.uniform(cam.reference_point[0] + 60, 780), rng.uniform(60, 410)
        for name, planner in (("original", TrajectoryPlanner(original=True)), ("ours", TrajectoryPlanner())):
            releases = planner.release_points(sling, (tx, ty))
            if not releases:
                break
            out[name].append(abs(miss_at(World(level), Shot(*releases[0].shot(sling)), tx) - ty))
        out["original"] = out["original"][: len(out["ours"])]
    return {
        name: {
            "median_px": float(np.median(v)),
            "p90_px": float(np.percentile(v, 90)),
            "max_px": float(np.max(v)),
            "within_2px": float(np.mean(np.array(v) <= 2)),
        }
        for name, v in out.items()
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", type=int, default=300)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    result = {"sweep": [sweep(False), sweep(True)], "aim": aims(args.targets)}
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print("simulated path vs the 2014 parabola, release 2..80 deg in 0.25-deg steps")
    print(f"{'drag':5} {'median':>10} {'p90':>10} {'max':>10} {'worst at':>9} {'>1px':>5} {'>5px':>5}")
    for r in result["sweep"]:
        print(
            f"{r['drag']:5} {r['median_px']:10.3g} {r['p90_px']:10.3g} {r['max_px']:10.3g} "
            f"{r['worst_deg']:8.2f}d {r['over_1px']:5d} {r['over_5px']:5d}"
        )
    print(f"\nvertical miss at the target's x, {args.targets} random targets in reach (low release)")
    for name, r in result["aim"].items():
        print(
            f"{name:9} median {r['median_px']:.2f} px, p90 {r['p90_px']:.2f}, max {r['max_px']:.2f}, "
            f"within 2 px {r['within_2px']:.1%}"
        )


if __name__ == "__main__":
    main()
