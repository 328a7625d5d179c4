"""arena/charts.py and the charts built on it: valid PNG, SVG and PDF files of the figure's size;
box plots, bars, bands and confidence bars where the statistics put them; the tournament's
3-star marks and wins; the thesis' line styles."""

from __future__ import annotations

import math
import re
import struct
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.patches import PathPatch, Rectangle

from arena.charts import DPI, band_line, bar_chart, box_plot, figure, save
from arena.experiments.chart import Panel, line_styles, panels_figure
from arena.experiments.stats import Series
from arena.pacman.figures import Curve, draw_curves, fig_6_5_figure, fig_6_6_figure
from arena.sim.birds import LEVELS
from arena.tournament.report import scores_chart, summarise, write_summary

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))


def small():
    fig, (ax,) = figure(size=(4.0, 3.0))
    box_plot(ax, ["01", "02"], {"a": [[1, 2, 3], [4, 5]], "b": [[2], []]}, marks=[2.5, None], mark_label="m")
    return fig


def test_a_chart_is_written_as_png_svg_or_pdf_of_its_size(tmp_path):
    png, svg, pdf = (save(small(), tmp_path / "sub" / f"c.{kind}") for kind in ("png", "svg", "pdf"))
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    assert struct.unpack(">II", data[16:24]) == (4 * DPI, 3 * DPI)
    root = ET.parse(svg).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert (root.get("width"), root.get("height")) == ("288pt", "216pt")  # 72 points an inch
    data = pdf.read_bytes()
    assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")
    box = re.search(rb"/MediaBox \[ ?0 0 ([\d.]+) ([\d.]+) ?\]", data)
    assert box and (float(box[1]), float(box[2])) == (288, 216)


def test_a_chart_path_must_say_png_svg_or_pdf(tmp_path):
    with pytest.raises(ValueError, match=r"\.png, \.svg, \.pdf, not '\.jpg'"):
        save(small(), tmp_path / "c.jpg")
    assert not (tmp_path / "c.jpg").exists()


def test_a_box_spans_the_quartiles_and_the_values_beyond_the_whiskers_are_dots():
    # numpy's linear percentiles of 1..5, 100: Q1 2.25, median 3.5, Q3 4.75; IQR 2.5, so the
    # whiskers end at 1 and 5 (within 4.75 + 3.75) and 100 is drawn alone
    fig, (ax,) = figure()
    box_plot(ax, ["01"], {"a": [[1, 2, 3, 4, 5, 100]]})
    (box,) = [p for p in ax.patches if isinstance(p, PathPatch)]
    ys = box.get_path().vertices[:, 1]
    assert (ys.min(), ys.max()) == pytest.approx((2.25, 4.75))
    ydata = [tuple(line.get_ydata()) for line in ax.lines]
    assert (3.5, 3.5) in ydata and (100.0,) in ydata
    whiskers = sorted(sorted(y) for y in ydata if len(y) == 2 and y[0] != y[1])
    assert whiskers == [[1.0, 2.25], [4.75, 5.0]]
    assert ax.get_legend_handles_labels()[1] == ["a"]


