"""``arena train rl-pacman``, ``arena eval rl-pacman`` and ``arena play rl-pacman`` (issue 12).

    arena train rl-pacman [--maze pink] [--episodes-phase1 1000] [--episodes-phase2 800] [--seed S] -o qtable.npz
    arena eval rl-pacman [--model FILE] [--episodes 100] [--games 50] [--markdown OUT] [--csv OUT]
                         [--agent rl-pacman|mcts|ensemble] [--iterations 50] [--ensemble FILE]
    arena play rl-pacman [--port 2005] [--model FILE] [--games 1] [--maze 1] [--realtime]

Training and evaluation run the engine in this process (arena/pacman/episodes.py); play goes
through the socket to a running ``arena serve pacman`` (bots/pacman/play.py). Without
``--model`` the Q-table that ships with the package is used.
"""

from __future__ import annotations

import argparse
import csv
import statistics
import sys
import time
from pathlib import Path

from arena.cli.options import add_command, add_seed
from arena.cli.pacman_agents import AGENTS, add_mcts_options
from arena.sim.pacman import load_maze, resolve_maze

EVAL_MAZES = ("pink", "light-blue", "orange")


def _agent(model: str | None, seed: int):
    from arena.bots.pacman.agent import RLPacman, shipped_model

    return RLPacman.load(model or shipped_model(), seed=seed)


