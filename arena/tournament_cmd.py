"""``arena tournament``: bots against each other over level packs (arena/tournament.py plays,
arena/tournament_report.py summarises).

    arena tournament --bots naive,angryber1,angryber2 --levels episode-1,episode-2 --runs 30 -o out
    arena tournament --bots naive,java2014=cmd:"java -cp ... ab.demo.MainEntry -nasc {host} {team}" \\
        --levels episode-1 --runs 1 -o out

writes ``out/results.jsonl`` (a line per level played), ``out/records/<bot>/<run>/<pack>/``
(the server's records: ``arena replay`` any of them), ``out/summary.md`` and
``out/summary.csv`` (Table 7.2's layout and the ranking) and ``out/plots/*.png``; shows
a progress bar on stderr. Re-running the same command resumes it.
"""

from __future__ import annotations

import argparse
import sys
import time

from arena.tournament import LEVEL_MINUTES, TournamentConfig, parse_bots, run_tournament


class ProgressBar:
    """``[#####.....] 12/40 runs  1m05s, ETA 2m10s`` on a stream, redrawn in place."""

    def __init__(self, stream=sys.stderr, width: int = 30):
        self.stream, self.width = stream, width
        self.start: float | None = None
        self.first = 0

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if self.start is None:
            self.start, self.first = now, done  # runs already done (resumed) say nothing of the speed
        elapsed = now - self.start
        fresh = done - self.first
        eta = f"ETA {_clock(elapsed / fresh * (total - done))}" if fresh else "ETA -"
        filled = self.width * done // max(total, 1)
        print(f"\r[{'#' * filled}{'.' * (self.width - filled)}] {done}/{total} runs  {_clock(elapsed)}, {eta}  ",
              end="" if done < total else "\n", file=self.stream, flush=True)


def _clock(seconds: float) -> str:
    m, s = divmod(int(round(seconds)), 60)
    return f"{m}m{s:02d}s"


def add_parser(sub: argparse._SubParsersAction) -> None:
    t = sub.add_parser("tournament", help="bots against each other over level packs, resumable (Tables 7.2-7.3)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    t.add_argument("--bots", required=True, metavar="LIST",
                   help='naive, angryber1, angryber2, cmd:"COMMAND" or LABEL=cmd:"COMMAND", comma-separated '
                        "(COMMAND may use {host}, {port}, {team}; without {port} it gets port 2004)")
    t.add_argument("--levels", required=True, metavar="PACK[,PACK...]",
                   help="bundled packs, level folders or files; a pack may name its levels: episode-1:1-5")
    t.add_argument("--runs", type=int, default=30, help="runs of each bot on each pack (default 30)")
    t.add_argument("--workers", type=int, default=1, help="runs played at once (processes or Ray tasks)")
    t.add_argument("--backend", choices=("local", "ray"), default="local")
    t.add_argument("--ray-address", metavar="ADDR", help="an existing Ray cluster (default: a local Ray)")
    t.add_argument("--seed", type=int, default=0, help="the tournament's seed; each run's is drawn from it")
    t.add_argument("--time-per-level", type=float, default=LEVEL_MINUTES, metavar="MIN",
                   help=f"minutes of simulated play a level (default {LEVEL_MINUTES:g}, AIBIRDS')")
    t.add_argument("--shot-noise", type=float, default=0.0, metavar="DEG",
                   help="the servers' launch-angle noise (std, degrees; default 0: exact)")
    t.add_argument("-o", "--out", required=True, metavar="DIR")
    t.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.ray_address and args.backend != "ray":
        raise ValueError("--ray-address needs --backend ray")
    config = TournamentConfig(tuple(parse_bots(args.bots)), tuple(p for p in args.levels.split(",") if p),
                              args.runs, args.seed, args.time_per_level, args.shot_noise, args.workers,
                              args.backend, args.ray_address)
    summary = run_tournament(config, args.out, ProgressBar())
    print(summary.markdown())
    print(f"\n{summary.runs_played} runs played now, {summary.runs_skipped} found done; wrote "
          + ", ".join(str(p) for p in summary.files))
    return 0
