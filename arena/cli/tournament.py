"""arena tournament: bots against each other over level packs, resumable (Tables 7.2-7.3).

  arena tournament --bots naive,angryber1,angryber2 --levels episode-1,episode-2 --runs 30 -o out
  arena tournament --bots naive,mine=./examples/my_bot.py --levels tutorial --runs 3 -o out
  arena tournament --bots naive,java2014=cmd:"java -jar ABSoftware.jar -nasc {host} {team}" \\
      --levels episode-1 --runs 1 -o out
  arena tournament --format competition --bots naive,angryber2 --levels episode-1 --runs 1 -o out

writes out/results.jsonl (a line per level played), out/records/<bot>/<run>/<pack>/ (the
server's records: arena replay any of them), out/summary.md and out/summary.csv (Table
7.2's layout and the ranking), out/plots/ and out/report.html (all of it to click through, a
link to each game); shows a progress bar on stderr. Re-running the same command resumes it
(docs/tournaments-and-replays.md)."""

from __future__ import annotations

import argparse
from pathlib import Path

from arena.cli.options import add_chart_format, add_command, add_seed, add_workers, positive
from arena.progress import Tally
from arena.tournament import FORMATS, LEVEL_MINUTES, TournamentConfig, finished_runs, parse_bots, run_tournament


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    t = add_command(subparsers, "tournament", "bots against each other over level packs (Table 7.2)", __doc__)
    t.add_argument(
        "--bots",
        required=True,
        metavar="LIST",
        help='naive, angryber1, angryber2, LABEL=path/to/bot.py[:Class], cmd:"COMMAND" or '
        'LABEL=cmd:"COMMAND", comma-separated (COMMAND may use {host}, {port}, {team}; '
        "without {port} it gets port 2004)",
    )
    t.add_argument(
        "--levels",
        required=True,
        metavar="PACK[,PACK...]",
        help="bundled packs, level folders or files; a pack may name its levels: episode-1:1-5",
    )
    t.add_argument("--runs", type=positive, default=30, help="runs of each bot on each pack")
    add_workers(t, "runs")
    add_seed(t, "the tournament's seed; each run's is drawn from it")
    t.add_argument(
        "--time-per-level",
        type=float,
        default=LEVEL_MINUTES,
        metavar="MIN",
        help="minutes of simulated play a level (the AIBIRDS 3)",
    )
    t.add_argument(
        "--format",
        choices=FORMATS,
        default=FORMATS[0],
        help="per-level: each level in order with its own time (the thesis' evaluation); competition: "
        "each run one AIBIRDS round, one total time for the pack, the bot picking its levels, "
        "the sum of its best score per level ranked",
    )
    t.add_argument(
        "--round-minutes",
        type=float,
        metavar="MIN",
        help="with --format competition: minutes of simulated play a round (default: levels x --time-per-level)",
    )
    t.add_argument(
        "--shot-noise",
        type=float,
        default=0.0,
        metavar="DEG",
        help="the servers' launch-angle noise (std, degrees; 0: exact)",
    )
    t.add_argument("-o", "--out", required=True, metavar="DIR", help="the tournament's folder (made, or resumed)")
    add_chart_format(t)
    t.set_defaults(run=run, kept=kept)


def run(args: argparse.Namespace) -> int:
    config = TournamentConfig(
        tuple(parse_bots(args.bots)),
        tuple(p for p in args.levels.split(",") if p),
        args.runs,
        args.seed,
        args.time_per_level,
        args.shot_noise,
        args.workers,
        args.backend,
        args.ray_address,
        args.format,
        args.round_minutes,
    )
    with Tally("tournament", "run") as tell:
        summary = run_tournament(config, args.out, tell, f".{args.chart}")
    print(summary.markdown())
    print(
        f"\n{summary.runs_played} runs played now, {summary.runs_skipped} found done; wrote "
        + ", ".join(str(p) for p in summary.files)
    )
    return 0


def kept(args: argparse.Namespace) -> str:
    return finished_runs(Path(args.out), args.line)
