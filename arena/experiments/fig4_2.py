"""Fig. 4.2: online LBRL-LSTD (Thompson sampling, Alg. 4.1) against online LSPI (Sec. 4.3).

Protocol: 1000 learning episodes; LBRL samples an MDP from its posterior at the start of
every episode and acts with its ADP policy; online LSPI explores epsilon-greedily with
epsilon_t = 0.9968^t (epsilon_0 = 1); the steps of each episode, 100 runs.

The claim (Sec. 4.3.2): on the pendulum "after 80 episodes more than 90 % of the runs [of
LBRL-LSTD] are optimal, while many LSPI runs fail to find a good solution even after
hundreds of episodes". Optimal: balanced to the episode cap.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arena.experiments import Claim
from arena.experiments.chart import Panel
from arena.experiments.common import DOMAINS, OnlineRuns, learning_curve, online_lspi, setup
from arena.experiments.fig4_1 import ylabel
from arena.experiments.runner import Unit
from arena.rl.lbrl import LBRLAgent, LBRLConfig

NAME = "fig4.2"
TITLE = "Fig. 4.2: online LBRL-LSTD and online LSPI"
METHODS = ("LBRL-LSTD", "LSPI")


@dataclass(frozen=True)
class Protocol(OnlineRuns):
    epsilon_decay: float = 0.9968
    n_states: int = 3000
    optimal_after: int = 80  # the claim's episode
    domains: tuple[str, ...] = DOMAINS


PROTOCOLS = {
    "paper": Protocol(runs=100, episodes=1000, pendulum_steps=3000),
    "smoke": Protocol(runs=3, episodes=12, pendulum_steps=300, n_states=1000, optimal_after=10),
}


def units(p: Protocol, seed: int) -> list[Unit]:
    return [Unit(NAME, d, m, "", r, seed) for d in p.domains for m in METHODS for r in range(p.runs)]


def agent_for(method: str, s, n_states: int, epsilon_decay: float, seed: int):
    if method == "LSPI":
        return online_lspi(s, epsilon_decay, seed)
    config = LBRLConfig(gamma=s.gamma, evaluation="lstd", n_states=n_states)
    return LBRLAgent(2, 3, s.outcome, s.value_features(), config, seed=seed, box=s.box)


def run_unit(p: Protocol, unit: Unit):
    s = setup(unit.panel, p.pendulum_steps)
    agent = agent_for(unit.method, s, p.n_states, p.epsilon_decay, unit.agent_seed)
    return learning_curve(s, agent, p.episodes, unit.data_seed), {}


def panels(curves, p: Protocol) -> list[Panel]:
    return [
        Panel(f"{d}, online", "episode", ylabel(d), [curves[d, m] for m in METHODS if (d, m) in curves])
        for d in p.domains
    ]


def optimal_share_after(series, episode: int, cap: int) -> float:
    """The share of runs balanced to the cap in every episode from ``episode`` on."""
    i = int(np.searchsorted(series.x, episode))
    runs = np.array(series.values[i:]).T  # runs x episodes
    return float(np.mean(np.all(runs >= cap, axis=1)))


def claims(curves, results, p: Protocol) -> list[Claim]:
    if "pendulum" not in p.domains:
        return []
    after = min(p.optimal_after, p.episodes)
    lbrl = optimal_share_after(curves["pendulum", "LBRL-LSTD"], after, p.pendulum_steps)
    lspi_last = curves["pendulum", "LSPI"].values[-1]
    lspi_fail = float(np.mean(lspi_last < p.pendulum_steps))
    return [
        Claim(
            f"pendulum, online: after {after} episodes more than 90 % of the LBRL-LSTD runs are optimal",
            lbrl > 0.9,
            f"{100 * lbrl:.0f} % of runs balanced ({p.pendulum_steps} steps) in every episode from "
            f"{after} on ({p.runs} runs)",
        ),
        Claim(
            f"pendulum, online: many LSPI runs fail to find a good solution (after {p.episodes} episodes)",
            lspi_fail >= 0.2,
            f"{100 * lspi_fail:.0f} % of LSPI runs not balanced in episode {p.episodes}, "
            f"mean {np.mean(lspi_last):.0f} steps",
        ),
    ]
