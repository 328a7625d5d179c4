"""The agent's own forward model of Ms. Pac-Man: a small simulation on the maze graph.

The search agents (bots/pacman/mcts.py) may not import the engine (docs/index.md, section 3: bots never
import sim), so they play out futures in this model, built from nothing but a
:class:`~bots.pacman.state.View`. It follows the rules the thesis states and the
"thesis" rules profile (docs/pacman.md, sections 2-3):

- one tick is one tile step of Ms. Pac-Man; she turns to the requested direction when
  that tile is free, else keeps her direction, then steps if she can;
- a pill is 10 points, a power pill 50 and makes every ghost outside the lair edible for
  ``edible_time`` ticks and reverses it; the n-th ghost eaten on one power pill is worth
  200 * 2^(n-1) (at most 1600);
- ghosts move at ``ghost_speed`` percent of her speed (edible ones at ``edible_speed``),
  by an accumulator that steps a ghost when it reaches 100 (the View does not carry the
  engine's accumulators: the model starts them at 0); in a corridor a ghost follows the
  corridor; at a junction a dangerous ghost goes "straight towards" her with probability
  ``p_chase`` = 0.8 (MASON's rule, the engine's thesis ghost: the way whose next tile is
  nearest her tile in squared straight-line distance, across a tunnel only when she is
  within ``TUNNEL_SIGHT`` = 4 columns on the other side; the first way on a tie), else,
  and always when edible, a uniformly random way that does not reverse;
- a touch is checked after her step and after the ghosts' steps: an edible ghost is
  eaten (it goes to the lair), any other touch is her death (the model stops there);
- ghosts in the lair stay there (the View does not carry lair timers), eaten ones too.

Everything is plain Python lists (``ModelTables``, once per maze) because a playout is
thousands of these ticks per decision.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from arena.bots.pacman.graph import DELTA, MazeGraph, reverse
from arena.bots.pacman.state import Ghost, View


@dataclass(frozen=True)
class ModelRules:
    """The model's speeds (percent of hers), timers and scores: the thesis profile's values."""

    ghost_speed: int = 90
    edible_speed: int = 60
    edible_time: int = 40
    p_chase: float = 0.8
    pill_score: int = 10
    power_score: int = 50
    ghost_score: int = 200


TUNNEL_SIGHT = 4  # a ghost measures across a tunnel only when she is this close in x


class ModelTables:
    """One maze's graph as Python lists: neighbours, ghosts' ways on, distances, junctions, tiles."""

    def __init__(self, graph: MazeGraph):
        self.graph = graph
        self.tiles = graph.tiles
        self.width = graph.width
        self.nbr = [list(row) for row in graph.nbr]
        self.forward = [list(row) for row in graph.forward]
        self.dist = graph.dist.tolist()
        self.junction = list(graph.junction)


@lru_cache(maxsize=16)
def model_tables(graph: MazeGraph) -> ModelTables:
    return ModelTables(graph)


class Sim:
    """One state of the model; :meth:`step` advances it one tick, :meth:`copy` forks it."""

    __slots__ = (
        "t",
        "rules",
        "pac",
        "pac_dir",
        "gnode",
        "gdir",
        "gacc",
        "gedible",
        "pellet",
        "left",
        "score",
        "dead",
        "eaten_seq",
        "rng",
    )

    def __init__(self, view: View, rules: ModelRules = ModelRules(), rng: random.Random | None = None):
        self.t = model_tables(view.graph)
        self.rules = rules
        self.pac, self.pac_dir = view.pac, view.pac_dir
        self.gnode = [g.node for g in view.ghosts]
        self.gdir = [g.direction for g in view.ghosts]
        self.gacc = [0] * len(view.ghosts)
        self.gedible = [max(0, int(g.edible)) for g in view.ghosts]
        self.pellet = bytearray(view.pellet.tobytes())
        self.left = len(self.pellet) - self.pellet.count(0)
        self.score = 0
        self.dead = False
        self.eaten_seq = 0  # ghosts eaten since the last power pill
        self.rng = rng or random.Random(0)

    def copy(self) -> Sim:
        s = object.__new__(Sim)
        s.t, s.rules, s.pac, s.pac_dir = self.t, self.rules, self.pac, self.pac_dir
        s.gnode, s.gdir, s.gacc, s.gedible = self.gnode[:], self.gdir[:], self.gacc[:], self.gedible[:]
        s.pellet = self.pellet[:]
        s.left, s.score, s.dead, s.eaten_seq, s.rng = self.left, self.score, self.dead, self.eaten_seq, self.rng
        return s

    @property
    def cleared(self) -> bool:
        return self.left == 0

    def view(self) -> View:
        """What the features would read in this state (an agent's table can play in the model)."""
        ghosts = tuple(Ghost(n, d, e) for n, d, e in zip(self.gnode, self.gdir, self.gedible))
        return View(self.t.graph, self.pac, self.pac_dir, ghosts, np.frombuffer(bytes(self.pellet), np.uint8))

    def step(self, action: int) -> None:
        """One tick with her requested direction ``action`` (0 N, 1 W, 2 S, 3 E)."""
        if self.dead or not self.left:
            return
        t, rules = self.t, self.rules
        nbr = t.nbr
        if nbr[self.pac][action] >= 0:
            self.pac_dir = action
        nxt = nbr[self.pac][self.pac_dir]
        if nxt >= 0:
            self.pac = nxt
        kind = self.pellet[self.pac]
        if kind:
            self.pellet[self.pac] = 0
            self.left -= 1
            if kind == 1:
                self.score += rules.pill_score
            else:
                self.score += rules.power_score
                self.eaten_seq = 0
                for k, node in enumerate(self.gnode):
                    if node >= 0:
                        self.gedible[k] = rules.edible_time
                        self.gdir[k] = reverse(self.gdir[k])
        if self._collide():
            return
        self._move_ghosts()
        if self._collide():
            return
        ed = self.gedible
        for k in range(len(ed)):
            if ed[k] > 0:
                ed[k] -= 1

    def _straight_towards(self, node: int, options: Sequence[int]) -> int:
        """The way whose next tile is nearest her in a straight line (see the module docstring)."""
        t = self.t
        pc, pr = t.tiles[self.pac]
        c, r = t.tiles[node]
        width, half = t.width, t.width // 2
        best, best_d = options[0], None
        for o in options:
            dx, dy = pc - c - DELTA[o][0], pr - r - DELTA[o][1]
            wrapped = (dx + half) % width - half
            if abs(wrapped) <= TUNNEL_SIGHT:
                dx = wrapped
            v = dx * dx + dy * dy
            if best_d is None or v < best_d:
                best, best_d = o, v
        return best

    def _move_ghosts(self) -> None:
        t, rules, rng = self.t, self.rules, self.rng
        nbr, forward = t.nbr, t.forward
        for k, here in enumerate(self.gnode):
            if here < 0:
                continue
            edible = self.gedible[k] > 0
            self.gacc[k] += rules.edible_speed if edible else rules.ghost_speed
            if self.gacc[k] < 100:
                continue
            self.gacc[k] -= 100
            options = forward[here][self.gdir[k]]
            if len(options) == 1:
                d = options[0]
            elif not edible and rng.random() < rules.p_chase:
                d = self._straight_towards(here, options)
            else:
                d = options[int(rng.random() * len(options))]
            self.gdir[k] = d
            self.gnode[k] = nbr[here][d]

    def _collide(self) -> bool:
        """Touches on her tile; True when she died."""
        for k, node in enumerate(self.gnode):
            if node != self.pac:
                continue
            if self.gedible[k] > 0:
                self.score += self.rules.ghost_score << min(self.eaten_seq, 3)
                self.eaten_seq += 1
                self.gnode[k] = -1
                self.gedible[k] = 0
            else:
                self.dead = True
                return True
        return False


__all__ = ["ModelRules", "ModelTables", "Sim", "model_tables"]
