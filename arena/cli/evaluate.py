"""arena eval rl-pacman: the thesis' Tables 6.3 (single-life episodes) and 6.4 (full games)
on pink, light blue and orange, for RL-PacMan or the agents beyond the thesis (--agent
mcts, ensemble)."""

from __future__ import annotations

import argparse

from arena.cli.options import add_command, add_subcommands
from arena.cli.rl_pacman import add_eval_parser


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    e = add_command(subparsers, "eval", "evaluate an agent with the thesis' tables", __doc__)
    add_eval_parser(add_subcommands(e, "evaluated", "AGENT"))
