"""The options of a competition round, the same for ``arena serve birds`` and ``arena serve pacman``
(server/round.py has their semantics)."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_round_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--time-limit", type=float, default=0.0, metavar="MIN",
                        help="round time in minutes, fractions allowed (0: none); then every request gets 0xFF "
                             "and clients are dropped 3 minutes later")
    parser.add_argument("--round", type=int, default=1, choices=(1, 2, 3, 4),
                        help="the round the configure reply names: 1, 2 qualification, 3 group, 4 knock-out")
    parser.add_argument("--teams", metavar="FILE", help="accept only these team ids (one per line, '#' comments)")


def round_settings(args: argparse.Namespace) -> dict:
    """The server config's round fields from the parsed options."""
    return {"time_limit": args.time_limit, "round": args.round,
            "teams": read_teams(args.teams) if args.teams else None}


def read_teams(path: str) -> set[int]:
    """Team ids, one per line; '#' starts a comment."""
    teams = set()
    for number, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), 1):
        text = line.split("#", 1)[0].strip()
        if text:
            try:
                teams.add(int(text))
            except ValueError:
                raise OSError(f"{path}:{number}: not a team id: {text!r}") from None
    return teams
