"""``arena angryber basis`` and ``arena train``: AngryBER's basis functions and its training
(``arena angryber explain`` is :mod:`arena.explain_cmd`).

``arena angryber basis`` samples node features from many scenes of our levels (each level
at rest and after a few random shots, seen through our vision exactly as the agent sees
them), clusters them (Sec. 7.3.4: agglomerative, standardised Euclidean distance) and
writes one basis file per variant, M = 150 functions each.

``arena train angryber2 --levels episode-1 episode-2 --passes 10 -o model.npz`` runs the
thesis' training procedure (Sec. 7.4): complete passes over the levels, staying on a
level until it is won (up to ``--retries`` restarts), the agent learning online after
every shot, against a server of our own in this process. The model is saved after every
pass, so a killed training keeps every finished pass.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from arena import explain_cmd
from arena.bots.angryber.features import VARIANTS

SHOTS_PER_LEVEL = 3  # random shots after the scene at rest, for the basis sample
SAMPLE_SEEDS = 4  # passes over the levels, each with its own random shots
BASIS_SIZE = 150  # M (Sec. 7.3.4)
TRAIN_RETRIES = 10  # restarts of a lost level before training moves on


def basis_path(variant: str, folder: Path | None = None) -> Path:
    """Where the basis of ``variant`` lives (default: the package's models folder)."""
    from arena.bots.angryber.agent import shipped_model

    return (folder or shipped_model(variant).parent) / f"{variant}-basis.npz"


def sample_features(paths: list[Path], seeds: int = SAMPLE_SEEDS, shots: int = SHOTS_PER_LEVEL) -> np.ndarray:
    """Every tree node's (x1, x2, x3, x4) in the scenes our vision sees of ``paths``: each
    level at rest, then after each of ``shots`` random full-drag shots (release angle
    uniform in 5..70 degrees), for ``seeds`` seeds."""
    from arena.bots.angryber.features import features
    from arena.bots.angryber.tree import build_tree
    from arena.sim.birds import PLAYING, Shot, World, load_any
    from arena.sim.birds.render import screenshot
    from arena.vision import segment

    rows = []
    for seed in range(seeds):
        rng = np.random.default_rng(seed)
        for path in paths:
            world = World(load_any(path), seed=seed)
            for k in range(shots + 1):
                if seed == 0 or k > 0:  # the scene at rest once
                    rows.append(features(build_tree(segment(screenshot(world)).objects)))
                if k == shots or world.state != PLAYING or not world.waiting:
                    break
                cam = world.camera
                theta, length = math.radians(rng.uniform(5, 70)), 10 * cam.sling_box[3]
                world.shoot(Shot(*cam.reference_point, round(-length * math.cos(theta)), round(length * math.sin(theta))))
    return np.concatenate(rows) if rows else np.zeros((0, 4))


def cmd_basis(args: argparse.Namespace) -> int:
    from arena.files import level_paths
    from arena.bots.angryber.basis import GaussianBasis
    from arena.bots.angryber.features import variant_features

    paths = level_paths(args.levels)
    t0 = time.perf_counter()
    X = sample_features(paths, args.seeds, args.shots)
    print(f"{len(X)} node feature vectors from {len(paths)} levels x {args.seeds} seeds "
          f"({time.perf_counter() - t0:.1f} s)")
    out = Path(args.out) if args.out else None
    if out:
        out.mkdir(parents=True, exist_ok=True)
    for variant in VARIANTS:
        basis = GaussianBasis.fit(variant_features(X, variant), args.size)
        path = basis_path(variant, out)
        basis.save(path)
        print(f"{variant}: {basis.M} basis functions over {basis.D} features -> {path}")
    return 0


def cmd_train(args: argparse.Namespace) -> int:
    from arena.files import level_paths
    from arena.local import local_birds_server
    from arena.bots.angryber.agent import AngryBER
    from arena.bots.angryber.basis import GaussianBasis
    from arena.bots.play import play

    paths = level_paths(args.levels)
    if args.model:
        agent = AngryBER.load(args.model, seed=args.seed)
        if agent.name != args.variant:
            raise ValueError(f"--model {args.model} is an {agent.name} model, not {args.variant}")
    else:
        agent = AngryBER.untrained(args.variant, GaussianBasis.load(args.basis or basis_path(args.variant)), args.seed)
    out = Path(args.out)
    print(f"training {args.variant} on {len(paths)} levels, {args.passes} passes, up to {args.retries} restarts "
          f"a level -> {out}")
    with local_birds_server(paths, seed=args.seed) as (host, port):
        for k in range(1, args.passes + 1):
            t0 = time.perf_counter()

            def progress(line: str) -> None:  # "level N attempt A ...": a bar of the levels reached
                if line.startswith("level "):
                    n = int(line.split()[1])
                    bar = "#" * n + "." * (len(paths) - n)
                    print(f"\rpass {k}/{args.passes} [{bar}] {line[:60]:60}", end="", file=sys.stderr, flush=True)

            results = play(agent, host, port, retries=args.retries, log=progress)
            agent.save(out)
            won = sum(r.won for r in results)
            shots = sum(r.shots for r in results)
            print(f"\rpass {k}/{args.passes}: won {won}/{len(results)} levels, {shots} shots, "
                  f"total {sum(r.best_score for r in results)}, {agent.ensemble.N} plays learned "
                  f"({time.perf_counter() - t0:.0f} s)", flush=True)
    return 0


def add_parsers(sub: argparse._SubParsersAction) -> argparse._SubParsersAction:
    """Register ``arena angryber basis``, ``arena angryber explain`` and ``arena train``; returns
    ``train``'s agent subcommands (other agents add theirs)."""
    ab = sub.add_parser("angryber", help="AngryBER's basis functions and decisions")
    ab_sub = ab.add_subparsers(dest="angryber_command", required=True, metavar="COMMAND")
    b = ab_sub.add_parser("basis", help="cluster node features of our levels into the basis functions (Sec. 7.3.4)")
    b.add_argument("--levels", nargs="+", default=["tutorial", "episode-1", "episode-2"], metavar="PACK_OR_LEVEL")
    b.add_argument("--seeds", type=int, default=SAMPLE_SEEDS, help=f"passes with random shots (default {SAMPLE_SEEDS})")
    b.add_argument("--shots", type=int, default=SHOTS_PER_LEVEL, help="random shots a level and pass")
    b.add_argument("--size", type=int, default=BASIS_SIZE, help=f"M, the number of basis functions ({BASIS_SIZE})")
    b.add_argument("-o", "--out", metavar="DIR", help="folder for the basis files (default: the package's)")
    b.set_defaults(run=cmd_basis)
    explain_cmd.add_parser(ab_sub)

    t = sub.add_parser("train", help="train an agent: angryber1/angryber2 (Sec. 7.4), rl-pacman (Sec. 6.4)")
    train_sub = t.add_subparsers(dest="variant", required=True, metavar="AGENT")
    for variant in sorted(VARIANTS):
        v = train_sub.add_parser(variant, help=f"train {variant} through the socket, the thesis' procedure (Sec. 7.4)")
        v.add_argument("--levels", nargs="+", default=["episode-1", "episode-2"], metavar="PACK_OR_LEVEL")
        v.add_argument("--passes", type=int, default=10)
        v.add_argument("--retries", type=int, default=TRAIN_RETRIES, help="restarts of a lost level before moving on")
        v.add_argument("--model", metavar="FILE", help="go on from this model instead of an untrained one")
        v.add_argument("--basis", metavar="FILE", help="basis file of an untrained model (default: the package's)")
        v.add_argument("--seed", type=int, default=0)
        v.add_argument("-o", "--out", required=True, metavar="FILE", help="where the model is saved after every pass")
        v.set_defaults(run=cmd_train)
    return train_sub
