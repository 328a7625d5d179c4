"""The thesis' statistics over runs (Sec. 2.3.2, 4.3.2, 5.3.2): the mean, the 95 % confidence
interval of the mean (Student t, "statistical significance") and the 90 % percentile band
(5th to 95th percentile, "robustness"), per panel, method and x; and the CSV of them."""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import stats as _stats

from arena.experiments.runner import Result

CSV_COLUMNS = ("figure", "panel", "method", "x", "runs", "mean", "ci95_low", "ci95_high", "p5", "p95")


@dataclass(frozen=True)
class Summary:
    """The statistics of ``values`` (one per run)."""

    n: int
    mean: float
    ci_low: float
    ci_high: float
    p5: float
    p95: float

    @property
    def half_width(self) -> float:
        return (self.ci_high - self.ci_low) / 2


def summarise(values: Iterable[float]) -> Summary:
    """mean +- t_{0.975, n-1} s / sqrt(n) (s the sample standard deviation) and the 5th and 95th
    percentiles (numpy's linear interpolation); one run has a zero-width interval.

    >>> s = summarise([1.0, 2.0, 3.0])
    >>> round(s.mean, 3), round(s.ci_high - s.mean, 3)  # t_{0.975, 2} = 4.303, s = 1
    (2.0, 2.484)
    """
    x = np.asarray(list(values), float)
    if not len(x):
        raise ValueError("summarise: no values")
    n, mean = len(x), float(x.mean())
    half = float(_stats.t.ppf(0.975, n - 1) * x.std(ddof=1) / math.sqrt(n)) if n > 1 else 0.0
    p5, p95 = np.percentile(x, [5, 95])
    return Summary(n, mean, mean - half, mean + half, float(p5), float(p95))


@dataclass
class Series:
    """One method's curve in one panel: x values and, per x, the runs' values."""

    panel: str
    method: str
    x: np.ndarray
    values: list[np.ndarray]  # values[i]: the runs' y at x[i]

    def summaries(self) -> list[Summary]:
        return [summarise(v) for v in self.values]

    @property
    def last(self) -> Summary:
        return summarise(self.values[-1])

    def means(self) -> np.ndarray:
        return np.array([v.mean() for v in self.values])


def series(results: list[Result]) -> dict[tuple[str, str], Series]:
    """The results grouped by (panel, method), the points of all runs gathered per x (in order of x)."""
    table: dict[tuple[str, str], dict[float, list[float]]] = {}
    for r in results:
        cell = table.setdefault((r.unit.panel, r.unit.method), {})
        for x, y in r.points:
            cell.setdefault(float(x), []).append(float(y))
    out = {}
    for (panel, method), cell in table.items():
        xs = sorted(cell)
        out[panel, method] = Series(panel, method, np.array(xs), [np.array(cell[x]) for x in xs])
    return out


def write_csv(path: Path, figure: str, curves: dict[tuple[str, str], Series]) -> None:
    """One row per (panel, method, x): the columns of ``CSV_COLUMNS``."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        for s in curves.values():
            for x, v in zip(s.x, s.summaries()):
                w.writerow(
                    [
                        figure,
                        s.panel,
                        s.method,
                        f"{x:g}",
                        v.n,
                        f"{v.mean:.6g}",
                        f"{v.ci_low:.6g}",
                        f"{v.ci_high:.6g}",
                        f"{v.p5:.6g}",
                        f"{v.p95:.6g}",
                    ]
                )
