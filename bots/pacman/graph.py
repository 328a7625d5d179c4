"""The maze as the agent sees it: a graph of walkable tiles and its all-pairs shortest paths.

A *junction* is a tile with three or more ways out; ``links`` join each junction to the
junctions one corridor away (the features' "way on" from an escape junction).

Built from the symbolic state's ``layout`` (one string per row, ``_`` walkable, ``#`` not),
so an agent on the socket needs no maze file. Tiles are indexed in reading order (row by
row, left to right), the engine's order, so a node index means the same tile on both
sides. A step off the border wraps to the opposite border when that tile is walkable
(the tunnels).

Shortest paths: one breadth-first search from every tile, once per maze, into the
table ``dist`` (tile steps; unit edges, so BFS is exact). Everything the features ask
per tick is then a lookup: a distance, or :meth:`MazeGraph.first_step`, the direction
of the first step of a shortest path.

Directions follow the thesis' order (Sec. 6.3.1): 0 north, 1 west, 2 south, 3 east.

>>> g = maze_graph(("#####", "#___#", "##_##", "#####"))
>>> g.n, int(g.dist[g.index[(1, 1)], g.index[(2, 2)]]), g.first_step(g.index[(1, 1)], g.index[(2, 2)])
(4, 2, 3)
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

NORTH, WEST, SOUTH, EAST = 0, 1, 2, 3
DELTA = ((0, -1), (-1, 0), (0, 1), (1, 0))
UNREACHABLE = 1 << 20
Tile = tuple[int, int]  # (col, row), row 0 at the top


def reverse(d: int) -> int:
    """The opposite direction: north <-> south, west <-> east."""
    return (d + 2) % 4


@dataclass(frozen=True, eq=False)
class MazeGraph:
    """Walkable tiles, neighbours (``nbr[node][d]``, -1 for a wall), junctions and ``dist``."""

    width: int
    height: int
    tiles: tuple[Tile, ...]
    index: dict[Tile, int]
    nbr: tuple[tuple[int, ...], ...]  # four directions each
    forward: tuple[tuple[tuple[int, ...], ...], ...]  # a ghost's ways on with direction d (no reversal)
    junction: tuple[bool, ...]  # three or more ways out
    junction_nodes: np.ndarray
    dist: np.ndarray  # (n, n) int32
    links: tuple[tuple[tuple[int, int], ...], ...]  # per junction (junction_nodes order): (junction, length)

    @property
    def n(self) -> int:
        return len(self.tiles)

    @cached_property
    def link_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``links`` as three flat arrays: the junction's position in ``junction_nodes``, the
        junction it leads to (a node) and the corridor's length."""
        rows = np.array([(c, k, n) for c, links in enumerate(self.links) for k, n in links], np.intp).reshape(-1, 3)
        return rows[:, 0], rows[:, 1], rows[:, 2]

    def first_step(self, src: int, dst: int, default: int = NORTH) -> int:
        """The direction of the first step of a shortest path ``src`` -> ``dst``; the first in
        N, W, S, E order on a tie; ``default`` when ``src == dst`` or ``dst`` is unreachable."""
        best, best_d = default, self.dist[src, dst]
        row = self.dist[:, dst]
        for d, m in enumerate(self.nbr[src]):
            if m >= 0 and row[m] < best_d:
                best, best_d = d, row[m]
        return best


def _bfs(nbr: Sequence[Sequence[int]], src: int, n: int) -> list[int]:
    out = [UNREACHABLE] * n
    out[src] = 0
    queue = deque([src])
    while queue:
        a = queue.popleft()
        da = out[a] + 1
        for b in nbr[a]:
            if b >= 0 and out[b] == UNREACHABLE:
                out[b] = da
                queue.append(b)
    return out


@lru_cache(maxsize=16)
def maze_graph(layout: tuple[str, ...]) -> MazeGraph:
    """The graph of ``layout`` (rows of ``_`` walkable / ``#`` not; cached per layout).

    A bad layout raises ValueError naming the row."""
    if not layout:
        raise ValueError("an empty maze layout")
    width, height = len(layout[0]), len(layout)
    for r, row in enumerate(layout):
        if len(row) != width:
            raise ValueError(f"maze layout row {r} has {len(row)} tiles, row 0 has {width}")
        if set(row) - {"_", "#"}:
            raise ValueError(f"maze layout row {r} has characters other than '_' and '#': {row!r}")
    tiles = tuple((c, r) for r, row in enumerate(layout) for c, ch in enumerate(row) if ch == "_")
    if not tiles:
        raise ValueError("a maze layout without a walkable tile")
    index = {t: k for k, t in enumerate(tiles)}
    nbr = tuple(tuple(index.get(((c + dc) % width, (r + dr) % height), -1) for dc, dr in DELTA) for c, r in tiles)
    forward = []
    for ways in nbr:
        legal = [d for d in range(4) if ways[d] >= 0]
        forward.append(tuple(tuple(e for e in legal if e != reverse(d)) or tuple(legal) for d in range(4)))
    junction = tuple(sum(m >= 0 for m in row) >= 3 for row in nbr)
    n = len(tiles)
    dist = np.array([_bfs(nbr, s, n) for s in range(n)], dtype=np.int32)
    junction_nodes = np.flatnonzero(junction).astype(np.intp)
    links = tuple(_links(nbr, junction, int(j)) for j in junction_nodes)
    return MazeGraph(width, height, tiles, index, nbr, tuple(forward), junction, junction_nodes, dist, links)


def _links(nbr: Sequence[Sequence[int]], junction: Sequence[bool], j: int) -> tuple[tuple[int, int], ...]:
    """The junctions one corridor away from junction ``j``, with the corridor's length in steps
    (dead ends and corridors that come back to ``j`` lead nowhere and are left out)."""
    out = []
    for first in nbr[j]:
        if first < 0:
            continue
        prev, here, length = j, first, 1
        while not junction[here]:
            ways = [m for m in nbr[here] if m >= 0 and m != prev]
            if not ways:
                break
            prev, here, length = here, ways[0], length + 1
        if junction[here] and here != j:
            out.append((here, length))
    return tuple(out)
