"""The arena command line: argparse only, one module per command.

Every command module has ``add_parser(subparsers)``, which adds its parser and sets
``run(args) -> int`` (the exit status) and, where the command keeps work on disk,
``kept(args) -> str``: what an interrupted run has kept and how to resume it. :func:`main`
turns our errors into one line on stderr (exit 1; 2 for a usage error) and Ctrl-C into a
clean stop (exit 130).
"""

# ruff: noqa: E402 (the BLAS threads are set before numpy is first imported)
from __future__ import annotations

import os

# The matrices here are small (AngryBER's 150 x 150, vision's): one BLAS thread a process,
# so that play, training and benchmark processes do not contend on a small machine.
for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")

import argparse
import sys

from arena.cli import (
    angryber,
    check_agent,
    demo,
    evaluate,
    figure,
    levels,
    pacman,
    play,
    render,
    replay,
    rl,
    serve,
    sim,
    tournament,
    train,
    vision,
)
from arena.cli.options import HelpFormatter
from arena.errors import UsageError

COMMANDS = (
    demo,
    play,
    tournament,
    replay,
    serve,
    check_agent,
    sim,
    render,
    levels,
    vision,
    angryber,
    train,
    pacman,
    evaluate,
    figure,
    rl,
)

DESCRIPTION = """A framework for game-AI competitions: Angry Birds and Ms. Pac-Man behind the AIBIRDS
protocol, their agents, tournaments, replays and the thesis' RL experiments.

  arena demo                                       naive and AngryBER2 play a few levels through the socket
  arena serve birds --port 2004                    the AIBIRDS-compatible game server
  arena play naive --port 2004                     an agent (ours, or ./my_bot.py) plays a running server
  arena tournament --bots naive,angryber2 --levels episode-1 --runs 30 -o out
  arena replay out/records/naive/0/episode-1/*.jsonl --verify

A level is a file (our JSON or Science Birds .xml) or a bundled level PACK/NAME, e.g.
tutorial/01-first-shot. Every command has --help; docs/ has the whole reference."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="arena", description=DESCRIPTION, formatter_class=HelpFormatter)
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except KeyboardInterrupt:
        kept = args.kept(args) if hasattr(args, "kept") else "nothing was kept"
        print(f"\narena {args.command}: interrupted; {kept}", file=sys.stderr)
        return 130
    except UsageError as e:
        print(f"{parser.prog} {args.command}: {e}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as e:  # ArenaError, and a bad level, maze, model or record file
        print(f"{parser.prog} {args.command}: {e}", file=sys.stderr)
        return 1
