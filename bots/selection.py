"""Which level to play next in a competition round (docs/tournaments-and-replays.md, section 9).

An AIBIRDS round gives a team one total time over a pack; the team picks its levels, may
play any of them again, and scores the sum of its best score per level (a replay can only
raise a level's best). :class:`LevelSelection` keeps what an agent knows of its own play,
per level: attempts, best score, won or not, the shots of the attempt that set the best,
the simulated seconds its attempts took. It picks, given the time left:

1. every level not yet played, in order (a first try is worth the most);
2. then the attempt of the largest expected gain per second, among the levels whose mean
   attempt fits in the time left (the shortest one if none does):

   - an unsolved level after ``f`` failed attempts is won by the next one with chance
     ``1 / (f + 2)`` (Laplace's rule of succession), worth the mean best of the levels won
     so far (``WIN_VALUE`` before any is won);
   - a won level's best is raised with chance ``1 / (f + 2)``, ``f`` the attempts since it
     was set, by up to its room: ``BIRD_SCORE`` for each bird beyond the first its best
     win needed (a win with one bird fewer scores one unused bird more; docs/level-format.md,
     scoring) plus ``ROOM_FLOOR`` (more damage to blocks).

A level on which ``STALLS`` attempts took no shot at all (the agent finds nothing to shoot
at: no time passes) is not picked again, so a round always ends. Ties go to the lowest level
number, so the pick is a function of the book alone: the same play gives the same picks.

>>> s = LevelSelection([1, 2])
>>> s.next_level(100.0)
1
>>> s.attempted(1, won=False, score=0, shots=3, seconds=20.0)
>>> s.next_level(80.0), s.next_level(0.0)
(2, None)
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

BIRD_SCORE = 10_000  # a won level's score for each unused bird (docs/level-format.md)
ROOM_FLOOR = 1_000  # what more damage may add to a win with no bird to save: two blocks' worth
WIN_VALUE = 20_000  # what a first win is taken to be worth before any level is won
STALLS = 2  # attempts without a shot after which a level is given up
MIN_SECONDS = 1.0  # s: an attempt is taken to cost at least this


@dataclass
class LevelBook:
    """What the agent knows of its play on one level."""

    level: int
    attempts: int = 0
    best: int = 0  # the best winning score (0: never won)
    best_shots: int = 0  # the shots of the attempt that set the best
    failures: int = 0  # attempts since the best was set (all of them while unsolved)
    seconds: float = 0.0  # simulated seconds of all its attempts
    stalls: int = 0  # attempts without a shot

    @property
    def won(self) -> bool:
        return self.best > 0  # every win scores (5000 a pig, docs/level-format.md)

    @property
    def attempt_seconds(self) -> float:
        """The mean simulated seconds of an attempt, at least MIN_SECONDS."""
        return max(self.seconds / self.attempts if self.attempts else 0.0, MIN_SECONDS)

    def gain(self, win_value: float) -> float:
        """The expected raise of the best score by one more attempt."""
        chance = 1 / (self.failures + 2)
        if not self.won:
            return chance * win_value
        return chance * (BIRD_SCORE * max(self.best_shots - 1, 0) + ROOM_FLOOR)


class LevelSelection:
    """A round's level picker over ``levels`` (1-based numbers, in the order to try them first)."""

    def __init__(self, levels: Iterable[int]):
        self.books = {n: LevelBook(n) for n in levels}
        if not self.books:
            raise ValueError("a round needs at least one level")

    def attempted(self, level: int, won: bool, score: int, shots: int, seconds: float) -> None:
        """One attempt at ``level`` ended (``won`` with ``score``) after ``shots`` shots and ``seconds``
        of simulated time."""
        book = self.books[level]
        book.attempts += 1
        book.seconds += seconds
        book.stalls += shots == 0
        if won and score > book.best:
            book.best, book.best_shots, book.failures = score, shots, 0
        else:
            book.failures += 1

    def next_level(self, seconds_left: float) -> int | None:
        """The level to play next with ``seconds_left`` of the round (None: the time is spent, or
        every level is given up)."""
        books = [b for b in self.books.values() if b.stalls < STALLS]
        if seconds_left <= 0 or not books:
            return None
        for book in books:
            if book.attempts == 0:
                return book.level
        won = [b.best for b in self.books.values() if b.won]
        value = sum(won) / len(won) if won else WIN_VALUE
        fits = [b for b in books if b.attempt_seconds <= seconds_left]
        if not fits:
            return min(books, key=lambda b: (b.attempt_seconds, b.level)).level
        return max(fits, key=lambda b: (b.gain(value) / b.attempt_seconds, -b.level)).level
