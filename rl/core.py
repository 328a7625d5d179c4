"""The small core every algorithm and domain of ``rl`` speaks: Domain, Transition, Agent.

A *domain* is an episodic MDP with a finite action set (thesis Sec. 1.2: the tuple
{S, A, P, R, gamma}). Like a Gymnasium environment it has ``reset`` and ``step``, but
nothing else is required: no spaces objects, no render, no info dicts.

    >>> from arena.rl.domains import BoyanChain
    >>> chain = BoyanChain(13)
    >>> chain.reset(seed=0)
    12
    >>> step = chain.step(0)          # action 0 moves one state down
    >>> step.state, step.reward, step.terminated
    (11, -3.0, False)

An *agent* acts (behaviour policy), observes one transition at a time, and offers its
greedy policy. ``run_episode`` ties the two together.

A *batch domain* also steps N independent episodes at once on arrays (``start_states``,
``step_batch``); ``evaluate_batch`` plays a batched policy ``actions(states) -> actions``
over many episodes in lock-step, which is how the offline figures evaluate their policies.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple, Protocol, runtime_checkable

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
    low: np.ndarray
    high: np.ndarray
    gamma: float

    @property
    def n_states(self) -> int | None: ...  # read-only: a domain's own may be int or None

    def reset(self, seed: int | None = None, state: State | None = None) -> State: ...

    def step(self, action: int) -> Step: ...


@runtime_checkable
class BatchDomain(Domain, Protocol):
    """A continuous domain that also steps N independent episodes at once (states N x d).

    ``step_batch`` applies the formulas of ``step`` to every row, draws the noise of every row
    from ``rng`` (the same distribution as ``step``) and returns (next states N x d, rewards N,
    terminated N); the time limit ``max_steps`` is left to the caller (``evaluate_batch``).
    """

    max_steps: int | None

    def start_states(self, n: int, rng: np.random.Generator) -> np.ndarray: ...

    def step_batch(
        self, states: np.ndarray, actions: np.ndarray, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...


def check_batch(where: str, states, actions, state_dim: int, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
    """``states`` as an N x state_dim float array and ``actions`` as N integers in 0..n_actions-1,
    or a ValueError that names ``where`` and what is wrong."""
    states = np.asarray(states, dtype=float)
    actions = np.asarray(actions)
    if states.ndim != 2 or states.shape[1] != state_dim:
        raise ValueError(f"{where}: states must be an N x {state_dim} array, got shape {states.shape}")
    if actions.shape != (len(states),) or not np.issubdtype(actions.dtype, np.integer):
        raise ValueError(
            f"{where}: actions must be {len(states)} integers (one per state), "
            f"got {actions.dtype} of shape {actions.shape}"
        )
    if len(actions) and (actions.min() < 0 or actions.max() >= n_actions):
        raise ValueError(f"{where}: actions must be in 0..{n_actions - 1}, got {sorted(set(actions.tolist()))}")
    return states, actions


def uniform_noise(rng: np.random.Generator, width: float, n: int) -> np.ndarray:
    """``n`` draws of U[-width, width] from ``rng`` (a batch step's noise); zeros, drawing nothing, when
    ``width`` is 0."""
    return rng.uniform(-width, width, size=n) if width else np.zeros(n)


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
    act: Callable[[State], int]
    if isinstance(policy, Agent):
        act = policy.act if learn else policy.greedy
    else:
        act = policy
    learner = policy if isinstance(policy, Agent) and learn else None
    total, discounted, discount, steps = 0.0, 0.0, 1.0, 0
    while True:
        action = act(state)
        step = domain.step(action)
        steps += 1
        truncated = step.truncated or (max_steps is not None and steps >= max_steps)
        if learner is not None:
            learner.observe(Transition(state, action, step.reward, step.state, step.terminated, truncated))
        total += step.reward
        discounted += discount * step.reward
        discount *= domain.gamma
        state = step.state
        if step.terminated or truncated:
            return EpisodeResult(steps, total, discounted, step.terminated)


@dataclass
class BatchResult:
    """Per-episode lengths and (undiscounted and discounted) returns of ``evaluate_batch``."""

    steps: np.ndarray  # int, one per episode
    total_reward: np.ndarray
    discounted_return: np.ndarray
    terminated: np.ndarray  # bool: ended in an absorbing state (not by the time limit)


def evaluate_batch(
    domain: BatchDomain,
    actions: Callable[[np.ndarray], np.ndarray],
    episodes: int,
    seed: int | None = None,
    *,
    starts: np.ndarray | None = None,
    max_steps: int | None = None,
) -> BatchResult:
    """Play ``episodes`` episodes of the batched policy ``actions(states N x d) -> actions N`` in
    lock-step: every step asks the policy for the actions of all episodes still running, steps
    them together (``domain.step_batch``), and drops the ones that ended (absorbing state, the
    domain's ``max_steps`` or ``max_steps`` here, whichever is smaller).

    Start states come from ``domain.start_states`` (or ``starts``, N x d); every noise draw from
    one generator seeded with ``seed``, so the result depends on the seed and the policy only.
    The policy keeps its own randomness (e.g. ``rl.lbrl.ModelPolicy``'s generator).
    """
    if episodes < 1:
        raise ValueError(f"evaluate_batch: episodes must be at least 1, got {episodes}")
    rng = np.random.default_rng(seed)
    states = domain.start_states(episodes, rng) if starts is None else np.array(starts, dtype=float)
    if states.ndim != 2 or len(states) != episodes:
        raise ValueError(f"evaluate_batch: starts must be {episodes} states (an N x d array), got shape {states.shape}")
    caps = [c for c in (domain.max_steps, max_steps) if c is not None]
    cap = min(caps) if caps else None
    steps = np.zeros(episodes, dtype=int)
    total, discounted = np.zeros(episodes), np.zeros(episodes)
    terminated = np.zeros(episodes, dtype=bool)
    live = np.arange(episodes)  # the episodes still running; ``states`` holds their rows
    t, discount = 0, 1.0
    while len(live):
        next_states, rewards, ended = domain.step_batch(states, actions(states), rng)
        t += 1
        steps[live] = t
        total[live] += rewards
        discounted[live] += discount * rewards
        discount *= domain.gamma
        terminated[live] = ended
        keep = ~ended if cap is None or t < cap else np.zeros(len(live), dtype=bool)
        live, states = live[keep], next_states[keep]
    return BatchResult(steps, total, discounted, terminated)


def batched(policy: Callable[[State], int]) -> Callable[[np.ndarray], np.ndarray]:
    """A policy's batched form: its own ``actions(states)`` if it has one (``rl.lbrl.ModelPolicy``,
    ``rl.lstd.GreedyPolicy``), else one call per row."""
    if hasattr(policy, "actions"):
        return policy.actions
    return lambda states: np.array([policy(s) for s in states], dtype=int)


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

    def sarsa_next_value(self, t: Transition) -> float:
        """SARSA's Q(s', a'): a' drawn epsilon-greedily now (the next ``act`` takes it); 0 at the end
        of an episode, and max_a Q(s', a) when it is truncated (bootstrapping from the greedy value)."""
        if not t.done:
            q_next = self.q_values(t.next_state)
            self._next_action = epsilon_greedy(q_next, self.epsilon, self.rng)
            return q_next[self._next_action]
        return self.q_values(t.next_state).max() if t.truncated else 0.0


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
