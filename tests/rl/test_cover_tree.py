"""The cover tree of thesis Sec. 5.2.1: its invariants, nearest neighbour and path queries."""

import itertools

import numpy as np
import pytest

from arena.rl.cover_tree import CoverTree, l1_distance, l2_distance, linf_distance


def hamming(a, b):
    """The number of differing coordinates, a metric on integer vectors."""
    return float(np.count_nonzero(a != b))


METRICS = {"l1": l1_distance, "l2": l2_distance, "linf": linf_distance, "hamming": hamming}


def reachable(tree):
    out, stack = [], [tree.root]
    while stack:
        node = stack.pop()
        out.append(node)
        stack.extend(c for kids in node.children.values() for c in kids)
    return out


def assert_invariants(tree):
    """Refinement, separation and parent proximity, by brute force over all node pairs."""
    zeta, psi = tree.zeta, tree.metric
    nodes = reachable(tree)
    # every point has exactly one node, reachable from the root through one parent
    assert sorted(n.index for n in nodes) == list(range(len(tree)))
    for node in nodes:
        for level, kids in node.children.items():
            for child in kids:
                assert child.level == level and child.parent is node
                assert child.depth == node.depth + 1
                # refinement / nesting: the explicit node is the point's top-most one, so its
                # parent exists one level above it: G_{l+1} holds the parent, G_l both
                assert child.level < node.level
                # parent proximity at level l + 1
                assert psi(child.point, node.point) <= zeta ** (child.level + 1)
    # separation: i and j are both in G_n for every n <= min(level_i, level_j)
    for a, b in itertools.combinations(nodes, 2):
        assert psi(a.point, b.point) > zeta ** min(a.level, b.level), (a, b)


def test_hand_built_tree_on_the_line():
    """zeta = 2, L1 on R: points 0, 8, 2, 3, 1 inserted in that order.

    0 is the root; 8 lies at distance 8 = 2^3, so the root takes level 3 and 8 joins it at
    level 2 (G_2 = {0, 8} is 4-separated, G_1 also 2-separated). 2 is within 2^1 of 0 but
    not 2^0: it joins 0 at level 0. 3 is within 2^0 of 2 and not 2^-1: it joins 2 at
    level -1. 1 is 1 from both 0 and 2 (the tie goes to the older 0) and joins at level -1.
    """
    tree = CoverTree(l1_distance, zeta=2.0)
    nodes = {x: tree.insert([x]) for x in (0.0, 8.0, 2.0, 3.0, 1.0)}
    got = {x: (n.level, n.depth, None if n.parent is None else float(n.parent.point[0])) for x, n in nodes.items()}
    assert got == {0.0: (3, 0, None), 8.0: (2, 1, 0.0), 2.0: (0, 1, 0.0), 3.0: (-1, 2, 2.0), 1.0: (-1, 1, 0.0)}
    assert_invariants(tree)
    assert [float(n.point[0]) for n in tree.path([3.0])] == [0.0, 2.0, 3.0]
    # 5 is within 2^2 of 8 (a level-2 node) and more than 2^1 from every node: parent 8
    assert [float(n.point[0]) for n in tree.path([5.0])] == [0.0, 8.0]
    node, dist = tree.nearest([2.6])
    assert float(node.point[0]) == 3.0 and dist == pytest.approx(0.4)
    # 40 is outside every ball but the root's (whose level would rise): only the root holds it
    assert tree.path([40.0]) == [tree.root]
    # the same answers from the batch walk; a stored point is held by its own node
    assert tree.deepest([[3.0], [5.0], [40.0], [0.0], [1.0], [8.0]]).tolist() == [
        nodes[3.0].index,
        nodes[8.0].index,
        0,
        0,
        nodes[1.0].index,
        nodes[8.0].index,
    ]
    # a point farther than 2^3 from the root raises the root's level: 20 is 20 <= 2^5 away
    far = tree.insert([20.0])
    assert tree.root.level == 5 and far.parent is tree.root and far.level == 4
    assert_invariants(tree)


def test_a_lone_root_answers_every_query():
    tree = CoverTree()
    root = tree.insert([1.0, -1.0])
    assert tree.path([5.0, 5.0]) == [root]
    assert tree.nearest([2.0, 2.0]) == (root, 4.0)


def test_duplicates_share_a_node_and_count():
    tree = CoverTree()
    a = tree.insert([1.0, 2.0])
    b = tree.insert([4.0, 0.0])
    assert tree.insert([1.0, 2.0]) is a and tree.insert([4.0, 0.0]) is b
    assert (a.count, b.count, len(tree)) == (2, 2, 2)
    assert tree.path([4.0, 0.0])[-1] is b


