"""What the model-based figures (4.1, 4.2, 5.3) share: the two domains as Secs. 4.3.1 and 5.3.1
set them up, the offline protocol (uniformly random rollouts of horizon 40, the policy
evaluated over fresh episodes) and the online one (learning episodes, the steps of each).

Performance is "the number of steps" (Secs. 4.3.2, 5.3.2): on mountain car the steps to the
goal (fewer is better, the cap 1000 is a failure), on the pendulum the steps balanced (more
is better, the cap counts as balanced: 3000 in the thesis).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from arena.rl.core import batched, evaluate_batch, rollout_transitions, run_episode, uniform_policy
from arena.rl.domains import THESIS, InvertedPendulum, MountainCar, PendulumConfig
from arena.rl.features import StateAction
from arena.rl.lbrl import (
    PENDULUM_BOX,
    mountain_car_outcome,
    mountain_car_value_features,
    pendulum_outcome,
    pendulum_value_features,
)
from arena.rl.lstd import LSPIConfig, OnlineLSPI, OnlineLSPIConfig, greedy_policy, lspi

DOMAINS = ("mountain car", "pendulum")


@dataclass(frozen=True)
class OnlineRuns:
    """What the online figures (2.1, 4.2) fix first: the runs, the learning episodes of each and
    the pendulum's cap on an episode (balanced that long)."""

    runs: int
    episodes: int
    pendulum_steps: int


@dataclass(frozen=True)
class Setup:
    """A domain with everything the methods need: its outcome (reward) function, the ADP's value
    basis, LSPI's state-action basis (the same basis per action), the ADP box and gamma."""

    name: str
    make: Callable[[], Any]
    outcome: Callable
    value_features: Callable
    gamma: float
    box: tuple[np.ndarray, np.ndarray] | None

    def lspi_features(self) -> StateAction:
        return StateAction(self.value_features(), 3)


def setup(domain: str, pendulum_steps: int = 3000) -> Setup:
    """Sec. 4.3.1 / 5.3.1: mountain car (gamma 0.999, 4 x 4 RBF grid + constant; the ADP states
    uniform on the state space) or the pendulum (gamma 0.95, 3 x 3 grid + constant; the box of
    rl.lbrl.PENDULUM_BOX), its episodes capped at ``pendulum_steps`` (the thesis: 3000)."""
    if domain == "mountain car":
        car = MountainCar(THESIS, gamma=0.999)
        return Setup(
            domain,
            lambda: MountainCar(THESIS, gamma=0.999),
            mountain_car_outcome,
            mountain_car_value_features,
            0.999,
            (car.low.copy(), car.high.copy()),
        )
    if domain == "pendulum":
        config = PendulumConfig(max_steps=pendulum_steps)
        return Setup(
            domain, lambda: InvertedPendulum(config), pendulum_outcome, pendulum_value_features, 0.95, PENDULUM_BOX
        )
    raise ValueError(f"unknown domain {domain!r}: choose one of {', '.join(DOMAINS)}")


def offline_data(s: Setup, rollouts: int, horizon: int, seed: int) -> list:
    """``rollouts`` uniformly random rollouts of at most ``horizon`` steps from the start distribution."""
    return rollout_transitions(s.make(), uniform_policy(3, seed=seed), rollouts, seed=seed, max_steps=horizon)


def evaluate(s: Setup, policy: Callable, episodes: int, seed: int) -> float:
    """The mean number of steps of ``policy`` over ``episodes`` fresh episodes, played in lock-step
    (``rl.core.evaluate_batch``: the policy's batched ``actions`` on all running episodes at once)."""
    return float(np.mean(evaluate_batch(s.make(), batched(policy), episodes, seed).steps))


def offline_lspi(s: Setup, data: list, reg: float = 1e-2) -> Callable:
    """Offline LSPI (Sec. 1.4.3) on the batch, with LSPI's basis; the greedy policy of its weights."""
    features = s.lspi_features()
    return greedy_policy(features, lspi(data, features, LSPIConfig(gamma=s.gamma, reg=reg)).w)


def online_lspi(s: Setup, epsilon_decay: float, seed: int) -> OnlineLSPI:
    """Online LSPI (Busoniu et al.), epsilon_t = epsilon_d^t with epsilon_0 = 1 (Secs. 4.3, 5.3)."""
    return OnlineLSPI(
        s.lspi_features(), OnlineLSPIConfig(gamma=s.gamma, epsilon0=1.0, epsilon_decay=epsilon_decay), seed=seed
    )


def learning_curve(s: Setup, agent, episodes: int, seed: int) -> list[tuple[float, float]]:
    """(episode, steps) of ``episodes`` learning episodes of ``agent`` (the policy acting is the one
    evaluated, Sec. 4.3: no separate evaluation phase online)."""
    env = s.make()
    env.reset(seed=seed)
    return [(k + 1, float(run_episode(env, agent).steps)) for k in range(episodes)]
