"""How fast a tournament plays (issues 13 and 27): level plays a minute a core for the naive agent
and for AngryBER2, the speed-up from 1 to 2 workers, where a level play spends its time, and the
floor, all measured in one run.

Each bot plays ``--runs`` runs of the pack (default episode-1, 21 levels, 3 simulated minutes a
level) through the socket with ``arena.tournament.run_tournament``, once with one worker (in this
process: the bot in this thread, its server in another) and once with two (two processes, their
start-up included), in fresh folders, after an untimed run of each bot (the two-worker measure's
forked processes inherit what this process has loaded). A level play is a result line.

- **Rates.** ``plays/min`` is by the wall clock; ``per core`` divides it by the workers; ``per cpu-min``
  is by the CPU time the tournament's processes used (this one's threads, or the workers'), which
  other work on a shared machine's cores disturbs less than the wall clock. BLAS and OpenCV run one
  thread each, so that a worker is one core. Targets (issue 27): 2,000 level plays a minute a core
  for the naive agent, 1,000 for AngryBER2 (the real competition allows 3 minutes a level: 0.33 a
  minute).
- **Floor.** The one-worker tournament's records replayed (``arena.replay.verify.replay``): every
  load and shot of those level plays simulated again with no server, no screenshots, no vision
  and no decisions, which also checks that every record verifies. A tournament cannot be faster
  than the simulation of its own shots; ``x floor`` is how many times slower it is.
- **Where the time goes.** One more one-worker tournament of each bot with a timer on each part,
  in ms a level play (wall clock) and its share: ``simulation`` (the server's world: loads and
  shots, sim/birds), ``render`` and ``encode`` (the screenshot drawn, and packed for message 11),
  ``vision`` (``vision.segment`` in the play loop), ``decision`` (the agent's ``act``), ``round
  trips`` (the client's requests but the server work above: the socket, the protocol, the server's
  bookkeeping and records), ``summary`` (the tournament's tables, charts and report page, once a
  tournament) and ``other`` (the play loop, each run's set-up, its records read back).

    python benchmarks/tournament.py [--runs 6] [--pack episode-1] [--json OUT.json]
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import Any

for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")

import cv2  # noqa: E402

cv2.setNumThreads(1)  # a worker is one core: OpenCV's own threads (vision, the renderer) would borrow another

from arena.bots import play as play_loop  # noqa: E402
from arena.bots.client import BirdsClient  # noqa: E402
from arena.replay.page import DecisionLog  # noqa: E402
from arena.replay.verify import replay  # noqa: E402
from arena.server import game as server_game  # noqa: E402
from arena.server import protocol  # noqa: E402
from arena.tournament import Bot, TournamentConfig, run_tournament  # noqa: E402
from arena.tournament import run as tournament_run  # noqa: E402

BOTS = ("naive", "angryber2")
TARGETS = {"naive": 2000.0, "angryber2": 1000.0}  # level plays a minute a core (issue 27)
REQUESTS = ("configure", "level_count", "load_level", "restart_level", "screenshot", "state", "level_score", "shoot")
SERVER_PARTS = ("simulation", "render", "encode")
PARTS = ("simulation", "render", "encode", "vision", "decision", "round trips", "summary", "other")
TIMED = ("simulation", "render", "encode", "vision", "decision", "summary")  # timed as such


def _cpu() -> float:
    """CPU seconds of this process and of its children that have ended."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def tournament(bot: str, pack: str, runs: int, workers: int, out: Path) -> tuple[int, float, float]:
    """One bot's tournament in ``out``: its level plays, wall and CPU seconds."""
    wall, cpu = time.perf_counter(), _cpu()
    run_tournament(TournamentConfig((Bot(bot),), (pack,), runs=runs, workers=workers), out)
    wall, cpu = time.perf_counter() - wall, _cpu() - cpu
    return len((out / "results.jsonl").read_text().splitlines()), wall, cpu


def floor(out: Path) -> tuple[float, int]:
    """Wall seconds to replay every record of the tournament in ``out``, and the shots replayed
    (an AssertionError if one does not verify)."""
    records = sorted(p for p in (out / "records").rglob("*.jsonl"))
    start = time.perf_counter()
    shots = [s for path in records for s in replay(path)]
    seconds = time.perf_counter() - start
    bad = [s.describe() for s in shots if not s.matches]
    assert not bad, f"records that do not verify: {bad[:3]}"
    return seconds, len(shots)


