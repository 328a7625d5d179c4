"""The arithmetic of AngryBER's targets (arena/birds/targets.py) on a summary made by hand:
two packs of two levels and one held-out level, every figure below worked out by hand."""

from arena.birds.targets import Scores, bot_table, checks, seed_spread, share
from arena.tournament.report import LevelStats

STARS = {("ep1", 1): 30000, ("ep1", 2): 50000, ("ep2", 1): 40000, ("ep2", 2): 60000, ("ho", 1): 20000}
# bot -> level -> (mean, max, win rate)
TABLE = {
    "naive": {
        ("ep1", 1): (20000, 25000, 1.0),  # 67 % of 3 stars: not hard
        ("ep1", 2): (25000, 30000, 1.0),  # 50 %: hard
        ("ep2", 1): (20000, 30000, 1.0),  # 50 %: hard
        ("ep2", 2): (40000, 45000, 0.85),  # 67 %: not hard
        ("ho", 1): (10000, 12000, 1.0),
    },
    "angryber1": {
        ("ep1", 1): (28000, 30000, 1.0),
        ("ep1", 2): (40000, 49000, 1.0),
        ("ep2", 1): (35000, 41000, 1.0),
        ("ep2", 2): (50000, 60000, 1.0),
        ("ho", 1): (12000, 15000, 1.0),
    },
    "angryber2": {
        ("ep1", 1): (27000, 31000, 1.0),
        ("ep1", 2): (45000, 50000, 0.9),
        ("ep2", 1): (30000, 39990, 1.0),
        ("ep2", 2): (55000, 61000, 0.9),
        ("ho", 1): (14000, 16000, 1.0),
    },
    "java": {
        ("ep1", 1): (26000, 0, 1.0),
        ("ep1", 2): (30000, 0, 1.0),
        ("ep2", 1): (25000, 0, 1.0),
        ("ep2", 2): (56000, 0, 1.0),
    },
}


def rows(table):
    return [
        LevelStats(pack, level, f"l{level}", STARS[(pack, level)], bot, 30, mean, 0.0, mean, 0.0, 0.0, top, rate)
        for bot, levels in table.items()
        for (pack, level), (mean, top, rate) in levels.items()
    ]


def test_the_counts_of_the_thesis_42_levels_scale_up_to_the_levels_played():
    assert [share(34, 42), share(30, 42), share(41, 42)] == [34, 30, 41]
    assert [share(34, 4), share(30, 4), share(41, 4)] == [4, 3, 4]  # 3.24, 2.86, 3.90 rounded up


def test_totals_wins_stars_and_hard_levels():
    s = Scores(rows(TABLE))
    assert s.total("angryber2", ["ep1"]) == 72000 and s.total("angryber1", ["ep1"]) == 68000
    assert s.total("angryber2", ["ep2"]) == s.total("angryber1", ["ep2"]) == 85000
    assert s.won("naive", ["ep1", "ep2"]) == 3  # 85 % on ep2/2
    assert s.won("angryber2", ["ep1", "ep2"]) == 4  # 90 % counts
    assert s.three_stars("angryber2", ["ep1", "ep2"]) == 3  # 39990 < 40000; 50000 = 50000 counts
    assert s.three_stars("angryber1", ["ep1", "ep2"]) == 3
    assert s.hard(["ep1", "ep2"]) == [("ep1", 2), ("ep2", 1)]  # 25000 < 30000, 20000 < 24000
    assert s.above("angryber2", "java", s.levels(["ep1", "ep2"])) == 3


def test_every_target_holds_or_not_as_worked_out():
    s = Scores(rows(TABLE))
    got = [(c.measured, c.holds) for c in checks(s, ["ep1", "ep2"], "ho", ["java"], 42.0)]
    assert got == [
        ("72000 vs 68000", True),  # ep1
        ("85000 vs 85000", False),  # ep2: level, not above
        ("1/2: ep1/2, ep2/1", False),  # 45000 > 40000 but 30000 < 35000: not most
        ("3/4", False),  # angryber2 3 stars: needs 4 of 4
        ("3/4", True),  # angryber1: needs 3 of 4
        ("4/4 and 4/4", True),
        ("3/4", False),  # above java: needs 4 of 4
        ("14000 / 10000 = 1.40", True),
        ("42.0 ms", True),
    ]


def test_the_spread_across_training_seeds():
    other = {bot: dict(levels) for bot, levels in TABLE.items()}
    other["angryber2"][("ep1", 1)] = (20000, 31000, 1.0)  # ep1: 65000 - 68000 = -3000
    spread = seed_spread({"seed-1": Scores(rows(TABLE)), "seed-2": Scores(rows(other))}, "ep1")
    assert spread.leads == (4000, -3000) and spread.mean == 500
    c = spread.check()
    assert c.measured == "lead mean +500, min -3000, max +4000" and c.holds is False


def test_the_bot_table_rows():
    s = Scores(rows(TABLE))
    lines = bot_table(s, ["naive", "angryber2"], ["ep1", "ep2"], "ho").splitlines()
    assert lines[2] == "| naive | 45000 | 60000 | 10000 | 3 | 0 | 4 |"  # no 3 stars; A2 above on all 4
    assert lines[3] == "| angryber2 | 72000 | 85000 | 14000 | 4 | 3 | - |"


def test_a_competition_round_ranks_angryber2_against_every_other_bot():
    s = Scores(rows(TABLE))
    ranking = [(c.target, c.measured, c.holds) for c in checks(s, ["ep1", "ep2"], competition=True)][-2:]
    assert ranking == [
        # ep1: 72000 against naive 45000, angryber1 68000, java 56000: first
        (
            "ep1 round: AngryBER2's sum of best scores above every other bot's",
            "72000 vs naive 45000, angryber1 68000, java 56000",
            True,
        ),
        # ep2: 85000 ties angryber1's 85000: not above
        (
            "ep2 round: AngryBER2's sum of best scores above every other bot's",
            "85000 vs naive 60000, angryber1 85000, java 81000",
            False,
        ),
    ]
