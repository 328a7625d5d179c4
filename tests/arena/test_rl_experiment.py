"""arena rl experiment: statistics against closed forms, seeded units independent of workers and
backend, resuming a killed experiment, the CSV, claim checks and command-line errors."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from arena import cli
from arena.experiments import fig4_1, run_figure
from arena.experiments.runner import Unit, backend, records_path, run_units
from arena.experiments.stats import CSV_COLUMNS, Series, summarise

# a tiny protocol: 3 methods x 1 k x 2 runs on the pendulum, episodes capped at 50 steps
TINY = fig4_1.Protocol(runs=2, rollouts=(5,), eval_episodes=1, pendulum_steps=50, n_states=100, domains=("pendulum",))
MODULE = "arena.experiments.fig4_1"


def tiny(out_dir, workers=1, name="local", protocol=TINY):
    return run_units(MODULE, "fig4.1", protocol, fig4_1.units(protocol, 0), out_dir, backend(name, workers))


def points(outcome):
    return {r.unit.key: r.points for r in outcome.results}


def test_mean_confidence_interval_and_percentile_band_by_hand():
    s = summarise([1.0, 2.0, 3.0, 4.0, 5.0])
    # mean 3, sample sd sqrt(2.5); t_{0.975, 4} = 2.776445 (tables); percentiles by linear
    # interpolation at positions 0.05 * 4 = 0.2 and 0.95 * 4 = 3.8: 1.2 and 4.8
    half = 2.776445 * math.sqrt(2.5) / math.sqrt(5)
    assert s.mean == 3.0 and s.n == 5
    assert (s.ci_low, s.ci_high) == pytest.approx((3.0 - half, 3.0 + half), abs=1e-5)
    assert (s.p5, s.p95) == pytest.approx((1.2, 4.8))
    one = summarise([7.0])
    assert (one.ci_low, one.ci_high, one.p5, one.p95) == (7.0, 7.0, 7.0, 7.0)
    with pytest.raises(ValueError, match="no values"):
        summarise([])


def test_unit_seeds_depend_on_the_unit_only():
    a = Unit("fig4.1", "pendulum", "LSPI", "5", 0)
    assert a.data_seed == Unit("fig4.1", "pendulum", "LBRL-FVI", "5", 0).data_seed  # same data for every method
    assert a.agent_seed != Unit("fig4.1", "pendulum", "LBRL-FVI", "5", 0).agent_seed
    assert a.data_seed != Unit("fig4.1", "pendulum", "LSPI", "5", 1).data_seed
    assert a.data_seed != Unit("fig4.1", "pendulum", "LSPI", "5", 0, seed=1).data_seed


def test_one_and_two_workers_give_the_same_results(tmp_path):
    one, two = tiny(tmp_path / "one", 1), tiny(tmp_path / "two", 2)
    assert len(one.results) == 6 and points(one) == points(two)
    assert len({tuple(p) for p in map(tuple, points(one).values())}) > 1  # the units differ from each other


def test_a_killed_experiment_resumes_without_redoing_finished_units(tmp_path, monkeypatch):
    full = tiny(tmp_path / "full")
    lines = records_path(tmp_path / "full", "fig4.1").read_text().splitlines()
    part = tmp_path / "part"
    part.mkdir()
    (part / "fig4.1.settings.json").write_text((tmp_path / "full" / "fig4.1.settings.json").read_text())
    records_path(part, "fig4.1").write_text(lines[0] + "\n" + lines[1] + "\n" + lines[2][: len(lines[2]) // 2])
    calls = []
    work = fig4_1.run_unit
    monkeypatch.setattr(fig4_1, "run_unit", lambda p, u: calls.append(u.key) or work(p, u))
    resumed = tiny(part)
    assert resumed.skipped == 2 and resumed.done_now == 4 and len(calls) == 4
    assert points(resumed) == points(full)
    kept = [json.loads(line) for line in records_path(part, "fig4.1").read_text().splitlines()]
    assert len(kept) == 6 and len({(k["method"], k["run"]) for k in kept}) == 6


def test_other_settings_in_the_folder_are_refused(tmp_path):
    tiny(tmp_path)
    other = fig4_1.Protocol(
        runs=2, rollouts=(6,), eval_episodes=1, pendulum_steps=50, n_states=100, domains=("pendulum",)
    )
    with pytest.raises(ValueError, match="rollouts"):
        tiny(tmp_path, protocol=other)


def test_the_csv_png_and_claims_files(tmp_path, monkeypatch):
    monkeypatch.setitem(fig4_1.PROTOCOLS, "smoke", TINY)
    done = run_figure("fig4.1", tmp_path, scale="smoke")
    with open(tmp_path / "fig4.1.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert tuple(rows[0]) == CSV_COLUMNS
    assert sorted(r[2] for r in rows[1:]) == ["LBRL-FVI", "LBRL-LSTD", "LSPI"]  # one x, one panel
    assert all(r[0] == "fig4.1" and r[1] == "pendulum" and r[3] == "5" and r[4] == "2" for r in rows[1:])
    for r in rows[1:]:
        mean, lo, hi, p5, p95 = map(float, r[5:])
        assert lo <= mean <= hi and p5 <= mean <= p95
    assert (tmp_path / "fig4.1.png").stat().st_size > 1000
    text = (tmp_path / "fig4.1.claims.txt").read_text()
    assert len(done.claims) == 2 and text.count("held") == 2


def test_a_chart_suffix_other_than_png_svg_pdf_is_refused_before_the_work(tmp_path):
    with pytest.raises(ValueError, match="not '.jpg'"):
        run_figure("fig4.1", tmp_path, scale="smoke", chart=".jpg")
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_ray_gives_the_same_results_as_local(tmp_path):
    pytest.importorskip("ray")
    assert points(tiny(tmp_path / "ray", 2, "ray")) == points(tiny(tmp_path / "local", 1))


def hand_series(method, runs_by_x):
    return Series(
        "mountain car", method, np.arange(len(runs_by_x), dtype=float), [np.array(v, float) for v in runs_by_x]
    )


def test_a_stability_claim_on_hand_made_results():
    narrow = hand_series("LBRL-LSTD", [[100, 101, 102], [90, 91, 92]])  # band widths 1.8, 1.8
    middle = hand_series("LBRL-FVI", [[100, 110, 120], [90, 100, 110]])  # 18, 18
    wide = hand_series("LSPI", [[100, 300, 500], [90, 500, 910]])  # 360, 738
    curves = {("mountain car", s.method): s for s in (narrow, middle, wide)}
    claim = fig4_1.stability_claim(curves, "mountain car", fig4_1.METHODS, "LBRL-LSTD", "LSPI", "stable")
    assert claim.held and "LBRL-LSTD 2" in claim.numbers and "LSPI 549" in claim.numbers
    curves["mountain car", "LSPI"] = hand_series("LSPI", [[100, 100.5, 101], [90, 90.5, 91]])  # the narrowest
    assert not fig4_1.stability_claim(curves, "mountain car", fig4_1.METHODS, "LBRL-LSTD", "LSPI", "stable").held


@pytest.mark.parametrize(
    "argv, why",
    [
        (["rl", "experiment", "fig9.9", "-o", "x"], "invalid choice: 'fig9.9'"),
        (["rl", "experiment", "fig4.1", "--runs", "0", "-o", "x"], "must be a whole number from 1 up, got 0"),
        (["rl", "experiment", "fig4.1", "--runs", "ten", "-o", "x"], "got 'ten'"),
        (["rl", "experiment", "fig4.1", "--scale", "huge", "-o", "x"], "invalid choice: 'huge'"),
    ],
)
def test_bad_command_lines_say_what(argv, why, capsys):
    with pytest.raises(SystemExit):
        cli.main(argv)
    assert why in capsys.readouterr().err


def test_ray_address_without_ray_is_refused(tmp_path, capsys):
    assert cli.main(["rl", "experiment", "fig4.1", "--ray-address", "a:1", "-o", str(tmp_path)]) == 2
    assert "--ray-address needs --backend ray" in capsys.readouterr().err
