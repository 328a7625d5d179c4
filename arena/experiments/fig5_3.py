"""Fig. 5.3: CTBRL against LBRL, GP-RL and LSPI, offline (a) and online (b), on mountain car and
the pendulum (Sec. 5.3).

Protocol (Sec. 5.3): offline, k in {10, 20, ..., 50, 100, ..., 1000} uniformly random rollouts
of horizon 40 (the same batch for every method of a run), each policy evaluated over 1000
episodes; online, 1000 learning episodes, online LSPI with epsilon_t = 0.997^t; the model-based
methods plan by API (25 iterations) on single-step transitions from 3000 uniform states of the
sampled model (CTBRL, LBRL: Thompson sampling) or the mean model (GP-RL); 100 runs.

The claims (Fig. 5.3's caption): "in all cases, CTBRL converges significantly quicker than
the other approaches. In addition ... it is also much more stable than LBRL, GPRL and LSPI".
Per panel: quicker = the best mean over all x (fewest steps on mountain car, most balanced
steps on the pendulum); more stable = the narrowest mean 90 % band.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arena.experiments import Claim
from arena.experiments.chart import Panel
from arena.experiments.common import DOMAINS, evaluate, learning_curve, offline_data, offline_lspi, online_lspi, setup
from arena.experiments.fig4_1 import band_width, ylabel
from arena.experiments.runner import Unit
from arena.rl.ctbrl import CTBRLAgent, CTBRLConfig
from arena.rl.gprl import GPRLAgent, GPRLConfig
from arena.rl.lbrl import EpisodicModelAgent, LBRLAgent, LBRLConfig
from arena.rl.lstd import OnlineLSPI

NAME = "fig5.3"
TITLE = "Fig. 5.3: CTBRL, LBRL, GP-RL and LSPI"
METHODS = ("CTBRL", "LBRL", "GP-RL", "LSPI")
MODES = ("offline", "online")


@dataclass(frozen=True)
class Protocol:
    runs: int
    rollouts: tuple[int, ...]
    eval_episodes: int
    episodes: int
    pendulum_steps: int
    horizon: int = 40
    n_states: int = 3000
    api_iterations: int = 25
    epsilon_decay: float = 0.997
    domains: tuple[str, ...] = DOMAINS
    modes: tuple[str, ...] = MODES


PROTOCOLS = {
    "paper": Protocol(
        runs=100,
        rollouts=(10, 20, 30, 40, 50, *range(100, 1001, 50)),
        eval_episodes=1000,
        episodes=1000,
        pendulum_steps=3000,
    ),
    "smoke": Protocol(
        runs=2, rollouts=(10, 30), eval_episodes=2, episodes=6, pendulum_steps=200, n_states=500, api_iterations=10
    ),
}


def units(p: Protocol, seed: int) -> list[Unit]:
    out = []
    for mode in p.modes:
        settings = [str(k) for k in p.rollouts] if mode == "offline" else [""]
        out += [
            Unit(NAME, f"{d}, {mode}", m, k, r, seed)
            for d in p.domains
            for k in settings
            for m in METHODS
            for r in range(p.runs)
        ]
    return out


#: each model-based method's configuration and agent (all three share LBRL's ADP and offline mode)
MODELS: dict[str, tuple[type[LBRLConfig], type[EpisodicModelAgent]]] = {
    "CTBRL": (CTBRLConfig, CTBRLAgent),
    "GP-RL": (GPRLConfig, GPRLAgent),
    "LBRL": (LBRLConfig, LBRLAgent),
}


def config(method: str, s, p: Protocol):
    """The method's configuration for the domain (its per-domain defaults where it has them, e.g.
    ``GPRLConfig.pendulum``), with the protocol's ADP size."""
    cls = MODELS[method][0]
    sizes = dict(n_states=p.n_states, api_iterations=p.api_iterations, gamma=s.gamma)
    per_domain = getattr(cls, s.name.replace(" ", "_"), None)
    return per_domain(**sizes) if callable(per_domain) else cls(**sizes)


def run_unit(p: Protocol, unit: Unit):
    domain, mode = unit.panel.split(", ")
    s = setup(domain, p.pendulum_steps)
    if mode == "offline":
        k = int(unit.setting)
        data = offline_data(s, k, p.horizon, unit.data_seed)
        if unit.method == "LSPI":
            policy = offline_lspi(s, data)
        else:
            policy = MODELS[unit.method][1].offline_policy(
                data, 3, s.outcome, s.value_features(), config(unit.method, s, p), unit.agent_seed, s.box
            )
        return [(k, evaluate(s, policy, p.eval_episodes, unit.data_seed + 1))], {}
    agent: OnlineLSPI | EpisodicModelAgent
    if unit.method == "LSPI":
        agent = online_lspi(s, p.epsilon_decay, unit.agent_seed)
    else:
        agent = MODELS[unit.method][1](
            2, 3, s.outcome, s.value_features(), config(unit.method, s, p), seed=unit.agent_seed, box=s.box
        )
    return learning_curve(s, agent, p.episodes, unit.data_seed), {}


def panels(curves, p: Protocol) -> list[Panel]:
    return [
        Panel(
            f"{d}, {mode}",
            "rollouts k" if mode == "offline" else "episode",
            ylabel(d),
            [curves[f"{d}, {mode}", m] for m in METHODS if (f"{d}, {mode}", m) in curves],
        )
        for mode in p.modes
        for d in p.domains
    ]


def claims(curves, results, p: Protocol) -> list[Claim]:
    out = []
    for mode in p.modes:
        for d in p.domains:
            panel = f"{d}, {mode}"
            sign = 1.0 if d == "pendulum" else -1.0  # higher is better on the pendulum
            score = {m: float(np.mean(curves[panel, m].means())) for m in METHODS}
            width = {m: band_width(curves[panel, m]) for m in METHODS}
            others = [m for m in METHODS if m != "CTBRL"]  # strictly better than each: a tie is not "quicker"
            quick = all(sign * score["CTBRL"] > sign * score[m] for m in others)
            stable = all(width["CTBRL"] < width[m] for m in others)
            out.append(
                Claim(
                    f"{panel}: CTBRL converges quicker and is more stable than LBRL, GP-RL and LSPI",
                    quick and stable,
                    "mean steps over all x: "
                    + ", ".join(f"{m} {v:.0f}" for m, v in score.items())
                    + "; 5-95 % band width: "
                    + ", ".join(f"{m} {v:.0f}" for m, v in width.items()),
                )
            )
    return out
