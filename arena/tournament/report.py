"""A tournament's summary from its result lines: per level and bot the thesis' Table 7.2
columns (3-star threshold, mean, std, median, IQR, min, max) and the win rate, as
Markdown and CSV; the ranking (the competition's score: the sum over levels of a bot's best
score, docs/protocol.md section 9: in the per-level format the best over all runs, in the
competition format a run's, each run being one round, ranked by its mean over the runs,
with the rounds each bot won); charts (per pack, the scores of each level as box plots per bot
with the level's 3-star threshold and, below, the runs each bot won; the wins of each bot).

The statistics of a level and bot are over its runs, a run's score being the level's
best winning score in that run, 0 if it was not won (a competition counts only won
levels). The std is the sample standard deviation (n - 1; 0 for one run), the IQR
``Q3 - Q1`` with numpy's linear percentiles.
"""

from __future__ import annotations

import csv
import io
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from arena.charts import bar_chart, box_plot, figure, grouped_bars, legend, save
from arena.server.game import level_file

COLUMNS = (
    "pack",
    "level",
    "name",
    "three_stars",
    "bot",
    "runs",
    "mean",
    "std",
    "median",
    "iqr",
    "min",
    "max",
    "win_rate",
)


@dataclass(frozen=True)
class LevelStats:
    """One row of Table 7.2: a bot's scores on one level over its runs."""

    pack: str
    level: int
    name: str
    three_stars: int | None
    bot: str
    runs: int
    mean: float
    std: float
    median: float
    iqr: float
    min: float
    max: float
    win_rate: float

    @classmethod
    def of(cls, pack: str, level: int, name: str, three_stars: int | None, bot: str, lines: list[dict]) -> LevelStats:
        s = np.array([line["score"] for line in lines], float)
        q1, q3 = np.percentile(s, [25, 75])
        return cls(
            pack,
            level,
            name,
            three_stars,
            bot,
            len(s),
            float(s.mean()),
            float(s.std(ddof=1)) if len(s) > 1 else 0.0,
            float(np.median(s)),
            float(q3 - q1),
            float(s.min()),
            float(s.max()),
            float(np.mean([line["won"] for line in lines])),
        )


@dataclass(frozen=True)
class Standing:
    """A bot's place: the sum over levels of its best score, the levels it won at least once,
    the mean and std of its runs' totals (a run's total: its scores over one pack each, summed),
    and the rounds (a run over a pack) whose total no other bot beat."""

    bot: str
    best_total: int
    levels_won: int
    levels: int
    mean_run_total: float
    std_run_total: float
    best_run_total: int = 0
    rounds_won: int = 0
    rounds: int = 0


@dataclass
class Summary:
    """What a tournament gives: its rows, its ranking and the files written."""

    rows: list[LevelStats]
    ranking: list[Standing]
    bots: list[str]
    runs_played: int = 0
    runs_skipped: int = 0
    files: list[Path] = field(default_factory=list)
    competition: bool = False  # ranked by the mean round total, as the competition format's summary

    def markdown(self) -> str:
        """Table 7.2's layout: a row per level and bot; then the ranking."""
        out = [
            "| level | 3 stars | bot | mean | std | median | IQR | min | max | won |",
            "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|",
        ]
        last = None
        for r in self.rows:
            first = (r.pack, r.level) != last
            last = (r.pack, r.level)
            out.append(
                f"| {f'{r.pack}/{r.level:02d} {r.name}' if first else ''} | "
                f"{(r.three_stars if r.three_stars is not None else '-') if first else ''} | {r.bot} | "
                f"{r.mean:.0f} | ±{r.std:.0f} | {r.median:.0f} | {r.iqr:.0f} | {r.min:.0f} | {r.max:.0f} | "
                f"{r.win_rate:.0%} |"
            )
        if self.competition:
            return "\n".join(out + self._rounds())
        out += [
            "",
            "| rank | bot | sum of best scores | levels won | mean run total | std |",
            "|---:|---|---:|---:|---:|---:|",
        ]
        for k, s in enumerate(self.ranking, 1):
            out.append(
                f"| {k} | {s.bot} | {s.best_total} | {s.levels_won}/{s.levels} | {s.mean_run_total:.0f} | "
                f"±{s.std_run_total:.0f} |"
            )
        return "\n".join(out)

    def _rounds(self) -> list[str]:
        """The competition format's ranking: a run's sum of best scores per level, over the runs."""
        out = [
            "",
            "| rank | bot | sum of best scores (mean a run) | std | best run | rounds won | levels won |",
            "|---:|---|---:|---:|---:|---:|---:|",
        ]
        for k, s in enumerate(self.ranking, 1):
            out.append(
                f"| {k} | {s.bot} | {s.mean_run_total:.0f} | ±{s.std_run_total:.0f} | {s.best_run_total} | "
                f"{s.rounds_won}/{s.rounds} | {s.levels_won}/{s.levels} |"
            )
        return out

    def csv(self) -> str:
        buf = io.StringIO()
        writer = csv.DictWriter(buf, COLUMNS, lineterminator="\n")
        writer.writeheader()
        for r in self.rows:
            writer.writerow({k: round(v, 4) if isinstance(v, float) else v for k, v in asdict(r).items()})
        return buf.getvalue()