def random_points(rng, metric_name, n, dim, duplicates):
    if metric_name == "hamming":
        return rng.integers(0, 3, size=(n, dim)).astype(float)
    pts = rng.normal(size=(n, dim)) * rng.choice([0.01, 1.0, 100.0])
    if duplicates:
        pts = pts[rng.integers(0, n // 3, size=n)]  # every point about three times
    return pts


CASES = [(m, dim, zeta, dup) for m in METRICS for dim in (1, 2, 5) for zeta in (2.0, 1.3, 3.0) for dup in (False, True)]


@pytest.mark.parametrize("metric_name,dim,zeta,duplicates", CASES)
def test_invariants_after_every_insertion_and_nearest_equals_brute_force(metric_name, dim, zeta, duplicates):
    rng = np.random.default_rng(CASES.index((metric_name, dim, zeta, duplicates)))
    psi = METRICS[metric_name]
    pts = random_points(rng, metric_name, 40, dim, duplicates)
    tree = CoverTree(psi, zeta=zeta)
    for p in pts:
        before = tree.path(p)
        node = tree.insert(p)
        assert_invariants(tree)
        after = tree.path(p)
        assert after[-1] is node and after[0] is tree.root
        # the new node extends the path the point had before; a duplicate keeps it
        assert after == (before if node.count > 1 else before + [node])
    assert sum(n.count for n in tree.nodes) == len(pts)
    queries = np.vstack([random_points(rng, metric_name, 30, dim, False), pts[:10]])
    for q in queries:
        node, dist = tree.nearest(q)
        brute = min(psi(q, p) for p in pts)
        assert dist == brute and psi(q, node.point) == brute


@pytest.mark.parametrize("zeta", [2.0, 1.3])
def test_every_node_on_a_path_covers_the_point(zeta):
    """Each non-root node i on path(z) has psi(z_i, z) <= zeta^(level_i + 1) max(1, 1/(zeta-1))."""
    rng = np.random.default_rng(7)
    tree = CoverTree(l1_distance, zeta=zeta)
    for p in rng.uniform(-1, 1, size=(200, 2)):
        tree.insert(p)
    spread = max(1.0, 1.0 / (zeta - 1.0))
    for z in rng.uniform(-1.5, 1.5, size=(100, 2)):
        path = tree.path(z)
        for parent, child in zip(path, path[1:]):
            assert child.parent is parent
        for node in path[1:]:
            assert l1_distance(node.point, z) <= spread * zeta ** (node.level + 1)


def paths_end(tree, queries):
    return [tree.path(q)[-1].index for q in queries]


DEEPEST_CASES = [(m, zeta, 3) for m in ("l1", "l2", "linf") for zeta in (1.1, 1.5, 2.0, 3.0)] + [
    (m, zeta, dim) for m in ("l1", "l2", "linf") for zeta in (1.1, 2.0) for dim in (1, 12)
]


@pytest.mark.parametrize("metric_name,zeta,dim", DEEPEST_CASES)
def test_batch_deepest_equals_the_path_of_each_point(metric_name, zeta, dim):
    rng = np.random.default_rng(DEEPEST_CASES.index((metric_name, zeta, dim)))
    tree = CoverTree(METRICS[metric_name], zeta=zeta)
    points = np.round(rng.uniform(-1, 1, (100, dim)), 1)  # on a 0.1 grid: duplicates and distance ties
    nodes = [tree.insert(p) for p in points]
    # a stored point is held by its own node (a duplicate by the first copy's)
    assert tree.deepest(points).tolist() == [n.index for n in nodes]
    # points outside the root's cover: up to 1000 times the data's radius
    far = rng.uniform(-1, 1, (30, dim)) * 10.0 ** rng.uniform(0, 3, (30, 1))
    queries = np.vstack([np.round(rng.uniform(-1.5, 1.5, (100, dim)), 1), far, points[:20] + 0.05])
    assert tree.deepest(queries).tolist() == paths_end(tree, queries)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_batch_deepest_on_trees_of_one_to_three_nodes(n):
    tree = CoverTree(zeta=2.0)
    nodes = [tree.insert([x]) for x in (0.0, 8.0, 2.0)[:n]]
    queries = np.array([[0.0], [8.0], [2.0], [3.0], [5.0], [1.0], [40.0], [-100.0]])
    got = tree.deepest(queries).tolist()
    assert got == paths_end(tree, queries)
    if n == 1:
        assert got == [0] * len(queries)  # a lone root holds everything
    else:
        assert got[:n] == [node.index for node in nodes]
        assert got[5] == 0  # 1 is 1 from both 0 and 2 (level 0): the tie goes to the older 0


def test_batch_deepest_follows_the_tree_as_it_grows():
    rng = np.random.default_rng(11)
    tree = CoverTree()
    for p in rng.uniform(-1, 1, (50, 2)):
        tree.insert(p)
    assert tree.deepest(rng.uniform(-1, 1, (10, 2))).shape == (10,)  # builds the children table
    more = rng.uniform(-4, 4, (50, 2))  # some raise the root's level
    nodes = [tree.insert(p) for p in more]
    assert tree.deepest(more).tolist() == [n.index for n in nodes]


def test_batch_deepest_with_another_metric_walks_each_path():
    rng = np.random.default_rng(12)
    tree = CoverTree(hamming, zeta=1.5)
    points = rng.integers(0, 3, size=(60, 4)).astype(float)
    nodes = [tree.insert(p) for p in points]
    assert tree.deepest(points).tolist() == [n.index for n in nodes]
    queries = rng.integers(0, 4, size=(40, 4)).astype(float)
    assert tree.deepest(queries).tolist() == paths_end(tree, queries)


def test_bad_input_is_rejected_with_a_clear_message():
    with pytest.raises(ValueError, match="zeta"):
        CoverTree(zeta=1.0)
    tree = CoverTree()
    with pytest.raises(ValueError, match="empty"):
        tree.nearest([0.0, 0.0])
    assert tree.path([0.0, 0.0]) == []
    tree.insert([0.0, 0.0])
    with pytest.raises(ValueError, match="dimension 3"):
        tree.insert([0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="not finite"):
        tree.nearest([np.nan, 0.0])
    with pytest.raises(ValueError, match=r"shape \(N, 2\)"):
        tree.deepest(np.zeros((5, 3)))
    with pytest.raises(ValueError, match="empty"):
        CoverTree().deepest(np.zeros((5, 2)))