def test_a_tournament_chart_marks_each_levels_three_stars_and_shows_the_wins():
    lines = [
        {"bot": bot, "pack": "p", "run": r, "level": n, "score": s, "won": s > 0}
        for bot, scores in (("a", {1: [0, 30000, 41000], 2: [0, 0, 0]}), ("b", {1: [25000, 0, 0], 2: [5, 7, 0]}))
        for n, runs in scores.items()
        for r, s in enumerate(runs)
    ]
    summary = summarise(lines, ["a", "b"], {"p": TUTORIAL[:2]})
    three = [next(r.three_stars for r in summary.rows if r.level == n) for n in (1, 2)]
    assert all(t > 0 for t in three)
    above, below = scores_chart("p", 2, lines, ["a", "b"], three).axes
    (mark,) = [line for line in above.lines if line.get_label() == "3-star threshold"]
    y, x = np.asarray(mark.get_ydata(), float), np.asarray(mark.get_xdata(), float)
    assert np.allclose(y, [three[0], three[0], np.nan, three[1], three[1], np.nan], equal_nan=True)
    assert np.allclose(x, [-0.45, 0.45, np.nan, 0.55, 1.45, np.nan], equal_nan=True)  # across each level's boxes
    assert "3-star threshold" in above.get_legend_handles_labels()[1]
    heights = sorted(
        (round(p.get_x() + p.get_width() / 2, 1), p.get_height())
        for p in below.patches
        if isinstance(p, Rectangle) and p.get_width() < 1
    )
    assert heights == [(-0.2, 2), (0.2, 1), (0.8, 0), (1.2, 2)]  # a: 2 and 0 runs won, b: 1 and 2
    assert below.get_ylabel() == "runs won" and below.get_ylim() == (0, 3)  # of 3 runs


def test_the_tournament_charts_keep_their_names_in_any_format(tmp_path):
    lines = [{"bot": "a", "pack": "p", "run": 0, "level": 1, "score": 30000, "won": True}]
    summary = summarise(lines, ["a"], {"p": TUTORIAL[:1]})
    write_summary(summary, lines, {"p": TUTORIAL[:1]}, tmp_path, charts=".svg")
    charts = [p.relative_to(tmp_path).as_posix() for p in summary.files if p.parent.name == "plots"]
    assert charts == ["plots/scores-p.svg", "plots/wins.svg"]
    assert all(ET.parse(tmp_path / c).getroot().tag.endswith("svg") for c in charts)


def test_a_three_star_mark_is_left_out_where_a_level_has_none():
    fig, (ax,) = figure()
    box_plot(ax, ["01", "02"], {"a": [[1.0], [2.0]]}, marks=[None, 7.0], mark_label="3-star threshold")
    (mark,) = [line for line in ax.lines if line.get_label() == "3-star threshold"]
    assert np.allclose(mark.get_ydata(), [7.0, 7.0, np.nan], equal_nan=True)


def test_a_bar_chart_writes_each_value_above_its_bar():
    (ax,) = bar_chart(["naive", "angryber2"], [3, 7], "levels won", "wins").axes
    assert [p.get_height() for p in ax.patches] == [3, 7]
    assert [t.get_text() for t in ax.texts] == ["3", "7"]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["naive", "angryber2"]


def test_the_thesis_captions_line_styles():
    # Fig. 5.3: CTBRL dashed, LBRL dotted, LSPI solid, GP-RL dash-dotted; Fig. 2.1: RVMTD solid, GPTD dashed
    assert line_styles(["CTBRL", "LBRL", "GP-RL", "LSPI"]) == {"CTBRL": "--", "LBRL": ":", "GP-RL": "-.", "LSPI": "-"}
    assert line_styles(["RVMTD", "GPTD"]) == {"RVMTD": "-", "GPTD": "--"}
    assert len(set(line_styles(["LBRL-LSTD", "LSPI"]).values())) == 2


def three_runs(panel, method, shift):
    return Series(panel, method, np.array([1.0, 2.0, 3.0]), [np.array([1.0, 2.0, 3.0]) + shift] * 3)


