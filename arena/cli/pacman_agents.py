"""Commands for the agents beyond the thesis and the learning-curve figures (issue 12).

    arena figure rl-pacman fig6.5 -o fig65.png [--runs 20] [--episodes 500] [--seed S]
    arena figure rl-pacman fig6.6 -o fig66.png [--runs 1] [--episodes-phase1 1000] [--episodes 800]
    arena train rl-pacman-ensemble [--tactics thesis survival greedy hunter] -o ensemble.npz
    arena play mcts [--port 2005] [--iterations N | --budget-ms 30] [--act direct|table] [--realtime]

``arena eval rl-pacman --agent mcts|ensemble`` (arena/rl_pacman_cmd.py) builds its
agents with :func:`agent_factory`.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from typing import TYPE_CHECKING, Callable

from arena.cli.options import add_command, add_seed
from arena.sim.pacman import load_maze, resolve_maze

if TYPE_CHECKING:
    from arena.bots.pacman.agent import RLPacman
    from arena.bots.pacman.contract import Agent

AGENTS = ("rl-pacman", "mcts", "ensemble")


def _mcts_config(args: argparse.Namespace):
    from arena.bots.pacman.mcts import MCTSConfig

    return MCTSConfig(iterations=args.iterations, budget_ms=args.budget_ms, act=args.act)


def add_mcts_options(p: argparse.ArgumentParser, iterations: int) -> None:
    p.add_argument("--iterations", type=int, default=iterations,
                   help=f"MCTS: iterations per move (default {iterations}; 0: the time budget instead)")
    p.add_argument("--budget-ms", type=float, default=30.0,
                   help="MCTS: time per move when --iterations is 0 (default 30: the Essex competition's 40 ms "
                        "tick less the state's trip through the socket)")
    p.add_argument("--act", choices=("direct", "table"), default="direct",
                   help="MCTS: move to the chosen target (direct) or let RL-PacMan's table act on it (default direct)")


def agent_factory(args: argparse.Namespace, table: RLPacman) -> Callable[[], Agent]:
    """``agent_for()`` for ``arena eval rl-pacman --agent NAME``: a fresh agent per table row
    (MCTS, RL-PacMan on ``table``'s Q-table); the one ensemble for every row, so that its
    bandit goes on learning from row to row."""
    from arena.bots.pacman.agent import RLPacman
    from arena.bots.pacman.mcts import MCTSPacman

    if args.agent == "mcts":
        config = _mcts_config(args)
        return lambda: MCTSPacman(config, args.seed, table.q)
    if args.agent == "ensemble":
        from arena.bots.pacman.ensemble import TacticEnsemble, shipped_ensemble

        ensemble = TacticEnsemble.load(args.ensemble or shipped_ensemble(), seed=args.seed)
        return lambda: ensemble
    return lambda: RLPacman(table.config, seed=args.seed, q=table.q)


def cmd_figure(args: argparse.Namespace) -> int:
    from arena.files import write_png
    from arena.pacman.figures import fig_6_5_curves, fig_6_5_image, fig_6_6_curves, fig_6_6_image

    maze = load_maze(resolve_maze(args.maze))
    t0 = time.perf_counter()
    if args.figure == "fig6.5":
        curves = fig_6_5_curves(maze, runs=args.runs or 20, episodes=args.episodes or 500, seed=args.seed)
        image = fig_6_5_image(curves, maze.name)
        summary = ", ".join(f"{c.label}: {c.mean[0]:.0f} -> {c.mean[-10:].mean():.0f} steps" for c in curves)
    else:
        curves = fig_6_6_curves(maze, runs=args.runs or 1, episodes_phase1=args.episodes_phase1,
                                episodes_phase2=args.episodes or 800, seed=args.seed)
        image = fig_6_6_image(curves, maze.name)
        summary = ", ".join(f"{c.label} at the end {c.mean[-1]:.0f}%" for c in curves)
    write_png(args.out, image)
    print(f"{args.figure}: {summary} ({time.perf_counter() - t0:.0f} s) -> {args.out}")
    return 0


def cmd_train_ensemble(args: argparse.Namespace) -> int:
    from arena.pacman.policies import train_ensemble

    maze = load_maze(resolve_maze(args.maze))
    t0 = time.perf_counter()

    def progress(name: str, phase: int, k: int, n: int, episodes) -> None:
        if k == n:
            last = episodes[-100:]
            print(f"{name} phase {phase}: {n} episodes, last {len(last)}: completion "
                  f"{100 * statistics.fmean(e.completion for e in last):.0f}%, wins "
                  f"{100 * statistics.fmean(e.won for e in last):.0f}% ({time.perf_counter() - t0:.0f} s)",
                  file=sys.stderr, flush=True)

    ensemble = train_ensemble(args.tactics, maze, args.episodes_phase1, args.episodes_phase2, args.seed, progress)
    ensemble.save(args.out)
    print(f"{len(args.tactics)} tactic tables ({', '.join(args.tactics)}) in {time.perf_counter() - t0:.0f} s "
          f"-> {args.out}")
    return 0


def cmd_play_mcts(args: argparse.Namespace) -> int:
    from arena.cli.rl_pacman import report_games
    from arena.bots.pacman.agent import RLPacman, shipped_model
    from arena.bots.pacman.mcts import MCTSPacman
    from arena.bots.pacman.play import play_games

    table = RLPacman.load(args.model or shipped_model()).q if args.act == "table" else None
    agent = MCTSPacman(_mcts_config(args), args.seed, table)
    results = play_games(agent, args.host, args.port, args.games, args.team, args.maze, args.realtime,
                         log=lambda line: print(line, flush=True))
    report_games(results, args.realtime)
    return 0


def add_figure_parser(sub: argparse._SubParsersAction) -> None:
    f = add_command(sub, "rl-pacman", "Fig. 6.5 (learning without ghosts) or 6.6 (with ghosts) as a PNG")
    f.add_argument("figure", choices=("fig6.5", "fig6.6"), help="the figure")
    f.add_argument("-o", "--out", required=True, metavar="PNG", help="the chart to write (.png, .svg or .pdf)")
    f.add_argument("--maze", default="pink", help="maze file or bundled maze")
    f.add_argument("--runs", type=int, help="runs averaged (default 20 for fig6.5, 1 for fig6.6)")
    f.add_argument("--episodes", type=int, help="episodes plotted (default 500 for fig6.5, phase 2's 800 for fig6.6)")
    f.add_argument("--episodes-phase1", type=int, default=1000, help="fig6.6: phase-1 episodes before")
    add_seed(f)
    f.set_defaults(run=cmd_figure)


def add_train_ensemble_parser(train_sub: argparse._SubParsersAction) -> None:
    from arena.bots.pacman.ensemble import DEFAULT_TACTICS
    from arena.bots.pacman.state import TACTICS

    t = add_command(train_sub, "rl-pacman-ensemble", "one RL-PacMan table per tactic, for the tactic ensemble")
    t.add_argument("--tactics", nargs="+", choices=tuple(TACTICS), default=list(DEFAULT_TACTICS),
                   help="the tactics, one table each")
    t.add_argument("--maze", default="pink", help="maze file or bundled maze")
    t.add_argument("--episodes-phase1", type=int, default=1000, metavar="N", help="episodes without ghosts")
    t.add_argument("--episodes-phase2", type=int, default=800, metavar="M", help="episodes with ghosts")
    add_seed(t)
    t.add_argument("-o", "--out", required=True, metavar="FILE", help="the ensemble file (.npz) to write")
    t.set_defaults(run=cmd_train_ensemble)


__all__ = ["AGENTS", "add_figure_parser", "add_mcts_options", "add_train_ensemble_parser", "agent_factory"]
