"""arena demo: the naive agent and AngryBER2 play a few bundled levels through the socket,
each against a local AIBIRDS server of its own; prints the levels side by side and writes
a small tournament's files, a replay GIF and the game's HTML replay."""

from __future__ import annotations

import argparse
import shlex
from pathlib import Path

from arena.cli.options import add_command, add_seed
from arena.demo import LEVELS, QUICK_LEVELS, demo_folder, run_demo
from arena.tournament import finished_runs


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = add_command(subparsers, "demo", "the naive agent and AngryBER2 play a few levels through the socket", __doc__)
    p.add_argument("--levels", default=LEVELS, metavar="PACK[:LEVELS]", help="a pack and the levels to play")
    p.add_argument(
        "--out", metavar="DIR", help="where the results, records and GIF go (default: a new temporary folder)"
    )
    add_seed(p)
    p.add_argument("--quick", action="store_true", help=f"two tutorial levels ({QUICK_LEVELS}) and a coarser GIF")
    p.set_defaults(run=run, kept=kept)


def run(args: argparse.Namespace) -> int:
    if args.out is None:  # made here, so that an interrupted demo can say where it is
        args.out = str(demo_folder(None))
        args.line += f" --out {shlex.quote(args.out)}"
    return run_demo(args.levels, args.out, args.seed, args.quick)


def kept(args: argparse.Namespace) -> str:
    return finished_runs(Path(args.out), args.line) if args.out else "nothing was kept"
