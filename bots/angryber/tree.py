"""The scene tree of the thesis (Sec. 7.3.1, Algorithm 7.1): the scene's blocks, pigs and TNT
as nodes, level by level from the ground up, each node's parents the nodes directly above it.

Construction, as Algorithm 7.1 has it:

1. **Complete tree.** Take the object with the lowest centre (largest screen y); the
   horizontal line through its centre meets a set of objects (their extents strictly span
   the line): they are level k, sorted by x. Remove them and repeat with k + 1.
2. **Virtual root** over the roof nodes, the nodes with nothing directly above them
   (:attr:`SceneTree.roofs`; the thesis' s11, s15 and s91 of Fig. 7.3 are roofs at
   levels 1 and 9).
3. **Reduction.** Two nodes of the same target class (pigs and TNT never) merge when they
   are adjacent and their facing sides are equal, both within ``MERGE_TOLERANCE_PX``:
   vertically (one on the other, the upper one's bottom side the lower one's top side:
   equal left and right edges, the gap between them at most the tolerance) and
   horizontally (side by side: equal top and bottom edges, the gap at most the
   tolerance). All vertical merges are done first, then the horizontal ones; this is
   repeated until nothing merges. The merged node's extent is the union (a rectangle,
   since the facing sides were equal) and its area the members' sum.
4. The reduced nodes are levelled again by the scan of step 1 (on their extents), so a
   merged tower stands on the level of its base, and the parents are recomputed.

Choices where the thesis is silent:

- Adjacency is geometric, not by level number: a block that rests on a tall post may be
  several scan levels above the post's level; they touch, so they are adjacent.
- ``MERGE_TOLERANCE_PX = 2``: our vision's extents are within a pixel of the truth on
  each side, so two touching, equally wide blocks can differ by up to 2 px.
- Every node's centre is the centre of its extent (for rectangles and circles this is
  the object's centre).
- "Directly above": A is above B when their extents overlap horizontally by more than
  ``OVERLAP_PX``, A's bottom is at most ``REST_PX`` below B's top (vision may let a
  resting block sink into its support by a pixel or two) and A's centre is higher. A is
  a parent of B when A is above B and no node C lies between them (A above C above B)
  that overlaps the x-range A and B share: the nearest above. This is what reproduces
  the cumulative weights of the thesis' Table 7.1 (see ``bots.angryber.features``).

>>> from arena.vision.scene import ABType, SceneObject, Shape
>>> def wood(x0, y0, x1, y1):
...     return SceneObject(ABType.WOOD, Shape.RECT, ((x0 + x1) / 2, (y0 + y1) / 2), (x1 - x0, y1 - y0))
>>> posts_and_plank = [wood(0, 10, 4, 40), wood(26, 10, 30, 40), wood(0, 6, 30, 10)]
>>> tree = build_tree(posts_and_plank)
>>> [(n.name, n.extent[0], [tree[p].name for p in n.parents]) for n in tree]
[('s11', 0.0, ['s21']), ('s12', 26.0, ['s21']), ('s21', 0.0, [])]
>>> build_tree([wood(0, 20, 10, 40), wood(0, 0, 10, 20)]).nodes[0].extent   # a stack merges
(0.0, 0.0, 10.0, 40.0)
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from arena.vision.scene import Point, SceneObject

Extent = tuple[float, float, float, float]  # xmin, ymin, xmax, ymax (screen px, y down)

TARGET_CLASSES = ("ice", "wood", "stone", "rolling_wood", "rolling_stone", "pig", "tnt")
UNMERGEABLE = ("pig", "tnt")
MERGE_TOLERANCE_PX = 2.0
OVERLAP_PX = 1.0
REST_PX = 2.0


@dataclass(frozen=True)
class Node:
    """One node of the tree: same-material objects taken as one target.

    ``id`` is the node's position in :attr:`SceneTree.nodes`; ``level`` (1 = the ground
    level) and ``index`` (1-based, left to right within the level) name it like the
    thesis (``s{level}{index}``); ``parents`` and ``children`` are node ids."""

    id: int
    level: int
    index: int
    target_class: str
    members: tuple[SceneObject, ...]
    extent: Extent
    area: float
    parents: tuple[int, ...] = ()
    children: tuple[int, ...] = ()

    @property
    def name(self) -> str:
        """The thesis' name: 's12' is the second node of level 1 ('s12_3' past nine)."""
        return f"s{self.level}{self.index}" if self.level < 10 and self.index < 10 else f"s{self.level}_{self.index}"

    @property
    def centre(self) -> Point:
        x0, y0, x1, y1 = self.extent
        return ((x0 + x1) / 2, (y0 + y1) / 2)

    @property
    def is_roof(self) -> bool:
        """A child of the virtual root: nothing is directly above it."""
        return not self.parents


