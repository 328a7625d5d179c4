"""The explicit cover tree of thesis Sec. 5.2.1 (after Beygelzimer, Kakade and Langford, 2006).

A cover tree on a metric space (Z, psi) with a constant zeta > 1 arranges the points
D_t = {z_1, ..., z_t} in *levels* n; G_n is the set of points at level n. The thesis
(Sec. 5.2.1, "Cover Tree Properties") requires:

1. Refinement (nesting): G_n is a subset of G_{n-1}; a point at level n is at every lower level.
2. Siblings separation: for i, j in G_n, psi(z_i, z_j) > zeta^n.
3. Parent proximity (covering): every i in G_{n-1} has a unique parent j in G_n with
   psi(z_i, z_j) <= zeta^n.

The *explicit* (reduced) representation stores only the top-most node of each point:
its ``level`` is the highest n with the point in G_n, and its parent is a node whose
level is above it (the node that covers it at level ``level + 1``). The *depth* d(i)
of a node is its number of ancestors in the reduced tree, 0 for the root. The thesis
defines the neighbourhood of node i as B_i = {z : psi(z_i, z) <= zeta^{d(i)}} and the
contexts of z as the nodes whose neighbourhood holds z, "a path in the tree". Read with
d(i) as a depth the radii would grow downwards; here the radius is indexed by the
level: a new point may become a child of i when it lies within zeta^(level_i + 1) of
it. The root covers everything: its level is raised whenever a point falls outside it.

``path(z)`` is that path made exact: the chain of nodes from the root to the deepest
node that would hold z, i.e. the node z is stored in if it is already in the tree,
else the parent ``insert`` would give it. It is what CTBRL's context tree walks
(Alg. 5.1, lines 10-11): inserting z appends its new node to exactly this path. Every
non-root node i on it has psi(z_i, z) <= zeta^(level_i + 1) max(1, 1/(zeta - 1)).

    >>> tree = CoverTree()
    >>> for x in (0.0, 8.0, 2.0, 3.0):
    ...     _ = tree.insert([x])
    >>> [(float(n.point[0]), n.level) for n in tree.path([3.0])]
    [(0.0, 3), (2.0, 0), (3.0, -1)]
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

Metric = Callable[[np.ndarray, np.ndarray], float]


def l1_distance(a: np.ndarray, b: np.ndarray) -> float:
    """psi(s, s') = ||s - s'||_1, the metric CTBRL builds its trees with (Sec. 5.2.1)."""
    return float(np.abs(a - b).sum())


def l2_distance(a: np.ndarray, b: np.ndarray) -> float:
    """The Euclidean distance ||s - s'||_2."""
    return float(np.sqrt(((a - b) ** 2).sum()))


def linf_distance(a: np.ndarray, b: np.ndarray) -> float:
    """The Chebyshev distance ||s - s'||_inf."""
    return float(np.abs(a - b).max())


class CoverTreeNode:
    """One point of the reduced tree: its top-most ``level``, parent, children by level.

    ``count`` is how many times the point was inserted (duplicates share a node, since
    two copies of a point can never be separated); ``index`` numbers nodes in order of
    creation.
    """

    __slots__ = ("point", "level", "parent", "children", "depth", "count", "index")

    def __init__(self, point: np.ndarray, level: int, parent: CoverTreeNode | None, index: int):
        self.point = point
        self.level = level
        self.parent = parent
        self.children: dict[int, list[CoverTreeNode]] = {}
        self.depth: int = 0 if parent is None else parent.depth + 1
        self.count = 1
        self.index = index

    def ancestors(self) -> list[CoverTreeNode]:
        """The nodes from the root down to this one, inclusive."""
        chain: list[CoverTreeNode] = []
        node: CoverTreeNode | None = self
        while node is not None:
            chain.append(node)
            node = node.parent
        return chain[::-1]

    def __repr__(self) -> str:
        return f"CoverTreeNode(index={self.index}, level={self.level}, depth={self.depth})"


class CoverTree:
    """The explicit cover tree for any metric: insertion, nearest neighbour, path queries.

    ``metric`` is psi (L1 by default, as the thesis uses); ``zeta`` > 1 the base of the
    level radii zeta^n (2 by default, the base of Beygelzimer et al.; the thesis does
    not give a value). For zeta < 2 the descendants of a level-n node lie within
    zeta^(n+1) / (zeta - 1) rather than zeta^(n+1), and the cover sets kept during
    insertion are widened by that factor so that separation still holds.
    """

    def __init__(self, metric: Metric = l1_distance, zeta: float = 2.0):
        if not zeta > 1.0 or not math.isfinite(zeta):
            raise ValueError(f"CoverTree: zeta must be a finite number > 1, got {zeta!r}")
        self.metric = metric
        self.zeta = float(zeta)
        self._spread = max(1.0, 1.0 / (self.zeta - 1.0))
        self.root: CoverTreeNode | None = None
        self.nodes: list[CoverTreeNode] = []
        self._dim: int | None = None
        # the nodes' points, levels and parents' indices as ``insert`` makes them, for ``deepest``
        self._points = np.empty((0, 0))  # grown by doubling; the rows from len(self) on are unused
        self._levels: list[int] = []
        self._parents: list[int] = []
        self._table: tuple[tuple[int, int], _ChildrenTable] | None = None

    def __len__(self) -> int:
        """The number of distinct points (nodes)."""
        return len(self.nodes)

    def radius(self, level: float) -> float:
        """zeta^level, the separation radius of level ``level``."""
        return self.zeta**level

    def insert(self, point: Sequence[float] | np.ndarray) -> CoverTreeNode:
        """Add ``point``; return its node (the existing one if the point is a duplicate).

        The Insert algorithm of Beygelzimer et al. as the thesis adapts it: walk down the
        levels keeping the cover set Q_n of nodes close to the point and attach the point
        below the nearest node of the deepest cover set that has one within zeta^n
        (parent proximity), one level below it (so that it is separated from all others).
        """
        z = self._check(point)
        if self.root is None:
            self.root = self._new_node(z, 0, None)
            return self.root
        d_root = self.metric(z, self.root.point)
        if d_root == 0.0:
            self.root.count += 1
            return self.root
        needed = self._level_covering(d_root)
        if len(self.nodes) == 1:
            self.root.level = needed  # a lone root takes exactly the level that covers z
        elif needed > self.root.level:
            self.root.level = needed
        parent, level = self._descend(self.root, z, self.root.level)
        if level is None:
            parent.count += 1
            return parent
        node = self._new_node(z, level, parent)
        parent.children.setdefault(level, []).append(node)
        return node

    def path(self, point: Sequence[float] | np.ndarray) -> list[CoverTreeNode]:
        """The nodes from the root to the deepest node that holds or would hold ``point``."""
        z = self._check(point)
        if self.root is None:
            return []
        d_root = self.metric(z, self.root.point)
        if d_root == 0.0 or len(self.nodes) == 1:
            return [self.root]
        top = max(self.root.level, self._level_covering(d_root))
        node, _ = self._descend(self.root, z, top)
        return node.ancestors()

    def deepest(self, points: np.ndarray) -> np.ndarray:
        """``path(z)[-1].index`` for every row z of ``points`` (N x d), ``_descend`` run for all rows at once.

        The cover sets of all rows are flat arrays of (row, node, distance) pairs, grouped by
        row. Each level expands them by their nodes' children one level down (a table built
        once per tree size, ``_children_table``), computes the new distances in one call and
        applies ``_descend``'s rules; rows leave as their walk ends. A row thus costs the
        nodes ``path`` visits: O(ln t) for a bounded expansion constant, the path search that
        Lemmas 5.2 and 5.4 count, not O(t).
        For the L1, L2 and L-infinity metrics; any other metric, and batches of fewer than 4
        rows (measured: the walk per row is cheaper there, and needs no table), fall back to
        ``path``. The table costs O(t) when the tree has grown since the last call.
        """
        Z = np.atleast_2d(np.asarray(points, float))
        if self.root is None:
            raise ValueError("CoverTree.deepest: the tree is empty")
        if Z.ndim != 2 or Z.shape[1] != self._dim or not np.all(np.isfinite(Z)):
            raise ValueError(f"CoverTree.deepest: need finite points of shape (N, {self._dim}), got {Z.shape}")
        norm = _ROW_NORMS.get(self.metric)
        if norm is None or len(Z) < 4:
            return np.array([self.path(z)[-1].index for z in Z], dtype=int)
        table = self._children_table(self.root)
        result = np.zeros(len(Z), dtype=int)  # the parent so far; the root holds every point
        ended = np.zeros(len(Z), dtype=bool)  # rows that met their own node (a duplicate)
        level = self.root.level
        # A row whose top level (``path``) is above the root's has only the root in its cover
        # set down to the root's level, kept if within zeta^(level + 1) max(1, 1/(zeta - 1)); a
        # duplicate of the root ends at once.
        d_root = norm(Z - table.points[0])
        rows = np.flatnonzero((d_root > 0.0) & (d_root <= self.radius(level + 1) * self._spread))
        nodes, dist = np.zeros(len(rows), dtype=int), d_root[rows]
        while len(rows):
            # parent proximity: the nearest node within zeta^level is the parent so far
            within = dist <= self.radius(level)
            least, near = _nearest_per_row(len(Z), rows[within], nodes[within], dist[within])
            hit = np.isfinite(least)
            result[hit] = near[hit]
            # a final cover set (no children below this level): its nearest node is the parent
            # if the level that just covers its distance is at most this one (when a node was
            # within zeta^level, that nearest node is already the parent)
            going_on = np.zeros(len(Z), dtype=bool)
            going_on[rows[table.lowest_child[nodes] < level]] = True
            final = ~going_on[rows]
            if final.any():
                least, near = _nearest_per_row(len(Z), rows[final], nodes[final], dist[final])
                ends = np.flatnonzero(np.isfinite(least))
                ends = ends[self._levels_covering(least[ends]) <= level]
                result[ends] = near[ends]
                rows, nodes, dist = rows[~final], nodes[~final], dist[~final]
            # the children at level - 1 of every node in a cover set, with their distances
            first, count = table.children_at(nodes, level - 1)
            pair = np.repeat(np.arange(len(rows)), count)
            child_rows = rows[pair]
            child_nodes = table.children[
                first[pair] + np.arange(len(pair)) - np.repeat(np.cumsum(count) - count, count)
            ]
            child_dist = norm(Z[child_rows] - table.points[child_nodes])
            duplicate = child_dist == 0.0
            result[child_rows[duplicate]] = child_nodes[duplicate]
            ended[child_rows[duplicate]] = True
            # the next cover set: the candidates within zeta^level max(1, 1/(zeta - 1))
            rows, nodes = np.concatenate([rows, child_rows]), np.concatenate([nodes, child_nodes])
            dist = np.concatenate([dist, child_dist])
            keep = (dist <= self.radius(level) * self._spread) & ~ended[rows]
            rows, nodes, dist = rows[keep], nodes[keep], dist[keep]
            level -= 1
        return result

    def _children_table(self, root: CoverTreeNode) -> _ChildrenTable:
        """The nodes' points and children by level as arrays, rebuilt when the tree has changed."""
        key = (len(self.nodes), root.level)
        if self._table is None or self._table[0] != key:
            self._table = key, _ChildrenTable(self, root.level)
        return self._table[1]

    def nearest(self, point: Sequence[float] | np.ndarray) -> tuple[CoverTreeNode, float]:
        """The node nearest to ``point`` and its distance (Find-Nearest of Beygelzimer et al.).

        Descends the levels keeping every node within best + zeta^n / (zeta - 1): the
        descendants of a level-(n-1) node lie within that bound of it, so no nearer point
        is pruned.
        """
        z = self._check(point)
        if self.root is None:
            raise ValueError("CoverTree.nearest: the tree is empty")
        dist = {self.root.index: self.metric(z, self.root.point)}
        cover = [self.root]
        level = self.root.level
        while True:
            below = [lv for q in cover for lv in q.children if lv < level]
            if not below:
                break
            level = max(below) + 1  # the next level at which a cover node has children
            candidates = list(cover)
            for q in cover:
                for child in q.children.get(level - 1, ()):
                    dist[child.index] = self.metric(z, child.point)
                    candidates.append(child)
            best = min(dist[q.index] for q in candidates)
            bound = best + self.radius(level) / (self.zeta - 1.0)
            cover = [q for q in candidates if dist[q.index] <= bound]
            level -= 1
        best_node = min(cover, key=lambda q: (dist[q.index], q.index))
        return best_node, dist[best_node.index]

    def _descend(self, root: CoverTreeNode, z: np.ndarray, top: int) -> tuple[CoverTreeNode, int | None]:
        """Return (parent, level for z) as ``insert`` places z, or (node of z, None) for a duplicate.

        At level n the cover set Q_n holds the level-n nodes within
        zeta^(n+1) max(1, 1/(zeta-1)) of z (beyond that no descendant can be near z). The
        parent is the nearest node of the deepest Q_n with a node within zeta^n, and z
        goes to level n - 1. Choosing the deepest such Q_n keeps separation on every level
        below too: a node r with psi(z, r) <= zeta^m, m <= n - 1, would have made Q_m
        deeper. Beygelzimer et al. stop at the first level whose candidates are all
        farther than zeta^n; for zeta < 2 that stop can miss a closer, deeper node and
        break separation, so the descent here goes on until no deeper node is left.
        """
        dist = {root.index: self.metric(z, root.point)}
        cover = [root]
        level = top
        parent, parent_level = root, top  # the root covers z at ``top`` by construction
        while cover:
            within = [q for q in cover if dist[q.index] <= self.radius(level)]
            if within:
                parent = min(within, key=lambda q: (dist[q.index], q.index))
                parent_level = level
            if not any(lv < level for q in cover for lv in q.children):
                # the cover set is final: its nearest node is a candidate down to the
                # level that just covers its distance
                nearest = min(cover, key=lambda q: (dist[q.index], q.index))
                deepest = self._level_covering(dist[nearest.index])
                if deepest < parent_level and deepest <= level:
                    parent, parent_level = nearest, deepest
                break
            candidates = list(cover)
            for q in cover:
                for child in q.children.get(level - 1, ()):
                    d = self.metric(z, child.point)
                    if d == 0.0:
                        return child, None
                    dist[child.index] = d
                    candidates.append(child)
            keep = self.radius(level) * self._spread
            cover = [q for q in candidates if dist[q.index] <= keep]
            level -= 1
        return parent, parent_level - 1

    def _level_covering(self, distance: float) -> int:
        """The smallest integer n with zeta^n >= distance (> 0)."""
        n = math.ceil(math.log(distance) / math.log(self.zeta))
        while self.radius(n) < distance:
            n += 1
        while self.radius(n - 1) >= distance:
            n -= 1
        return n

    def _levels_covering(self, distances: np.ndarray) -> np.ndarray:
        """``_level_covering`` of every entry of ``distances`` (all > 0)."""
        n = np.ceil(np.log(distances) / math.log(self.zeta))
        for _ in range(3):
            n += self.radius(n) < distances
            n -= self.radius(n - 1) >= distances
        return n.astype(int)

    def _new_node(self, z: np.ndarray, level: int, parent: CoverTreeNode | None) -> CoverTreeNode:
        node = CoverTreeNode(z, level, parent, len(self.nodes))
        if parent is None:  # the root, the first node
            self._points = np.empty((64, z.size))
        elif node.index == len(self._points):  # full: double the capacity
            self._points = np.concatenate([self._points, np.empty_like(self._points)])
        self._points[node.index] = z
        self._levels.append(level)
        self._parents.append(-1 if parent is None else parent.index)
        self.nodes.append(node)
        return node

    def _check(self, point) -> np.ndarray:
        z = np.array(point, dtype=float).reshape(-1)
        if self._dim is None:
            self._dim = z.size
        if z.size != self._dim or z.size == 0:
            raise ValueError(f"CoverTree: point of dimension {z.size}, the tree holds dimension {self._dim}")
        if not np.all(np.isfinite(z)):
            raise ValueError(f"CoverTree: point {z.tolist()} is not finite")
        return z


class _ChildrenTable:
    """A cover tree's nodes as arrays, for ``CoverTree.deepest``: their points, the lowest level
    at which each has children, and the children of every (node, level) as one run of
    ``children`` (compressed sparse rows, sorted by parent, then level)."""

    def __init__(self, tree: CoverTree, root_level: int):
        t = len(tree)
        self.points = tree._points[:t].copy()
        levels = np.array(tree._levels[1:t], dtype=int)
        parents = np.array(tree._parents[1:t], dtype=int)
        # key (parent, level) -> parent * span + level - base, span covering every level below the root's
        self._base = int(levels.min()) if len(levels) else root_level
        self._span = root_level - self._base + 1
        keys = parents * self._span + (levels - self._base)
        order = np.argsort(keys, kind="stable")
        self._keys, self.children = keys[order], order + 1
        first = np.flatnonzero(np.r_[True, np.diff(parents[order]) != 0]) if len(order) else order
        self.lowest_child = np.full(t, np.inf)
        self.lowest_child[parents[order][first]] = levels[order][first]  # runs of a parent start at its lowest level

    def children_at(self, nodes: np.ndarray, level: int) -> tuple[np.ndarray, np.ndarray]:
        """(first, count): the children of ``nodes[k]`` at ``level`` are ``children[first[k]:][:count[k]]``."""
        if not self._base <= level < self._base + self._span - 1:
            return np.zeros(len(nodes), dtype=int), np.zeros(len(nodes), dtype=int)
        key = nodes * self._span + (level - self._base)
        first = np.searchsorted(self._keys, key, side="left")
        return first, np.searchsorted(self._keys, key, side="right") - first


def _nearest_per_row(
    n_rows: int, rows: np.ndarray, nodes: np.ndarray, dist: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """For each of ``n_rows`` rows, from its (node, distance) pairs: the least distance (inf if
    it has none) and the lowest node index at that distance (``_descend``'s tie-breaking)."""
    least = np.full(n_rows, np.inf)
    np.minimum.at(least, rows, dist)
    at_least = dist == least[rows]
    nearest = np.full(n_rows, np.iinfo(np.int64).max)
    np.minimum.at(nearest, rows[at_least], nodes[at_least])
    return least, nearest


#: the metrics ``CoverTree.deepest`` evaluates for many pairs at once: psi of each row of a
#: difference array, computed as the scalar metric computes it
_ROW_NORMS: dict = {
    l1_distance: lambda diff: np.abs(diff).sum(axis=1),
    l2_distance: lambda diff: np.sqrt((diff**2).sum(axis=1)),
    linf_distance: lambda diff: np.abs(diff).max(axis=1),
}
