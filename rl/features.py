"""Feature maps phi: S -> R^k for linear value functions V(s) = phi(s)^T w (Eq. 1.2.6).

Thesis Sec. 1.2.2 names three families, all here: state aggregation (one binary feature
per cell of a grid), tile coding (several offset grids, one active tile each) and
Gaussian radial basis functions (Eq. 1.2.7). ``StateAction`` turns any of them into
the state-action features phi(s, a) of Eq. 1.4.3: one copy of phi(s) per action.

    >>> rbf = RBFGrid.grid([(-1.0, 1.0)], [3], sigma=1.0, constant=True)
    >>> rbf.dim, rbf(np.array([0.0])).round(3).tolist()
    (4, [1.0, 0.607, 1.0, 0.607])
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Protocol

import numpy as np


class FeatureMap(Protocol):
    dim: int

    def __call__(self, state) -> np.ndarray: ...


class OneHot:
    """The tabular representation of a finite domain: phi(s) = e_s."""

    def __init__(self, n_states: int):
        self.dim = n_states
        self._eye = np.eye(n_states)

    def __call__(self, state) -> np.ndarray:
        return self._eye[int(state)]


class Table:
    """Features read from a table, row ``s`` for state ``s`` (e.g. Boyan's spike features)."""

    def __init__(self, table: np.ndarray):
        self.table = np.asarray(table, dtype=float)
        self.dim = self.table.shape[1]

    def __call__(self, state) -> np.ndarray:
        return self.table[int(state)]


def _cell(state: np.ndarray, low: np.ndarray, high: np.ndarray, bins: np.ndarray) -> np.ndarray:
    """Grid coordinates of ``state`` in a ``bins`` grid over the box [low, high]."""
    x = (np.asarray(state, float) - low) / (high - low)
    return np.clip((x * bins).astype(int), 0, bins - 1)


class StateAggregation:
    """One binary feature per cell of a regular ``bins`` grid over [low, high]."""

    def __init__(self, low: Sequence[float], high: Sequence[float], bins: Sequence[int]):
        self.low, self.high = np.asarray(low, float), np.asarray(high, float)
        self.bins = np.asarray(bins, int)
        self.dim = int(np.prod(self.bins))
        self._strides = np.cumprod(np.concatenate([[1], self.bins[:-1]]))

    def index(self, state) -> int:
        return int(_cell(state, self.low, self.high, self.bins) @ self._strides)

    def __call__(self, state) -> np.ndarray:
        phi = np.zeros(self.dim)
        phi[self.index(state)] = 1.0
        return phi


class TileCoding:
    """``n_tilings`` grids of ``tiles`` cells, each shifted by a fraction of a tile.

    Tiling ``i`` is displaced by ``i / n_tilings`` of a tile times the odd numbers
    (1, 3, 5, ...) per dimension, the asymmetric offsets Sutton & Barto recommend. Every
    grid has one extra cell per dimension so that shifted grids still cover the box.
    Exactly ``n_tilings`` features are 1 at every state.
    """

    def __init__(self, low: Sequence[float], high: Sequence[float], tiles: Sequence[int], n_tilings: int = 8):
        self.low, self.high = np.asarray(low, float), np.asarray(high, float)
        self.tiles = np.asarray(tiles, int)
        self.n_tilings = n_tilings
        self.width = (self.high - self.low) / self.tiles
        odd = 2 * np.arange(len(self.tiles)) + 1
        self.offsets = [(i * odd / n_tilings % 1.0) * self.width for i in range(n_tilings)]
        self.per_tiling = int(np.prod(self.tiles + 1))
        self.dim = n_tilings * self.per_tiling
        self._strides = np.cumprod(np.concatenate([[1], self.tiles[:-1] + 1]))

    def active(self, state) -> np.ndarray:
        """Indices of the ``n_tilings`` active tiles."""
        s = np.asarray(state, float)
        out = np.empty(self.n_tilings, int)
        for i, off in enumerate(self.offsets):
            cell = np.clip(((s - self.low + off) / self.width).astype(int), 0, self.tiles)
            out[i] = i * self.per_tiling + cell @ self._strides
        return out

    def __call__(self, state) -> np.ndarray:
        phi = np.zeros(self.dim)
        phi[self.active(state)] = 1.0
        return phi


class RBFGrid:
    """Gaussian RBFs phi_i(s) = exp(-sum_d (s_d - c_id)^2 / (2 sigma_d^2)) (Eq. 1.2.7).

    ``centres`` is an (n_centres x n_dims) array; ``sigma`` is one width or one per
    dimension; ``constant`` prepends a feature 1. A state is a vector of ``n_dims``
    numbers, or, when ``n_dims`` is 1, also a scalar (e.g. an integer state).
    """

    def __init__(self, centres: np.ndarray, sigma: float | Sequence[float], constant: bool = False):
        self.centres = np.atleast_2d(np.asarray(centres, float))
        self.sigma = np.broadcast_to(np.asarray(sigma, float), (self.centres.shape[1],)).copy()
        self.constant = constant
        self.dim = len(self.centres) + int(constant)

    @classmethod
    def grid(
        cls, ranges: Sequence[tuple[float, float]], counts: Sequence[int], sigma, constant: bool = False
    ) -> RBFGrid:
        """Centres on the product grid of ``counts[d]`` equidistant points per range."""
        axes = [np.linspace(lo, hi, n) for (lo, hi), n in zip(ranges, counts)]
        return cls(np.array(list(itertools.product(*axes))), sigma, constant)

    def point(self, state) -> np.ndarray:
        """``state`` as a 1-d float vector of the centres' dimension.

        A scalar (a Python or numpy integer or float, or a 0-d array) is a one-dimensional
        state, so the integer states of finite domains such as Boyan's chain need no wrapper.
        """
        s = np.asarray(state)
        if not (np.issubdtype(s.dtype, np.integer) or np.issubdtype(s.dtype, np.floating)):
            raise TypeError(f"RBFGrid: a state must be a number or a vector of numbers, got {state!r}")
        shape = s.shape
        s = s.astype(float).reshape(-1) if s.ndim == 0 else s.astype(float)
        n_dims = self.centres.shape[1]
        if s.ndim != 1 or len(s) != n_dims:
            expected = "a scalar or shape (1,)" if n_dims == 1 else f"shape ({n_dims},)"
            raise ValueError(
                f"RBFGrid: the centres have {n_dims} dimension(s), so a state must be {expected}; "
                f"got {state!r} of shape {shape}"
            )
        return s

    def __call__(self, state) -> np.ndarray:
        return self._phi(self.point(state))

    def batch(self, states: np.ndarray) -> np.ndarray:
        """The features of every row of ``states`` (N x n_dims) as an N x dim matrix (Eq. 1.2.7)."""
        states = np.asarray(states, dtype=float)
        if states.ndim != 2 or states.shape[1] != self.centres.shape[1]:
            raise ValueError(
                f"RBFGrid.batch: the centres have {self.centres.shape[1]} dimension(s), so states must "
                f"be an N x {self.centres.shape[1]} array; got shape {states.shape}"
            )
        return self._phi(states)

    def _phi(self, s: np.ndarray) -> np.ndarray:
        """Eq. 1.2.7 along the last axis: a state (n_dims,) -> (dim,), or states (N, n_dims) -> (N, dim)."""
        q = ((s[..., None, 0] - self.centres[:, 0]) / self.sigma[0]) ** 2  # one dimension at a time: no
        for k in range(1, len(self.sigma)):  # N x n_centres x n_dims temporary (4x faster on 30000 states)
            q += ((s[..., None, k] - self.centres[:, k]) / self.sigma[k]) ** 2
        phi = np.empty((*s.shape[:-1], self.dim))
        phi[..., 0] = 1.0  # the constant, overwritten below if there is none
        np.exp(-0.5 * q, out=phi[..., int(self.constant) :])
        return phi


def features_batch(features: FeatureMap, states) -> np.ndarray:
    """``features`` of every state of ``states`` as an N x dim matrix: the map's own ``batch`` if
    it has one (``RBFGrid``), else one call per state."""
    if hasattr(features, "batch"):
        return features.batch(states)
    return np.array([features(s) for s in states]).reshape(len(states), features.dim)


class StateAction:
    """phi(s, a): the state features in the block of action ``a``, zeros elsewhere (Eq. 1.4.3)."""

    def __init__(self, base: FeatureMap, n_actions: int):
        self.base, self.n_actions = base, n_actions
        self.dim = base.dim * n_actions

    def __call__(self, state, action: int) -> np.ndarray:
        phi = np.zeros(self.dim)
        k = self.base.dim
        phi[action * k : (action + 1) * k] = self.base(state)
        return phi

    def all_actions(self, state) -> np.ndarray:
        """The (n_actions x dim) matrix whose row ``a`` is phi(s, a)."""
        out = np.zeros((self.n_actions, self.dim))
        base, k = self.base(state), self.base.dim
        for a in range(self.n_actions):
            out[a, a * k : (a + 1) * k] = base
        return out

    def q_values(self, state, w: np.ndarray) -> np.ndarray:
        """Q(s, a) = phi(s, a)^T w for every action, without building phi(s, a)."""
        return w.reshape(self.n_actions, self.base.dim) @ self.base(state)

    def q_values_batch(self, states, w: np.ndarray) -> np.ndarray:
        """Q(s, a) for every state of ``states`` (rows) and every action: an N x n_actions matrix."""
        return features_batch(self.base, states) @ w.reshape(self.n_actions, self.base.dim).T


def pendulum_features() -> StateAction:
    """LSPI's 30 pendulum features: per action a constant and a 3 x 3 RBF grid, sigma^2 = 1."""
    base = RBFGrid.grid([(-math.pi / 4, math.pi / 4), (-1.0, 1.0)], [3, 3], sigma=1.0, constant=True)
    return StateAction(base, 3)
