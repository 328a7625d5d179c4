"""arena play AGENT: an agent plays a running game server through the socket.

AGENT is one of ours (Angry Birds: naive, angryber1, angryber2 against arena serve birds;
Ms. Pac-Man: rl-pacman, mcts, ensemble against arena serve pacman) or your own agent,
path/to/bot.py[:ClassName] or package.module:ClassName (docs/your-bot.md). A line per
shot (game) is printed, then a summary; AngryBER, RL-PacMan and the ensemble start from
the models that ship unless --model names another. Before a Ms. Pac-Man game that takes
minutes (MCTS, or a real-time server) a line says how long; a bar on stderr shows its ticks
(in Angry Birds, the levels done).

  arena play naive --port 2004 --levels 1-21 --seed 3
  arena play ./examples/my_bot.py --levels 1-2
  arena play rl-pacman --port 2005 --games 3"""

from __future__ import annotations

import argparse
from typing import Any

from tqdm import tqdm

from arena.agents import AGENTS, resolve
from arena.bots.pacman import play as pacman_play
from arena.bots.pacman.ensemble import TacticEnsemble
from arena.bots.pacman.mcts import MCTSPacman
from arena.bots.play import RETRIES, TEAM, play, summary
from arena.cli.options import add_command, add_search_options, add_seed, level_numbers, port_number, search_options
from arena.errors import UsageError
from arena.progress import Tally, progress, say
from arena.server import pacman_protocol

