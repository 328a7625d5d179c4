"""The small core every algorithm and domain of ``rl`` speaks: Domain, Transition, Agent.

A *domain* is an episodic MDP with a finite action set (thesis Sec. 1.2: the tuple
{S, A, P, R, gamma}). Like a Gymnasium environment it has ``reset`` and ``step``, but
nothing else is required: no spaces objects, no render, no info dicts.

    >>> from rl.domains import BoyanChain
    >>> chain = BoyanChain(13)
    >>> chain.reset(seed=0)
    12
    >>> step = chain.step(0)          # action 0 moves one state down
    >>> step.state, step.reward, step.terminated
    (11, -3.0, False)

An *agent* acts (behaviour policy), observes one transition at a time, and offers its
greedy policy. ``run_episode`` ties the two together.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, NamedTuple, Protocol, runtime_checkable

import numpy as np

State = Any  # an int for finite domains, a 1-D float array for continuous ones


class Step(NamedTuple):
    """What ``Domain.step`` returns (Gymnasium's tuple without ``info``)."""

    state: State
    reward: float
    terminated: bool  # reached an absorbing state: its value is 0
    truncated: bool  # stopped by the time limit: the state still has a value


class Transition(NamedTuple):
    """One observed transition (s, a, r, s') with the episode flags."""

    state: State
    action: int
    reward: float
    next_state: State
    terminated: bool = False
    truncated: bool = False

    @property
    def done(self) -> bool:
        return self.terminated or self.truncated


@runtime_checkable
class Domain(Protocol):
    """An episodic domain with ``n_actions`` discrete actions.

    ``n_states`` is the number of states of a finite domain (states are ``0..n-1``)
    and ``None`` for a continuous one, whose states lie in the box ``[low, high]``.
    ``reset(seed)`` re-seeds the domain's generator when a seed is given (as in
    Gymnasium); ``reset(state=...)`` starts from a chosen state.
    """

    n_actions: int
    n_states: int | None
    low: np.ndarray
    high: np.ndarray
    gamma: float

    def reset(self, seed: int | None = None, state: State | None = None) -> State: ...

    def step(self, action: int) -> Step: ...


@runtime_checkable
class Agent(Protocol):
    """act (behaviour policy) / observe (learn from one transition) / greedy policy."""

    def act(self, state: State) -> int: ...

    def observe(self, transition: Transition) -> None: ...

    def greedy(self, state: State) -> int: ...


class EpisodeMixin:
    """Seeding and the time limit shared by the domains (``max_steps`` truncation)."""

    max_steps: int | None = None
    rng: np.random.Generator
    t: int = 0

    def _seed(self, seed: int | None) -> None:
        if seed is not None or not hasattr(self, "rng"):
            self.rng = np.random.default_rng(seed)
        self.t = 0

    def _tick(self) -> bool:
        """Advance the step counter; True when the time limit truncates the episode."""
        self.t += 1
        return self.max_steps is not None and self.t >= self.max_steps


@dataclass
class EpisodeResult:
    """Length and (undiscounted and discounted) return of one episode."""

    steps: int
    total_reward: float
    discounted_return: float
    terminated: bool


def run_episode(
    domain: Domain,
    policy: Callable[[State], int] | Agent,
    *,
    learn: bool = True,
    seed: int | None = None,
    start: State | None = None,
    max_steps: int | None = None,
) -> EpisodeResult:
    """Play one episode; an ``Agent`` acts and (if ``learn``) observes every transition.

    A plain callable ``policy(state) -> action`` is played as is.
    """
    state = domain.reset(seed=seed, state=start)
    is_agent = isinstance(policy, Agent)
    act = policy.act if is_agent and learn else (policy.greedy if is_agent else policy)
    total, discounted, discount, steps = 0.0, 0.0, 1.0, 0
    while True:
        action = act(state)
        step = domain.step(action)
        steps += 1
        truncated = step.truncated or (max_steps is not None and steps >= max_steps)
        if is_agent and learn:
            policy.observe(Transition(state, action, step.reward, step.state, step.terminated, truncated))
        total += step.reward
        discounted += discount * step.reward
        discount *= domain.gamma
        state = step.state
        if step.terminated or truncated:
            return EpisodeResult(steps, total, discounted, step.terminated)


class EpsilonGreedy:
    """Epsilon-greedy behaviour over ``self.q_values(state)`` (with ``self.epsilon`` and
    ``self.rng``). ``act`` first returns an action already drawn for this state while the
    last transition was learned (SARSA's a', kept in ``_next_action``)."""

    epsilon: float
    rng: np.random.Generator
    q_values: Callable[[State], np.ndarray]  # defined by the agent
    _next_action: int | None = None

    def greedy(self, state: State) -> int:
        return argmax_random(self.q_values(state), self.rng)

    def act(self, state: State) -> int:
        if self._next_action is not None:
            action, self._next_action = self._next_action, None
            return action
        return epsilon_greedy(self.q_values(state), self.epsilon, self.rng)


def epsilon_greedy(values: np.ndarray, epsilon: float, rng: np.random.Generator) -> int:
    """With probability epsilon a uniform action, else the argmax (ties broken at random)."""
    if epsilon > 0.0 and rng.random() < epsilon:
        return int(rng.integers(len(values)))
    return argmax_random(values, rng)


def argmax_random(values: np.ndarray, rng: np.random.Generator) -> int:
    """The index of the maximum, a uniform choice among exact ties."""
    values = np.asarray(values)
    best = np.flatnonzero(values == values.max())
    return int(best[0]) if len(best) == 1 else int(rng.choice(best))


def rollout_transitions(
    domain: Domain,
    policy: Callable[[State], int],
    episodes: int,
    *,
    seed: int | None = None,
    max_steps: int | None = None,
) -> list[Transition]:
    """Transitions of ``episodes`` episodes of ``policy`` (the batch data of LSTD / LSPI)."""
    out: list[Transition] = []
    domain.reset(seed=seed)
    for _ in range(episodes):
        state = domain.reset()
        for t in range(max_steps or 10**9):
            action = policy(state)
            step = domain.step(action)
            truncated = step.truncated or (max_steps is not None and t + 1 >= max_steps)
            out.append(Transition(state, action, step.reward, step.state, step.terminated, truncated))
            state = step.state
            if step.terminated or truncated:
                break
    return out


def uniform_policy(n_actions: int, seed: int | None = None) -> Callable[[State], int]:
    """The policy that picks every action with equal probability."""
    rng = np.random.default_rng(seed)
    return lambda state: int(rng.integers(n_actions))
