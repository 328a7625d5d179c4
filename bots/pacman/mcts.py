"""Monte-Carlo tree search for RL-PacMan's target (thesis Sec. 6.3.3, the Essex-era MCTS agents).

The thesis proposes MCTS to choose s5, the target, and never evaluates it. Here the
tree's nodes are the junctions she can reach, its edges the corridors between them
(Pepels and Winands' Ms. Pac-Man tree): from her tile each way out is an edge that
follows the corridor, turning at corners, up to the next junction; below the root an
edge never goes back the way she came. One iteration, in the forward model of
bots/pacman/forward.py built from the View:

1. selection: from the root, the child with the largest UCB1 value
   ``mean + c * sqrt(ln N_parent / N_child)`` while the node has no untried way;
2. expansion: one untried way of that node (in N, W, S, E order) becomes a child;
3. playout: from there, random ways at junctions (never reversing, and not closing in on
   a dangerous ghost fewer than ``near`` = 8 steps away while another way does not) until
   ``horizon`` = 40 ticks from the root have passed, she dies, or the maze is clear;
4. back-propagation: the playout's value, in [0, 1], is added to every node on the path.

A playout's value is 0 when she dies, 1 when she clears the maze, else
``0.5 + 0.3 * min(1, points / (pill_score * horizon)) + 0.2 * (1 - min(1, d / (d0 + horizon)))``:
surviving counts for half, the points scored (pills, power pills, ghosts) for 0.3, and
closing in on the food for 0.2 (``d`` her distance to the nearest pellet at the end, ``d0``
at the root): without it, once the pills near her are gone, every way scores alike and
she dawdles until the ghosts come.

The decision is the root's most visited child (the larger mean on a tie): its direction
is the chosen target's, the first step of the corridor to the junction MCTS picked.
:class:`MCTSPacman` then acts on it in one of two ways (``act``):

- ``"direct"``: that direction is the move;
- ``"table"``: RL-PacMan's Q-table on the state whose s5 is replaced by that direction.

When no ghost outside the lair is within ``calm_distance`` (10) steps, there is nothing
for the search to weigh but the food, which random playouts find badly once the pills
near her are gone (measured: she survived but dawdled, whole levels ran into the time
limit): then the target is s5's own (the nearest safe pill), without a search.
The View carries no ghost speed accumulators, so each playout draws them at random
(``random_phase``), rather than assuming that every ghost has just stepped.

The budget is either a fixed number of iterations (``iterations``, deterministic for a
seed: the evaluation and the tests) or a time per move (``budget_ms``, within the 160 ms
of a tile step in real-time play, the Essex pace), whichever the config sets.
"""

from __future__ import annotations

import math
import random
import time
from dataclasses import dataclass, field

import numpy as np

from arena.bots.pacman.contract import Decision, Observation, Outcome
from arena.bots.pacman.forward import ModelRules, Sim
from arena.bots.pacman.graph import reverse
from arena.bots.pacman.state import View, features

ACTS = ("direct", "table")


@dataclass(frozen=True)
class MCTSConfig:
    """The search's settings: a fixed ``iterations`` count, or ``budget_ms`` per move when it is 0."""

    iterations: int = 0
    budget_ms: float = 40.0
    horizon: int = 40  # ticks from the root to the end of a playout
    c: float = 0.7  # UCB1's exploration constant (values lie in [0, 1])
    near: int = 8  # the playout steers away from dangerous ghosts fewer than this many steps away
    calm_distance: int = 10  # no ghost out of the lair this near: s5's own target, no search (0: always search)
    random_phase: bool = True  # each playout draws the ghosts' speed accumulators (the View has none)
    act: str = "direct"
    rules: ModelRules = field(default_factory=ModelRules)

    def __post_init__(self) -> None:
        if self.act not in ACTS:
            raise ValueError(f"MCTSConfig.act: {self.act!r}, not one of {', '.join(ACTS)}")
        if self.iterations < 0 or (self.iterations == 0 and self.budget_ms <= 0):
            raise ValueError("MCTSConfig: iterations > 0, or iterations 0 with budget_ms > 0")
        if self.horizon < 1:
            raise ValueError(f"MCTSConfig.horizon: {self.horizon}, at least 1 tick")


