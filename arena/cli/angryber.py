"""arena angryber basis|explain: AngryBER's basis functions (Sec. 7.3.4) and one decision
explained (Table 7.1, Fig. 7.7)."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from arena.birds.explain import DEFAULT_VARIANT, describe, draw, explain, load_agent
from arena.birds.training import BASIS_SIZE, SAMPLE_SEEDS, SHOTS_PER_LEVEL, fit_bases, sample_features, training_levels
from arena.bots.angryber.features import VARIANTS
from arena.cli.options import add_command, add_generated, add_subcommands
from arena.files import read_image, write_png
from arena.vision import segment

EXPLAIN = """arena angryber explain SCREENSHOT: what AngryBER sees and decides in one screenshot.

Prints the scene tree like the thesis' Table 7.1 (node, level, type, x1..x4) with, per
node, whether it is feasible and by which trajectory (low, high; "egg" for the white
bird's drop), the plays n of its regressor, the regressor's predicted score (mean),
predictive standard deviation and UCB value (Eq. 7.3.10), the chosen node marked; then
the sling bird, N (total plays) and the shot the agent would send (drag, tap).

--draw OUT.png writes the screenshot with the tree over it, like the thesis' Fig. 7.7.
--json prints the same facts as one JSON object (an unplayed regressor's UCB is null).
Exit status: 0, or 2 when the screenshot has no sling (nothing to decide)."""


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    ab = add_command(subparsers, "angryber", "AngryBER's basis functions and decisions", __doc__)
    sub = add_subcommands(ab, "angryber_command")
    b = add_command(sub, "basis", "cluster node features of our levels into the basis functions (Sec. 7.3.4)")
    b.add_argument(
        "--levels",
        nargs="+",
        default=["tutorial", "episode-1", "episode-2"],
        metavar="PACK_OR_LEVEL",
        help="the levels whose scenes are sampled: packs, folders, files, or generated:A-B (the levels of seeds A..B)",
    )
    add_generated(b, "generated/ in -o DIR")
    b.add_argument("--seeds", type=int, default=SAMPLE_SEEDS, help="passes with random shots")
    b.add_argument("--shots", type=int, default=SHOTS_PER_LEVEL, help="random shots a level and pass")
    b.add_argument("--size", type=int, default=BASIS_SIZE, help="M, the number of basis functions")
    b.add_argument("-o", "--out", metavar="DIR", help="folder for the basis files (default: the package's)")
    b.set_defaults(run=run_basis)
    _add_explain(sub)


def run_basis(args: argparse.Namespace) -> int:
    folder = Path(args.generated_dir or Path(args.out or ".") / "generated")
    paths = training_levels(args.levels, folder, args.difficulty)
    t0 = time.perf_counter()
    X = sample_features(paths, args.seeds, args.shots)
    print(
        f"{len(X)} node feature vectors from {len(paths)} levels x {args.seeds} seeds "
        f"({time.perf_counter() - t0:.1f} s)"
    )
    for variant, basis, path in fit_bases(X, args.size, Path(args.out) if args.out else None):
        print(f"{variant}: {basis.M} basis functions over {basis.D} features -> {path}")
    return 0


def _add_explain(sub: argparse._SubParsersAction) -> None:
    p = add_command(sub, "explain", "AngryBER's scene tree, feasibility and UCB for a screenshot (Table 7.1)", EXPLAIN)
    p.add_argument("image", metavar="SCREENSHOT", help="a screenshot (PNG, ...), normally 840 x 480")
    p.add_argument("--model", metavar="FILE", help="a learned model (default: the shipped one of --variant)")
    p.add_argument(
        "--variant", choices=sorted(VARIANTS), help=f"the agent (default: the model's, else {DEFAULT_VARIANT})"
    )
    p.add_argument("--draw", metavar="OUT.png", help="write the screenshot with the tree and the chosen path drawn")
    p.add_argument("--json", action="store_true", help="print the facts as one JSON object")
    p.set_defaults(run=run_explain)


def run_explain(args: argparse.Namespace) -> int:
    if not Path(args.image).is_file():
        raise OSError(f"no such screenshot: {args.image}")
    frame = read_image(args.image)
    agent, origin = load_agent(args.model, args.variant)
    scene = segment(frame)
    d, facts = explain(agent, scene, frame)
    if args.json:
        print(json.dumps({"image": str(args.image), "model": origin, **facts}))
    else:
        print(describe(facts, origin))
    if args.draw:
        shot = facts["shot"]
        release = (
            d.targets[d.chosen].release
            if d.chosen is not None
            else agent.planner.release(scene.sling, *shot["drag"])
            if shot
            else None
        )
        write_png(args.draw, draw(frame, scene, d, release, shot["aim"] if shot else None, agent.planner))
        if not args.json:
            print(f"wrote {args.draw}")
    return 0 if scene.sling is not None else 2
