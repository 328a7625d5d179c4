"""arena check-agent AGENT: play an Angry Birds agent (yours: path/to/bot.py[:Class] or
module:Class) for a few tutorial levels against a real server on a free port, and report
every breach of the agent contract in plain words: a wrong return type, an exception, a
decision slower than the competition allows, a shot outside the screenshot (docs/your-bot.md).
Exit status 0 when there is none, 1 otherwise."""

from __future__ import annotations

import argparse

from arena.check_agent import DECISION_SECONDS, LEVELS, check_agent
from arena.cli.options import add_command, add_seed


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = add_command(subparsers, "check-agent", "play an agent; report every breach of its contract", __doc__)
    p.add_argument("agent", metavar="AGENT", help="path/to/bot.py[:Class], package.module:Class, or one of ours")
    p.add_argument("--levels", default=LEVELS, metavar="PACK[:LEVELS]", help="the levels played")
    p.add_argument(
        "--decision-seconds", type=float, default=DECISION_SECONDS, metavar="S", help="the longest a decision may take"
    )
    p.add_argument("--model", metavar="FILE", help="a model file the agent's load() reads")
    add_seed(p, "the agent's and the server's seed")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    report = check_agent(args.agent, args.levels, args.seed, args.decision_seconds, args.model)
    print(report.text())
    return 0 if report.ok else 1