@dataclass(frozen=True)
class SceneTree:
    """The reduced tree: nodes ordered by level, then left to right (``nodes[i].id == i``);
    the virtual root is implicit, its children are :attr:`roofs`. ``complete_size`` is the
    number of nodes of the complete tree, before the reduction."""

    nodes: tuple[Node, ...]
    complete_size: int

    def __len__(self) -> int:
        return len(self.nodes)

    def __iter__(self) -> Iterator[Node]:
        return iter(self.nodes)

    def __getitem__(self, i: int) -> Node:
        return self.nodes[i]

    @property
    def levels(self) -> int:
        """The number of levels (the virtual root sits one above)."""
        return max((n.level for n in self.nodes), default=0)

    @property
    def roofs(self) -> tuple[int, ...]:
        """The virtual root's children."""
        return tuple(n.id for n in self.nodes if n.is_roof)

    def find(self, name: str) -> Node:
        """The node called ``name`` ('s61')."""
        for n in self.nodes:
            if n.name == name:
                return n
        raise KeyError(f"no node {name!r} in the tree (nodes: {', '.join(n.name for n in self.nodes)})")

    def ancestors(self, i: int) -> tuple[int, ...]:
        """All nodes above node ``i``, transitively (the virtual root excluded), by id."""
        seen: set[int] = set()
        todo = list(self.nodes[i].parents)
        while todo:
            p = todo.pop()
            if p not in seen:
                seen.add(p)
                todo.extend(self.nodes[p].parents)
        return tuple(sorted(seen))

    def node_of(self, obj: SceneObject) -> Node | None:
        """The node holding ``obj`` (by identity), None if it is not in the tree."""
        for n in self.nodes:
            if any(m is obj for m in n.members):
                return n
        return None


@dataclass(frozen=True)
class _Group:
    target_class: str
    members: tuple[SceneObject, ...]
    extent: Extent

    def merged(self, other: _Group) -> _Group:
        a, b = self.extent, other.extent
        members = tuple(sorted(self.members + other.members, key=lambda o: (o.extent[0], o.extent[1])))
        return _Group(self.target_class, members, (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3])))


def tree_objects(objects: Iterable[SceneObject]) -> list[SceneObject]:
    """The objects that become nodes: blocks, pigs and TNT (not hills, birds, unknowns)."""
    return [o for o in objects if o.target_class in TARGET_CLASSES]


def complete_tree(objects: Iterable[SceneObject]) -> SceneTree:
    """The complete tree of Algorithm 7.1 (steps 1-2): one node per object."""
    objs = tree_objects(objects)
    return _assemble([_Group(o.target_class, (o,), o.extent) for o in objs], len(objs))


def build_tree(objects: Iterable[SceneObject], tolerance: float = MERGE_TOLERANCE_PX) -> SceneTree:
    """The reduced tree of Algorithm 7.1 for a scene's objects (``Scene.objects``; anything
    that is not a block, pig or TNT is ignored)."""
    if tolerance < 0:
        raise ValueError(f"merge tolerance must be >= 0 px, got {tolerance}")
    objs = tree_objects(objects)
    groups = [_Group(o.target_class, (o,), o.extent) for o in objs]
    while True:  # vertical merges until none is left, then horizontal ones, until nothing merges
        _merge_all(groups, tolerance, vertical=True)
        if not _merge_all(groups, tolerance, vertical=False):
            return _assemble(groups, len(objs))


def _merge_all(groups: list[_Group], tol: float, vertical: bool) -> bool:
    """Merge in one direction until no pair is left; whether anything merged."""
    merged = False
    while _merge_one(groups, tol, vertical):
        merged = True
    return merged


