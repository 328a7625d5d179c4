"""``arena demo``: the naive agent and AngryBER2 play a few bundled levels through the socket.

The demo is a small tournament (``arena.tournament``): each bot, the competition's naive
agent and AngryBER2 with the model that ships, plays the levels in order against a
local AIBIRDS server of its own on a free port, screenshot in, shot out, with the
competition's 3 minutes of simulated play a level. It prints the levels side by side
(score, shots, the 3-star threshold), writes the tournament's files (results, the
Table 7.2 summary, charts, every game's record, the report page) and AngryBER2's game,
re-simulated from its record, as a GIF (``arena.replay.film``) and as an HTML replay beside
its record (``arena.replay.page``, linked from the report), and says where they are.

No network (loopback only), no display, no simulator inside the agents.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from arena.files import read_lines
from arena.replay.film import EVERY, render_record
from arena.replay.page import render_page
from arena.tournament.config import Bot, TournamentConfig, pack_label
from arena.tournament.page import write_report_page
from arena.tournament.run import run_tournament

BOTS = ("naive", "angryber2")
LEVELS = "episode-1:1-6"
QUICK_LEVELS = "tutorial:1-2"


def run_demo(levels: str = LEVELS, out: str | None = None, seed: int = 0, quick: bool = False) -> int:
    """Play ``levels`` (a pack, optionally with the levels to play: ``episode-1:1-6``) with
    naive and AngryBER2; ``quick``: the first two tutorial levels and a coarser GIF."""
    if quick and levels == LEVELS:
        levels = QUICK_LEVELS
    out_dir = demo_folder(out)
    config = TournamentConfig(tuple(Bot(b) for b in BOTS), (levels,), runs=1, seed=seed, workers=len(BOTS))
    print(
        f"arena demo: naive and AngryBER2 (its shipped model) play {levels} through the AIBIRDS socket,\n"
        f"each against a local server of its own, {config.level_minutes:g} minutes of simulated play a level\n"
    )
    start = time.perf_counter()
    summary = run_tournament(config, out_dir)
    lines = read_lines(out_dir / "results.jsonl")
    print(side_by_side(lines, summary.rows))
    print(f"\n{time.perf_counter() - start:.1f} s wall")

    label = pack_label(levels)
    record = next((out_dir / "records" / "angryber2" / "0").glob("*/*.jsonl"))
    gif = out_dir / "angryber2.gif"
    render_record(record, gif, every=EVERY * (4 if quick else 1))
    page = render_page(record, record.with_suffix(".html"))  # beside its record, where the report links it
    write_report_page(summary, lines, out_dir)
    print(
        f"\nfiles in {out_dir}/:\n"
        f"  report.html              the tournament to click through: tables, charts, a link to each game\n"
        f"  summary.md, summary.csv  the levels' statistics per bot (the thesis' Table 7.2)\n"
        f"  plots/                   score per level, levels won\n"
        f"  records/                 every game, for 'arena replay RECORD [--render OUT.gif] [--html OUT.html]'\n"
        f"  {gif.name:<24} AngryBER2's game on {label}, replayed\n"
        f"\nAngryBER2's game to watch in a browser (play, step, overlays):\n  {page}"
    )
    return 0


def demo_folder(out: str | None) -> Path:
    """``out``, or a new temporary folder when it is None."""
    return Path(out) if out else Path(tempfile.mkdtemp(prefix="arena-demo-"))


def side_by_side(lines: list[dict], rows) -> str:
    """One line per level: its 3-star threshold, then each bot's score (WON/lost) and shots."""
    three = {r.level: r.three_stars for r in rows}
    by = {(line["bot"], line["level"]): line for line in lines}
    levels = sorted({line["level"]: line["name"] for line in lines}.items())
    head = f"{'level':<24} {'3 stars':>7}" + "".join(f"   {bot:>10} {'':>4} {'shots':>5}" for bot in BOTS)
    out = [head, "-" * len(head)]
    for number, name in levels:
        row = f"{name[:24]:<24} {three.get(number) or '-':>7}"
        for bot in BOTS:
            line = by.get((bot, number))
            row += (
                f"   {line['score']:>10,} {'WON' if line['won'] else 'lost':>4} {line['shots']:>5}"
                if line
                else f"   {'-':>10} {'':>4} {'':>5}"
            )
        out.append(row)
    total = f"{'total':<24} {'':>7}"
    for bot in BOTS:
        mine = [line for line in lines if line["bot"] == bot]
        won = sum(line["won"] for line in mine)
        total += (
            f"   {sum(line['score'] for line in mine):>10,} {f'{won}/{len(mine)}':>4} "
            f"{sum(line['shots'] for line in mine):>5}"
        )
    return "\n".join([*out, "-" * len(head), total])
