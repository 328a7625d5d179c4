"""The charts every command draws, on matplotlib's object-oriented API with the Agg backend
attached explicitly (no pyplot, never a display): a figure of one or more axes in one house
style, saving as PNG, SVG or PDF by the path's suffix, and the kinds of chart drawn into an
axes: box plots per group with a mark per group, bars, and a mean line over a shaded band
with confidence bars (the thesis' Figs. 2.1 and 5.3: methods told apart by the line's style).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}
DPI = 150  # of a PNG; SVG and PDF are vector
LINESTYLES = ("-", "--", ":", "-.")  # solid, dashed, dotted, dash-dotted


def colour(k: int) -> str:
    """The k-th colour of matplotlib's default cycle (tab10)."""
    return f"C{k % 10}"


def figure(
    rows: int = 1,
    columns: int = 1,
    *,
    size: tuple[float, float] = (6.4, 4.0),
    sharex: bool = False,
    height_ratios: Sequence[float] | None = None,
) -> tuple[Figure, list[Axes]]:
    """A figure of ``rows`` x ``columns`` axes (row by row), ``size`` in inches, laid out by
    matplotlib's constrained layout: light grid lines, no top or right frame."""
    fig = Figure(figsize=size, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.subplots(rows, columns, squeeze=False, sharex=sharex, height_ratios=height_ratios)
    axes = list(grid.ravel())
    for ax in axes:
        ax.grid(True, color="0.88", linewidth=0.6)
        ax.set_axisbelow(True)
        ax.spines[["top", "right"]].set_visible(False)
    return fig, axes


def format_of(path: str | Path) -> str:
    """The format a chart at ``path`` is written in, from its suffix: png, svg or pdf.

    >>> format_of("plots/wins.SVG")
    'svg'
    """
    path = Path(path)
    kind = FORMATS.get(path.suffix.lower())
    if kind is None:
        raise ValueError(f"{path}: a chart is written as {', '.join(FORMATS)}, not {path.suffix or 'no suffix'!r}")
    return kind


def save(fig: Figure, path: str | Path) -> Path:
    """Write ``fig`` to ``path`` as PNG, SVG or PDF, as its suffix says; creates the folder."""
    kind = format_of(path)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format=kind)
    return path


def _offsets(n: int) -> tuple[np.ndarray, float]:
    """Where ``n`` side-by-side items sit about their group's centre, and the width of each."""
    width = 0.8 / max(n, 1)
    return (np.arange(n) - (n - 1) / 2) * width, width


def box_plot(
    ax: Axes,
    groups: Sequence[str],
    series: Mapping[str, Sequence[Sequence[float]]],
    *,
    marks: Sequence[float | None] | None = None,
    mark_label: str = "",
) -> None:
    """Per group (x axis) one box per series side by side: the box from Q1 to Q3 (numpy's
    linear percentiles) with the median, whiskers to the furthest values within 1.5 IQR, the
    values beyond as dots (a box of no height: its median in the series' colour);
    ``series[name][g]`` are group g's values (an empty group draws no box). ``marks[g]``
    (None: none) is drawn as a dashed black line across group g's boxes."""
    offsets, width = _offsets(len(series))
    for k, (name, per_group) in enumerate(series.items()):
        filled = [(g, np.asarray(v, float)) for g, v in enumerate(per_group) if len(v)]
        if not filled:
            continue
        drawn = ax.boxplot(
            [v for _, v in filled],
            positions=[g + offsets[k] for g, _ in filled],
            widths=0.85 * width,
            patch_artist=True,
            manage_ticks=False,
            boxprops={"facecolor": colour(k), "edgecolor": "0.2", "alpha": 0.85},
            medianprops={"color": "black", "linewidth": 1.5},
            whiskerprops={"color": "0.2"},
            capprops={"color": "0.2"},
            flierprops={"marker": ".", "markerfacecolor": colour(k), "markeredgecolor": colour(k)},
        )
        drawn["boxes"][0].set_label(name)
        for (_, v), median in zip(filled, drawn["medians"]):
            if np.ptp(np.percentile(v, [25, 75])) == 0:  # one run, or all alike: no box, the median in colour
                median.set(color=colour(k), linewidth=3)
    if marks is not None and any(m is not None for m in marks):
        half = 0.45
        xs = [x for g, m in enumerate(marks) if m is not None for x in (g - half, g + half, np.nan)]
        ys = [y for m in marks if m is not None for y in (m, m, np.nan)]
        ax.plot(xs, ys, color="black", linestyle="--", linewidth=1.2, label=mark_label)
    ax.set_xticks(range(len(groups)), groups)
    ax.set_xlim(-0.6, len(groups) - 0.4)
    ax.xaxis.grid(False)


def grouped_bars(ax: Axes, groups: Sequence[str], series: Mapping[str, Sequence[float]]) -> None:
    """Per group (x axis) one bar per series side by side, in the series' colours (as
    :func:`box_plot` places its boxes); integer ticks on the value axis."""
    offsets, width = _offsets(len(series))
    for k, (name, values) in enumerate(series.items()):
        ax.bar(np.arange(len(values)) + offsets[k], values, 0.85 * width, color=colour(k), label=name)
    ax.set_xticks(range(len(groups)), groups)
    ax.set_xlim(-0.6, len(groups) - 0.4)
    ax.xaxis.grid(False)
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))


def bar_chart(labels: Sequence[str], values: Sequence[float], title: str, ylabel: str) -> Figure:
    """One bar per label in its own colour, its value written above it."""
    fig, (ax,) = figure(size=(max(4.0, 1.2 + 0.9 * len(labels)), 3.6))
    bars = ax.bar(range(len(labels)), values, 0.6, color=[colour(k) for k in range(len(labels))])
    ax.bar_label(bars, fmt="%g", padding=2)
    ax.set_xticks(range(len(labels)), labels)
    ax.xaxis.grid(False)
    ax.set_ylim(0, max([*values, 1]) * 1.15)
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set(title=title, ylabel=ylabel)
    return fig


def band_line(
    ax: Axes,
    x: np.ndarray,
    mean: np.ndarray,
    band: tuple[np.ndarray, np.ndarray],
    *,
    label: str,
    k: int = 0,
    linestyle: str = "-",
    errors: tuple[np.ndarray, np.ndarray] | None = None,
    bars: int = 12,
) -> None:
    """A mean line in colour ``k`` and ``linestyle`` over its band ``(low, high)`` shaded, and
    if ``errors`` are given ``(low, high)`` as error bars at about ``bars`` of the x positions
    (staggered by ``k``, so the bars of several lines do not overlap). A single point is marked."""
    x, mean = np.asarray(x, float), np.asarray(mean, float)
    ax.fill_between(x, band[0], band[1], color=colour(k), alpha=0.15, linewidth=0)
    ax.plot(
        x, mean, color=colour(k), linestyle=linestyle, linewidth=1.6, label=label, marker="o" if len(x) == 1 else None
    )
    if errors is not None:
        step = max(1, len(x) // bars)
        i = np.arange(k % step, len(x), step)
        yerr = np.maximum(0.0, [mean[i] - np.asarray(errors[0])[i], np.asarray(errors[1])[i] - mean[i]])
        ax.errorbar(x[i], mean[i], yerr=yerr, fmt="none", ecolor=colour(k), elinewidth=1.0, capsize=2.5)


def legend(ax: Axes, **kwargs) -> None:
    """The axes' legend in the house style: no frame, long enough handles to tell the line styles apart."""
    ax.legend(frameon=False, handlelength=3.0, fontsize="small", **kwargs)
