"""How fast a tournament plays (issue 13): level plays per minute per core for the naive agent
and for AngryBER2, and the speed-up from 1 to 2 workers, measured in one run.

Each bot plays ``--runs`` runs of the pack (default episode-1, 21 levels, 3 simulated
minutes a level) through the socket with ``arena.tournament.run_tournament``, once with one
worker (in this process) and once with two (two processes, their start-up included), in
fresh folders, after an untimed run of each bot (the two-worker measure's forked processes
inherit what this process has loaded). A level play is a result line; per core is per worker. Target: at least
60 level plays per minute per core for the naive agent (the real competition allows 3
minutes a level: 0.33 a minute).

    python benchmarks/tournament.py [--runs 6] [--pack episode-1] [--json OUT.json]
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")


from arena.tournament import Bot, TournamentConfig, run_tournament  # noqa: E402

TARGET = 60.0  # level plays per minute per core, naive agent


def measure(bot: str, pack: str, runs: int, workers: int) -> dict:
    """One bot's tournament of ``runs`` runs with ``workers`` workers: plays, wall time and rates."""
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        run_tournament(TournamentConfig((Bot(bot),), (pack,), runs=runs, workers=workers), out)
        wall = time.perf_counter() - start
        plays = len((Path(out) / "results.jsonl").read_text().splitlines())
    per_minute = plays / wall * 60
    return {
        "bot": bot,
        "workers": workers,
        "runs": runs,
        "level_plays": plays,
        "wall_s": round(wall, 2),
        "plays_per_min": round(per_minute, 1),
        "plays_per_min_per_core": round(per_minute / workers, 1),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=6, help="runs of the pack per bot and worker count")
    ap.add_argument("--pack", default="episode-1")
    ap.add_argument("--json", metavar="OUT.json", help="write the figures here too")
    args = ap.parse_args()
    for bot in ("naive", "angryber2"):  # untimed: imports, models and level files loaded once, as the
        measure(bot, args.pack, 1, 1)  # forked workers inherit them from this process
    rows = [measure(bot, args.pack, args.runs, workers) for bot in ("naive", "angryber2") for workers in (1, 2)]
    print(f"{'bot':10} {'workers':>7} {'plays':>6} {'wall s':>7} {'plays/min':>10} {'per core':>9}")
    for r in rows:
        print(
            f"{r['bot']:10} {r['workers']:7d} {r['level_plays']:6d} {r['wall_s']:7.1f} {r['plays_per_min']:10.1f} "
            f"{r['plays_per_min_per_core']:9.1f}"
        )
    speedups = {}
    for bot in ("naive", "angryber2"):
        one, two = (r for r in rows if r["bot"] == bot)
        speedups[bot] = round(two["plays_per_min"] / one["plays_per_min"], 2)
        print(f"{bot}: speed-up from 1 to 2 workers x{speedups[bot]:.2f}")
    naive = rows[0]["plays_per_min_per_core"]
    print(
        f"target: naive >= {TARGET:g} level plays/min/core: {naive:.1f} ({'met' if naive >= TARGET else 'MISSED'}); "
        f"{os.cpu_count()} cores on this machine"
    )
    if args.json:
        Path(args.json).write_text(json.dumps({"rows": rows, "speedup": speedups}, indent=1) + "\n")


if __name__ == "__main__":
    main()
