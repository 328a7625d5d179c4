"""arena figure rl-pacman fig6.5|fig6.6: RL-PacMan's learning curves, the thesis' Figs. 6.5
(steps to clear the maze without ghosts, a line per lambda) and 6.6 (level completion and
wins with ghosts), as PNG, SVG or PDF (docs/pacman.md); a bar on stderr counts the episodes
(the full Fig. 6.5 is 30,000 episodes, about 50 minutes on one core)."""

from __future__ import annotations

import argparse
import time

from arena.charts import save
from arena.cli.options import add_command, add_seed, add_subcommands
from arena.pacman.figures import fig_6_5_curves, fig_6_5_figure, fig_6_6_curves, fig_6_6_figure
from arena.progress import Tally
from arena.sim.pacman import load_maze, resolve_maze


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    f = add_command(subparsers, "figure", "draw a figure of the thesis", __doc__)
    sub = add_subcommands(f, "agent", "AGENT")
    r = add_command(sub, "rl-pacman", "Fig. 6.5 (learning without ghosts) or 6.6 (with ghosts)", __doc__)
    r.add_argument("figure", choices=("fig6.5", "fig6.6"), help="the figure")
    r.add_argument("-o", "--out", required=True, metavar="FILE", help="the chart to write (.png, .svg or .pdf)")
    r.add_argument(
        "--maze",
        default="arcade:pink",
        help="maze file or bundled maze (default: the arcade's pink; arena:pink is our own, docs/pacman.md section 5)",
    )
    r.add_argument("--runs", type=int, help="runs averaged (default 20 for fig6.5, 1 for fig6.6)")
    r.add_argument("--episodes", type=int, help="episodes plotted (default 500 for fig6.5, phase 2's 800 for fig6.6)")
    r.add_argument("--episodes-phase1", type=int, default=1000, help="fig6.6: phase-1 episodes before")
    r.add_argument(
        "--epsilon-decay",
        type=float,
        default=0.995,
        help="fig6.5: epsilon (0.05) times this after every episode (default 0.995; 1: a constant epsilon)",
    )
    add_seed(r)
    r.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    maze = load_maze(resolve_maze(args.maze))
    t0 = time.perf_counter()
    if args.figure == "fig6.5":
        with Tally(args.figure, "episode") as tell:
            curves = fig_6_5_curves(
                maze,
                runs=args.runs or 20,
                episodes=args.episodes or 500,
                seed=args.seed,
                epsilon_decay=args.epsilon_decay,
                progress=tell,
            )
        chart = fig_6_5_figure(curves, maze.name, seed=args.seed)
        summary = ", ".join(f"{c.label}: {c.mean[0]:.0f} -> {c.mean[-10:].mean():.0f} steps" for c in curves)
    else:
        with Tally(args.figure, "episode") as tell:
            pair = fig_6_6_curves(
                maze,
                runs=args.runs or 1,
                episodes_phase1=args.episodes_phase1,
                episodes_phase2=args.episodes or 800,
                seed=args.seed,
                progress=tell,
            )
        chart = fig_6_6_figure(pair, maze.name, seed=args.seed)
        summary = ", ".join(f"{c.label} at the end {c.mean[-1]:.0f}%" for c in pair)
    path = save(chart, args.out)
    print(f"{args.figure}, seed {args.seed}: {summary} ({time.perf_counter() - t0:.0f} s) -> {path}")
    return 0
