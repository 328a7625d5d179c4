"""Fig. 4.1: offline LBRL-FVI, LBRL-LSTD and LSPI on mountain car and the pendulum (Sec. 4.3).

Protocol (Sec. 4.3): k uniformly random rollouts of horizon 40 from the start distribution
(k in {50, 100, ..., 1000}), the same batch for every method of a run; LBRL samples one MDP
from the posterior of phi(s) = [s, 1] and runs API (FVI or LSTD, regularised 1e-2 I) on
single-step transitions from 3000 uniform states; LSPI runs on the batch with the same basis
per action. Each policy is evaluated over 1000 episodes; 100 runs.

The claim (Sec. 4.3.2): "the most stable approach is LBRL-LSTD, while LSPI is the most
unstable" (mountain car; on the pendulum "LBRL-LSTD being the most stable" and LSPI failing
in about 5 % of runs). Stability is read as the width of the 90 % percentile band.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arena.experiments import Claim
from arena.experiments.chart import Panel
from arena.experiments.common import DOMAINS, evaluate, offline_data, offline_lspi, setup
from arena.experiments.runner import Unit
from arena.rl.lbrl import LBRLAgent, LBRLConfig

NAME = "fig4.1"
TITLE = "Fig. 4.1: offline LBRL-FVI, LBRL-LSTD and LSPI"
METHODS = ("LBRL-FVI", "LBRL-LSTD", "LSPI")


@dataclass(frozen=True)
class Protocol:
    runs: int
    rollouts: tuple[int, ...]  # k
    eval_episodes: int
    pendulum_steps: int  # the pendulum's cap (balanced)
    horizon: int = 40
    n_states: int = 3000
    domains: tuple[str, ...] = DOMAINS


PROTOCOLS = {
    "paper": Protocol(runs=100, rollouts=tuple(range(50, 1001, 50)), eval_episodes=1000, pendulum_steps=3000),
    "smoke": Protocol(runs=3, rollouts=(20, 100), eval_episodes=3, pendulum_steps=300, n_states=1000),
}


def units(p: Protocol, seed: int) -> list[Unit]:
    return [
        Unit(NAME, d, m, str(k), r, seed) for d in p.domains for k in p.rollouts for m in METHODS for r in range(p.runs)
    ]


def policy_for(method: str, s, data, n_states: int, seed: int):
    """The offline policy of ``method`` from the batch ``data``."""
    if method == "LSPI":
        return offline_lspi(s, data)
    evaluation = {"LBRL-FVI": "fvi", "LBRL-LSTD": "lstd"}[method]
    config = LBRLConfig(gamma=s.gamma, evaluation=evaluation, n_states=n_states)
    return LBRLAgent.offline_policy(data, 3, s.outcome, s.value_features(), config, seed=seed, box=s.box)


def run_unit(p: Protocol, unit: Unit):
    s = setup(unit.panel, p.pendulum_steps)
    k = int(unit.setting)
    data = offline_data(s, k, p.horizon, unit.data_seed)
    policy = policy_for(unit.method, s, data, p.n_states, unit.agent_seed)
    return [(k, evaluate(s, policy, p.eval_episodes, unit.data_seed + 1))], {"transitions": len(data)}


def ylabel(domain: str) -> str:
    return "steps to the goal" if domain == "mountain car" else "steps balanced"


def panels(curves, p: Protocol) -> list[Panel]:
    return [
        Panel(f"{d}, offline", "rollouts k", ylabel(d), [curves[d, m] for m in METHODS if (d, m) in curves])
        for d in p.domains
    ]


def band_width(series) -> float:
    """The mean width of the 90 % percentile band over x: the thesis' (in)stability."""
    return float(np.mean([v.p95 - v.p5 for v in series.summaries()]))


def stability_claim(curves, domain: str, methods: tuple[str, ...], most: str, least: str, text: str) -> Claim:
    widths = {m: band_width(curves[domain, m]) for m in methods}
    held = min(widths, key=widths.__getitem__) == most and max(widths, key=widths.__getitem__) == least
    numbers = ", ".join(f"{m} {w:.0f}" for m, w in widths.items())
    return Claim(text, held, f"mean 5-95 % band width (steps): {numbers}")


def claims(curves, results, p: Protocol) -> list[Claim]:
    out = [
        stability_claim(
            curves, d, METHODS, "LBRL-LSTD", "LSPI", f"{d}: offline, LBRL-LSTD is the most stable and LSPI the least"
        )
        for d in p.domains
    ]
    if "pendulum" in p.domains:
        runs = np.concatenate(curves["pendulum", "LSPI"].values)
        failed = float(np.mean(runs < 0.5 * p.pendulum_steps))
        out.append(
            Claim(
                "pendulum: LSPI often finds the optimal policy, but about 5 % of its runs fail",
                0.0 < failed <= 0.15 and float(np.mean(runs >= p.pendulum_steps)) >= 0.5,
                f"LSPI runs balancing to the cap {100 * np.mean(runs >= p.pendulum_steps):.0f} %, "
                f"falling before half of it {100 * failed:.0f} % (all k)",
            )
        )
    return out
