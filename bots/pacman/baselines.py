"""Two baseline Ms. Pac-Man agents of the contract (bots/pacman/contract.py), for
``arena pacman play`` and as the floor any learned agent should beat.

- :class:`RandomPacman`: a uniformly random direction every tick (a wall is a wasted move);
- :class:`CorridorPacman`: keeps going along a corridor and takes a random way on at a
  junction, never turning back (but out of a dead end).

Each keeps one seeded ``random.Random`` for all its games, so a run is deterministic for a seed.
"""

from __future__ import annotations

import random

from arena.bots.pacman.contract import Decision, Observation, Outcome


class RandomPacman:
    name = "random"

    def __init__(self, seed: int | None = 0):
        self.rng = random.Random(seed)

    def level_started(self, level: int) -> None:
        """Nothing to prepare."""

    def act(self, observation: Observation) -> Decision:
        return Decision(self.rng.randrange(4))

    def observe(self, outcome: Outcome) -> None:
        """Nothing to learn."""


class CorridorPacman(RandomPacman):
    name = "corridor"

    def act(self, observation: Observation) -> Decision:
        """A random one of her ways on (``MazeGraph.forward``: every way but back, unless back
        is the only one)."""
        view = observation.view
        ways = view.graph.forward[view.pac][view.pac_dir]
        return Decision(ways[self.rng.randrange(len(ways))])


__all__ = ["CorridorPacman", "RandomPacman"]