def measure(bot: str, pack: str, runs: int, workers: int) -> dict:
    """The rates of one bot's tournament with ``workers`` workers, and with one worker its floor."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder)
        plays, wall, cpu = tournament(bot, pack, runs, workers, out)
        row: dict[str, Any] = {
            "bot": bot,
            "workers": workers,
            "runs": runs,
            "level_plays": plays,
            "wall_s": round(wall, 2),
            "cpu_s": round(cpu, 2),
            "plays_per_min": round(plays / wall * 60, 1),
            "plays_per_min_per_core": round(plays / wall * 60 / workers, 1),
            "plays_per_cpu_min": round(plays / cpu * 60, 1),
        }
        if workers == 1:
            seconds, shots = floor(out)
            row |= {"floor_s": round(seconds, 2), "floor_shots": shots, "x_floor": round(wall / seconds, 2)}
        return row


class Split:
    """Wall seconds spent in each part of a level play, by timers put on the functions that do it."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)

    def timer(self, owner: Any, name: str, part: str) -> Callable[[], None]:
        """Time every call of ``owner.name`` as ``part``; returns what puts the function back."""
        original = getattr(owner, name)
        seconds = self.seconds

        def timed(*args: Any, **kwargs: Any) -> Any:
            start = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                seconds[part] += time.perf_counter() - start

        setattr(owner, name, timed)
        return lambda: setattr(owner, name, original)

    @contextmanager
    def timing(self) -> Iterator[Split]:
        """The timers on while the block runs."""
        with ExitStack() as stack:
            for owner, name, part in (
                (server_game.BirdsGame, "load", "simulation"),
                (server_game.BirdsGame, "shoot", "simulation"),
                (server_game, "screenshot", "render"),
                (protocol, "screenshot_reply", "encode"),
                (play_loop, "segment", "vision"),
                (DecisionLog, "act", "decision"),
                (tournament_run, "write_summary", "summary"),
                (tournament_run, "write_report_page", "summary"),
                *((BirdsClient, request, "requests") for request in REQUESTS),
            ):
                stack.callback(self.timer(owner, name, part))
            yield self

    def parts(self, wall: float) -> dict[str, float]:
        """Seconds per part of :data:`PARTS` in a tournament of ``wall`` seconds."""
        s = self.seconds
        out = {part: s[part] for part in TIMED}
        out["round trips"] = max(0.0, s["requests"] - sum(s[part] for part in SERVER_PARTS))
        out["other"] = max(0.0, wall - sum(out.values()))
        return {part: out[part] for part in PARTS}


def split(bot: str, pack: str, runs: int) -> dict:
    """Ms a level play in each part, and its share, for a one-worker tournament with timers."""
    with tempfile.TemporaryDirectory() as folder, Split().timing() as timers:
        plays, wall, _ = tournament(bot, pack, runs, 1, Path(folder))
    parts = timers.parts(wall)
    return {
        "bot": bot,
        "ms_per_play": {k: round(v / plays * 1000, 2) for k, v in parts.items()},
        "share": {k: round(v / wall, 3) for k, v in parts.items()},
        "wall_ms_per_play": round(wall / plays * 1000, 2),
    }


def _met(value: float, target: float) -> str:
    return "met" if value >= target else "MISSED"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=6, help="runs of the pack per bot and worker count")
    ap.add_argument("--pack", default="episode-1")
    ap.add_argument("--json", metavar="OUT.json", help="write the figures here too")
    args = ap.parse_args()
    for bot in BOTS:  # untimed: imports, models and level files loaded once, as the
        measure(bot, args.pack, 1, 1)  # forked workers inherit them from this process
    rows = [measure(bot, args.pack, args.runs, workers) for bot in BOTS for workers in (1, 2)]
    splits = [split(bot, args.pack, args.runs) for bot in BOTS]
    heads = (
        f"{'workers':>7} {'plays':>6} {'wall s':>7} {'cpu s':>6} {'plays/min':>10} {'per core':>9} {'per cpu-min':>12}"
    )
    print(f"{'bot':10} {heads}")
    for r in rows:
        print(
            f"{r['bot']:10} {r['workers']:7d} {r['level_plays']:6d} {r['wall_s']:7.2f} {r['cpu_s']:6.2f} "
            f"{r['plays_per_min']:10.1f} {r['plays_per_min_per_core']:9.1f} {r['plays_per_cpu_min']:12.1f}"
        )
    speedups = {}
    for bot in BOTS:
        one, two = (r for r in rows if r["bot"] == bot)
        speedups[bot] = round(two["plays_per_min"] / one["plays_per_min"], 2)
        print(
            f"{bot}: speed-up from 1 to 2 workers x{speedups[bot]:.2f}; floor (the same {one['floor_shots']} shots "
            f"replayed, no server): {one['floor_s']:.2f} s, {one['level_plays'] / one['floor_s'] * 60:.0f} plays/min; "
            f"the tournament x{one['x_floor']:.2f} the floor"
        )
    print("\nms a level play, one worker, by part (wall clock, timers on):")
    print(f"{'bot':10}" + "".join(f"{p:>12}" for p in PARTS) + f"{'total':>8}")
    for s in splits:
        print(
            f"{s['bot']:10}" + "".join(f"{s['ms_per_play'][p]:12.2f}" for p in PARTS) + f"{s['wall_ms_per_play']:8.2f}"
        )
        print(f"{'  share':10}" + "".join(f"{s['share'][p]:12.1%}" for p in PARTS))
    for bot in BOTS:
        one = next(r for r in rows if r["bot"] == bot)
        wall, cpu, target = one["plays_per_min_per_core"], one["plays_per_cpu_min"], TARGETS[bot]
        print(
            f"target: {bot} >= {target:g} level plays/min/core: by the wall clock {wall:.1f} ({_met(wall, target)}), "
            f"by CPU time {cpu:.1f} ({_met(cpu, target)})"
        )
    print(f"{os.cpu_count()} cores on this machine")
    if args.json:
        figures = {"rows": rows, "speedup": speedups, "split": splits}
        Path(args.json).write_text(json.dumps(figures, indent=1) + "\n")


if __name__ == "__main__":
    main()
