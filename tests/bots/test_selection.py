"""The competition round's level selection, on hand-made books whose right pick is plain."""

import pytest

from arena.bots.selection import BIRD_SCORE, LevelSelection


def book(*attempts):
    """A selection over levels 1-4 after ``attempts``: (level, won, score, shots, seconds) each."""
    s = LevelSelection([1, 2, 3, 4])
    for level, won, score, shots, seconds in attempts:
        s.attempted(level, won=won, score=score, shots=shots, seconds=seconds)
    return s


def test_every_level_is_played_once_in_order_first():
    s = LevelSelection([1, 2, 3])
    picks = []
    for won in (False, True, False):  # level 1 lost: the next level still comes first
        picks.append(s.next_level(1000.0))
        s.attempted(picks[-1], won=won, score=30_000 if won else 0, shots=3, seconds=20.0)
    assert picks == [1, 2, 3]


def test_then_the_level_still_unsolved():
    """Levels 1, 2, 4 won with one bird (nothing to save), level 3 lost once: play level 3."""
    s = book((1, True, 30_000, 1, 6.0), (2, True, 30_000, 1, 6.0), (3, False, 0, 3, 18.0), (4, True, 30_000, 1, 6.0))
    assert s.next_level(1000.0) == 3


def test_then_the_win_with_most_birds_to_save():
    """All won in the same time; level 2's best took four birds (30,000 more to save), the others one."""
    s = book(
        (1, True, 40_000, 1, 20.0), (2, True, 25_000, 4, 20.0), (3, True, 40_000, 1, 20.0), (4, True, 40_000, 1, 20.0)
    )
    assert s.next_level(1000.0) == 2


def test_a_level_that_keeps_failing_yields_to_an_improvable_one():
    """Level 3 lost 20 times (a 1-in-22 chance left) against level 2 just won with three birds
    (a 1-in-2 chance of saving up to 20,000): level 2."""
    s = book(
        (1, True, 40_000, 1, 20.0),
        (2, True, 30_000, 3, 20.0),
        *[(3, False, 0, 3, 20.0)] * 20,
        (4, True, 40_000, 1, 20.0),
    )
    assert s.next_level(1000.0) == 2
    for _ in range(30):  # level 2 never improves: its chance falls below level 3's again
        s.attempted(2, won=True, score=30_000, shots=3, seconds=20.0)
    assert s.next_level(1000.0) == 3


def test_the_time_left_rules_out_an_attempt_that_cannot_finish():
    """Level 3 unsolved, its attempts 60 s; the others won with one bird, 6 s: with 10 s left
    level 3 cannot finish, and a 6-s level is played."""
    s = book((1, True, 40_000, 1, 6.0), (2, True, 40_000, 1, 6.0), (3, False, 0, 3, 60.0), (4, True, 40_000, 1, 6.0))
    assert s.next_level(1000.0) == 3
    assert s.next_level(10.0) == 1


def test_with_no_attempt_fitting_the_shortest_is_played():
    """Both unsolved: level 1 lost once in 30 s, level 2 five times in 20 s each. With time to spare
    level 1 (a 1-in-3 chance a 30 s) is the better bet; with 10 s left, the shorter level 2."""
    s = LevelSelection([1, 2])
    for level, times, seconds in ((1, 1, 30.0), (2, 5, 20.0)):
        for _ in range(times):
            s.attempted(level, won=False, score=0, shots=3, seconds=seconds)
    assert s.next_level(1000.0) == 1
    assert s.next_level(10.0) == 2


def test_no_pick_once_the_time_is_spent_or_every_level_stalls():
    s = book((1, True, 40_000, 1, 6.0), (2, True, 40_000, 1, 6.0), (3, True, 40_000, 1, 6.0))
    assert s.next_level(0.0) is None and s.next_level(-1.0) is None
    s = LevelSelection([1, 2])
    for level in (1, 2, 1, 2):  # nothing to shoot at, twice each
        assert s.next_level(100.0) == level
        s.attempted(level, won=False, score=0, shots=0, seconds=0.0)
    assert s.next_level(100.0) is None


def test_a_lower_score_never_lowers_the_book():
    s = book((1, True, 30_000, 2, 10.0), (1, True, 20_000, 1, 10.0), (1, False, 0, 2, 10.0))
    b = s.books[1]
    assert (b.best, b.best_shots, b.failures, b.attempts, b.attempt_seconds) == (30_000, 2, 2, 3, 10.0)
    assert b.gain(0) == pytest.approx((BIRD_SCORE + 1_000) / 4)  # 1 / (2 + 2) of one bird plus the floor
