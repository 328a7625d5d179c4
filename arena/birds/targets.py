"""AngryBER's targets (thesis Sec. 7.4, Tables 7.2-7.3) judged on tournament summaries.

A :class:`Scores` holds the rows of one or more tournaments' summaries
(:class:`arena.tournament.report.LevelStats`: per level and bot the mean, max and win rate
over the runs, and the level's 3-star threshold) and answers the questions the targets ask:

- a bot's *total* on a pack: the sum over its levels of the bot's mean score;
- the levels a bot won in at least 90 % of its runs;
- the levels it scored 3 stars on in some run (its max at least the level's threshold);
- the levels where one bot's mean is above another's;
- the *hard* levels: where the naive agent's mean is under 60 % of the 3-star threshold.

:func:`checks` turns them into the targets, each a :class:`Check` that holds or not. The
thesis' counts are out of its 42 episode levels (AngryBER2 3 stars on 34, AngryBER1 on 30;
Sec. 7.4); on another number of levels ``n`` a count target is the same share, rounded up
(34 of 42 is 5 of 6). :func:`seed_spread` gives AngryBER2's lead over AngryBER1 across
models trained with different seeds (docs/agents.md, section 12).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from arena.tournament.report import LevelStats

NAIVE, A1, A2 = "naive", "angryber1", "angryber2"
WON_RATE = 0.9  # a level counts as won by a bot that wins it in this share of runs
HARD = 0.6  # a level is hard when the naive agent's mean is under this share of 3 stars
THESIS_LEVELS = 42  # the two episodes' levels, out of which the thesis counts
THREE_STARS = {A2: 34, A1: 30}  # levels with 3 stars in some run, of 42 (Sec. 7.4)
ABOVE_EXTERNAL = 41  # levels of 42 on which AngryBER2's mean beats an external bot's
HELD_OUT_RATIO = 1.3  # AngryBER2's total over the naive agent's on the held-out levels
DECISION_MS = 50.0  # the median decision time


def share(count: int, n: int) -> int:
    """``count`` of the thesis' 42 levels as the same share of ``n``, rounded up.

    >>> share(34, 42), share(34, 6), share(41, 5)
    (34, 5, 5)
    """
    return math.ceil(count * n / THESIS_LEVELS - 1e-9)


@dataclass(frozen=True)
class Check:
    """One target: what it asks, what was measured, and whether it holds (None: not measured)."""

    target: str
    measured: str
    holds: bool | None


class Scores:
    """Summary rows indexed by (pack, level, bot)."""

    def __init__(self, rows: Iterable[LevelStats]):
        self.rows = {(r.pack, r.level, r.bot): r for r in rows}
        self.bots = list(dict.fromkeys(r.bot for r in self.rows.values()))

    def levels(self, packs: Iterable[str]) -> list[tuple[str, int]]:
        """The (pack, level) keys of ``packs`` that some bot played, in order."""
        wanted = list(packs)
        keys = dict.fromkeys((p, n) for p, n, _ in self.rows if p in wanted)
        return sorted(keys, key=lambda k: (wanted.index(k[0]), k[1]))

    def has(self, bot: str) -> bool:
        return bot in self.bots

    def row(self, bot: str, key: tuple[str, int]) -> LevelStats | None:
        return self.rows.get((*key, bot))

    def mean(self, bot: str, key: tuple[str, int]) -> float:
        """The bot's mean on a level; 0 if it did not play it."""
        r = self.row(bot, key)
        return r.mean if r else 0.0

    def total(self, bot: str, packs: Iterable[str]) -> float:
        """The sum of the bot's means over the levels of ``packs``."""
        return sum(self.mean(bot, k) for k in self.levels(packs))

    def won(self, bot: str, packs: Iterable[str]) -> int:
        """Levels the bot won in at least WON_RATE of its runs."""
        return sum(1 for k in self.levels(packs) if (r := self.row(bot, k)) and r.win_rate >= WON_RATE - 1e-9)

    def three_stars(self, bot: str, packs: Iterable[str]) -> int:
        """Levels on which the bot scored 3 stars in some run."""
        return sum(
            1
            for k in self.levels(packs)
            if (r := self.row(bot, k)) and r.three_stars is not None and r.max >= r.three_stars
        )

    def above(self, bot: str, other: str, keys: Iterable[tuple[str, int]]) -> int:
        """Levels of ``keys`` on which ``bot``'s mean is above ``other``'s."""
        return sum(1 for k in keys if self.mean(bot, k) > self.mean(other, k))

    def hard(self, packs: Iterable[str]) -> list[tuple[str, int]]:
        """The levels whose naive mean is under HARD of their 3-star threshold."""
        out = []
        for k in self.levels(packs):
            r = self.row(NAIVE, k)
            if r and r.three_stars and r.mean < HARD * r.three_stars:
                out.append(k)
        return out


