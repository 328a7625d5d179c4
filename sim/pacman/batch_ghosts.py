"""The ghost policies of :mod:`arena.sim.pacman.ghosts` for N games at once, and each game's draws.

Game ``g`` of a batch draws exactly the numbers the single :class:`~arena.sim.pacman.engine.Game`
with the same seed draws, in the same order (docs/pacman.md, section 10): its stream is
Python's ``random.Random(seed)``, a Mersenne Twister seeded by ``init_by_array`` with the
seed's 32-bit words, whose ``random()`` is the 53-bit double of two 32-bit outputs. numpy's
``MT19937`` seeded the same way (``RandomState.seed(words)``) yields the same doubles, so each
game keeps one and :class:`Draws` holds a row of its next numbers; a draw takes, for every game
that draws, the number at its cursor and moves that cursor on. Which games draw is decided per
game as the single engine decides it (a junction, the chase test, the uniform pick), one
ghost after the other, so the order of each game's draws is the single engine's.

The policies' choices are computed for all games at once: :func:`choose` returns the
direction of every ghost that steps from a junction this tick.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from arena.sim.pacman.ghosts import (
    TUNNEL_SIGHT,
    DirectionalGhost,
    EssexStarterGhost,
    RandomGhost,
    ShortestPathGhost,
    ThesisGhost,
    ghost_policies,
)
from arena.sim.pacman.graph import DELTA

MAX_DRAWS_PER_TICK = 9  # a random reversal, then at most two for each of four ghosts
DX = np.array([d[0] for d in DELTA] + [0], np.int64)  # index -1 (no option) reads the 0 at the end
DY = np.array([d[1] for d in DELTA] + [0], np.int64)
FAR = 1 << 40


def seed_words(seed: int) -> list[int]:
    """The key ``random.Random(seed)`` seeds its Mersenne Twister with: |seed| in 32-bit words, low first."""
    n = abs(seed)
    words = []
    while True:
        words.append(n & 0xFFFFFFFF)
        n >>= 32
        if not n:
            return words


class Draws:
    """Per game, the next ``size`` numbers of its stream (``random.Random(seed).random()``, in order)."""

    def __init__(self, n: int, size: int = 256):
        self.size = size
        self._bits = [np.random.MT19937(0) for _ in range(n)]
        self._seeders = [np.random.RandomState(b) for b in self._bits]
        self._generators = [np.random.Generator(b) for b in self._bits]
        self.buffer = np.zeros((n, size))
        self._flat = self.buffer.reshape(-1)
        self._row = np.arange(n, dtype=np.int64) * size
        self.cursor = np.zeros(n, np.int64)

    def seed(self, game: int, seed: int) -> None:
        """Game ``game`` starts the stream of ``random.Random(seed)``."""
        self._seeders[game].seed(seed_words(seed))
        self.buffer[game] = self._generators[game].random(self.size)
        self.cursor[game] = 0

    def refill(self) -> None:
        """Before a tick: every game has at least a tick's worth of numbers left."""
        low = np.flatnonzero(self.cursor > self.size - MAX_DRAWS_PER_TICK)
        for g in low.tolist():
            used = int(self.cursor[g])
            row = self.buffer[g]
            row[: self.size - used] = row[used:]
            row[self.size - used :] = self._generators[g].random(used)
            self.cursor[g] = 0

    def draw(self, mask: np.ndarray) -> np.ndarray:
        """The next number of every game (meaningful where ``mask``); the games in ``mask`` move on."""
        u = self._flat[self._row + self.cursor]
        self.cursor += mask
        return u


@dataclass(frozen=True)
class Slot:
    """One ghost's policy as numbers: its kind, its probability (chase, consistency, attack) and
    ``p_scared`` (CS188's flee probability; the Essex ghosts' pill proximity)."""

    kind: str
    p: float = 0.0
    p_scared: float = 0.0


def policy_slots(spec: Any, n: int) -> list[Slot]:
    """The policies of ``ghost_policies(spec, n)`` as :class:`Slot`; a policy of another class
    cannot be batched (a ``ValueError``)."""
    slots = []
    for policy in ghost_policies(spec, n):
        if isinstance(policy, ThesisGhost):
            slots.append(Slot("thesis", policy.p_chase))
        elif isinstance(policy, ShortestPathGhost):
            slots.append(Slot("shortest-path", policy.p_chase))
        elif isinstance(policy, RandomGhost):
            slots.append(Slot("random"))
        elif isinstance(policy, EssexStarterGhost):
            slots.append(Slot("essex", policy.consistency, float(policy.pill_proximity)))
        elif isinstance(policy, DirectionalGhost):
            slots.append(Slot("cs188", policy.prob_attack, policy.prob_scared_flee))
        else:
            raise ValueError(f"ghost policy {policy!r} has no batched form (one of the ghosts module's classes)")
    return slots