def ucb1(mean: float, n_parent: int, n_child: int, c: float) -> float:
    """UCB1: ``mean + c * sqrt(ln(n_parent) / n_child)``; infinite for an unvisited child."""
    if n_child == 0:
        return math.inf
    return mean + c * math.sqrt(math.log(n_parent) / n_child)


class Node:
    """A junction of the tree (the root: her tile), reached by a corridor arriving in ``arrive``."""

    __slots__ = ("arrive", "children", "untried", "visits", "total")

    def __init__(self, ways: list[int], arrive: int | None):
        self.arrive = arrive
        self.children: dict[int, Node] = {}
        self.untried = ways if arrive is None else [d for d in ways if d != reverse(arrive)]
        self.visits = 0
        self.total = 0.0

    @property
    def mean(self) -> float:
        return self.total / self.visits if self.visits else 0.0


def playout_value(sim: Sim, food: list[int], d0: int, horizon: int) -> float:
    """A finished playout's value in [0, 1] (see the module docstring): 0 dead, 1 the maze clear,
    else survival, points and closing in on the food; ``food`` are the pellets' nodes at the
    playout's start, ``d0`` her distance to the nearest one there, ``horizon`` its ticks."""
    if sim.dead:
        return 0.0
    if sim.cleared:
        return 1.0
    points = min(1.0, sim.score / (sim.rules.pill_score * horizon))
    row, pellet = sim.t.dist[sim.pac], sim.pellet
    d = min((row[n] for n in food if pellet[n]), default=0)
    return 0.5 + 0.3 * points + 0.2 * (1.0 - min(1.0, d / (d0 + horizon)))


def calm(view: View, distance: int) -> bool:
    """No ghost outside the lair is fewer than ``distance`` steps from her (never with ``distance`` 0):
    nothing for a search to weigh but the food."""
    d = view.graph.dist[view.pac]
    return distance > 0 and all(g.node < 0 or d[g.node] >= distance for g in view.ghosts)


def follow_corridor(sim: Sim, direction: int, ticks_left: int) -> int:
    """Step ``sim`` from her tile in ``direction`` along the corridor up to the next junction
    (or until ``ticks_left`` run out, she dies or the maze is clear); the ticks used."""
    t = sim.t
    used, d = 0, direction
    while used < ticks_left:
        sim.step(d)
        used += 1
        if sim.dead or sim.cleared or t.junction[sim.pac]:
            break
        row, back = t.nbr[sim.pac], reverse(sim.pac_dir)
        d = next((k for k in range(4) if row[k] >= 0 and k != back), back)  # on, round a corner, or back
    return used


def _ways(sim: Sim) -> list[int]:
    return [d for d in range(4) if sim.t.nbr[sim.pac][d] >= 0]


