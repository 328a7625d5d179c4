"""arena eval rl-pacman: the thesis' Tables 6.3 (single-life episodes) and 6.4 (full games)
on pink, light blue and orange, for RL-PacMan or the agents beyond the thesis (--agent
mcts, ensemble). The engine runs in this process (arena/pacman/episodes.py); a bar on
stderr counts each table's episodes (games)."""

from __future__ import annotations

import argparse
import csv
import statistics
import sys
import time
from pathlib import Path

from arena.agents import AGENTS
from arena.bots.pacman.ensemble import TacticEnsemble
from arena.bots.pacman.state import TACTICS
from arena.cli.options import add_command, add_search_options, add_seed, add_subcommands, search_options
from arena.errors import UsageError
from arena.pacman.episodes import FULL_GAME_TICKS, TimedAgent, csv_rows, markdown, table_6_3, table_6_4
from arena.progress import Tally
from arena.sim.pacman import MAZE_SETS, bundled_mazes

EVAL_MAZES = ("pink", "light-blue", "orange")
PACMAN_AGENTS = tuple(name for name, spec in AGENTS.items() if spec.game == "pacman")


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    e = add_command(subparsers, "eval", "evaluate an agent with the thesis' tables", __doc__)
    sub = add_subcommands(e, "evaluated", "AGENT")
    r = add_command(sub, "rl-pacman", "Tables 6.3 and 6.4 on pink, light blue and orange", __doc__)
    r.add_argument("--agent", choices=PACMAN_AGENTS, default="rl-pacman", help="the agent (docs/pacman.md)")
    r.add_argument("--model", metavar="FILE", help="RL-PacMan's Q-table (default: the one that ships)")
    r.add_argument("--ensemble", metavar="FILE", help="the ensemble file (default: the one that ships)")
    r.add_argument(
        "--members",
        nargs="+",
        choices=tuple(TACTICS),
        metavar="TACTIC",
        help="ensemble: play only these members of the file (one: that tactic's table alone)",
    )
    r.add_argument("--episodes", type=int, default=100, help="single-life episodes per maze (Table 6.3)")
    r.add_argument("--games", type=int, default=50, help="full games per maze (Table 6.4)")
    r.add_argument(
        "--max-ticks",
        type=int,
        default=FULL_GAME_TICKS,
        metavar="N",
        help="end a full game after N ticks (a strong agent's game can last for ever)",
    )
    r.add_argument(
        "--mazes", choices=tuple(MAZE_SETS), default="arcade", help="the maze set played (docs/pacman.md, section 5)"
    )
    add_seed(r)
    r.add_argument("--markdown", metavar="OUT", help="write the tables as Markdown")
    r.add_argument("--csv", metavar="OUT", help="write the tables as CSV")
    add_search_options(r, iterations=50)
    r.add_argument("--save-ensemble", metavar="FILE", help="write the ensemble with what its bandit learned")
    r.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    spec = AGENTS[args.agent]
    ms: list[float] = []  # every decision's time
    if args.agent == "ensemble" and args.model:
        raise UsageError("--model is RL-PacMan's Q-table; the ensemble's file is --ensemble FILE")
    if args.agent != "ensemble" and (args.ensemble or args.members):
        raise UsageError(f"--ensemble and --members are the ensemble's; --agent is {args.agent}")
    model = args.ensemble if args.agent == "ensemble" else args.model
    if args.agent == "ensemble":  # one ensemble for every row: its bandit goes on learning from row to row
        ensemble = spec.make(args.seed, model, **search_options(args))
        if args.members:
            members = [m for m in ensemble.members if m.tactic.name in args.members]
            ensemble = TacticEnsemble(members, selection=args.select, seed=args.seed)
        timed = TimedAgent(ensemble, ms)
        agent_for = lambda: timed  # noqa: E731
    else:  # a fresh agent for every row
        agent_for = lambda: TimedAgent(spec.make(args.seed, model, **search_options(args)), ms)  # noqa: E731
    mazes = bundled_mazes(args.mazes)
    names = [m.name for m in mazes]
    rows = [names.index(n) for n in EVAL_MAZES]
    t0 = time.perf_counter()
    t63, t64 = [], []
    if args.episodes:
        with Tally("Table 6.3", "episode") as tell:
            t63 = table_6_3(agent_for, [mazes[i] for i in rows], args.episodes, args.seed, tell)
    if args.games:
        with Tally("Table 6.4", "game") as tell:
            t64 = table_6_4(agent_for, mazes, rows, args.games, args.seed, args.max_ticks, tell)
    text = markdown(t63, t64, args.seed)
    print(text, end="")
    print(
        f"({args.agent} {time.perf_counter() - t0:.1f} s; {len(ms)} decisions: median "
        f"{statistics.median(ms) if ms else 0:.3f} ms, max {max(ms, default=0):.3f} ms)",
        file=sys.stderr,
    )
    if args.agent == "ensemble" and ensemble.selection == "life":
        print(
            "ensemble lives per tactic: "
            + ", ".join(
                f"{n} {c} (mean {s / max(c, 1):.2f})"
                for n, c, s in zip(ensemble.tactics, ensemble.counts, ensemble.sums)
            ),
            file=sys.stderr,
        )
    if args.agent == "ensemble" and ensemble.selection == "move":
        print(
            "ensemble moves where the members disagreed, followed per tactic: "
            + ", ".join(f"{n} {k}" for n, k in zip(ensemble.tactics, ensemble.followed)),
            file=sys.stderr,
        )
    if args.agent == "ensemble" and args.save_ensemble:
        ensemble.save(args.save_ensemble)
    if args.markdown:
        Path(args.markdown).write_text(text, encoding="utf-8")
    if args.csv:
        with open(args.csv, "w", newline="", encoding="utf-8") as f:
            csv.writer(f).writerows(csv_rows(t63, t64))
    return 0
