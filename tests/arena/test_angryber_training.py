"""Training AngryBER on generated levels only (docs/agents.md, section 12): the seed ranges
``generated:A-B`` parse, a range reaching into the held-out seeds 1000-1019 is refused, the
difficulty is taken in turn by seed, and the training levels and the held-out levels are
different levels."""

import json

import pytest

from arena.birds.training import (
    HELD_OUT_SEEDS,
    difficulty_of,
    generated_levels,
    parse_difficulties,
    parse_seed_range,
    training_levels,
    training_seeds,
)
from arena.cli import main


def test_seed_ranges_parse_with_both_ends_included():
    assert parse_seed_range("0-41") == range(0, 42)
    assert list(parse_seed_range("7")) == [7]
    assert len(parse_seed_range(" 100-199 ")) == 100
    for bad in ("5-3", "a-b", "", "-1", "3-"):
        with pytest.raises(ValueError):
            parse_seed_range(bad)


def test_a_training_range_never_reaches_into_the_held_out_seeds():
    assert HELD_OUT_SEEDS == range(1000, 1020)
    assert training_seeds("generated:0-999") == range(0, 1000)
    assert training_seeds("generated:1020-1500") == range(1020, 1501)
    for overlapping in ("generated:990-1000", "generated:1019-1030", "generated:1005", "generated:0-5000"):
        with pytest.raises(ValueError, match="held-out"):
            training_seeds(overlapping)


def test_difficulties_are_taken_in_turn_by_seed():
    assert parse_difficulties("1-5") == (1, 2, 3, 4, 5)
    assert parse_difficulties("1,3,5") == (1, 3, 5)
    with pytest.raises(ValueError):
        parse_difficulties("4-6")
    assert [difficulty_of(s, (1, 3, 5)) for s in range(6)] == [1, 3, 5, 1, 3, 5]
    held = [difficulty_of(s) for s in HELD_OUT_SEEDS]  # 1000 = 0 mod 5: 1..5, four times over
    assert held == [1, 2, 3, 4, 5] * 4


def test_training_levels_and_held_out_levels_are_different_levels(tmp_path):
    train = training_levels(["generated:0-2"], tmp_path / "train")
    held = generated_levels(HELD_OUT_SEEDS[:3], tmp_path / "held")
    assert [p.name for p in train] == ["gen-d1-s0.json", "gen-d2-s1.json", "gen-d3-s2.json"]
    assert [p.name for p in held] == ["gen-d1-s1000.json", "gen-d2-s1001.json", "gen-d3-s1002.json"]

    def body(path):  # the level without its name (which names its seed)
        level = json.loads(path.read_text())
        level.pop("name")
        return json.dumps(level, sort_keys=True)

    assert not {body(p) for p in train} & {body(p) for p in held}
    again = generated_levels(range(0, 1), tmp_path / "train")  # written once, then reused
    assert again == train[:1] and body(again[0]) == body(train[0])


def test_training_in_a_log_writes_a_bar_a_pass_not_a_bar_a_line(tmp_path, capsys):
    """Off a terminal a bar is a line every 5 % of its levels (arena/progress.py): one pass over
    the 7 tutorial levels writes at most 7 + 1 bar lines, however many shots it plays."""
    out = tmp_path / "model.npz"
    assert main(["train", "angryber1", "--levels", "tutorial", "--passes", "1", "-o", str(out)]) == 0
    bar_lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("pass 1/1:")]
    assert 1 <= len(bar_lines) <= 8, bar_lines


def test_rl_pacman_training_in_a_log_writes_a_bar_a_phase(tmp_path, capsys):
    """40 episodes a phase: a line at the start and after every 2 episodes (5 %), at most 21 a phase."""
    words = ["train", "rl-pacman", "--episodes-phase1", "40", "--episodes-phase2", "40", "-o", str(tmp_path / "q.npz")]
    assert main(words) == 0
    err = capsys.readouterr().err.splitlines()
    for phase in (1, 2):
        lines = [line for line in err if line.startswith(f"phase {phase}:")]
        assert 1 <= len(lines) <= 21, lines
