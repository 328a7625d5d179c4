"""arena play AGENT: an agent plays a running game server through the socket.

AGENT is one of ours (Angry Birds: naive, angryber1, angryber2 against arena serve birds;
Ms. Pac-Man: rl-pacman, mcts against arena serve pacman) or your own Angry Birds agent,
path/to/bot.py[:ClassName] or package.module:ClassName (docs/your-bot.md). A line per
shot (game) is printed, then a summary; AngryBER and RL-PacMan start from the models
that ship unless --model names another.

  arena play naive --port 2004 --levels 1-21 --seed 3
  arena play ./examples/my_bot.py --levels 1-2
  arena play rl-pacman --port 2005 --games 3"""

from __future__ import annotations

import argparse

from arena.agents import AGENTS, resolve
from arena.bots.play import RETRIES, TEAM, play, summary
from arena.cli.options import add_command, add_seed, level_numbers
from arena.cli.pacman_agents import add_mcts_options, cmd_play_mcts
from arena.cli.rl_pacman import cmd_play as cmd_play_rl_pacman
from arena.errors import UsageError

PACMAN_AGENTS = {"rl-pacman": cmd_play_rl_pacman, "mcts": cmd_play_mcts}
PORTS = {"birds": 2004, "pacman": 2005}


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = add_command(subparsers, "play", "an agent (ours, or your own file) plays a running game server", __doc__)
    p.add_argument("agent", metavar="AGENT",
                   help=f"{', '.join([*sorted(AGENTS), *PACMAN_AGENTS])}, or path/to/bot.py[:Class] or module:Class")
    p.add_argument("--host", default="127.0.0.1", help="the game server's host")
    p.add_argument("--port", type=int, help="the game server's port (default: 2004 for Angry Birds, 2005 for Ms. Pac-Man)")
    p.add_argument("--team", type=int, default=TEAM, help="the team id the agent gives (the sample agent's)")
    p.add_argument("--model", metavar="FILE", help="the learned model a learning agent starts from (default: the shipped one)")
    add_seed(p, "the agent's random seed")
    birds = p.add_argument_group("Angry Birds")
    birds.add_argument("--levels", type=level_numbers, metavar="LIST",
                       help='levels to play, e.g. "1-21", "3" or "1,4,7-9" (default: all the server has)')
    birds.add_argument("--retries", type=int, default=RETRIES, metavar="N", help="restarts of a lost level before moving on")
    birds.add_argument("--save", metavar="FILE", help="save what a learning agent learned while playing")
    pacman = p.add_argument_group("Ms. Pac-Man")
    pacman.add_argument("--games", type=int, default=1, help="games to play")
    pacman.add_argument("--maze", type=int, default=1, help="1-based maze of the server's cycle each game starts on")
    pacman.add_argument("--realtime", action="store_true", help="the server runs in real time (its --realtime)")
    add_mcts_options(pacman, iterations=0)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Play until the levels (games) are done or the round is over; print the summary."""
    if args.agent in PACMAN_AGENTS:
        args.port = args.port or PORTS["pacman"]
        return PACMAN_AGENTS[args.agent](args)
    spec = resolve(args.agent)
    agent = spec.make(args.seed, args.model)
    if args.save and not callable(getattr(agent, "save", None)):
        raise UsageError(f"--save: the {spec.name} agent learns nothing (it has no save method)")
    results = play(agent, args.host, args.port or PORTS[spec.game], args.team, args.levels, retries=args.retries)
    print(summary(results))
    if args.save:
        agent.save(args.save)
        print(f"learned state saved to {args.save}")
    return 0
