"""Fig. 3.3: online EM against online LSPI with N x N RBF grids per action on puddle world (Sec. 3.3).

Protocol (Sec. 3.3.1, docs/rl.md section 5): gamma 0.999, cluster threshold nu = 0.7, step size
0.09, epsilon 0.1 decaying; online LSPI with an equidistant N x N grid of Gaussian RBFs
(width: the grid spacing) per action, N in {15, 20, 25} (900, 1600, 2500 basis functions);
the mean return of the last 30 episodes after each episode. Online EM uses the part-1
puddle setting (initial variance 0.04, floor 0.01) and the kernel winner argmax k(x, c_j)
(rl.online_em: the printed posterior winner makes about 1,600 clusters here, the kernel
one about 480, the thesis' 450-550).

The claim (Sec. 3.3.2): "the online EM algorithm manages to discover the optimal policy by
creating approximately 450 - 550 basis functions" (the brief's range: 300-550). The optimum
is not printed; the check asks for online EM's final return to be at least the best LSPI
grid's (the means) with a cluster count in 300-550.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arena.experiments import Claim
from arena.experiments.chart import Panel
from arena.experiments.fig3_2 import trailing_mean
from arena.experiments.runner import Unit
from arena.rl.core import run_episode
from arena.rl.domains import PuddleConfig, PuddleWorld
from arena.rl.features import RBFGrid, StateAction
from arena.rl.lstd import OnlineLSPI, OnlineLSPIConfig
from arena.rl.online_em import OnlineEMAgent, OnlineEMConfig

NAME = "fig3.3"
TITLE = "Fig. 3.3: online EM and online LSPI on puddle world"
PANEL = "puddle world"


@dataclass(frozen=True)
class Protocol:
    runs: int
    episodes: int
    grids: tuple[int, ...]  # N of online LSPI's N x N grids
    max_steps: int = 1000
    window: int = 30
    epsilon: float = 0.1
    epsilon_decay: float = 0.99
    em_solve_every: int = 50
    lspi_improve_every: int = 100
    clusters: tuple[int, int] = (300, 550)


PROTOCOLS = {
    "paper": Protocol(runs=30, episodes=500, grids=(15, 20, 25)),
    "smoke": Protocol(runs=2, episodes=20, grids=(15,), max_steps=300),
}


def methods(p: Protocol) -> tuple[str, ...]:
    return ("online EM", *(f"LSPI {n}x{n}" for n in p.grids))


def units(p: Protocol, seed: int) -> list[Unit]:
    return [Unit(NAME, PANEL, m, "", r, seed) for m in methods(p) for r in range(p.runs)]


def agent_for(p: Protocol, method: str, seed: int) -> OnlineEMAgent | OnlineLSPI:
    if method == "online EM":
        em = OnlineEMConfig(
            gamma=0.999,
            nu=0.7,
            step_size=0.09,
            initial_var=0.04,
            min_var=0.01,
            winner="kernel",
            epsilon=p.epsilon,
            epsilon_decay=p.epsilon_decay,
            solve_every=p.em_solve_every,
        )
        return OnlineEMAgent(2, 4, em, seed=seed)
    n = int(method.split()[1].split("x")[0])
    grid = RBFGrid.grid([(0.0, 1.0), (0.0, 1.0)], [n, n], sigma=1.0 / (n - 1))
    config = OnlineLSPIConfig(
        gamma=0.999, epsilon0=p.epsilon, epsilon_decay=p.epsilon_decay, improve_every=p.lspi_improve_every
    )
    return OnlineLSPI(StateAction(grid, 4), config, seed=seed)


def run_unit(p: Protocol, unit: Unit):
    env = PuddleWorld(PuddleConfig(max_steps=p.max_steps))
    env.reset(seed=unit.data_seed)
    agent = agent_for(p, unit.method, unit.agent_seed)
    returns = [run_episode(env, agent).total_reward for _ in range(p.episodes)]
    extra = {"clusters": agent.mixture.size} if isinstance(agent, OnlineEMAgent) else {}
    return list(zip(range(1, p.episodes + 1), trailing_mean(returns, p.window))), extra


def panels(curves, p: Protocol) -> list[Panel]:
    return [
        Panel(
            PANEL,
            "episode",
            f"return, last {p.window} episodes",
            [curves[PANEL, m] for m in methods(p) if (PANEL, m) in curves],
        )
    ]


def claims(curves, results, p: Protocol) -> list[Claim]:
    em = curves[PANEL, "online EM"].last
    lspi = {m: curves[PANEL, m].last for m in methods(p)[1:]}
    best = max(lspi, key=lambda m: lspi[m].mean)
    clusters = [r.extra["clusters"] for r in results if r.unit.method == "online EM"]
    lo, hi = p.clusters
    held = em.mean >= lspi[best].mean and lo <= np.mean(clusters) <= hi
    return [
        Claim(
            f"online EM finds the optimum (at least the best LSPI grid) with {lo}-{hi} basis functions",
            held,
            f"return of the last {p.window} after {p.episodes} episodes: online EM {em.mean:.1f} +- "
            f"{em.half_width:.1f} with {np.mean(clusters):.0f} clusters (runs {min(clusters)}-{max(clusters)}); "
            + ", ".join(f"{m} {s.mean:.1f}" for m, s in lspi.items()),
        )
    ]
