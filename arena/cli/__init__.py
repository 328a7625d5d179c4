"""The arena command line: argparse only, one module per command.

Every command module has ``add_parser(subparsers)``, which adds its parser and sets
``run(args) -> int`` (the exit status) and, where the command keeps work on disk,
``kept(args) -> str``: what an interrupted run has kept and how to resume it (``args.line``
is the command as typed, to be run again). :func:`main` turns our errors into one line on
stderr (exit 1; 2 for a usage error) and Ctrl-C or SIGTERM into a clean stop (exit 130):
both raise KeyboardInterrupt in the command, whose ``finally`` blocks stop its servers and
workers and write what is finished (docs/tournaments-and-replays.md, "Stopping").
"""

# ruff: noqa: E402 (the BLAS threads are set before numpy is first imported)
from __future__ import annotations

import os

# The matrices here are small (AngryBER's 150 x 150, vision's): one BLAS thread a process,
# so that play, training and benchmark processes do not contend on a small machine.
for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")

import argparse
import shlex
import signal
import sys
import threading

# Loading the commands takes a moment (numpy, matplotlib, the vision tables): Ctrl-C then
# ends the command line quietly, before any command has started.
try:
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
except KeyboardInterrupt:  # nothing has started: leave at once, whatever a half-imported module left behind
    sys.stderr.write("\narena: interrupted while starting; nothing was kept\n")
    sys.stderr.flush()
    os._exit(130)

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
    words = sys.argv[1:] if argv is None else argv
    args = parser.parse_args(words)
    args.line = shlex.join(["arena", *words])
    try:
        with _terminate_as_interrupt():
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


class _terminate_as_interrupt:
    """SIGTERM raises KeyboardInterrupt while the command runs, as Ctrl-C does, so that a
    stopped command cleans up the same way (forked workers reset it: arena.jobs)."""

    def __enter__(self) -> None:
        self.main = threading.current_thread() is threading.main_thread()  # signals are the main thread's
        if self.main:
            self.before = signal.signal(signal.SIGTERM, _interrupt)

    def __exit__(self, *exc: object) -> None:
        if self.main:
            signal.signal(signal.SIGTERM, self.before)


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt
