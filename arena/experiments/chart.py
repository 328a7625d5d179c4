"""The thesis' figure style (arena/charts.py on matplotlib): per panel, each method's mean as a
line, its 95 % confidence interval of the mean as error bars and its 90 % percentile band
(5th to 95th percentile) shaded, the methods told apart by colour and by the line styles of
the thesis' captions (Fig. 2.1: "the solid line shows RVMTD, while the dashed line shows
GPTD"; Fig. 5.3: "the dashed line shows CTBRL, the dotted line shows LBRL, the solid line
shows LSPI, while the dash-dotted line shows GPRL"). Panels are laid out in a grid under a
caption."""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import ScalarFormatter

from arena.charts import LINESTYLES, band_line, figure, legend
from arena.experiments.stats import Series

CAPTION_STYLES = {"RVMTD": "-", "GPTD": "--", "CTBRL": "--", "LBRL": ":", "LSPI": "-", "GP-RL": "-."}
PANEL_SIZE = (5.0, 3.6)  # inches
FEW_X = 8  # a panel with at most this many x values has a tick at each


@dataclass
class Panel:
    """One chart: a title, axis labels and the series drawn in it (in legend order)."""

    title: str
    xlabel: str
    ylabel: str
    series: list[Series]
    log_x: bool = False


def line_styles(methods: Sequence[str]) -> dict[str, str]:
    """Each method's line style: the thesis captions' own where they name the method, the
    styles left over in order for the others (so no two methods of a figure share a style
    while styles last).

    >>> line_styles(["LBRL-FVI", "LBRL-LSTD", "LSPI"])
    {'LBRL-FVI': '--', 'LBRL-LSTD': ':', 'LSPI': '-'}
    """
    taken = {CAPTION_STYLES[m] for m in methods if m in CAPTION_STYLES}
    free = iter([s for s in LINESTYLES if s not in taken] or LINESTYLES)
    out: dict[str, str] = {}
    for m in methods:
        out[m] = CAPTION_STYLES.get(m) or next(free, LINESTYLES[len(out) % len(LINESTYLES)])
    return out


def draw_panel(ax: Axes, panel: Panel, order: Sequence[str], bars: int = 12) -> None:
    """``panel`` into ``ax``: bands (5-95 %), mean lines and 95 % CI bars at about ``bars`` x
    positions; ``order`` is the figure's methods, giving each its colour and line style. The
    value axis spans the bands and means (a few runs' t quantile can make a CI far wider: its
    bars are clipped)."""
    styles = line_styles(order)
    lo, hi = np.inf, -np.inf
    for s in panel.series:
        st = s.summaries()
        mean = np.array([v.mean for v in st])
        p5, p95 = np.array([v.p5 for v in st]), np.array([v.p95 for v in st])
        band_line(
            ax,
            s.x,
            mean,
            (p5, p95),
            label=s.method,
            k=list(order).index(s.method),
            linestyle=styles[s.method],
            errors=(np.array([v.ci_low for v in st]), np.array([v.ci_high for v in st])),
            bars=bars,
        )
        lo, hi = min(lo, p5.min(), mean.min()), max(hi, p95.max(), mean.max())
    if panel.series:
        pad = 0.05 * max(hi - lo, 1e-6)
        ax.set_ylim(lo - pad, hi + pad)
        legend(ax)
    if panel.log_x:
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(ScalarFormatter())  # 10, 100, 1000
    xs = sorted({float(x) for s in panel.series for x in s.x})
    if 0 < len(xs) <= FEW_X:  # a few settings (rollouts k): a tick at each
        ax.set_xticks(xs, [f"{x:g}" for x in xs])
    ax.set_title(panel.title, fontsize="medium")
    ax.set(xlabel=panel.xlabel, ylabel=panel.ylabel)


def panels_figure(panels: Sequence[Panel], title: str, columns: int = 2) -> Figure:
    """The panels in a grid of ``columns`` (empty cells hidden), ``title`` as the caption above."""
    columns = max(1, min(columns, len(panels)))
    rows = max(1, -(-len(panels) // columns))
    w, h = PANEL_SIZE
    fig, axes = figure(rows, columns, size=(w * columns, h * rows + 0.5))
    order = list(dict.fromkeys(s.method for p in panels for s in p.series))
    for ax, panel in zip(axes, panels):
        draw_panel(ax, panel, order)
    for ax in axes[len(panels) :]:
        ax.set_visible(False)
    fig.suptitle(textwrap.fill(title, int(11 * w * columns)), fontsize="medium")
    return fig