def checks(
    scores: Scores,
    episodes: list[str],
    held_out: str | None = None,
    externals: Iterable[str] = (),
    decision_ms: float | None = None,
    competition: bool = False,
) -> list[Check]:
    """Every target on the ``episodes`` packs (and the ``held_out`` pack, the bots ``externals``
    given on the command line, the median decision time); with ``competition`` (the scores of
    competition rounds, a level's score its best in the round) also the round's ranking:
    AngryBER2's sum of best scores above every other bot's on each pack."""
    keys = scores.levels(episodes)
    n = len(keys)
    out = [
        Check(
            f"AngryBER2's total above AngryBER1's on {pack}",
            f"{scores.total(A2, [pack]):.0f} vs {scores.total(A1, [pack]):.0f}",
            scores.total(A2, [pack]) > scores.total(A1, [pack]),
        )
        for pack in episodes
    ]
    hard = scores.hard(episodes)
    wins = scores.above(A2, A1, hard)
    out.append(
        Check(
            "AngryBER2 above AngryBER1 on most hard levels (naive < 60 % of 3 stars)",
            f"{wins}/{len(hard)}" + (f": {', '.join(f'{p}/{lv}' for p, lv in hard)}" if hard else ""),
            wins > len(hard) / 2 if hard else None,
        )
    )
    for bot, count in THREE_STARS.items():
        got = scores.three_stars(bot, episodes)
        out.append(
            Check(
                f"{bot}: 3 stars in some run on >= {share(count, n)}/{n} levels", f"{got}/{n}", got >= share(count, n)
            )
        )
    won = {bot: scores.won(bot, episodes) for bot in (A1, A2)}
    out.append(
        Check(
            f"every level won in >= {WON_RATE:.0%} of runs by angryber1 and angryber2",
            f"{won[A1]}/{n} and {won[A2]}/{n}",
            n > 0 and won[A1] == won[A2] == n,
        )
    )
    for bot in externals:
        got = scores.above(A2, bot, keys)
        need = share(ABOVE_EXTERNAL, n)
        out.append(Check(f"AngryBER2's mean above {bot}'s on >= {need}/{n} levels", f"{got}/{n}", got >= need))
    if competition:
        for pack in episodes:
            others = [b for b in scores.bots if b != A2]
            level_or_ahead = [b for b in others if scores.total(b, [pack]) >= scores.total(A2, [pack])]
            out.append(
                Check(
                    f"{pack} round: AngryBER2's sum of best scores above every other bot's",
                    f"{scores.total(A2, [pack]):.0f} vs "
                    + ", ".join(f"{b} {scores.total(b, [pack]):.0f}" for b in others),
                    not level_or_ahead,
                )
            )
    if held_out is not None:
        a2, naive = scores.total(A2, [held_out]), scores.total(NAIVE, [held_out])
        ratio = a2 / naive if naive else math.inf
        levels = len(scores.levels([held_out]))
        out.append(
            Check(
                f"held-out generated levels ({levels}): AngryBER2 >= {HELD_OUT_RATIO} x naive",
                f"{a2:.0f} / {naive:.0f} = {ratio:.2f}",
                ratio >= HELD_OUT_RATIO,
            )
        )
    if decision_ms is not None:
        out.append(
            Check(
                f"AngryBER2's median decision time <= {DECISION_MS:g} ms",
                f"{decision_ms:.1f} ms",
                decision_ms <= DECISION_MS,
            )
        )
    return out


@dataclass(frozen=True)
class Spread:
    """AngryBER2's total minus AngryBER1's on one pack, over the training seeds."""

    pack: str
    leads: tuple[float, ...]

    @property
    def mean(self) -> float:
        return sum(self.leads) / len(self.leads)

    def check(self) -> Check:
        return Check(
            f"AngryBER2 above AngryBER1 on {self.pack} for every training seed ({len(self.leads)})",
            f"lead mean {self.mean:+.0f}, min {min(self.leads):+.0f}, max {max(self.leads):+.0f}",
            min(self.leads) > 0,
        )


def seed_spread(per_seed: dict[str, Scores], pack: str) -> Spread:
    """AngryBER2 - AngryBER1 totals on ``pack`` for each seed's scores."""
    return Spread(pack, tuple(s.total(A2, [pack]) - s.total(A1, [pack]) for s in per_seed.values()))


def bot_table(scores: Scores, bots: list[str], episodes: list[str], held_out: str | None = None) -> str:
    """Per bot: its total on each pack, the levels won in >= 90 % of runs, with 3 stars in
    some run, and on which AngryBER2's mean is above it."""
    packs = episodes + ([held_out] if held_out else [])
    keys, n = scores.levels(episodes), len(scores.levels(episodes))
    head = ["bot", *packs, f"won>=90% /{n}", f"3 stars /{n}", f"A2 above /{n}"]
    lines = [" | ".join(head), " | ".join("---" for _ in head)]
    for bot in bots:
        cells = [bot, *(f"{scores.total(bot, [p]):.0f}" for p in packs)]
        cells += [str(scores.won(bot, episodes)), str(scores.three_stars(bot, episodes))]
        cells.append("-" if bot == A2 else str(scores.above(A2, bot, keys)))
        lines.append(" | ".join(cells))
    return "\n".join(f"| {line} |" for line in lines)


def check_table(rows: list[Check]) -> str:
    """The targets as a Markdown table: target, measured, holds (yes / NO / -)."""
    lines = ["| target | measured | holds |", "|---|---|---|"]
    for c in rows:
        lines.append(f"| {c.target} | {c.measured} | {'-' if c.holds is None else 'yes' if c.holds else 'NO'} |")
    return "\n".join(lines)