class MCTS:
    """The search; :meth:`search` returns the root (its children carry the statistics)."""

    def __init__(self, config: MCTSConfig = MCTSConfig(), seed: int | None = 0):
        self.config = config
        self.rng = random.Random(seed)
        self.last_iterations = 0

    def value(self, sim: Sim, food: list[int], d0: int) -> float:
        """A finished playout's value in [0, 1] (:func:`playout_value` over the search's horizon)."""
        return playout_value(sim, food, d0, self.config.horizon)

    def playout(self, sim: Sim, ticks_left: int) -> None:
        """Her playout policy for ``ticks_left`` ticks (or to her death / a clear maze): at a
        junction a random way on (never back) among those that do not close in on a dangerous
        ghost fewer than ``near`` steps away (all ways on when each does)."""
        rng, t, near = self.rng, sim.t, self.config.near
        nbr, dist = t.nbr, t.dist
        while ticks_left > 0 and not sim.dead and not sim.cleared:
            here, back = sim.pac, reverse(sim.pac_dir)
            ways = [d for d in range(4) if nbr[here][d] >= 0 and d != back] or [back]
            if len(ways) > 1:
                close = [g for g, e in zip(sim.gnode, sim.gedible) if g >= 0 and e <= 0 and dist[here][g] < near]
                if close:
                    safe = [d for d in ways if all(dist[nbr[here][d]][g] >= dist[here][g] for g in close)]
                    ways = safe or ways
            ticks_left -= follow_corridor(sim, ways[int(rng.random() * len(ways))], ticks_left)

    def iterate(self, root: Node, start: Sim, food: list[int], d0: int) -> None:
        """One iteration: selection, expansion, playout, back-propagation."""
        cfg = self.config
        sim, rng = start.copy(), self.rng  # the copy draws from the search's generator, as ``start`` does
        if cfg.random_phase:
            sim.gacc = [int(rng.random() * 100) for _ in sim.gacc]
        path, node, ticks = [root], root, cfg.horizon
        while ticks > 0 and not sim.dead and not sim.cleared:
            if node.untried:  # expansion
                d = node.untried.pop(0)
                ticks -= follow_corridor(sim, d, ticks)
                child = Node(_ways(sim), sim.pac_dir)
                node.children[d] = child
                path.append(child)
                break
            if not node.children:
                break
            n = node.visits
            d, node = max(node.children.items(), key=lambda kv: ucb1(kv[1].mean, n, kv[1].visits, cfg.c))
            ticks -= follow_corridor(sim, d, ticks)
            path.append(node)
        self.playout(sim, ticks)
        v = self.value(sim, food, d0)
        for p in path:
            p.visits += 1
            p.total += v

    def search(self, view: View) -> Node:
        start = Sim(view, self.config.rules, self.rng)
        root = Node(_ways(start), None)
        food = np.flatnonzero(view.pellet).tolist()
        d0 = min((start.t.dist[start.pac][n] for n in food), default=0)
        cfg = self.config
        if cfg.iterations:
            for _ in range(cfg.iterations):
                self.iterate(root, start, food, d0)
            self.last_iterations = cfg.iterations
            return root
        deadline = time.perf_counter() + cfg.budget_ms / 1000
        k, first = 0, len(root.untried)  # every way out once, then until the time is up
        while k < first or time.perf_counter() < deadline:
            self.iterate(root, start, food, d0)
            k += 1
        self.last_iterations = k
        return root

    def best_direction(self, view: View) -> int:
        """The direction of the target MCTS chooses: the root's most visited child."""
        root = self.search(view)
        if not root.children:
            return view.pac_dir
        return max(root.children.items(), key=lambda kv: (kv[1].visits, kv[1].mean, -kv[0]))[0]


class MCTSPacman:
    """The MCTS agent (the contract's :class:`~bots.pacman.contract.Agent`; it learns nothing
    between moves); ``table`` is RL-PacMan's Q-table (2048 x 4) for ``act="table"``."""

    name = "mcts"

    def __init__(self, config: MCTSConfig = MCTSConfig(), seed: int | None = 0, table: np.ndarray | None = None):
        if config.act == "table" and table is None:
            raise ValueError("MCTSPacman: act='table' needs RL-PacMan's Q-table")
        self.config = config
        self.search = MCTS(config, seed)
        self.table = table

    def calm(self, view: View) -> bool:
        """No ghost outside the lair is fewer than ``calm_distance`` steps away (:func:`calm`)."""
        return calm(view, self.config.calm_distance)

    def level_started(self, level: int) -> None:
        """Nothing to prepare: every move is a fresh search."""

    def act(self, observation: Observation) -> Decision:
        view = observation.view
        calm = self.calm(view)
        if self.config.act == "direct" and not calm:
            return Decision(self.search.best_direction(view))  # the search alone: no features needed
        f = features(view)
        if self.config.act == "direct":
            return Decision(f.target, "calm: s5's target")
        direction = f.target if calm else self.search.best_direction(view)
        assert self.table is not None  # act="table" comes with one (checked in __init__)
        row = self.table[f._replace(target=direction).row]
        return Decision(int(np.flatnonzero(row == row.max())[0]))

    def observe(self, outcome: Outcome) -> None:
        """Nothing to learn."""


__all__ = ["ACTS", "MCTS", "MCTSConfig", "MCTSPacman", "Node", "calm", "follow_corridor", "playout_value", "ucb1"]
