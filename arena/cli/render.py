"""arena render LEVEL -o OUT.png: a level's first screenshot (840 x 480), as an agent sees it."""

from __future__ import annotations

import argparse

from arena.cli.options import add_command
from arena.files import load_level, write_png
from arena.sim.birds import World
from arena.sim.birds.render import screenshot


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = add_command(subparsers, "render", "write a level's first screenshot as PNG", __doc__)
    p.add_argument("level", help="level file or PACK/NAME")
    p.add_argument("-o", "--output", required=True, help="PNG file to write")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    write_png(args.output, screenshot(World(load_level(args.level))))
    print(f"wrote {args.output}")
    return 0
