"""Ghost policies: what a ghost does at a junction (it never chooses to reverse, thesis 6.1).

The engine calls ``choose`` only where a ghost has two or more ways forward; in a
corridor it follows the corridor. ``options`` are directions (0 north, 1 west,
2 south, 3 east) that do not reverse; ``rng`` is the game's seeded
``random.Random``, so a game is deterministic for a seed and an action sequence.
A policy reads the game only through :class:`Board`, the few fields it needs, so this
module sits below the engine (sim/pacman/engine.py's ``Game`` is a Board).

* :class:`ThesisGhost` - the thesis (section 6.1): "ghosts moved randomly in 20% of
  the time and straight towards Ms. Pac-Man in the remaining 80%". The thesis ran on
  MASON's Pac-Man, whose ghosts go "straight towards" a target greedily: of the ways
  forward, the one whose next tile is nearest the target in a straight line (squared
  Euclidean distance on the tile grid, measured across a tunnel only when she is
  within 4 tiles on the other side; the first way on a tie). Edible ghosts turn back
  when the power pill is eaten and then wander at random (MASON's frightened ghosts).
* :class:`ShortestPathGhost` - a harder chaser: the same 0.8 / 0.2 split, but towards
  her by the maze's shortest path, and away from her by it when edible.
* :class:`RandomGhost` - uniform at every junction.
* :class:`EssexStarterGhost` - like the Essex competition's starter ghosts: flee when
  edible or when Ms. Pac-Man is within 4 tiles (15 nodes) of a power pill, else
  chase with probability 0.9, else random.
* :class:`DirectionalGhost` - CS188's DirectionalGhost (docs/pacman.md, section 4): the best
  options by Manhattan distance (closest, or farthest when scared) share
  ``prob_attack`` = 0.8, every option shares the other 0.2; ties broken at random.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from typing import Protocol

from arena.sim.pacman.graph import DELTA, Graph
from arena.sim.pacman.maze import Maze


class Board(Protocol):
    """What a ghost policy reads of the game: the maze and its graph, her tile, each ghost's
    edible ticks, the pellets (per tile: 0 none, 1 pill, 2 power pill) and the power pills' tiles."""

    maze: Maze
    graph: Graph
    pac: int
    edible: list[int]
    pellet: bytearray
    power_nodes: list[int]


