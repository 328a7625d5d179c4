"""arena train AGENT: train one of our learning agents.

  angryber1, angryber2   the thesis' procedure (Sec. 7.4): passes over the levels through the
                         socket, the model saved after every pass (a killed training keeps
                         every finished pass; --model FILE goes on from it)
  rl-pacman              RL-PacMan's two training phases on the engine (Sec. 6.4)
  rl-pacman-ensemble     one RL-PacMan table per tactic, for the tactic ensemble"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from arena.birds.training import TRAIN_RETRIES, start_agent, train
from arena.bots.angryber.features import VARIANTS
from arena.cli.options import add_command, add_seed, add_subcommands
from arena.cli.pacman_agents import add_train_ensemble_parser
from arena.cli.rl_pacman import add_train_parser
from arena.files import level_paths


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    t = add_command(subparsers, "train", "train an agent: angryber1/angryber2 (Sec. 7.4), rl-pacman (Sec. 6.4)",
                    __doc__)
    agents = add_subcommands(t, "variant", "AGENT")
    for variant in sorted(VARIANTS):
        v = add_command(agents, variant, f"train {variant} through the socket, the thesis' procedure (Sec. 7.4)")
        v.add_argument("--levels", nargs="+", default=["episode-1", "episode-2"], metavar="PACK_OR_LEVEL",
                       help="the levels of every pass")
        v.add_argument("--passes", type=int, default=10, help="complete passes over the levels")
        v.add_argument("--retries", type=int, default=TRAIN_RETRIES, help="restarts of a lost level before moving on")
        v.add_argument("--model", metavar="FILE", help="go on from this model instead of an untrained one")
        v.add_argument("--basis", metavar="FILE", help="basis file of an untrained model (default: the package's)")
        add_seed(v)
        v.add_argument("-o", "--out", required=True, metavar="FILE", help="where the model is saved after every pass")
        v.set_defaults(run=run_angryber, kept=kept_angryber)
    add_train_parser(agents)
    add_train_ensemble_parser(agents)


def run_angryber(args: argparse.Namespace) -> int:
    paths = level_paths(args.levels)
    agent = start_agent(args.variant, args.seed, args.model, args.basis)
    out = Path(args.out)
    print(f"training {args.variant} on {len(paths)} levels, {args.passes} passes, up to {args.retries} restarts "
          f"a level -> {out}")
    t0 = time.perf_counter()

    def progress(k: int, line: str) -> None:  # "level N attempt A ...": a bar of the levels reached
        if line.startswith("level "):
            n = int(line.split()[1])
            bar = "#" * n + "." * (len(paths) - n)
            print(f"\rpass {k}/{args.passes} [{bar}] {line[:60]:60}", end="", file=sys.stderr, flush=True)

    for k, results in enumerate(train(agent, paths, args.passes, out, args.seed, args.retries, progress), 1):
        won = sum(r.won for r in results)
        shots = sum(r.shots for r in results)
        print(f"\rpass {k}/{args.passes}: won {won}/{len(results)} levels, {shots} shots, "
              f"total {sum(r.best_score for r in results)}, {agent.ensemble.N} plays learned "
              f"({time.perf_counter() - t0:.0f} s)", flush=True)
        t0 = time.perf_counter()
    return 0


def kept_angryber(args: argparse.Namespace) -> str:
    return (f"{args.out} holds the model of the last finished pass; go on from it with "
            f"arena train {args.variant} --model {args.out} -o {args.out}")
