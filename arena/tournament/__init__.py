"""Tournaments over level packs: the thesis' evaluation (Sec. 7.4, Tables 7.2-7.3).

``config`` says what is played, ``run`` plays it (resumably, on any worker pool),
``results`` keeps the folder, ``report`` summarises it (docs/tournaments-and-replays.md).
"""

from arena.tournament.config import FORMATS, LEVEL_MINUTES, Bot, TournamentConfig, parse_bots
from arena.tournament.report import Summary
from arena.tournament.results import finished_runs
from arena.tournament.run import run_tournament

__all__ = [
    "FORMATS",
    "LEVEL_MINUTES",
    "Bot",
    "Summary",
    "TournamentConfig",
    "finished_runs",
    "parse_bots",
    "run_tournament",
]