def test_a_panel_draws_the_mean_its_95_percent_bars_and_its_5_to_95_percent_band():
    # runs 1, 2, 3: mean 2, t_{0.975, 2} = 4.303 and s = 1, so the CI is 2 -+ 2.484; percentiles 1.1, 2.9
    panels = [
        Panel("mountain car", "episode", "steps", [three_runs("mc", m, 0.0) for m in ("CTBRL", "LSPI")]),
        Panel("pendulum", "episode", "steps", [three_runs("p", "LBRL", 0.0)]),
        Panel("pendulum, offline", "rollouts k", "steps", [three_runs("po", "GP-RL", 0.0)], log_x=True),
    ]
    fig = panels_figure(panels, "Fig. 5.3: a caption", columns=2)
    assert tuple(fig.get_size_inches()) == pytest.approx((10.0, 7.7))
    first, second, third, empty = fig.axes
    assert not empty.get_visible() and third.get_xscale() == "log"
    styles = {
        line.get_label(): line.get_linestyle()
        for ax in fig.axes
        for line in ax.lines
        if not line.get_label().startswith("_")
    }
    assert styles == {"CTBRL": "--", "LSPI": "-", "LBRL": ":", "GP-RL": "-."}
    assert np.allclose(first.lines[0].get_ydata(), [2.0, 2.0, 2.0])
    half = 4.302653 / math.sqrt(3)
    (bars,) = [c for c in first.collections if isinstance(c, LineCollection)][:1]
    for seg in bars.get_segments():
        assert sorted(seg[:, 1]) == pytest.approx([2 - half, 2 + half], abs=1e-5)
    band = [c for c in first.collections if isinstance(c, PolyCollection)][0]
    ys = band.get_paths()[0].vertices[:, 1]
    assert (ys.min(), ys.max()) == pytest.approx((1.1, 2.9))
    assert first.get_ylim() == pytest.approx((1.1 - 0.09, 2.9 + 0.09))  # the band and means; the CI is clipped
    assert [t.get_text() for t in first.get_legend().get_texts()] == ["CTBRL", "LSPI"]
    assert fig.get_suptitle() == "Fig. 5.3: a caption"
    assert [t.get_text() for t in third.get_xticklabels()] == ["1", "2", "3"]  # few settings: a tick at each


def test_band_line_marks_a_lone_point():
    fig, (ax,) = figure()
    band_line(ax, np.array([5.0]), np.array([1.0]), (np.array([0.5]), np.array([1.5])), label="x")
    assert ax.lines[0].get_marker() == "o"


def test_the_rl_pacman_curves_are_means_over_a_band_of_one_std():
    x = np.arange(1, 5)
    runs = np.array([[10.0, 8, 6, 4], [14, 12, 10, 8]])  # mean 12, 10, 8, 6; std 2
    curves = [Curve("lambda = 0", x, runs), Curve("lambda = 0.8", x, runs + 100)]
    fig, (ax,) = figure()
    draw_curves(ax, curves, "t", "episode", "steps")
    assert [line.get_linestyle() for line in ax.lines] == ["-", "--"]
    assert np.allclose(ax.lines[0].get_ydata(), [12, 10, 8, 6])
    ys = ax.collections[0].get_paths()[0].vertices[:, 1]
    assert (ys.min(), ys.max()) == pytest.approx((4, 14))
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["lambda = 0", "lambda = 0.8"]
    (one,) = fig_6_5_figure(curves, seed=4).axes
    assert one.get_ylabel() == "steps to clear the maze" and len(one.lines) == 2
    assert one.get_title().endswith("band ±1 std, seed 4)")
    fig = fig_6_6_figure((Curve("level completion", x, runs), Curve("wins", x, runs)), window=3, seed=9)
    a, b = fig.axes
    assert a.get_ylim() == b.get_ylim() == (0, 100) and "last 3 episodes" in b.get_title()
    assert fig.get_suptitle() == "Fig. 6.6: learning with ghosts (pink, 2 runs, seed 9)"


def test_a_box_of_no_height_shows_its_median_in_the_series_colour():
    fig, (ax,) = figure()
    box_plot(ax, ["01"], {"a": [[1.0, 2.0, 3.0]], "b": [[7.0, 7.0]]})
    medians = [
        (tuple(line.get_ydata()), line.get_color())
        for line in ax.lines
        if len(line.get_xdata()) == 2 and line.get_color() != "0.2"
    ]  # not the whiskers and caps
    assert medians == [((2.0, 2.0), "black"), ((7.0, 7.0), "C1")]