PORTS = {"birds": 2004, "pacman": 2005}
SEARCHED = 0.74  # of MCTS's ticks, those with a ghost near, which it searches (docs/pacman.md, section 9)
MEASURED_TICKS = (6_000, 51_000)  # the shortest and the longest MCTS game measured (docs/pacman.md, section 9)
ITERATION_MS = 3.9 / 50  # MCTS at 50 iterations a move: 3.9 ms median (docs/benchmarks.md)
ENSEMBLE_TICK_MS = 3.1  # the ensemble's playouts spread over its ticks, on average (docs/pacman.md, section 9)


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    ours = "\n".join(f"  {name:<10} {spec.about}" for name, spec in AGENTS.items())
    description = f"{__doc__}\n\nOur agents:\n{ours}"
    p = add_command(subparsers, "play", "an agent (ours, or your own file) plays a running game server", description)
    p.add_argument("agent", metavar="AGENT", help=f"{', '.join(AGENTS)}, or path/to/bot.py[:Class] or module:Class")
    p.add_argument("--host", default="127.0.0.1", help="the game server's host")
    p.add_argument(
        "--port", type=port_number, help="the game server's port (default: 2004 for Angry Birds, 2005 for Ms. Pac-Man)"
    )
    p.add_argument("--team", type=int, default=TEAM, help="the team id the agent gives (the sample agent's)")
    p.add_argument(
        "--model", metavar="FILE", help="the learned model a learning agent starts from (default: the shipped one)"
    )
    add_seed(p, "the agent's random seed")
    birds = p.add_argument_group("Angry Birds")
    birds.add_argument(
        "--levels",
        type=level_numbers,
        metavar="LIST",
        help='levels to play, e.g. "1-21", "3" or "1,4,7-9" (default: all the server has)',
    )
    birds.add_argument(
        "--retries", type=int, default=RETRIES, metavar="N", help="restarts of a lost level before moving on"
    )
    birds.add_argument("--save", metavar="FILE", help="save what a learning agent learned while playing")
    pacman = p.add_argument_group("Ms. Pac-Man")
    pacman.add_argument("--games", type=int, default=1, help="games to play")
    pacman.add_argument("--maze", type=int, default=1, help="1-based maze of the server's cycle each game starts on")
    pacman.add_argument("--realtime", action="store_true", help="the server runs in real time (its --realtime)")
    pacman.add_argument(
        "--max-ticks",
        type=int,
        default=pacman_play.MAX_TICKS,
        metavar="N",
        help="end a game after N ticks (a game otherwise lasts until the last life is lost)",
    )
    add_search_options(pacman, iterations=0)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Play until the levels (games) are done or the round is over; print the summary."""
    spec = resolve(args.agent)
    agent = spec.make(args.seed, args.model, **search_options(args))
    if args.save and not callable(getattr(agent, "save", None)):
        raise UsageError(f"--save: the {spec.name} agent learns nothing (it has no save method)")
    port = args.port or PORTS[spec.game]
    if spec.game == "pacman":
        line = pace(agent, args.realtime, args.max_ticks)
        if line:
            print(line, flush=True)
        bars: dict[int, tqdm] = {}

        def moved(k: int, result: pacman_play.GameResult) -> None:  # a bar a game, over its ticks
            if k not in bars:
                for done in bars.values():
                    done.close()
                bars[k] = progress(args.max_ticks, f"game {k + 1}/{args.games}", "tick")
            bar = bars[k]
            bar.set_postfix_str(f"level {result.level + 1}, score {result.score}", refresh=False)
            bar.update(result.ticks - bar.n)

        try:
            results = pacman_play.play_games(
                agent,
                args.host,
                port,
                args.games,
                args.team,
                args.maze,
                args.realtime,
                args.max_ticks,
                log=say,
                on_move=moved,
            )
        finally:
            for bar in bars.values():
                bar.close()
        print(pacman_play.summary(results, args.realtime))
    else:
        with Tally("levels", "level") as tell:
            levels = play(agent, args.host, port, args.team, args.levels, retries=args.retries, log=say, progress=tell)
        print(summary(levels))
    if args.save:
        agent.save(args.save)
        print(f"learned state saved to {args.save}")
    return 0


def _minutes(seconds: float) -> str:
    return f"{seconds / 60:.0f} minutes" if seconds >= 90 else f"{seconds:.0f} s"


def pace(agent: Any, realtime: bool, cap: int = pacman_play.MAX_TICKS) -> str | None:
    """The line said before a long game: how an agent's ticks take their time and how long a
    game then takes (a game lasts until the last life is lost, at most ``cap`` ticks). In
    real time every tick is a tile step at the Essex pace, 160 ms, whatever the agent; in
    lock-step only MCTS and the ensemble's bandit per move take long, on the ticks with a
    ghost near. None for a quick game."""
    if realtime:
        tick = pacman_protocol.TICK_SECONDS
        return (
            f"the server steps a tile every {pacman_protocol.TICK_MS} ms (the Essex pace): a game of 10,000 ticks "
            f"takes about {_minutes(10_000 * tick)}, at most {_minutes(tick * cap)} (the {cap:,}-tick cap)"
        )
    if isinstance(agent, TacticEnsemble) and agent.selection == "move":
        typical, top = (ticks * ENSEMBLE_TICK_MS / 1000 for ticks in (20_000, cap))
        return (
            f"the ensemble plays its members out where they disagree near a ghost ({ENSEMBLE_TICK_MS:g} ms a tick "
            f"on average): a game of 20,000 ticks takes about {_minutes(typical)}, at most {_minutes(top)} "
            f"(the {cap:,}-tick cap)"
        )
    if not isinstance(agent, MCTSPacman):
        return None
    cfg = agent.config
    search_ms = cfg.iterations * ITERATION_MS if cfg.iterations else cfg.budget_ms
    how = (
        f"searches {cfg.iterations} iterations (about {search_ms:.0f} ms)"
        if cfg.iterations
        else f"decides in {cfg.budget_ms:g} ms"
    )
    lo, hi, top = (ticks * SEARCHED * search_ms / 1000 for ticks in (*MEASURED_TICKS, cap))
    return (
        f"MCTS {how} on each tick with a ghost near, about 3 in 4: a game takes about {_minutes(lo)} to "
        f"{_minutes(hi)} (its games lasted {MEASURED_TICKS[0]:,} to {MEASURED_TICKS[1]:,} ticks), at most "
        f"{_minutes(top)} (the {cap:,}-tick cap)"
    )