class GhostPolicy(Protocol):
    name: str

    def choose(self, game: Board, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        """The direction ghost ``ghost`` takes from tile ``node``: one of ``options``."""
        ...


def _uniform_choice(options: Sequence[int], rng: random.Random) -> int:
    """One of ``options``, uniformly, from one ``rng.random()`` draw."""
    return options[int(rng.random() * len(options))]


def _by_distance(game: Board, node: int, options: tuple[int, ...], target: int, away: bool) -> int:
    """The option whose next tile is nearest ``target`` (farthest if ``away``); the first on a tie."""
    nbr, dist = game.graph.nbr[node], game.graph.dist
    best, best_d = options[0], None
    for d in options:
        v = dist[nbr[d]][target]
        if away:
            v = -v
        if best_d is None or v < best_d:
            best, best_d = d, v
    return best


TUNNEL_SIGHT = 4  # MASON measures across a tunnel only when the target is this close in x


def straight_line(game: Board, node: int, options: tuple[int, ...], target: int) -> int:
    """The option whose next tile is nearest ``target`` in a straight line; the first on a tie.

    Squared Euclidean distance on the tile grid; the horizontal difference wraps through
    the tunnel only when the wrapped one is at most ``TUNNEL_SIGHT`` tiles (MASON)."""
    tiles, width = game.graph.tiles, game.maze.width
    tc, tr = tiles[target]
    c, r = tiles[node]
    best, best_d = options[0], None
    for d in options:
        dx, dy = tc - c - DELTA[d][0], tr - r - DELTA[d][1]
        wrapped = (dx + width // 2) % width - width // 2
        if abs(wrapped) <= TUNNEL_SIGHT:
            dx = wrapped
        v = dx * dx + dy * dy
        if best_d is None or v < best_d:
            best, best_d = d, v
    return best


class ThesisGhost:
    """Straight towards Ms. Pac-Man with probability ``p_chase`` (0.8), else random; edible: random."""

    name = "thesis"

    def __init__(self, p_chase: float = 0.8):
        self.p_chase = p_chase

    def choose(self, game: Board, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        if game.edible[ghost] <= 0 and rng.random() < self.p_chase:
            return straight_line(game, node, options, game.pac)
        return _uniform_choice(options, rng)


class ShortestPathGhost:
    """Towards Ms. Pac-Man by shortest path with probability ``p_chase`` (0.8), else random;
    edible ones flee by the same rule."""

    name = "shortest-path"

    def __init__(self, p_chase: float = 0.8):
        self.p_chase = p_chase

    def choose(self, game: Board, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        if rng.random() < self.p_chase:
            return _by_distance(game, node, options, game.pac, game.edible[ghost] > 0)
        return _uniform_choice(options, rng)


class RandomGhost:
    name = "random"

    def choose(self, game: Board, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        return _uniform_choice(options, rng)


class EssexStarterGhost:
    """Flee if edible or if she is near a power pill; else chase with ``consistency`` (0.9)."""

    name = "essex"

    def __init__(self, consistency: float = 0.9, pill_proximity: int = 4):
        self.consistency = consistency
        self.pill_proximity = pill_proximity

    def choose(self, game: Board, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        dist_pac = game.graph.dist[game.pac]
        near_power = any(dist_pac[p] <= self.pill_proximity for p in game.power_nodes if game.pellet[p])
        if game.edible[ghost] > 0 or near_power:
            return _by_distance(game, node, options, game.pac, True)
        if rng.random() < self.consistency:
            return _by_distance(game, node, options, game.pac, False)
        return _uniform_choice(options, rng)


class DirectionalGhost:
    """CS188's DirectionalGhost: best by Manhattan distance with ``prob_attack``, else uniform."""

    name = "cs188"

    def __init__(self, prob_attack: float = 0.8, prob_scared_flee: float = 0.8):
        self.prob_attack = prob_attack
        self.prob_scared_flee = prob_scared_flee

    def choose(self, game: Board, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        tiles = game.graph.tiles
        pc, pr = tiles[game.pac]
        c, r = tiles[node]
        scared = game.edible[ghost] > 0
        scores = [abs(c + DELTA[d][0] - pc) + abs(r + DELTA[d][1] - pr) for d in options]
        target = max(scores) if scared else min(scores)
        best = [d for d, s in zip(options, scores) if s == target]
        p_best = self.prob_scared_flee if scared else self.prob_attack
        if rng.random() < p_best:
            return _uniform_choice(best, rng)
        return _uniform_choice(options, rng)


POLICIES = {
    "thesis": ThesisGhost,
    "shortest-path": ShortestPathGhost,
    "random": RandomGhost,
    "essex": EssexStarterGhost,
    "cs188": DirectionalGhost,
}


def ghost_policies(spec: str | GhostPolicy | Sequence[str | GhostPolicy], n: int = 4) -> list[GhostPolicy]:
    """``n`` policies from one name/policy (the same for every ghost) or one per ghost.

    >>> [p.name for p in ghost_policies(["thesis", "random", "essex", "cs188"])]
    ['thesis', 'random', 'essex', 'cs188']
    """
    items = [spec] * n if isinstance(spec, str) or not isinstance(spec, Sequence) else list(spec)
    if len(items) < n:
        raise ValueError(f"{len(items)} ghost policies for {n} ghosts")
    out = []
    for item in items[:n]:
        if isinstance(item, str):
            if item not in POLICIES:
                raise ValueError(f"unknown ghost policy {item!r} (one of {', '.join(POLICIES)})")
            out.append(POLICIES[item]())
        else:
            out.append(item)
    return out
