"""The maze as a graph, computed once per maze: tile indices, neighbour tables, distances.

Everything the engine needs per tick is a list lookup here (the benchmark's 20,000
ticks per second rests on it): ``nbr[node][d]`` is the tile one step in direction
``d`` (-1 for a wall), ``forward[node][d]`` the directions a ghost arriving with
direction ``d`` may take (all but the reversal; the reversal only at a dead end,
thesis 6.1: "they can only traverse forward if they are on a corridor"), and
``dist[a][b]`` the shortest-path length in tile steps (tunnels included).

Directions follow the thesis' order (section 6.2): north, west, south, east.

>>> from arena.sim.pacman.maze import parse_maze
>>> g = graph(parse_maze("#######\\n_P.._o_\\n#######", name="tunnel"))
>>> g.nbr[g.index[(0, 1)]][WEST] == g.index[(6, 1)]   # west out of column 0 is column 6
True
>>> g.dist[g.index[(1, 1)]][g.index[(5, 1)]]            # through the tunnel: 3 steps, not 4
3
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path

from arena.sim.pacman.maze import Maze, Tile

NORTH, WEST, SOUTH, EAST = 0, 1, 2, 3
DIRECTIONS = ("north", "west", "south", "east")
DELTA = ((0, -1), (-1, 0), (0, 1), (1, 0))
UNREACHABLE = 1 << 20


def reverse(d: int) -> int:
    """The opposite direction: north <-> south, west <-> east."""
    return (d + 2) % 4


@dataclass(frozen=True)
class Graph:
    tiles: tuple[Tile, ...]  # node index -> (col, row)
    index: dict[Tile, int]
    nbr: tuple[tuple[int, ...], ...]  # four directions each
    forward: tuple[tuple[tuple[int, ...], ...], ...]
    junction: tuple[bool, ...]  # three or more ways out
    dist: list[list[int]]

    @property
    def junctions(self) -> int:
        return sum(self.junction)


@lru_cache(maxsize=32)
def graph(maze: Maze) -> Graph:
    """The maze's graph (cached: a maze is immutable)."""
    tiles = tuple(sorted(maze.floor, key=lambda t: (t[1], t[0])))
    index = {t: k for k, t in enumerate(tiles)}
    nbr = []
    for c, r in tiles:
        nbr.append(tuple(index.get(((c + dc) % maze.width, (r + dr) % maze.height), -1) for dc, dr in DELTA))
    forward = []
    for row in nbr:
        legal = [d for d in range(4) if row[d] >= 0]
        per_dir = []
        for d in range(4):
            opts = tuple(e for e in legal if e != reverse(d))
            per_dir.append(opts or tuple(e for e in legal))
        forward.append(tuple(per_dir))
    junction = tuple(sum(1 for n in row if n >= 0) >= 3 for row in nbr)
    n = len(tiles)
    src = [a for a, row in enumerate(nbr) for b in row if b >= 0]
    dst = [b for row in nbr for b in row if b >= 0]
    adj = csr_matrix((np.ones(len(src)), (src, dst)), shape=(n, n))
    d = shortest_path(adj, method="D", unweighted=True)
    d[np.isinf(d)] = UNREACHABLE
    return Graph(tiles, index, tuple(nbr), tuple(forward), junction, d.astype(np.int64).tolist())
