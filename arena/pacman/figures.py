"""RL-PacMan's learning curves, the thesis' Figures 6.5 and 6.6, as data and as PNG charts.

- :func:`fig_6_5_curves`: phase 1 (pink, no ghosts): the steps to clear the maze in each
  episode, for ``runs`` runs of each trace decay lambda (0, 0.2, 0.8 in the thesis). An
  episode that does not clear the maze ends at the level's time limit (1000 steps), so
  such an episode counts 1000. The thesis starts from an arbitrary Q0 and explores
  epsilon-greedily (no epsilon, no schedule given); so does the figure by default (Q0 = 0,
  ``prior`` 0, epsilon 0.05 times ``epsilon_decay`` = 0.995 after every episode): with the
  shipped agent's s5 prior and epsilon 0 there is nothing to learn without ghosts (she
  follows s5 from the first episode, 257 steps on the arcade's pink, 301 on our own).

  Measured on the arcade's pink (20 runs, 500 episodes, docs/pacman.md section 8): with
  the decaying epsilon all three lambdas end at the walk (258-259 steps), lambda = 0.8
  last to reach it (by episode 100). With a constant 0.05 (``epsilon_decay`` 1),
  lambda = 0 and 0.2 find the walk within a few episodes, lose it after 90-100 and relearn
  it only slowly (685 and 468 steps over the last ten); lambda = 0.8 stays at the limit
  for about 80 episodes, then settles by episode 170 at about 270 steps (exploration
  included). The loss: SARSA learns the value of the epsilon-greedy policy itself, and
  with epsilon 0.05 it walks into a wall (-100) every forty steps or so, so every value
  falls for hundreds of episodes from Q0 = 0. The pairs played most (s, s5) fall fastest,
  and a rarely tried action overtakes them until its own value has fallen too. The long
  traces of lambda = 0.8 spread each fall over the pairs before it, so the values fall
  together and the order of actions holds; a decaying epsilon stops the fall itself.
- :func:`fig_6_6_curves`: phase 2 (with ghosts, from phase 1's table, the shipped agent's
  settings): level completion (%) and wins (%) over the last ``window`` = 100 episodes
  after each episode, the mean over ``runs`` runs.

The charts (arena/charts.py, on matplotlib): :func:`draw_curves` draws each curve's mean as a
line (solid, dashed, dotted, ...) over a shaded band of +- one standard deviation over the
runs; :func:`fig_6_5_figure` and :func:`fig_6_6_figure` are the two figures, to be written by
``arena.charts.save`` as PNG, SVG or PDF.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from arena.bots.pacman.agent import RLPacman, RLPacmanConfig
from arena.charts import LINESTYLES, band_line, figure, legend
from arena.pacman.episodes import TRAINING, GameObserver, episode_seeds, run_episode, single_life_game, train
from arena.progress import counter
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


def fig_6_5_curves(
    maze: Maze,
    lams: Sequence[float] = (0.0, 0.2, 0.8),
    runs: int = 20,
    episodes: int = 500,
    seed: int = 0,
    prior: float = 0.0,
    epsilon: float = 0.05,
    epsilon_decay: float = 0.995,
    progress: Callable[[int, int], None] | None = None,
) -> list[Curve]:
    """Steps per phase-1 episode, one :class:`Curve` per lambda (run r's agent and games seeded from
    ``seed`` and r alike for every lambda, so the lambdas differ only in lambda: its games are
    training run r's phase-1 games, :func:`arena.pacman.episodes.train`);
    ``progress(done, total)`` after each episode."""
    if runs < 1 or episodes < 1:
        raise ValueError(f"fig 6.5: runs {runs} and episodes {episodes} must be positive")
    played = counter(len(lams) * runs * episodes, progress)
    out = []
    for lam in lams:
        steps = np.zeros((runs, episodes))
        for r in range(runs):
            config = RLPacmanConfig(lam=lam, prior=prior, epsilon=epsilon, epsilon_decay=epsilon_decay)
            agent = RLPacman(config, seed=seed * 1000 + r, learning=True)
            observer = GameObserver()
            for k, game_seed in enumerate(episode_seeds(seed, episodes, TRAINING, r, 1)):
                game = single_life_game(maze, game_seed, ghosts=False)
                steps[r, k] = run_episode(agent, game, observer=observer).steps
                played()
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


def fig_6_6_curves(
    maze: Maze,
    runs: int = 1,
    episodes_phase1: int = 1000,
    episodes_phase2: int = 800,
    seed: int = 0,
    window: int = 100,
    config: RLPacmanConfig = RLPacmanConfig(),
    progress: Callable[[int, int], None] | None = None,
) -> tuple[Curve, Curve]:
    """Phase 2's level completion (%) and wins (%) over the last ``window`` episodes, per episode;
    ``progress(done, total)`` after each episode of either phase."""
    if runs < 1 or episodes_phase2 < 1:
        raise ValueError(f"fig 6.6: runs {runs} and phase-2 episodes {episodes_phase2} must be positive")
    played = counter(runs * (episodes_phase1 + episodes_phase2), progress)
    completion, wins = np.zeros((runs, episodes_phase2)), np.zeros((runs, episodes_phase2))
    for r in range(runs):
        _, phase2 = train(
            RLPacman(config, seed=seed * 1000 + r, learning=True),
            maze,
            episodes_phase1,
            episodes_phase2,
            seed,
            lambda phase, k, n, episodes: played(),
            run=r,
        )
        completion[r] = 100 * trailing_mean(np.array([e.completion for e in phase2]), window)
        wins[r] = 100 * trailing_mean(np.array([float(e.won) for e in phase2]), window)
    x = np.arange(1, episodes_phase2 + 1)
    return Curve("level completion", x, completion), Curve("wins", x, wins)


# -- drawing ---------------------------------------------------------------------


def draw_curves(
    ax: Axes, curves: Sequence[Curve], title: str, xlabel: str, ylabel: str, ylim: tuple[float, float] | None = None
) -> None:
    """``curves`` into ``ax``: each mean as a line in its own colour and line style over a
    band of +- one std; a legend when there are several."""
    for k, c in enumerate(curves):
        band_line(
            ax,
            c.x,
            c.mean,
            (c.mean - c.std, c.mean + c.std),
            label=c.label,
            k=k,
            linestyle=LINESTYLES[k % len(LINESTYLES)],
        )
    ax.set_xlim(min(c.x[0] for c in curves), max(c.x[-1] for c in curves))
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.set_title(title, fontsize="medium")
    ax.set(xlabel=xlabel, ylabel=ylabel)
    if len(curves) > 1:
        legend(ax)


def fig_6_5_figure(curves: Sequence[Curve], maze: str = "pink", seed: int = 0) -> Figure:
    """Fig. 6.5: the steps to clear the maze per phase-1 episode, a line per lambda (the title names the seed)."""
    runs = curves[0].runs.shape[0] if curves else 0
    fig, (ax,) = figure(size=(7.0, 4.2))
    draw_curves(
        ax,
        curves,
        f"Fig. 6.5: learning without ghosts ({maze}, mean of {runs} runs, band ±1 std, seed {seed})",
        "episode",
        "steps to clear the maze",
    )
    return fig


def fig_6_6_figure(curves: tuple[Curve, Curve], maze: str = "pink", window: int = 100, seed: int = 0) -> Figure:
    """Fig. 6.6: (a) level completion and (b) wins over the last ``window`` episodes, one panel above
    the other (the title names the seed)."""
    runs = curves[0].runs.shape[0]
    fig, axes = figure(2, 1, size=(7.0, 6.4), sharex=True)
    for k, (ax, c) in enumerate(zip(axes, curves)):
        draw_curves(
            ax,
            [c],
            f"({'ab'[k]}) {c.label} over the last {window} episodes",
            "phase-2 episode" if k else "",
            "%",
            ylim=(0, 100),
        )
    fig.suptitle(
        f"Fig. 6.6: learning with ghosts ({maze}, {runs} run{'s' * (runs > 1)}, seed {seed})", fontsize="medium"
    )
    return fig


__all__ = [
    "Curve",
    "draw_curves",
    "fig_6_5_curves",
    "fig_6_5_figure",
    "fig_6_6_curves",
    "fig_6_6_figure",
    "trailing_mean",
]
