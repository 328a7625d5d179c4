"""arena play AGENT: an agent plays a running game server through the socket.

AGENT is one of ours (Angry Birds: naive, angryber1, angryber2 against arena serve birds;
Ms. Pac-Man: rl-pacman, mcts, ensemble against arena serve pacman) or your own agent,
path/to/bot.py[:ClassName] or package.module:ClassName (docs/your-bot.md). A line per
shot (game) is printed, then a summary; AngryBER, RL-PacMan and the ensemble start from
the models that ship unless --model names another.

  arena play naive --port 2004 --levels 1-21 --seed 3
  arena play ./examples/my_bot.py --levels 1-2
  arena play rl-pacman --port 2005 --games 3"""

from __future__ import annotations

import argparse

from arena.agents import AGENTS, resolve
from arena.bots.pacman import play as pacman_play
from arena.bots.play import RETRIES, TEAM, play, summary
from arena.cli.options import add_command, add_mcts_options, add_seed, level_numbers, mcts_options, port_number
from arena.errors import UsageError

PORTS = {"birds": 2004, "pacman": 2005}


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
    add_mcts_options(pacman, iterations=0)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Play until the levels (games) are done or the round is over; print the summary."""
    spec = resolve(args.agent)
    agent = spec.make(args.seed, args.model, **mcts_options(args))
    if args.save and not callable(getattr(agent, "save", None)):
        raise UsageError(f"--save: the {spec.name} agent learns nothing (it has no save method)")
    port = args.port or PORTS[spec.game]
    if spec.game == "pacman":
        results = pacman_play.play_games(
            agent,
            args.host,
            port,
            args.games,
            args.team,
            args.maze,
            args.realtime,
            log=lambda line: print(line, flush=True),
        )
        print(pacman_play.summary(results, args.realtime))
    else:
        print(summary(play(agent, args.host, port, args.team, args.levels, retries=args.retries)))
    if args.save:
        agent.save(args.save)
        print(f"learned state saved to {args.save}")
    return 0
