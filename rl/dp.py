"""Dynamic programming on finite MDPs (thesis Sec. 1.4.1): value and policy iteration.

``mdp`` is anything with tables ``P[a, s, s']``, ``R[s, a]``, a discount ``gamma`` and
optionally a set ``terminal`` of absorbing states whose value is 0 (``FiniteMDP``).

    >>> from arena.rl.domains import BoyanChain
    >>> V, policy, _ = policy_iteration(BoyanChain(13).to_mdp())
    >>> float(V[12]), int(policy[12])    # always step two states down: six steps of -3
    (-18.0, 1)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def q_from_v(mdp, V: np.ndarray) -> np.ndarray:
    """Q(s, a) = R(s, a) + gamma sum_s' P(s' | s, a) V(s') (the bracket of Eq. 1.4.1)."""
    return mdp.R + mdp.gamma * np.einsum("ast,t->sa", mdp.P, V)


def _policy_tables(mdp, policy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """P_pi (S x S) and R_pi (S) of a deterministic (S,) or stochastic (S x A) policy."""
    policy = np.asarray(policy)
    if policy.ndim == 1:
        policy = np.eye(mdp.P.shape[0])[policy]
    return np.einsum("sa,ast->st", policy, mdp.P), np.einsum("sa,sa->s", policy, mdp.R)


def policy_evaluation(mdp, policy: np.ndarray) -> np.ndarray:
    """V^pi: the solution of the linear Bellman equations (Eq. 1.4.1), V = 0 at terminals."""
    P, R = _policy_tables(mdp, policy)
    n = len(R)
    live = np.array([s not in getattr(mdp, "terminal", ()) for s in range(n)])
    V = np.zeros(n)
    A = np.eye(live.sum()) - mdp.gamma * P[np.ix_(live, live)]
    V[live] = np.linalg.solve(A, R[live])
    return V


@dataclass
class ValueIterationResult:
    V: np.ndarray
    policy: np.ndarray
    iterations: int
    loss_bound: float  # ||V^policy - V*||_inf < 2 epsilon gamma / (1 - gamma)


def value_iteration(
    mdp, epsilon: float = 1e-6, max_iterations: int = 100_000, V0: np.ndarray | None = None
) -> ValueIterationResult:
    """Apply the Bellman optimality operator until successive values differ by < epsilon.

    Sec. 1.4.1's stopping rule: once max_s |V_{k+1}(s) - V_k(s)| < epsilon, the greedy
    policy's loss against an optimal policy is below 2 epsilon gamma / (1 - gamma).
    """
    terminal = list(getattr(mdp, "terminal", ()))
    V = np.zeros(mdp.R.shape[0]) if V0 is None else np.array(V0, dtype=float)
    for k in range(1, max_iterations + 1):  # noqa: B007 (k: the sweeps done, returned)
        V_new = q_from_v(mdp, V).max(axis=1)
        V_new[terminal] = 0.0
        diff = np.abs(V_new - V).max()
        V = V_new
        if diff < epsilon:
            break
    bound = 2 * epsilon * mdp.gamma / (1 - mdp.gamma) if mdp.gamma < 1 else np.inf
    return ValueIterationResult(V, q_from_v(mdp, V).argmax(axis=1), k, bound)


def policy_iteration(
    mdp, policy: np.ndarray | None = None, max_iterations: int = 10_000
) -> tuple[np.ndarray, np.ndarray, int]:
    """Alternate exact evaluation (Eq. 1.4.1) and greedy improvement until the policy is stable.

    The improvement keeps the current action on ties, so the loop cannot cycle.
    Returns (V*, an optimal policy, number of iterations).
    """
    n_states = mdp.R.shape[0]
    policy = np.zeros(n_states, int) if policy is None else np.asarray(policy, int).copy()
    for k in range(1, max_iterations + 1):
        V = policy_evaluation(mdp, policy)
        Q = q_from_v(mdp, V)
        best = Q.max(axis=1)
        keep = Q[np.arange(n_states), policy] >= best - 1e-12 * (1 + np.abs(best))
        new = np.where(keep, policy, Q.argmax(axis=1))
        if np.array_equal(new, policy):
            return V, policy, k
        policy = new
    raise RuntimeError(f"policy iteration did not converge in {max_iterations} iterations")
