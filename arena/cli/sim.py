"""arena sim shot LEVEL --dx DX --dy DY: simulate one shot from the reference point and print
its outcome (score, pigs and birds left, what was destroyed, the trajectory with --json)."""

from __future__ import annotations

import argparse
import json
import time

from arena.cli.options import add_command, add_seed, add_subcommands
from arena.files import load_level
from arena.sim.birds import Shot, World


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = add_command(subparsers, "sim", "run the simulator directly", __doc__)
    sub = add_subcommands(p, "sim_command", "SIM_COMMAND")
    shot = add_command(sub, "shot", "simulate one shot from the reference point", __doc__)
    shot.add_argument("level", help="level file or PACK/NAME")
    shot.add_argument("--dx", type=int, required=True, help="drag in x, screenshot pixels (negative: pull left)")
    shot.add_argument("--dy", type=int, required=True, help="drag in y, screenshot pixels (positive: pull down)")
    shot.add_argument("--tap", type=int, default=0, help="tap time in ms after release (0: no tap)")
    add_seed(shot)
    shot.add_argument("--json", action="store_true", help="print one JSON object")
    shot.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    level = load_level(args.level)
    world = World(level, seed=args.seed)
    cam = world.camera
    fx, fy = cam.reference_point
    start = time.perf_counter()
    result = world.shoot(Shot(fx, fy, args.dx, args.dy, 0, args.tap))
    wall = time.perf_counter() - start
    x, y, w, h = cam.sling_box
    report = {
        "level": level.name,
        "score": result.score,
        "outcome": result.outcome,
        "pigs_left": result.pigs_left,
        "birds_left": result.birds_left,
        "destroyed": result.destroyed,
        "trajectory": [[round(px, 2), round(py, 2)] for px, py in result.trajectory],
        "sling": {"x": x, "y": y, "w": w, "h": h},
        "reference_point": [fx, fy],
        "sim_seconds": round(result.sim_seconds, 4),
        "wall_seconds": round(wall, 4),
    }
    if args.json:
        print(json.dumps(report))
    else:
        print(
            f"{level.name}: {result.outcome}, score {result.score}, {result.pigs_left} pig(s) and "
            f"{result.birds_left} bird(s) left, {len(result.destroyed)} destroyed; "
            f"{result.sim_seconds:.2f} s simulated in {wall * 1000:.0f} ms"
        )
    return 0
