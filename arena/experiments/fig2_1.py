"""Fig. 2.1: RVMTD against GPTD in SARSA-style control on mountain car and the pendulum (Sec. 2.3).

Protocol (Sec. 2.3, docs/rl.md section 5): 1000 learning episodes, sparsity nu = 0.1; a Gaussian state
kernel per dimension (mountain car: RVMTD 0.08 / 0.0008, GPTD 0.04 / 0.0004; pendulum both
0.01 / 0.25) times an action kernel (1 for the same action, else 0; GPTD on mountain car
0.6 for adjacent actions); GPTD's noise variance 1 (mountain car) or 0.1 (pendulum);
gamma 0.99 / 0.95; epsilon-greedy "slowly decreasing toward zero" (here 0.1, times 0.99 after
every episode, benchmarks/rl_kernel.py's setting); the steps of each episode, 100 runs.

The claims (Sec. 2.3.2): on mountain car "RVMTD significantly outperforms GPTD ... presents
a more robust behaviour" and its dictionary is much smaller (about 129 against 220); on the
pendulum "after 70 episodes more than 90 % of the [RVMTD] runs are optimal".
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arena.experiments import Claim
from arena.experiments.chart import Panel
from arena.experiments.common import DOMAINS, OnlineRuns
from arena.experiments.fig4_2 import optimal_share_after
from arena.experiments.runner import Unit
from arena.rl.core import run_episode
from arena.rl.domains import THESIS, InvertedPendulum, MountainCar, PendulumConfig
from arena.rl.gptd import GPTD, GPTDConfig
from arena.rl.kernel_agents import KernelSarsa
from arena.rl.kernels import GaussianKernel, StateActionKernel, action_kernel
from arena.rl.rvmtd import RVMTD, RVMTDConfig

NAME = "fig2.1"
TITLE = "Fig. 2.1: RVMTD and GPTD (kernel SARSA)"
METHODS = ("RVMTD", "GPTD")


@dataclass(frozen=True)
class Protocol(OnlineRuns):
    epsilon: float = 0.1
    epsilon_decay: float = 0.99
    nu: float = 0.1
    tail: float = 0.1  # the claims compare the last ``tail`` share of the episodes
    optimal_after: int = 70
    domains: tuple[str, ...] = DOMAINS


PROTOCOLS = {
    "paper": Protocol(runs=100, episodes=1000, pendulum_steps=3000),
    "smoke": Protocol(runs=2, episodes=12, pendulum_steps=300, tail=0.34, optimal_after=8),
}


def units(p: Protocol, seed: int) -> list[Unit]:
    return [Unit(NAME, d, m, "", r, seed) for d in p.domains for m in METHODS for r in range(p.runs)]


def engine(domain: str, method: str, nu: float):
    """The kernel model with Sec. 2.3's settings for ``domain``."""
    if domain == "mountain car":
        if method == "RVMTD":
            return RVMTD(
                StateActionKernel(GaussianKernel([0.08, 0.0008]), action_kernel(3)), RVMTDConfig(nu=nu, gamma=0.99)
            )
        return GPTD(
            StateActionKernel(GaussianKernel([0.04, 0.0004]), action_kernel(3, adjacent=0.6)),
            GPTDConfig(nu=nu, sigma2=1.0, gamma=0.99),
        )
    kernel = StateActionKernel(GaussianKernel([0.01, 0.25]), action_kernel(3))
    if method == "RVMTD":
        return RVMTD(kernel, RVMTDConfig(nu=nu, gamma=0.95))
    return GPTD(kernel, GPTDConfig(nu=nu, sigma2=0.1, gamma=0.95))


def run_unit(p: Protocol, unit: Unit):
    env = (
        MountainCar(THESIS)
        if unit.panel == "mountain car"
        else InvertedPendulum(PendulumConfig(max_steps=p.pendulum_steps))
    )
    env.reset(seed=unit.data_seed)
    model = engine(unit.panel, unit.method, p.nu)
    agent = KernelSarsa(model, 3, epsilon=p.epsilon, epsilon_decay=p.epsilon_decay, seed=unit.agent_seed)
    points = [(k + 1, float(run_episode(env, agent).steps)) for k in range(p.episodes)]
    return points, {"dictionary": model.dictionary.size}


def panels(curves, p: Protocol) -> list[Panel]:
    labels = {"mountain car": "steps to the goal", "pendulum": "steps balanced"}
    return [Panel(d, "episode", labels[d], [curves[d, m] for m in METHODS if (d, m) in curves]) for d in p.domains]


def tail(series, share: float) -> np.ndarray:
    """Per run, the mean over the last ``share`` of the episodes."""
    k = max(1, int(round(share * len(series.x))))
    return np.array(series.values[-k:]).mean(axis=0)


def claims(curves, results, p: Protocol) -> list[Claim]:
    out = []
    if "mountain car" in p.domains:
        rv, gp = tail(curves["mountain car", "RVMTD"], p.tail), tail(curves["mountain car", "GPTD"], p.tail)
        k = max(1, int(round(p.tail * p.episodes)))
        out.append(
            Claim(
                "mountain car: RVMTD outperforms GPTD",
                rv.mean() < gp.mean(),
                f"mean steps over the last {k} episodes: RVMTD {rv.mean():.0f}, GPTD {gp.mean():.0f}",
            )
        )
        spread = {
            m: float(np.mean([v.p95 - v.p5 for v in curves["mountain car", m].summaries()[-k:]])) for m in METHODS
        }
        out.append(
            Claim(
                "mountain car: RVMTD is more robust (a narrower 90 % band)",
                spread["RVMTD"] < spread["GPTD"],
                f"5-95 % band width over the last {k} episodes: RVMTD {spread['RVMTD']:.0f}, GPTD {spread['GPTD']:.0f}",
            )
        )
        size = {
            m: float(
                np.mean(
                    [r.extra["dictionary"] for r in results if r.unit.panel == "mountain car" and r.unit.method == m]
                )
            )
            for m in METHODS
        }
        out.append(
            Claim(
                "mountain car: RVMTD's dictionary is much smaller (about 129 vs 220)",
                size["RVMTD"] < 0.8 * size["GPTD"],
                f"mean |D| after {p.episodes} episodes: RVMTD {size['RVMTD']:.0f}, GPTD {size['GPTD']:.0f}",
            )
        )
    if "pendulum" in p.domains:
        after = min(p.optimal_after, p.episodes)
        share = {m: optimal_share_after(curves["pendulum", m], after, p.pendulum_steps) for m in METHODS}
        out.append(
            Claim(
                f"pendulum: after {after} episodes more than 90 % of the RVMTD runs are optimal",
                share["RVMTD"] > 0.9,
                f"runs balanced ({p.pendulum_steps} steps) in every episode from {after} "
                f"on: RVMTD {100 * share['RVMTD']:.0f} %, GPTD {100 * share['GPTD']:.0f} %",
            )
        )
    return out
