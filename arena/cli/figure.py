"""arena figure rl-pacman fig6.5|fig6.6: RL-PacMan's learning curves, the thesis' Figs. 6.5
(steps to clear the maze without ghosts) and 6.6 (with ghosts)."""

from __future__ import annotations

import argparse

from arena.cli.options import add_command, add_subcommands
from arena.cli.pacman_agents import add_figure_parser


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    f = add_command(subparsers, "figure", "draw a figure of the thesis", __doc__)
    add_figure_parser(add_subcommands(f, "agent", "AGENT"))