def summarise(lines: list[dict], bots: list[str], levels: dict[str, list[Path]], competition: bool = False) -> Summary:
    """The summary of ``lines``; ``levels`` maps each pack to its level files (for the 3-star
    thresholds and names), ``bots`` gives the bots' order; ``competition``: ranked by the mean
    of the runs' totals (the competition format), else by the sum of the best over all runs."""
    by: dict[tuple, list[dict]] = {}
    for line in lines:
        by.setdefault((line["pack"], line["level"], line["bot"]), []).append(line)
    rows = []
    for pack, paths in levels.items():
        for number, path in enumerate(paths, 1):
            stars = level_file(path).level.stars  # read once a process, as the runs' servers read it
            three = stars[2] if len(stars) >= 3 else None
            rows += [
                LevelStats.of(pack, number, path.stem, three, bot, by[(pack, number, bot)])
                for bot in bots
                if (pack, number, bot) in by
            ]
    n_levels = sum(len(p) for p in levels.values())
    rounds: dict[tuple, dict[str, int]] = {}  # (pack, run) -> bot -> its round total
    for line in lines:
        scores = rounds.setdefault((line["pack"], line["run"]), {})
        scores[line["bot"]] = scores.get(line["bot"], 0) + line["score"]
    ranking = []
    for bot in bots:
        mine = [line for line in lines if line["bot"] == bot]
        best: dict[tuple, int] = {}
        totals: dict[int, int] = {}
        for line in mine:
            key = (line["pack"], line["level"])
            best[key] = max(best.get(key, 0), line["score"])
            totals[line["run"]] = totals.get(line["run"], 0) + line["score"]
        t = np.array(list(totals.values()) or [0], float)
        won = len({(line["pack"], line["level"]) for line in mine if line["won"]})
        played = [r for r in rounds.values() if bot in r]
        ranking.append(
            Standing(
                bot,
                sum(best.values()),
                won,
                n_levels,
                float(t.mean()),
                float(t.std(ddof=1)) if len(t) > 1 else 0.0,
                int(t.max()),
                sum(r[bot] == max(r.values()) for r in played),
                len(played),
            )
        )
    if competition:
        ranking.sort(key=lambda s: (-s.mean_run_total, -s.best_total))
    else:
        ranking.sort(key=lambda s: -s.best_total)
    return Summary(rows, ranking, bots, competition=competition)


def scores_chart(pack: str, levels: int, lines: list[dict], bots: list[str], three_stars: list[int | None]) -> Figure:
    """``pack``'s levels 1..``levels``: above, each bot's scores over its runs as a box per level
    and the level's 3-star threshold (``three_stars[n - 1]``, None: none) as a dashed line;
    below, the runs each bot won on each level (the axis up to the most runs a level had)."""
    groups = [f"{n:02d}" for n in range(1, levels + 1)]
    mine = [line for line in lines if line["pack"] == pack]
    scores = {
        bot: [
            [line["score"] for line in mine if line["bot"] == bot and line["level"] == n] for n in range(1, levels + 1)
        ]
        for bot in bots
    }
    wins = {
        bot: [
            sum(line["won"] for line in mine if line["bot"] == bot and line["level"] == n) for n in range(1, levels + 1)
        ]
        for bot in bots
    }
    fig, (above, below) = figure(
        2, 1, size=(min(max(6.4, 1.5 + 0.16 * levels * len(bots)), 24.0), 5.6), sharex=True, height_ratios=(3, 1)
    )
    box_plot(above, groups, scores, marks=three_stars, mark_label="3-star threshold")
    grouped_bars(below, groups, wins)
    above.set(title=f"{pack}: score per level over the runs", ylabel="score")
    below.set(xlabel="level", ylabel="runs won")
    below.set_ylim(0, max([len(v) for s in scores.values() for v in s] + [1]))  # up to the runs played
    legend(above)
    return fig


def write_summary(
    summary: Summary, lines: list[dict], levels: dict[str, list[Path]], out_dir: Path, charts: str | None = ".png"
) -> None:
    """``summary.md``, ``summary.csv`` and the charts ``plots/scores-<pack>`` and ``plots/wins``
    (``charts``: .png, .svg or .pdf; None: the tables alone); their paths go to ``summary.files``."""
    md, table = out_dir / "summary.md", out_dir / "summary.csv"
    md.write_text(summary.markdown() + "\n", encoding="utf-8")
    table.write_text(summary.csv(), encoding="utf-8")
    summary.files += [md, table]
    if charts is None:
        return
    three = {(r.pack, r.level): r.three_stars for r in summary.rows}
    for pack, paths in levels.items():
        chart = scores_chart(
            pack, len(paths), lines, summary.bots, [three.get((pack, n)) for n in range(1, len(paths) + 1)]
        )
        summary.files.append(save(chart, out_dir / "plots" / f"scores-{pack}{charts}"))
    wins = [sum(line["won"] for line in lines if line["bot"] == bot) for bot in summary.bots]
    plays = [sum(line["bot"] == bot for line in lines) for bot in summary.bots]
    chart = bar_chart(summary.bots, wins, f"levels won (of {max(plays, default=0)} level plays a bot)", "wins")
    summary.files.append(save(chart, out_dir / "plots" / f"wins{charts}"))
