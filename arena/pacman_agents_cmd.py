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
                   help="MCTS: move to the chosen target (direct) or let RL-PacMan's table act on it")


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
    from arena.rl_pacman_figures import fig_6_5_curves, fig_6_5_image, fig_6_6_curves, fig_6_6_image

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
    from arena.pacman_agents import train_ensemble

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
    from arena.rl_pacman_cmd import report_games
    from arena.bots.pacman.agent import RLPacman, shipped_model
    from arena.bots.pacman.mcts import MCTSPacman
    from arena.bots.pacman.play import play_games

    table = RLPacman.load(args.model or shipped_model()).q if args.act == "table" else None
    agent = MCTSPacman(_mcts_config(args), args.seed, table)
    results = play_games(agent, args.host, args.port, args.games, args.team, args.maze, args.realtime,
                         log=lambda line: print(line, flush=True))
    report_games(results, args.realtime)
    return 0


def add_parsers(sub: argparse._SubParsersAction, train_sub: argparse._SubParsersAction,
                play_sub: argparse._SubParsersAction) -> None:
    from arena.bots.pacman.ensemble import DEFAULT_TACTICS
    from arena.bots.pacman.play import TEAM
    from arena.bots.pacman.state import TACTICS

    f = sub.add_parser("figure", help="draw a figure of the thesis")
    f_sub = f.add_subparsers(dest="agent", required=True, metavar="AGENT")
    r = f_sub.add_parser("rl-pacman", help="Fig. 6.5 (learning without ghosts) or 6.6 (with ghosts) as a PNG")
    r.add_argument("figure", choices=("fig6.5", "fig6.6"))
    r.add_argument("-o", "--out", required=True, metavar="PNG")
    r.add_argument("--maze", default="pink")
    r.add_argument("--runs", type=int, help="runs averaged (default 20 for fig6.5, 1 for fig6.6)")
    r.add_argument("--episodes", type=int, help="episodes plotted (default 500 for fig6.5, phase 2's 800 for fig6.6)")
    r.add_argument("--episodes-phase1", type=int, default=1000, help="fig6.6: phase-1 episodes before (default 1000)")
    r.add_argument("--seed", type=int, default=0)
    r.set_defaults(run=cmd_figure)

    t = train_sub.add_parser("rl-pacman-ensemble", help="one RL-PacMan table per tactic, for the tactic ensemble")
    t.add_argument("--tactics", nargs="+", choices=tuple(TACTICS), default=list(DEFAULT_TACTICS))
    t.add_argument("--maze", default="pink")
    t.add_argument("--episodes-phase1", type=int, default=1000, metavar="N")
    t.add_argument("--episodes-phase2", type=int, default=800, metavar="M")
    t.add_argument("--seed", type=int, default=0)
    t.add_argument("-o", "--out", required=True, metavar="FILE", help="the ensemble file (.npz) to write")
    t.set_defaults(run=cmd_train_ensemble)

    p = play_sub.add_parser("mcts", help="MCTS (s5's target by tree search) plays a Ms. Pac-Man server")
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=2005)
    p.add_argument("--team", type=int, default=TEAM)
    p.add_argument("--games", type=int, default=1)
    p.add_argument("--maze", type=int, default=1, help="1-based maze of the server's cycle each game starts on")
    p.add_argument("--realtime", action="store_true", help="the server runs in real time (--realtime)")
    p.add_argument("--model", metavar="FILE", help="RL-PacMan's Q-table for --act table (default: the shipped one)")
    p.add_argument("--seed", type=int, default=0)
    add_mcts_options(p, iterations=0)
    p.set_defaults(run=cmd_play_mcts)


__all__ = ["AGENTS", "add_mcts_options", "add_parsers", "agent_factory"]
