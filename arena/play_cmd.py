"""``arena play AGENT``: an agent plays a running Angry Birds server through the socket.

    arena play naive --port 2004 --levels 1-21 --seed 3

prints a line per shot and a summary table (bots/play.py does the playing). AGENTS maps
each agent's name to a factory ``(seed, model) -> Agent``; AngryBER starts from the
model that ships with the package unless ``--model`` names another.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

from arena.bots.agent import Agent

Factory = Callable[[int, "str | None"], Agent]


def _naive(seed: int, model: str | None) -> Agent:
    from arena.bots.naive import NaiveAgent

    if model is not None:
        raise ValueError("--model: the naive agent learns nothing and reads no model file")
    return NaiveAgent(seed=seed)


def _angryber(variant: str) -> Factory:
    def make(seed: int, model: str | None) -> Agent:
        from arena.bots.angryber.agent import AngryBER, shipped_model

        agent = AngryBER.load(model or shipped_model(variant), seed=seed)
        if agent.name != variant:
            raise ValueError(f"--model {model}: an {agent.name} model, not {variant}")
        return agent

    return make


AGENTS: dict[str, Factory] = {"naive": _naive, "angryber1": _angryber("angryber1"),
                                     "angryber2": _angryber("angryber2")}


def parse_levels(text: str) -> list[int]:
    """Level numbers from "1-21", "3" or "1,4,7-9" (1-based, in order, no duplicates)."""
    out: list[int] = []
    for part in text.split(","):
        part = part.strip()
        lo, sep, hi = part.partition("-")
        try:
            first, last = int(lo), int(hi) if sep else int(lo)
        except ValueError:
            raise ValueError(f"{text!r}: {part!r} is not a level number or a range like 7-9") from None
        if first < 1 or last < first:
            raise ValueError(f"{text!r}: {part!r} is not a range of levels from 1 up")
        out += [n for n in range(first, last + 1) if n not in out]
    return out


def _levels_arg(text: str) -> list[int]:
    try:
        return parse_levels(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def add_parser(subparsers: argparse._SubParsersAction) -> argparse._SubParsersAction:
    """Register ``play`` with one subcommand per Angry Birds agent; returns them for other games' agents."""
    from arena.bots.play import RETRIES, TEAM

    p = subparsers.add_parser("play", help="an agent plays a running game server (Angry Birds: naive, angryber1, "
                                           "angryber2; Ms. Pac-Man: rl-pacman)")
    agents = p.add_subparsers(dest="agent", required=True, metavar="AGENT")
    for name in sorted(AGENTS):
        a = agents.add_parser(name, help=f"{name} plays a running Angry Birds server (arena serve birds)")
        a.add_argument("--host", default="127.0.0.1")
        a.add_argument("--port", type=int, default=2004)
        a.add_argument("--team", type=int, default=TEAM, help=f"team id (default {TEAM}, the sample agent's)")
        a.add_argument("--model", metavar="FILE", help="the learned model a learning agent starts from")
        a.add_argument("--levels", type=_levels_arg, metavar="LIST",
                       help='levels to play, e.g. "1-21", "3" or "1,4,7-9" (default: all the server has)')
        a.add_argument("--seed", type=int, default=0, help="the agent's random seed")
        a.add_argument("--retries", type=int, default=RETRIES, metavar="N",
                       help=f"restarts of a lost level before moving on (default {RETRIES})")
        a.add_argument("--save", metavar="FILE", help="save what a learning agent learned while playing")
        a.set_defaults(run=run)
    return agents


def run(args: argparse.Namespace) -> int:
    """Play until the levels are done or the round is over; print the summary."""
    from arena.bots.play import play, summary

    agent = AGENTS[args.agent](args.seed, args.model)
    if args.save and not hasattr(agent, "save"):
        raise ValueError(f"--save: the {args.agent} agent learns nothing")
    results = play(agent, args.host, args.port, args.team, args.levels, retries=args.retries)
    print(summary(results))
    if args.save:
        agent.save(args.save)
        print(f"learned state saved to {args.save}")
    return 0
