"""The node features of the thesis (Sec. 7.3.2), one row per tree node:

- ``x1`` individual weight: the node's area (px^2) times ``c`` (10 for pig and TNT, else 1);
- ``x2`` distance (px) from the node's centre to the nearest pig's centre / 100, clipped
  to [0, 1]. A pig's own x2 is the distance to the nearest *other* pig (1 when it is the
  only one): its distance to itself says nothing, and Table 7.1 gives its pig s61 a
  non-zero x2;
- ``x3`` cumulative weight of the ancestors, ``x3(s) = sum over parents p of (x1(p) + x3(p))``:
  each ancestor counted once per upward path from the node to it. This, not the sum over
  the set of ancestors, is what Table 7.1 holds: its s41 has x3 = 2096 = (318 + 416) +
  (72 + 556) + (318 + 416) from its parents s51, s52, s53 (the set sum would be 1264),
  and all 16 of its x3 values follow this rule from its x1 column and its tree;
- ``x4`` distance (px) between the node's centre and the farthest ancestor's centre / 200,
  clipped to [0, 1]; 0 for roof nodes.

Distances are between node centres (extent centres): Table 7.1's s52, the small block
directly under the pig, has x2 = 0.082, which a distance between extents (0 for touching
nodes) cannot give.

>>> from arena.vision.scene import ABType, SceneObject, Shape
>>> from arena.bots.angryber.tree import build_tree
>>> plank = SceneObject(ABType.WOOD, Shape.RECT, (100.0, 95.0), (40.0, 10.0))
>>> pig = SceneObject(ABType.PIG, Shape.CIRCLE, (100.0, 80.0), (10.0, 10.0), radius=5.0)
>>> x = features(build_tree([plank, pig]))
>>> x[:, 0].round(1).tolist(), x[:, 1].tolist(), x[:, 2].round(1).tolist(), x[:, 3].tolist()
([400.0, 785.4], [0.15, 1.0], [785.4, 0.0], [0.075, 0.0])
"""

from __future__ import annotations

import math

import numpy as np

from arena.bots.angryber.tree import SceneTree

WEIGHT_FACTOR = {"pig": 10.0, "tnt": 10.0}  # c_s; 1 for every other material
PIG_DISTANCE_PX = 100.0  # x2's normalising threshold
HEIGHT_PX = 200.0  # x4's normalising threshold
VARIANTS = {"angryber1": (0, 1, 2), "angryber2": (0, 1, 3)}  # columns (x1, x2, x3) and (x1, x2, x4)
NAMES = ("x1", "x2", "x3", "x4")


def features(tree: SceneTree) -> np.ndarray:
    """``(len(tree), 4)`` array of (x1, x2, x3, x4), row i for node i."""
    n = len(tree)
    out = np.zeros((n, 4))
    if not n:
        return out
    centres = np.array([node.centre for node in tree])
    dist = np.hypot(*(centres[:, None, :] - centres[None]).transpose(2, 0, 1))
    out[:, 0] = [node.area * WEIGHT_FACTOR.get(node.target_class, 1.0) for node in tree]
    pigs = np.array([node.target_class == "pig" for node in tree])
    to_pig = np.where(pigs[None] & ~np.eye(n, dtype=bool), dist, math.inf).min(1)
    out[:, 1] = np.clip(to_pig / PIG_DISTANCE_PX, 0.0, 1.0)
    for node in sorted(tree, key=lambda s: s.centre[1]):  # parents are higher: done before their children
        out[node.id, 2] = sum(out[p, 0] + out[p, 2] for p in node.parents)
        ancestors = tree.ancestors(node.id)
        out[node.id, 3] = min(1.0, dist[node.id, list(ancestors)].max() / HEIGHT_PX) if ancestors else 0.0
    return out


def variant_features(x: np.ndarray, variant: str) -> np.ndarray:
    """The columns a variant learns from: (x1, x2, x3) for 'angryber1', (x1, x2, x4) for 'angryber2'."""
    if variant not in VARIANTS:
        raise ValueError(f"unknown AngryBER variant {variant!r} (known: {', '.join(VARIANTS)})")
    return np.asarray(x)[:, list(VARIANTS[variant])]
