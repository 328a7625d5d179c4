"""RL-PacMan's learning curves, the thesis' Figures 6.5 and 6.6, as data and as PNG charts.

- :func:`fig_6_5_curves`: phase 1 (pink, no ghosts): the steps to clear the maze in each
  episode, for ``runs`` runs of each trace decay lambda (0, 0.2, 0.8 in the thesis). An
  episode that does not clear the maze ends at the level's time limit (1000 steps), so
  such an episode counts 1000. The thesis starts from an arbitrary Q0 and explores
  epsilon-greedily; so does the figure by default (Q0 = 0, ``prior`` 0, epsilon 0.05):
  with the shipped agent's s5 prior and epsilon 0 there is nothing to learn without
  ghosts (she follows s5 from the first episode, 301 steps on pink, in every run alike).

  Measured (20 runs, 500 episodes, 3047 s): lambda = 0 and 0.2 find the s5 walk within
  five episodes, lose it after 70-100, and relearn it only slowly (694 and 563 steps at
  episode 500); lambda = 0.8 stays at the limit for about 100 episodes, then settles by
  episode 220 at about 330 steps (exploration included) and stays there. The thesis'
  choice of lambda = 0.8 holds; its "faster" does not. The loss: SARSA learns the value
  of the epsilon-greedy policy itself, and with epsilon 0.05 it walks into a wall (-100)
  every forty steps or so, so every value falls for hundreds of episodes from Q0 = 0.
  The pairs played most (s, s5) fall fastest, and a rarely tried action overtakes them
  until its own value has fallen too. The long traces of lambda = 0.8 spread each fall
  over the pairs before it, so the values fall together and the order of actions holds.
- :func:`fig_6_6_curves`: phase 2 (with ghosts, from phase 1's table, the shipped agent's
  settings): level completion (%) and wins (%) over the last ``window`` = 100 episodes
  after each episode, the mean over ``runs`` runs.

The charts are drawn with OpenCV (already a dependency: no plotting library needed):
:func:`line_chart` draws curves with a shaded band (mean +- one standard deviation over
the runs), axes with ticks, a legend.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Sequence

import numpy as np

from arena.charts import COLOURS, ticks
from arena.rl_pacman import GameObserver, run_episode, single_life_game, train
from arena.bots.pacman.agent import RLPacman, RLPacmanConfig
from arena.sim.pacman import Maze



@dataclass(frozen=True)
class Curve:
    """One line of a chart: ``runs`` x ``len(x)`` values; the chart shows their mean and a band."""

    label: str
    x: np.ndarray
    runs: np.ndarray

    @property
    def mean(self) -> np.ndarray:
        return self.runs.mean(axis=0)

    @property
    def std(self) -> np.ndarray:
        return self.runs.std(axis=0)


def fig_6_5_curves(maze: Maze, lams: Sequence[float] = (0.0, 0.2, 0.8), runs: int = 20, episodes: int = 500,
                   seed: int = 0, prior: float = 0.0, epsilon: float = 0.05) -> list[Curve]:
    """Steps per phase-1 episode, one :class:`Curve` per lambda (run r's agent and games seeded from
    ``seed`` and r alike for every lambda, so the lambdas differ only in lambda)."""
    if runs < 1 or episodes < 1:
        raise ValueError(f"fig 6.5: runs {runs} and episodes {episodes} must be positive")
    out = []
    for lam in lams:
        steps = np.zeros((runs, episodes))
        for r in range(runs):
            agent = RLPacman(RLPacmanConfig(lam=lam, prior=prior, epsilon=epsilon), seed=seed * 1000 + r,
                             learning=True)
            observer = GameObserver()
            for k in range(episodes):
                game = single_life_game(maze, seed * 1_000_003 + r * 10_000 + k, ghosts=False)
                steps[r, k] = run_episode(agent, game, observer=observer).steps
        out.append(Curve(f"lambda = {lam:g}", np.arange(1, episodes + 1), steps))
    return out


def trailing_mean(values: np.ndarray, window: int) -> np.ndarray:
    """The mean of the last ``window`` values (fewer at the start) after each one.

    >>> trailing_mean(np.array([1.0, 0.0, 1.0, 1.0]), 2).tolist()
    [1.0, 0.5, 0.5, 1.0]
    """
    c = np.concatenate([[0.0], np.cumsum(values, dtype=float)])
    k = np.arange(1, len(values) + 1)
    lo = np.maximum(0, k - window)
    return (c[k] - c[lo]) / (k - lo)


def fig_6_6_curves(maze: Maze, runs: int = 1, episodes_phase1: int = 1000, episodes_phase2: int = 800,
                   seed: int = 0, window: int = 100,
                   config: RLPacmanConfig = RLPacmanConfig()) -> tuple[Curve, Curve]:
    """Phase 2's level completion (%) and wins (%) over the last ``window`` episodes, per episode."""
    if runs < 1 or episodes_phase2 < 1:
        raise ValueError(f"fig 6.6: runs {runs} and phase-2 episodes {episodes_phase2} must be positive")
    completion, wins = np.zeros((runs, episodes_phase2)), np.zeros((runs, episodes_phase2))
    for r in range(runs):
        _, phase2 = train(RLPacman(config, seed=seed * 1000 + r, learning=True), maze, episodes_phase1,
                          episodes_phase2, seed * 1000 + r)
        completion[r] = 100 * trailing_mean(np.array([e.completion for e in phase2]), window)
        wins[r] = 100 * trailing_mean(np.array([float(e.won) for e in phase2]), window)
    x = np.arange(1, episodes_phase2 + 1)
    return Curve("level completion", x, completion), Curve("wins", x, wins)


