"""Charts drawn with OpenCV (already a dependency, so no plotting library is needed): the
axis ticks and colours every chart shares, box plots and bar charts. Images are RGB
``numpy`` arrays (H x W x 3, uint8), written with ``arena.files.write_png``."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

COLOURS = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40))  # RGB
BLACK, GREY, WHITE = (0, 0, 0), (200, 200, 200), (255, 255, 255)


def ticks(lo: float, hi: float, n: int = 5) -> np.ndarray:
    """Round tick values (1, 2 or 5 times a power of ten apart) covering [lo, hi] in at most ``n`` steps.

    >>> ticks(0, 100).tolist()
    [0.0, 20.0, 40.0, 60.0, 80.0, 100.0]
    """
    span = max(hi - lo, 1e-9)
    step = 10 ** np.floor(np.log10(span / n))
    for m in (1, 2, 5, 10):
        if span / (m * step) <= n:
            step *= m
            break
    return np.arange(np.ceil(lo / step) * step, hi + step / 2, step)


def _frame(width: int, height: int, title: str, ylabel: str, ylim: tuple[float, float],
           margins: tuple[int, int, int, int]):
    """A white canvas with a title, horizontal grid lines at the ticks and their labels;
    returns it and ``v(y)``, the pixel row of value y."""
    import cv2

    left, right, top, bottom = margins
    img = np.full((height, width, 3), 255, np.uint8)
    y0, y1 = ylim

    def v(y: float) -> int:
        return int(round(height - bottom - (y - y0) / (y1 - y0) * (height - top - bottom)))

    font = cv2.FONT_HERSHEY_SIMPLEX
    for t in ticks(y0, y1):
        cv2.line(img, (left, v(t)), (width - right, v(t)), GREY, 1)
        cv2.putText(img, f"{t:g}", (4, v(t) + 4), font, 0.4, BLACK, 1, cv2.LINE_AA)
    cv2.rectangle(img, (left, top), (width - right, height - bottom), BLACK, 1)
    cv2.putText(img, title, (left, 18), font, 0.55, BLACK, 1, cv2.LINE_AA)
    cv2.putText(img, ylabel, (4, top - 8), font, 0.4, BLACK, 1, cv2.LINE_AA)
    return img, v


def _legend(img: np.ndarray, labels: Sequence[str], right: int, y: int) -> None:
    """A colour swatch and label per series, in a row ending at the right margin, at height ``y``."""
    import cv2

    font = cv2.FONT_HERSHEY_SIMPLEX
    x = img.shape[1] - right
    for k in reversed(range(len(labels))):
        (tw, _), _ = cv2.getTextSize(labels[k], font, 0.45, 1)
        x -= tw + 34
        cv2.rectangle(img, (x, y - 5), (x + 20, y + 5), COLOURS[k % len(COLOURS)], -1)
        cv2.putText(img, labels[k], (x + 26, y + 5), font, 0.45, BLACK, 1, cv2.LINE_AA)


def box_plot(groups: Sequence[str], series: dict[str, Sequence[Sequence[float]]], title: str, ylabel: str,
             height: int = 420) -> np.ndarray:
    """Per group (x axis) one box per series side by side: the box from Q1 to Q3 with the
    median, whiskers to the furthest values within 1.5 IQR, the values beyond as dots.
    ``series[name][g]`` are the values of group ``g`` (an empty group draws nothing)."""
    import cv2

    names = list(series)
    left, right, top, bottom = 70, 20, 56, 50
    slot = max(16 * len(names) + 12, 40)
    width = max(left + right + slot * len(groups), 100 * len(names) + 260)
    values = [x for s in series.values() for g in s for x in g] or [0.0]
    lo, hi = min(min(values), 0.0), max(values)
    img, v = _frame(width, height, title, ylabel, (lo, hi + 0.05 * max(hi - lo, 1.0)), (left, right, top, bottom))
    box = (slot - 10) // len(names)
    for g, group in enumerate(groups):
        x0 = left + g * slot + 5
        cv2.putText(img, group[:6], (x0, height - bottom + 16 + 12 * (g % 2)), cv2.FONT_HERSHEY_SIMPLEX, 0.35,
                    BLACK, 1, cv2.LINE_AA)
        for k, name in enumerate(names):
            data = np.asarray(series[name][g], float)
            if not len(data):
                continue
            colour = COLOURS[k % len(COLOURS)]
            a, b = x0 + k * box + 1, x0 + (k + 1) * box - 1
            q1, med, q3 = np.percentile(data, [25, 50, 75])
            inside = data[(data >= q1 - 1.5 * (q3 - q1)) & (data <= q3 + 1.5 * (q3 - q1))]
            mid = (a + b) // 2
            cv2.line(img, (mid, v(inside.min())), (mid, v(inside.max())), colour, 1)
            cv2.rectangle(img, (a, v(q3)), (b, v(q1)), colour, -1)
            flat = q3 == q1  # one run, or all alike: the median alone, in the series' colour
            cv2.line(img, (a, v(med)), (b, v(med)), colour if flat else BLACK, 3 if flat else 2)
            for x in data[(data < inside.min()) | (data > inside.max())]:
                cv2.circle(img, (mid, v(x)), 2, colour, -1)
    _legend(img, names, right, 34)
    return img


def bar_chart(labels: Sequence[str], values: Sequence[float], title: str, ylabel: str,
              ylim: tuple[float, float] | None = None, height: int = 360) -> np.ndarray:
    """One bar per label, its value written above it."""
    import cv2

    left, right, top, bottom = 70, 20, 40, 40
    slot = 90
    width = max(left + right + slot * len(labels), 360)
    y0, y1 = ylim or (0.0, max([*values, 1.0]) * 1.1)
    img, v = _frame(width, height, title, ylabel, (y0, y1), (left, right, top, bottom))
    font = cv2.FONT_HERSHEY_SIMPLEX
    for k, (label, value) in enumerate(zip(labels, values)):
        a = left + k * slot + 15
        cv2.rectangle(img, (a, v(value)), (a + slot - 30, v(y0)), COLOURS[k % len(COLOURS)], -1)
        cv2.putText(img, f"{value:g}", (a, v(value) - 4), font, 0.4, BLACK, 1, cv2.LINE_AA)
        cv2.putText(img, label[:11], (a - 8, height - bottom + 16), font, 0.4, BLACK, 1, cv2.LINE_AA)
    return img
