"""``arena pacman render|play|validate`` and ``arena serve pacman`` (issue 6).

    arena pacman render MAZE -o out.png          a maze's first frame (224 x 248)
    arena pacman play --policy random -n 10      games with a simple agent, summary statistics
    arena pacman validate MAZE...                load and check mazes (ours or CS188 .lay)
    arena serve pacman [--port 2005] [--mazes ...] [--realtime] [--record DIR]
                       [--time-limit MIN] [--round R] [--teams FILE]

MAZE is a file or a bundled maze by name (pink, light-blue, orange, dark-blue) or number.
"""

from __future__ import annotations

import argparse
import json
import logging
import random
import statistics
import sys
import time
from pathlib import Path

from arena.round_options import add_round_options, round_settings
from arena.sim.pacman import MazeError, bundled_maze_paths, load_maze, resolve_maze
from arena.sim.pacman.ghosts import POLICIES


def _mazes(refs: list[str] | None) -> list[Path]:
    return [resolve_maze(r) for r in refs] if refs else bundled_maze_paths()


def cmd_render(args: argparse.Namespace) -> int:
    from arena.sim.pacman.engine import Game
    from arena.sim.pacman.render import Renderer, write_png

    try:
        maze = load_maze(resolve_maze(args.maze))
    except MazeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    write_png(args.output, Renderer(args.tile).render(Game(maze)))
    print(f"{args.output}: {maze.name} {maze.width * args.tile} x {maze.height * args.tile}")
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    from arena.sim.pacman.graph import graph

    failed = 0
    for ref in args.maze:
        try:
            m = load_maze(resolve_maze(ref))
        except MazeError as e:
            print(f"error: {e}", file=sys.stderr)
            failed += 1
            continue
        print(f"{m.source}: ok: {m.name} {m.width} x {m.height}, {len(m.pills)} pills + {len(m.power_pills)} "
              f"power pills at {sorted(m.power_pills)}, tunnel rows {m.tunnel_rows}, {len(m.ghost_homes)} ghosts, "
              f"{graph(m).junctions} junctions")
    return 1 if failed else 0


def cmd_play(args: argparse.Namespace) -> int:
    from arena.sim.pacman.engine import Game
    from arena.sim.pacman.graph import reverse

    try:
        mazes = [load_maze(p) for p in _mazes(args.mazes)]
    except MazeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    rng = random.Random(args.seed)
    scores, ticks, levels = [], [], []
    start = time.perf_counter()
    for k in range(args.episodes):
        game = Game(mazes, rules=args.rules, ghosts=args.ghosts, seed=args.seed + k)
        while not game.game_over and game.tick < args.max_ticks:
            if args.policy == "random":
                action = rng.randrange(4)
            else:  # "corridor": keep going, pick a random new way (not back) at junctions
                opts = game.graph.forward[game.pac][game.pac_dir]
                action = opts[rng.randrange(len(opts))] if reverse(game.pac_dir) not in opts else game.pac_dir
            game.step(action)
        scores.append(game.score)
        ticks.append(game.tick)
        levels.append(game.level)
    wall = time.perf_counter() - start
    summary = {
        "episodes": args.episodes, "policy": args.policy, "rules": args.rules, "ghosts": args.ghosts,
        "score_mean": round(statistics.fmean(scores), 1), "score_std": round(statistics.pstdev(scores), 1),
        "score_max": max(scores), "ticks_mean": round(statistics.fmean(ticks), 1),
        "levels_cleared_mean": round(statistics.fmean(levels), 3), "wall_seconds": round(wall, 3),
    }
    if args.json:
        print(json.dumps(summary))
    else:
        for key, value in summary.items():
            print(f"{key:>20}: {value}")
    return 0


def cmd_serve(args: argparse.Namespace) -> int:
    from arena.server.pacman import PacmanConfig, serve

    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s")
    try:
        config = PacmanConfig(mazes=_mazes(args.mazes), host=args.host, port=args.port, realtime=args.realtime,
                              record_dir=Path(args.record) if args.record else None, seed=args.seed,
                              rules=args.rules, ghosts=args.ghosts, **round_settings(args))
        serve(config)
    except MazeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


def _game_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--rules", choices=["thesis", "essex"], default="thesis", help="rules profile (docs/pacman.md)")
    p.add_argument("--ghosts", choices=list(POLICIES), default="thesis", help="ghost policy (sim/pacman/ghosts.py)")
    p.add_argument("--seed", type=int, default=0)


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``pacman`` (render, play, validate) on the ``arena`` command's subparsers."""
    pac = subparsers.add_parser("pacman", help="the tile-based Ms. Pac-Man simulator")
    sub = pac.add_subparsers(dest="pacman_command", required=True)
    r = sub.add_parser("render", help="a maze's first frame as PNG")
    r.add_argument("maze")
    r.add_argument("-o", "--output", default="pacman.png")
    r.add_argument("--tile", type=int, default=8, help="pixels per tile")
    r.set_defaults(run=cmd_render)
    v = sub.add_parser("validate", help="load and check mazes")
    v.add_argument("maze", nargs="+")
    v.set_defaults(run=cmd_validate)
    pl = sub.add_parser("play", help="play games with a simple agent and print summary statistics")
    pl.add_argument("--policy", choices=["random", "corridor"], default="random")
    pl.add_argument("-n", "--episodes", type=int, default=10)
    pl.add_argument("--mazes", nargs="+", help="maze files or names (default: the four bundled mazes)")
    pl.add_argument("--max-ticks", type=int, default=20_000)
    pl.add_argument("--json", action="store_true")
    _game_options(pl)
    pl.set_defaults(run=cmd_play)
    return pac


def add_serve_parser(serve_subparsers) -> argparse.ArgumentParser:
    """Register ``pacman`` under ``arena serve``."""
    s = serve_subparsers.add_parser("pacman", help="the Ms. Pac-Man server (AIBIRDS framing, port 2005)")
    s.add_argument("--host", default="127.0.0.1")
    s.add_argument("--port", type=int, default=2005)
    s.add_argument("--mazes", nargs="+", help="maze files or names (default: the four bundled mazes)")
    s.add_argument("--realtime", action="store_true", help="25 ticks per second with the latest move")
    s.add_argument("--record", metavar="DIR", help="one JSON-lines record per connection")
    add_round_options(s)
    _game_options(s)
    s.set_defaults(run=cmd_serve)
    return s