# -- drawing ---------------------------------------------------------------------


def line_chart(curves: Sequence[Curve], title: str, xlabel: str, ylabel: str, size: tuple[int, int] = (720, 420),
               ylim: tuple[float, float] | None = None) -> np.ndarray:
    """An RGB image (H x W x 3) of ``curves``: each mean as a line over a band of +- one std."""
    import cv2

    w, h = size
    left, right, top, bottom = 70, 20, 40, 50
    img = np.full((h, w, 3), 255, np.uint8)
    xs = np.concatenate([c.x for c in curves]).astype(float)
    if ylim is None:
        lo = min(float((c.mean - c.std).min()) for c in curves)
        hi = max(float((c.mean + c.std).max()) for c in curves)
        pad = 0.05 * max(hi - lo, 1.0)
        ylim = (lo - pad, hi + pad)
    x0, x1, (y0, y1) = xs.min(), max(xs.max(), xs.min() + 1), ylim

    def px(x, y):
        u = left + (np.asarray(x, float) - x0) / (x1 - x0) * (w - left - right)
        v = h - bottom - (np.asarray(y, float) - y0) / (y1 - y0) * (h - top - bottom)
        return np.stack([u, v], axis=-1).round().astype(np.int32)

    font, grey, black = cv2.FONT_HERSHEY_SIMPLEX, (200, 200, 200), (0, 0, 0)
    for t in ticks(y0, y1):
        (u, v), = px([x0], [t])
        cv2.line(img, (left, int(v)), (w - right, int(v)), grey, 1)
        cv2.putText(img, f"{t:g}", (5, int(v) + 4), font, 0.4, black, 1, cv2.LINE_AA)
    for t in ticks(x0, x1):
        (u, v), = px([t], [y0])
        cv2.line(img, (int(u), h - bottom), (int(u), h - bottom + 4), black, 1)
        cv2.putText(img, f"{t:g}", (int(u) - 10, h - bottom + 18), font, 0.4, black, 1, cv2.LINE_AA)
    for k, c in enumerate(curves):
        colour = COLOURS[k % len(COLOURS)]
        band = np.concatenate([px(c.x, c.mean + c.std), px(c.x[::-1], (c.mean - c.std)[::-1])])
        layer = img.copy()
        cv2.fillPoly(layer, [band], colour)
        img = cv2.addWeighted(layer, 0.2, img, 0.8, 0)
    for k, c in enumerate(curves):
        cv2.polylines(img, [px(c.x, c.mean)], False, COLOURS[k % len(COLOURS)], 2, cv2.LINE_AA)
    cv2.rectangle(img, (w - right - 158, top + 2), (w - right - 2, top + 8 + 18 * len(curves)), (255, 255, 255), -1)
    for k, c in enumerate(curves):
        colour = COLOURS[k % len(COLOURS)]
        cv2.line(img, (w - right - 150, top + 12 + 18 * k), (w - right - 125, top + 12 + 18 * k), colour, 2)
        cv2.putText(img, c.label, (w - right - 118, top + 16 + 18 * k), font, 0.45, black, 1, cv2.LINE_AA)
    cv2.rectangle(img, (left, top), (w - right, h - bottom), black, 1)
    cv2.putText(img, title, (left, 18), font, 0.55, black, 1, cv2.LINE_AA)
    cv2.putText(img, xlabel, ((w - len(xlabel) * 8) // 2, h - 12), font, 0.45, black, 1, cv2.LINE_AA)
    cv2.putText(img, ylabel, (left, top - 4), font, 0.4, black, 1, cv2.LINE_AA)
    return img


def fig_6_5_image(curves: Sequence[Curve], maze: str = "pink") -> np.ndarray:
    runs = curves[0].runs.shape[0] if curves else 0
    return line_chart(curves, f"Fig. 6.5: learning without ghosts ({maze}, mean of {runs} runs, band +- 1 std)",
                      "episode", "steps to clear the maze")


def fig_6_6_image(curves: tuple[Curve, Curve], maze: str = "pink", window: int = 100) -> np.ndarray:
    """(a) level completion and (b) wins over the last ``window`` episodes, one chart above the other."""
    runs = curves[0].runs.shape[0]
    panels = [line_chart([replace(c, label=c.label)], f"Fig. 6.6 ({'ab'[k]}): {c.label} over the last {window} "
                         f"episodes ({maze}, with ghosts, {runs} run{'s' * (runs > 1)})", "phase-2 episode", "%",
                         ylim=(0, 100)) for k, c in enumerate(curves)]
    return np.concatenate(panels, axis=0)


__all__ = ["Curve", "fig_6_5_curves", "fig_6_5_image", "fig_6_6_curves", "fig_6_6_image", "line_chart",
           "trailing_mean"]