def cmd_train(args: argparse.Namespace) -> int:
    from arena.pacman.episodes import train
    from arena.bots.pacman.agent import RLPacman, RLPacmanConfig

    maze = load_maze(resolve_maze(args.maze))
    config = RLPacmanConfig(alpha=args.alpha, gamma=args.gamma, lam=args.lam, epsilon=args.epsilon)
    agent = RLPacman(config, seed=args.seed, learning=True)
    out = Path(args.out)
    print(f"training rl-pacman on {maze.name}: {args.episodes_phase1} episodes without ghosts, "
          f"{args.episodes_phase2} with -> {out}")
    t0 = time.perf_counter()

    def progress(phase: int, k: int, n: int, episodes) -> None:
        if k % 20 and k != n:
            return
        last = episodes[-100:]
        bar = "#" * (20 * k // n) + "." * (20 - 20 * k // n)
        print(f"\rphase {phase} [{bar}] {k}/{n}  last {len(last)}: steps {statistics.fmean(e.steps for e in last):.0f}"
              f", completion {100 * statistics.fmean(e.completion for e in last):.0f}%, "
              f"wins {100 * statistics.fmean(e.won for e in last):.0f}%  ({time.perf_counter() - t0:.0f} s)",
              end="\n" if k == n else "", file=sys.stderr, flush=True)

    train(agent, maze, args.episodes_phase1, args.episodes_phase2, args.seed, progress)
    agent.save(out)
    wall = time.perf_counter() - t0
    print(f"{agent.episodes} episodes in {wall:.1f} s ({agent.episodes / max(wall, 1e-9):.1f} episodes/s) -> {out}")
    return 0


def cmd_eval(args: argparse.Namespace) -> int:
    from arena.cli.pacman_agents import agent_factory
    from arena.pacman.episodes import FULL_GAME_TICKS, csv_rows, markdown, table_6_3, table_6_4
    from arena.sim.pacman import bundled_mazes

    base = _agent(args.model, args.seed)
    mazes = bundled_mazes()
    names = [m.name for m in mazes]
    rows = [names.index(n) for n in EVAL_MAZES]
    agent_for = agent_factory(args, base)

    t0 = time.perf_counter()
    t63 = table_6_3(agent_for, [mazes[i] for i in rows], args.episodes, args.seed) if args.episodes else []
    t64 = table_6_4(agent_for, mazes, rows, args.games, args.seed, args.max_ticks or FULL_GAME_TICKS) if args.games else []
    text = markdown(t63, t64)
    print(text, end="")
    print(f"({args.agent} {time.perf_counter() - t0:.1f} s)", file=sys.stderr)
    if args.agent == "ensemble":
        ens = agent_for()
        print("ensemble lives per tactic: " + ", ".join(
            f"{n} {c} (mean {s / max(c, 1):.2f})" for n, c, s in zip(ens.tactics, ens.counts, ens.sums)),
            file=sys.stderr)
        if args.save_ensemble:
            ens.save(args.save_ensemble)
    if args.markdown:
        Path(args.markdown).write_text(text)
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            csv.writer(f).writerows(csv_rows(t63, t64))
    return 0


def cmd_play(args: argparse.Namespace) -> int:
    from arena.bots.pacman.play import play_games

    agent = _agent(args.model, args.seed)
    results = play_games(agent, args.host, args.port, args.games, args.team, args.maze, args.realtime,
                         log=lambda line: print(line, flush=True))
    report_games(results, args.realtime)
    return 0


def report_games(results, realtime: bool) -> None:
    """The games' scores and the decision times (median, p99; late decisions in real time)."""
    times = sorted(t for r in results for t in r.decision_ms)
    if times:
        p99 = times[min(len(times) - 1, int(0.99 * len(times)))]
        print(f"{len(results)} games, average score {statistics.fmean(r.score for r in results):.0f}, "
              f"max {max(r.score for r in results)}; decision {statistics.median(times):.2f} ms median, "
              f"{p99:.2f} ms p99" + (f", {sum(r.late for r in results)} late" if realtime else ""))


def add_train_parser(train_sub: argparse._SubParsersAction) -> None:
    t = add_command(train_sub, "rl-pacman", "RL-PacMan's two training phases on the engine (Sec. 6.4)")
    t.add_argument("--maze", default="pink", help="maze file or bundled maze (default pink)")
    t.add_argument("--episodes-phase1", type=int, default=1000, metavar="N", help="without ghosts (default 1000)")
    t.add_argument("--episodes-phase2", type=int, default=800, metavar="M", help="with ghosts (default 800)")
    t.add_argument("--alpha", type=float, default=0.01, help="the step size alpha")
    t.add_argument("--gamma", type=float, default=0.99, help="the discount gamma")
    t.add_argument("--lam", type=float, default=0.8, help="trace decay lambda")
    t.add_argument("--epsilon", type=float, default=0.0, help="epsilon-greedy exploration (default 0)")
    add_seed(t)
    t.add_argument("-o", "--out", required=True, metavar="FILE", help="the Q-table file (.npz) to write")
    t.set_defaults(run=cmd_train)


def add_eval_parser(e_sub: argparse._SubParsersAction) -> None:
    r = add_command(e_sub, "rl-pacman", "Tables 6.3 and 6.4 on pink, light blue and orange")
    r.add_argument("--model", metavar="FILE", help="Q-table file (default: the one that ships)")
    r.add_argument("--episodes", type=int, default=100, help="single-life episodes per maze (Table 6.3)")
    r.add_argument("--games", type=int, default=50, help="full games per maze (Table 6.4)")
    r.add_argument("--max-ticks", type=int, metavar="N",
                   help="end a full game after N ticks (default 100,000: a strong agent's game can last for ever)")
    add_seed(r)
    r.add_argument("--markdown", metavar="OUT", help="write the tables as Markdown")
    r.add_argument("--csv", metavar="OUT", help="write the tables as CSV")
    r.add_argument("--agent", choices=AGENTS, default="rl-pacman",
                   help="rl-pacman (default), mcts (its target by tree search) or ensemble (tactics by UCB1)")
    add_mcts_options(r, iterations=50)
    r.add_argument("--ensemble", metavar="FILE", help="ensemble file (default: the one that ships)")
    r.add_argument("--save-ensemble", metavar="FILE", help="write the ensemble with what its bandit learned")
    r.set_defaults(run=cmd_eval)
