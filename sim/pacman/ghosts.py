"""Ghost policies: what a ghost does at a junction (it never chooses to reverse, thesis 6.1).

The engine calls ``choose`` only where a ghost has two or more ways forward; in a
corridor it follows the corridor. ``options`` are directions (0 north, 1 west,
2 south, 3 east) that do not reverse; ``rng`` is the game's seeded
``random.Random``, so a game is deterministic for a seed and an action sequence.

* :class:`ThesisGhost` - the thesis (section 6.1): "ghosts moved randomly in 20% of
  the time and straight towards Ms. Pac-Man in the remaining 80%", by shortest path.
  Edible ghosts (the thesis is silent) flee by the same rule.
* :class:`RandomGhost` - uniform at every junction.
* :class:`EssexStarterGhost` - like the Essex competition's starter ghosts: flee when
  edible or when Ms. Pac-Man is within 4 tiles (15 nodes) of a power pill, else
  chase with probability 0.9, else random.
* :class:`DirectionalGhost` - CS188's DirectionalGhost (spec section 5): the best
  options by Manhattan distance (closest, or farthest when scared) share
  ``prob_attack`` = 0.8, every option shares the other 0.2; ties broken at random.
"""

from __future__ import annotations

import random
from typing import TYPE_CHECKING, Protocol, Sequence

from sim.pacman.graph import DELTA

if TYPE_CHECKING:
    from sim.pacman.engine import Game


class GhostPolicy(Protocol):
    name: str

    def choose(self, game: Game, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        """The direction ghost ``ghost`` takes from tile ``node``: one of ``options``."""
        ...


def _by_distance(game: Game, node: int, options: tuple[int, ...], target: int, away: bool) -> int:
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


class ThesisGhost:
    """Towards Ms. Pac-Man by shortest path with probability ``p_chase`` (0.8), else random."""

    name = "thesis"

    def __init__(self, p_chase: float = 0.8):
        self.p_chase = p_chase

    def choose(self, game: Game, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        if rng.random() < self.p_chase:
            return _by_distance(game, node, options, game.pac, game.edible[ghost] > 0)
        return options[int(rng.random() * len(options))]


class RandomGhost:
    name = "random"

    def choose(self, game: Game, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        return options[int(rng.random() * len(options))]


class EssexStarterGhost:
    """Flee if edible or if she is near a power pill; else chase with ``consistency`` (0.9)."""

    name = "essex"

    def __init__(self, consistency: float = 0.9, pill_proximity: int = 4):
        self.consistency = consistency
        self.pill_proximity = pill_proximity

    def choose(self, game: Game, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        dist_pac = game.graph.dist[game.pac]
        near_power = any(dist_pac[p] <= self.pill_proximity for p in game.power_nodes if game.pellet[p])
        if game.edible[ghost] > 0 or near_power:
            return _by_distance(game, node, options, game.pac, True)
        if rng.random() < self.consistency:
            return _by_distance(game, node, options, game.pac, False)
        return options[int(rng.random() * len(options))]


class DirectionalGhost:
    """CS188's DirectionalGhost: best by Manhattan distance with ``prob_attack``, else uniform."""

    name = "cs188"

    def __init__(self, prob_attack: float = 0.8, prob_scared_flee: float = 0.8):
        self.prob_attack = prob_attack
        self.prob_scared_flee = prob_scared_flee

    def choose(self, game: Game, ghost: int, node: int, options: tuple[int, ...], rng: random.Random) -> int:
        tiles = game.graph.tiles
        pc, pr = tiles[game.pac]
        c, r = tiles[node]
        scared = game.edible[ghost] > 0
        scores = [abs(c + DELTA[d][0] - pc) + abs(r + DELTA[d][1] - pr) for d in options]
        target = max(scores) if scared else min(scores)
        best = [d for d, s in zip(options, scores) if s == target]
        p_best = self.prob_scared_flee if scared else self.prob_attack
        if rng.random() < p_best:
            return best[int(rng.random() * len(best))]
        return options[int(rng.random() * len(options))]


POLICIES = {"thesis": ThesisGhost, "random": RandomGhost, "essex": EssexStarterGhost, "cs188": DirectionalGhost}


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
