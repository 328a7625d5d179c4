"""Kernels and the online sparsification by approximate linear dependence (thesis Sec. 2.1.1).

Points are 1-D float arrays. A state-action point is the state with the action index
appended as its last coordinate (``sa_point``); ``StateActionKernel`` multiplies a state
kernel and an action kernel, k((s, a), (s', a')) = k_s(s, s') k_a(a, a') (Sec. 2.2.4).

``Dictionary`` keeps the dictionary D_t of representative points with K~_t and its inverse
updated by the partitioned-inverse formula (Eq. 2.2.15): every point seen so far is
within squared feature-space distance nu of the span of the dictionary (Eq. 2.1.13).

    >>> d = Dictionary(GaussianKernel([1.0]), nu=0.1)
    >>> [d.observe(np.array([x]))[2] for x in (0.0, 0.05, 3.0)]   # added?
    [True, False, True]
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np


class Kernel(Protocol):
    def __call__(self, x: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """k(x, y_j) for every row y_j of ``Y``."""
        ...

    def diag(self, x: np.ndarray) -> float:
        """k(x, x)."""
        ...


class GaussianKernel:
    """k(x, y) = exp(-1/2 sum_d (x_d - y_d)^2 / v_d), one variance v_d per dimension.

    The thesis' "scalar parameter per dimension" (mountain car 0.08 / 0.0008, pendulum
    0.01 / 0.25) is read as these variances.
    """

    def __init__(self, variances: Sequence[float] | np.ndarray):
        self.inv = 1.0 / np.asarray(variances, float)

    def __call__(self, x: np.ndarray, Y: np.ndarray) -> np.ndarray:
        d = np.asarray(Y, float) - np.asarray(x, float)
        return np.exp(-0.5 * (d * d) @ self.inv)

    def diag(self, x: np.ndarray) -> float:
        return 1.0


class DeltaKernel:
    """k(s, s') = 1 if s = s' else 0: the tabular kernel of a finite domain."""

    def __call__(self, x: np.ndarray, Y: np.ndarray) -> np.ndarray:
        return np.all(np.asarray(Y) == np.asarray(x), axis=-1).astype(float)

    def diag(self, x: np.ndarray) -> float:
        return 1.0


def action_kernel(n_actions: int, adjacent: float = 0.0) -> np.ndarray:
    """k_a: 1 for the same action, ``adjacent`` for neighbouring ones (GPTD's 0.6), else 0."""
    K = np.eye(n_actions)
    idx = np.arange(n_actions - 1)
    K[idx, idx + 1] = K[idx + 1, idx] = adjacent
    return K


class StateActionKernel:
    """k((s, a), (s', a')) = k_s(s, s') k_a(a, a'); points are ``sa_point(s, a)``."""

    def __init__(self, state_kernel: Kernel, action_matrix: np.ndarray):
        self.ks, self.ka = state_kernel, np.asarray(action_matrix, float)

    def __call__(self, x: np.ndarray, Y: np.ndarray) -> np.ndarray:
        Y = np.asarray(Y)
        return self.ks(x[:-1], Y[:, :-1]) * self.ka[int(x[-1]), Y[:, -1].astype(int)]

    def diag(self, x: np.ndarray) -> float:
        return self.ks.diag(x[:-1]) * self.ka[int(x[-1]), int(x[-1])]


def as_point(state) -> np.ndarray:
    return np.atleast_1d(np.asarray(state, dtype=float))


def sa_point(state, action: int) -> np.ndarray:
    """The state-action input (s, a) as one array, the action last."""
    return np.append(as_point(state), float(action))


def ald(kernel: Kernel, x: np.ndarray, points: np.ndarray, K_inv: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """k~(x), alpha = K~^-1 k~(x) (Eq. 2.1.11) and delta = k(x, x) - k~^T alpha (Eq. 2.1.12)."""
    k = kernel(x, points)
    a = K_inv @ k
    return k, a, float(kernel.diag(x) - k @ a)


def grow_inverse(K_inv: np.ndarray, a: np.ndarray, delta: float) -> np.ndarray:
    """K~_t^-1 from K~_{t-1}^-1 when x joins the dictionary (Eq. 2.2.15, partitioned inverse)."""
    n = len(a)
    out = np.empty((n + 1, n + 1))
    out[:n, :n] = K_inv + np.outer(a, a) / delta
    out[:n, n] = out[n, :n] = -a / delta
    out[n, n] = 1.0 / delta
    return out


class Dictionary:
    """The ALD dictionary D_t, K~_t and K~_t^-1 (Sec. 2.1.1), grown in place."""

    def __init__(self, kernel: Kernel, nu: float):
        self.kernel, self.nu = kernel, nu
        self._points: np.ndarray | None = None
        self.size = 0
        self.K = np.zeros((0, 0))
        self.K_inv = np.zeros((0, 0))

    @property
    def points(self) -> np.ndarray:
        """The dictionary's points, one a row (none before the first is added)."""
        return np.zeros((0, 0)) if self._points is None else self._points[: self.size]

    def k(self, x: np.ndarray) -> np.ndarray:
        """k~_t(x): the kernel between x and every dictionary point."""
        return self.kernel(x, self.points) if self.size else np.zeros(0)

    def observe(self, x: np.ndarray) -> tuple[np.ndarray, float, bool]:
        """ALD test of ``x``: (alpha, delta, added). When added, alpha is the old-size vector
        K~_{t-1}^-1 k~_{t-1}(x) that the recursive updates need (the new alpha is e_new)."""
        x = as_point(x)
        if self.size == 0:
            self._append(x, np.zeros(0), np.zeros(0), self.kernel.diag(x))
            return np.zeros(0), self.kernel.diag(x), True
        k, a, delta = ald(self.kernel, x, self.points, self.K_inv)
        if delta > self.nu:
            self._append(x, k, a, delta)
            return a, delta, True
        return a, delta, False

    def _append(self, x: np.ndarray, k: np.ndarray, a: np.ndarray, delta: float) -> None:
        n = self.size
        if self._points is None:
            self._points = np.empty((16, len(x)))
        elif n == len(self._points):
            self._points = np.concatenate([self._points, np.empty_like(self._points)])
        self._points[n] = x
        K = np.empty((n + 1, n + 1))
        K[:n, :n], K[:n, n], K[n, :n], K[n, n] = self.K, k, k, self.kernel.diag(x)
        self.K = K
        self.K_inv = grow_inverse(self.K_inv, a, delta) if n else np.array([[1.0 / delta]])
        self.size = n + 1

    def residual(self, x: np.ndarray) -> float:
        """Squared distance of phi(x) from the span of the dictionary (Eq. 2.1.12): k(x, x) from
        the empty one."""
        x = as_point(x)
        return ald(self.kernel, x, self.points, self.K_inv)[2] if self.size else self.kernel.diag(x)
