"""Fig. 5.2: the context tree's regression of s' ~ N(sin s, 0.1) (Sec. 5.2.3).

Protocol: s drawn uniformly on an interval (the thesis' is not printed; here [-2 pi, 2 pi]),
s' | s ~ N(sin s, 0.1) (variance 0.1); a one-dimensional ``rl.ctbrl.ContextTree`` with CTBRLConfig's prior (1e-2) and
tree constant (2) observes them; the figure shows sin s,
the marginal expectation E_{p_t}[s' | s] and the means of two models sampled from p_t(mu).

The claim: the piecewise-linear structure fits sin s: the marginal's RMSE to sin s on the
interval is small next to the noise (sd 0.32) and far below the best single linear fit's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from arena.experiments import Claim
from arena.experiments.chart import Panel
from arena.experiments.runner import Unit
from arena.rl.bayes import LinearGaussianPrior
from arena.rl.ctbrl import ContextTree

NAME = "fig5.2"
TITLE = "Fig. 5.2: the context tree's fit of s' ~ N(sin s, 0.1)"
PANEL = "regression"
METHODS = ("sin s", "marginal", "sampled model 1", "sampled model 2")


@dataclass(frozen=True)
class Protocol:
    runs: int
    samples: int
    low: float = -2 * math.pi
    high: float = 2 * math.pi
    variance: float = 0.1
    grid: int = 101
    prior: float = 1e-2  # CTBRLConfig's: the best evidence on this data (the authors' 1e-6 fits worse)
    zeta: float = 2.0  # CTBRLConfig's tree constant (the authors' 1.1 fits no better, inserts ~10x slower)
    rmse_bound: float = 0.15


PROTOCOLS = {"paper": Protocol(runs=100, samples=1000), "smoke": Protocol(runs=2, samples=1000)}


def units(p: Protocol, seed: int) -> list[Unit]:
    return [Unit(NAME, PANEL, m, "", r, seed) for m in METHODS for r in range(p.runs)]


def data(p: Protocol, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    s = rng.uniform(p.low, p.high, p.samples)
    return s, np.sin(s) + rng.normal(0.0, math.sqrt(p.variance), p.samples)


def run_unit(p: Protocol, unit: Unit):
    grid = np.linspace(p.low, p.high, p.grid)
    if unit.method == "sin s":
        return list(zip(grid, np.sin(grid))), {}

    s, s_next = data(p, unit.data_seed)
    tree = ContextTree(1, LinearGaussianPrior(2, 1, precision=p.prior, scale=p.prior), p.zeta)
    for x, y in zip(s, s_next):
        tree.observe(np.array([x]), np.array([y]))
    states = grid[:, None]
    if unit.method == "marginal":
        mean = np.asarray(tree.predictive_mean(states)).reshape(-1)
        X = np.vstack([s, np.ones_like(s)]).T  # the best single linear fit, for comparison
        w = np.linalg.lstsq(X, s_next, rcond=None)[0]
        linear = np.vstack([grid, np.ones_like(grid)]).T @ w
        extra = {
            "rmse": float(np.sqrt(np.mean((mean - np.sin(grid)) ** 2))),
            "linear_rmse": float(np.sqrt(np.mean((linear - np.sin(grid)) ** 2))),
        }
        return list(zip(grid, mean)), extra
    rng = np.random.default_rng(unit.agent_seed)
    mean = np.asarray(tree.sample(rng).mean(states)).reshape(-1)
    return list(zip(grid, mean)), {}


def panels(curves, p: Protocol) -> list[Panel]:
    return [
        Panel(
            f"s' ~ N(sin s, {p.variance:g}), {p.samples} samples",
            "s",
            "E[s' | s]",
            [curves[PANEL, m] for m in METHODS if (PANEL, m) in curves],
        )
    ]


def claims(curves, results, p: Protocol) -> list[Claim]:
    marginal = [r.extra for r in results if r.unit.method == "marginal"]
    rmse, linear = np.mean([m["rmse"] for m in marginal]), np.mean([m["linear_rmse"] for m in marginal])
    return [
        Claim(
            "the context tree's piecewise-linear marginal fits sin s",
            rmse < p.rmse_bound and rmse < 0.5 * linear,
            f"RMSE to sin s on [{p.low:.2f}, {p.high:.2f}]: marginal {rmse:.3f} (bound {p.rmse_bound:g}), "
            f"one linear fit {linear:.3f} (noise sd {math.sqrt(p.variance):.3f}, {p.runs} runs)",
        )
    ]