def _argbest(values: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """The index of the smallest value among the valid options; the first on a tie."""
    return np.where(valid, values, FAR).argmin(-1)


def straight_line_index(t: Any, g: np.ndarray, node: np.ndarray, opts: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """:func:`~arena.sim.pacman.ghosts.straight_line` towards her: index of the option."""
    key = t.base[g] + node
    pkey = t.base[g] + t.pac[g]
    c, r = t.col[key][:, None], t.row[key][:, None]
    dx = t.col[pkey][:, None] - c - DX[opts]
    dy = t.row[pkey][:, None] - r - DY[opts]
    half = t.width // 2
    wrapped = (dx + half) % t.width - half
    dx = np.where(np.abs(wrapped) <= TUNNEL_SIGHT, wrapped, dx)
    return _argbest(dx * dx + dy * dy, valid)


def distance_index(
    t: Any, g: np.ndarray, node: np.ndarray, opts: np.ndarray, valid: np.ndarray, away: np.ndarray
) -> np.ndarray:
    """``_by_distance``: the option whose next tile is nearest her by the maze (farthest if ``away``)."""
    nxt = t.nbr[(t.base[g] + node)[:, None] * 4 + np.maximum(opts, 0)]
    v = t.dist[(t.base[g][:, None] + np.maximum(nxt, 0)) * t.nodes + t.pac[g][:, None]]
    return _argbest(np.where(away[:, None], -v, v), valid)


def manhattan_best(
    t: Any, g: np.ndarray, node: np.ndarray, opts: np.ndarray, valid: np.ndarray, scared: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """CS188's best options by Manhattan distance (nearest her, farthest when scared), in order, and their count."""
    key = t.base[g] + node
    pkey = t.base[g] + t.pac[g]
    s = np.abs(t.col[key][:, None] + DX[opts] - t.col[pkey][:, None]) + np.abs(
        t.row[key][:, None] + DY[opts] - t.row[pkey][:, None]
    )
    s = np.where(scared[:, None], -s, s)
    s = np.where(valid, s, FAR)
    best = valid & (s == s.min(-1, keepdims=True))
    order = np.argsort(~best, axis=-1, kind="stable")
    return np.where(np.take_along_axis(best, order, -1), np.take_along_axis(opts, order, -1), -1), best.sum(-1)


def near_power(t: Any, g: np.ndarray, proximity: float) -> np.ndarray:
    """Per game of ``g``: a power pill still there within ``proximity`` maze steps of her."""
    pn = t.power_nodes[t.maze[g]]
    there = (pn >= 0) & (t.pellet[g[:, None], np.maximum(pn, 0)] > 0)
    d = t.dist[(t.base[g] + t.pac[g])[:, None] * t.nodes + np.maximum(pn, 0)]
    return (there & (d <= proximity)).any(-1)


def _groups(slots: Sequence[Slot]) -> dict[tuple[str, float], np.ndarray]:
    """The ghost slots by the greedy choice they need (kind; the Essex ghosts' pill proximity)."""
    groups: dict[tuple[str, float], list[int]] = {}
    for k, slot in enumerate(slots):
        groups.setdefault((slot.kind, slot.p_scared if slot.kind == "essex" else 0.0), []).append(k)
    return {key: np.array(ks, np.int64) for key, ks in groups.items()}


def choose(t: Any, slots: Sequence[Slot], pick: np.ndarray, opts: np.ndarray, nopt: np.ndarray) -> np.ndarray:
    """The directions ghosts take where ``pick`` (N, 4): those stepping from a junction.

    ``opts`` (N, 4, K) are the ways forward (-1 after the last), ``nopt`` their count; ``t`` is
    the batch (its tables and state). Draws are taken ghost by ghost, as the single engine does."""
    n = pick.shape[0]
    ar = np.arange(n)
    edible = t.edible > 0
    greedy = np.zeros((n, 4), np.int64)
    best_opts, n_best = opts, nopt
    near: dict[float, np.ndarray] = {}
    for (kind, proximity), ks in _groups(slots).items():
        if kind == "random":
            continue
        g, j = np.nonzero(pick[:, ks])
        if not len(g):
            continue
        ghost = ks[j]
        node, o = t.ghost_node[g, ghost], opts[g, ghost]
        valid = o >= 0
        if kind == "thesis":
            idx = straight_line_index(t, g, node, o, valid)
        elif kind == "cs188":
            best_opts, n_best = opts.copy(), nopt.copy()
            best_opts[g, ghost], n_best[g, ghost] = manhattan_best(t, g, node, o, valid, edible[g, ghost])
            continue
        else:
            away = edible[g, ghost]
            if kind == "essex":
                near[proximity] = near_power(t, ar, proximity)
                away = away | near[proximity][g]
            idx = distance_index(t, g, node, o, valid, away)
        greedy[g, ghost] = o[np.arange(len(g)), idx]
    out = np.zeros((n, 4), np.int64)
    draws = t.draws
    for k, slot in enumerate(slots):
        here = pick[:, k]
        if not here.any():
            continue
        ed = edible[:, k]
        if slot.kind == "cs188":
            u1 = draws.draw(here)
            best = u1 < np.where(ed, slot.p_scared, slot.p)
            u2 = draws.draw(here)
            pick_best = best_opts[ar, k, (u2 * n_best[:, k]).astype(np.int64)]
            pick_all = opts[ar, k, (u2 * nopt[:, k]).astype(np.int64)]
            out[:, k] = np.where(best, pick_best, pick_all)
            continue
        flee = np.zeros(n, bool)
        if slot.kind == "random":
            test = flee
        elif slot.kind == "thesis":
            test = here & ~ed
        elif slot.kind == "shortest-path":
            test = here
        else:  # essex: flee without a draw when edible or she is near a power pill
            flee = here & (ed | near[slot.p_scared])
            test = here & ~flee
        u1 = draws.draw(test)
        greedy_now = test & (u1 < slot.p)
        uniform = here & ~greedy_now & ~flee
        u2 = draws.draw(uniform)
        pick_all = opts[ar, k, (u2 * nopt[:, k]).astype(np.int64)]
        out[:, k] = np.where(flee | greedy_now, greedy[:, k], pick_all)
    return out
