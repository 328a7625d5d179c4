"""arena pacman render|play|validate: the tile-based Ms. Pac-Man simulator.

  arena pacman render pink -o out.png          a maze's first frame (224 x 248)
  arena pacman play --policy random -n 10      games with a simple agent, summary statistics
  arena pacman validate pink arena:pink a.txt  load and check mazes (ours, CS188 .lay, Essex node files)
  arena pacman convert a.txt -o pink.txt       a maze of any format in ours

MAZE is a file (ours, a CS188 .lay layout, an Essex node file) or a bundled maze by name
(pink, light-blue, orange, dark-blue) or number: the arcade's mazes by default, our own
earlier set as arena:pink ... (docs/pacman.md, section 5). The server is arena serve pacman."""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from arena.bots.pacman.baselines import CorridorPacman, RandomPacman
from arena.cli.options import add_command, add_pacman_game_options, add_subcommands
from arena.pacman.episodes import GAMES, GameObserver, episode_seeds, run_episode
from arena.sim.pacman import MazeError, load_maze, resolve_maze, resolve_mazes
from arena.sim.pacman.engine import Game
from arena.sim.pacman.graph import graph
from arena.sim.pacman.render import Renderer, write_png


def cmd_render(args: argparse.Namespace) -> int:
    maze = load_maze(resolve_maze(args.maze))
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    write_png(args.output, Renderer(args.tile).render(Game(maze)))
    print(f"{args.output}: {maze.name} {maze.width * args.tile} x {maze.height * args.tile}")
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    failed = 0
    for ref in args.maze:
        try:
            m = load_maze(resolve_maze(ref))
        except MazeError as e:
            print(f"arena pacman validate: {e}", file=sys.stderr)
            failed += 1
            continue
        print(
            f"{m.source}: ok: {m.name} {m.width} x {m.height}, {len(m.pills)} pills + {len(m.power_pills)} "
            f"power pills at {sorted(m.power_pills)}, tunnel rows {m.tunnel_rows}, {len(m.ghost_homes)} ghosts, "
            f"{graph(m).junctions} junctions"
        )
    return 1 if failed else 0


def cmd_convert(args: argparse.Namespace) -> int:
    maze = load_maze(resolve_maze(args.maze))
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    Path(args.output).write_text(maze.to_text(), encoding="utf-8")
    print(f"{args.output}: {maze.name} {maze.width} x {maze.height}, {len(maze.pills)} pills")
    return 0


def cmd_play(args: argparse.Namespace) -> int:
    mazes = [load_maze(p) for p in resolve_mazes(args.mazes)]
    agent = (RandomPacman if args.policy == "random" else CorridorPacman)(args.seed)
    observer = GameObserver()
    scores, ticks, levels = [], [], []
    start = time.perf_counter()
    for game_seed in episode_seeds(args.seed, args.episodes, GAMES):
        game = Game(mazes, rules=args.rules, ghosts=args.ghosts, seed=game_seed)
        episode = run_episode(agent, game, one_level=False, max_ticks=args.max_ticks, observer=observer)
        scores.append(episode.score)
        ticks.append(episode.steps)
        levels.append(episode.level)
    wall = time.perf_counter() - start
    summary = {
        "episodes": args.episodes,
        "seed": args.seed,
        "policy": args.policy,
        "rules": args.rules,
        "ghosts": args.ghosts,
        "score_mean": round(statistics.fmean(scores), 1),
        "score_std": round(statistics.pstdev(scores), 1),
        "score_max": max(scores),
        "ticks_mean": round(statistics.fmean(ticks), 1),
        "levels_cleared_mean": round(statistics.fmean(levels), 3),
        "wall_seconds": round(wall, 3),
    }
    if args.json:
        print(json.dumps(summary))
    else:
        for key, value in summary.items():
            print(f"{key:>20}: {value}")
    return 0


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    pac = add_command(subparsers, "pacman", "the tile-based Ms. Pac-Man simulator: render, play, validate", __doc__)
    sub = add_subcommands(pac, "pacman_command")
    r = add_command(sub, "render", "a maze's first frame as PNG")
    r.add_argument("maze", help="a maze file or bundled maze (pink, light-blue, orange, dark-blue, 1-4, arena:pink)")
    r.add_argument("-o", "--output", default="pacman.png", help="the PNG to write")
    r.add_argument("--tile", type=int, default=8, help="pixels per tile")
    r.set_defaults(run=cmd_render)
    v = add_command(sub, "validate", "load and check mazes")
    v.add_argument("maze", nargs="+", help="maze files (ours, CS188 .lay, Essex node files) or bundled mazes")
    v.set_defaults(run=cmd_validate)
    c = add_command(sub, "convert", "write a maze of any format in ours")
    c.add_argument("maze", help="a maze file (ours, CS188 .lay, Essex node file) or bundled maze")
    c.add_argument("-o", "--output", required=True, help="the maze file to write")
    c.set_defaults(run=cmd_convert)
    pl = add_command(sub, "play", "play games with a simple agent and print summary statistics")
    pl.add_argument(
        "--policy",
        choices=["random", "corridor"],
        default="random",
        help="random moves, or along corridors with a random turn at junctions",
    )
    pl.add_argument("-n", "--episodes", type=int, default=10, help="games to play")
    pl.add_argument(
        "--mazes", nargs="+", help="maze files, names or a set (arcade, arena; default: the arcade's four mazes)"
    )
    pl.add_argument("--max-ticks", type=int, default=20_000, help="end a game after this many ticks")
    pl.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    add_pacman_game_options(pl)
    pl.set_defaults(run=cmd_play)
