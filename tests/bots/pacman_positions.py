"""Hand-built Ms. Pac-Man positions shared by the feature and the search tests."""

import numpy as np

from arena.bots.pacman.contract import Observation
from arena.bots.pacman.graph import WEST, maze_graph
from arena.bots.pacman.state import Ghost, View

# Two corridors joined at both ends and in the middle: junctions at (8, 1) and (8, 3) only.
LADDER = ("#################", "#_______________#", "#_######_######_#", "#_______________#", "#################")
G = maze_graph(LADDER)


def at(c, r):
    return G.index[(c, r)]


def view(pac, ghosts=(), pills=(), power=(), pac_dir=WEST):
    """Her tile, ghosts as ((col, row) or None in the lair, direction, edible ticks), pellets."""
    pellet = np.zeros(G.n, np.uint8)
    for t in pills:
        pellet[at(*t)] = 1
    for t in power:
        pellet[at(*t)] = 2
    return View(G, at(*pac), pac_dir, tuple(Ghost(at(*t) if t else -1, d, e) for t, d, e in ghosts), pellet)


def seen(v, tick=0, score=0, lives=3):
    """The agents' :class:`Observation` of view ``v`` on the first level."""
    return Observation(v, tick, 0, score, lives)