def _merge_one(groups: list[_Group], tol: float, vertical: bool) -> bool:
    """Merge one pair (the lowest, then leftmost) that may merge in this direction."""
    if len(groups) < 2:
        return False
    ext = np.array([g.extent for g in groups], float)
    x0, y0, x1, y1 = ext.T
    classes = [g.target_class for g in groups]
    cls = np.array([TARGET_CLASSES.index(c) for c in classes])
    ok = (cls[:, None] == cls[None]) & np.array([c not in UNMERGEABLE for c in classes])[:, None]
    if vertical:  # a on top of b
        ok &= (
            (np.abs(x0[:, None] - x0[None]) <= tol)
            & (np.abs(x1[:, None] - x1[None]) <= tol)
            & (np.abs(y1[:, None] - y0[None]) <= tol)
            & (y0[:, None] + y1[:, None] < y0[None] + y1[None])
        )
    else:  # a left of b
        ok &= (
            (np.abs(y0[:, None] - y0[None]) <= tol)
            & (np.abs(y1[:, None] - y1[None]) <= tol)
            & (np.abs(x1[:, None] - x0[None]) <= tol)
            & (x0[:, None] + x1[:, None] < x0[None] + x1[None])
        )
    pairs = np.argwhere(ok)
    if not len(pairs):
        return False
    # the pair whose lower (vertical) or left (horizontal) member is lowest, then leftmost
    a, b = min(pairs.tolist(), key=lambda p: (-y1[p[1] if vertical else p[0]], x0[p[1] if vertical else p[0]], *p))
    groups[a] = groups[a].merged(groups[b])
    del groups[b]
    return True


def scan_levels(extents: np.ndarray) -> list[list[int]]:
    """Step 1 of Algorithm 7.1 on ``(n, 4)`` extents: the levels from the ground up, each a
    list of indices sorted by x (centre, then top)."""
    ext = np.asarray(extents, float).reshape(-1, 4)
    cx, cy = (ext[:, 0] + ext[:, 2]) / 2, (ext[:, 1] + ext[:, 3]) / 2
    remaining = np.ones(len(ext), bool)
    levels: list[list[int]] = []
    while remaining.any():
        left = np.nonzero(remaining)[0]
        lowest = int(left[np.argmax(cy[left])])
        line = remaining & (ext[:, 1] < cy[lowest]) & (ext[:, 3] > cy[lowest])
        line[lowest] = True
        levels.append(sorted(np.nonzero(line)[0].tolist(), key=lambda i: (cx[i], cy[i])))
        remaining &= ~line
    return levels


def parent_pairs(extents: np.ndarray) -> list[tuple[int, int]]:
    """``(parent, child)`` index pairs of "directly above" (module docstring) for ``(n, 4)`` extents."""
    ext = np.asarray(extents, float).reshape(-1, 4)
    x0, y0, x1, y1 = ext.T
    cy = (y0 + y1) / 2
    overlap = np.minimum(x1[:, None], x1[None]) - np.maximum(x0[:, None], x0[None])
    above = (overlap > OVERLAP_PX) & (y1[:, None] <= y0[None] + REST_PX) & (cy[:, None] < cy[None])
    pairs = []
    for a, b in np.argwhere(above).tolist():
        lo, hi = max(x0[a], x0[b]), min(x1[a], x1[b])
        between = above[a] & above[:, b] & (np.minimum(x1, hi) - np.maximum(x0, lo) > OVERLAP_PX)
        if not between.any():
            pairs.append((a, b))
    return pairs


def _assemble(groups: list[_Group], complete_size: int) -> SceneTree:
    ext = np.array([g.extent for g in groups], float).reshape(-1, 4)
    order = [(k + 1, j + 1, i) for k, level in enumerate(scan_levels(ext)) for j, i in enumerate(level)]
    new_id = {i: n for n, (_, _, i) in enumerate(order)}
    parents: dict[int, list[int]] = {n: [] for n in range(len(order))}
    children: dict[int, list[int]] = {n: [] for n in range(len(order))}
    for a, b in parent_pairs(ext):
        parents[new_id[b]].append(new_id[a])
        children[new_id[a]].append(new_id[b])
    nodes = tuple(
        Node(
            n,
            level,
            index,
            groups[i].target_class,
            groups[i].members,
            groups[i].extent,
            float(sum(o.area for o in groups[i].members)),
            tuple(sorted(parents[n])),
            tuple(sorted(children[n])),
        )
        for n, (level, index, i) in enumerate(order)
    )
    return SceneTree(nodes, complete_size)
