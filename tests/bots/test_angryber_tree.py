"""The scene tree (thesis Sec. 7.3.1, Algorithm 7.1) on hand-built scenes with known trees."""

import pytest

from arena.bots.angryber.tree import MERGE_TOLERANCE_PX, build_tree, complete_tree
from arena.vision.scene import ABType
from tests.bots.angryber_scenes import TABLE_7_1, I, S, W, ball, bird, box, hill, table_7_1


def shape(tree):
    """{name: (class, extent, parents' names)} of a tree."""
    return {n.name: (n.target_class, n.extent, tuple(tree[p].name for p in n.parents)) for n in tree}


def test_levels_are_scan_lines_from_the_ground_up():
    """Level 1 is the line through the lowest centre (the short block's, 435): it meets the
    tall post too. The block on the short one is level 2 although the post spans it; the
    plank on the post is level 3."""
    post, short, on_short, plank = (
        box(W, 100, 380, 110, 440),
        box(S, 130, 430, 160, 440),
        box(I, 130, 410, 160, 430),
        box(S, 95, 370, 115, 380),
    )
    tree = complete_tree([plank, on_short, post, short])
    assert [(n.name, n.members[0]) for n in tree] == [("s11", post), ("s12", short), ("s21", on_short), ("s31", plank)]
    assert shape(tree)["s31"][2] == () and shape(tree)["s11"][2] == ("s31",) and shape(tree)["s12"][2] == ("s21",)


def test_a_stack_of_equal_blocks_merges_into_one_node():
    blocks = [box(W, 200, 420, 220, 440), box(W, 200, 400, 220, 420), box(W, 200, 380, 220, 400)]
    tree = build_tree(blocks)
    assert len(tree) == 1 and tree.complete_size == 3
    node = tree[0]
    assert node.extent == (200, 380, 220, 440) and node.area == pytest.approx(3 * 400)
    assert set(map(id, node.members)) == set(map(id, blocks)) and node.level == 1


def test_materials_widths_and_gaps_keep_nodes_apart():
    assert len(build_tree([box(W, 200, 420, 220, 440), box(I, 200, 400, 220, 420)])) == 2  # wood on ice
    assert len(build_tree([box(W, 200, 420, 220, 440), box(W, 200, 400, 223, 420)])) == 2  # 3 px wider
    assert len(build_tree([box(W, 200, 420, 220, 440), box(W, 200, 400, 221.5, 420)])) == 1  # within 2 px
    assert len(build_tree([box(W, 200, 420, 220, 440), box(W, 223, 420, 243, 440)])) == 2  # 3 px apart
    assert len(build_tree([box(W, 200, 420, 220, 440), box(W, 221.5, 420, 241.5, 440)])) == 1  # 1.5 px apart
    assert len(build_tree([box(W, 200, 420, 220, 440), box(W, 220, 423, 240, 440)])) == 2  # 3 px lower
    assert MERGE_TOLERANCE_PX == 2.0


def test_pigs_and_tnt_never_merge():
    pigs = [ball(ABType.PIG, 300, 430, 10), ball(ABType.PIG, 320, 430, 10)]
    tnt = [box(ABType.TNT, x0, y0, x0 + 20, y0 + 20) for x0, y0 in ((400, 420), (400, 400), (420, 420))]
    tree = build_tree(pigs + tnt)
    assert len(tree) == 5 and sorted(n.target_class for n in tree) == ["pig", "pig", "tnt", "tnt", "tnt"]


def test_vertical_merges_come_first():
    """A on B, C beside B, all 20 x 10: vertical first gives {A+B, C}; horizontal first
    would have given {A, B+C}."""
    a, b, c = box(W, 200, 420, 220, 430), box(W, 200, 430, 220, 440), box(W, 220, 430, 240, 440)
    tree = build_tree([a, b, c])
    assert sorted(n.extent for n in tree) == [(200, 420, 220, 440), (220, 430, 240, 440)]


def test_merging_repeats_until_nothing_merges():
    """B and C side by side under A (twice as wide): nothing merges vertically at first;
    B + C merge horizontally, and then A merges with them vertically."""
    a, b, c = box(W, 200, 420, 240, 430), box(W, 200, 430, 220, 440), box(W, 220, 430, 240, 440)
    tree = build_tree([a, b, c])
    assert [n.extent for n in tree] == [(200, 420, 240, 440)]
    grid = [box(S, x, y, x + 10, y + 10) for x in (300, 310) for y in (420, 430)]
    assert [n.extent for n in build_tree(grid)] == [(300, 420, 320, 440)]


def test_virtual_root_and_directly_above():
    """A wooden box with a pig inside and a plank on top of a stone roof: the plank's
    parent is none (it is a roof), the roof is the posts' parent and the pig's, the pig the
    floor's; the roof is not the floor's parent (the pig lies between them). A lone block
    beside the box is a roof too."""
    floor, left, right = box(W, 300, 430, 360, 440), box(W, 300, 400, 306, 430), box(W, 354, 400, 360, 430)
    roof, plank = box(S, 300, 394, 360, 400), box(W, 320, 388, 340, 394)
    pig = ball(ABType.PIG, 330, 420, 10)
    lone = box(I, 400, 420, 420, 440)
    tree = build_tree([floor, left, right, roof, plank, pig, lone])
    names = {m: tree.node_of(m).name for m in (floor, left, right, roof, plank, pig, lone)}
    parents = {name: {tree[p].name for p in tree.find(name).parents} for name in names.values()}
    assert parents[names[plank]] == set() and parents[names[lone]] == set()
    assert parents[names[roof]] == {names[plank]}
    assert parents[names[left]] == parents[names[right]] == parents[names[pig]] == {names[roof]}
    assert parents[names[floor]] == {names[left], names[right], names[pig]}
    assert {tree[i].name for i in tree.roofs} == {names[plank], names[lone]}
    assert {tree[i].name for i in tree.ancestors(tree.node_of(floor).id)} == {
        names[left],
        names[right],
        names[pig],
        names[roof],
        names[plank],
    }
    for node in tree:  # children mirror parents
        assert all(node.id in tree[c].parents for c in node.children)


def test_hills_and_birds_are_not_nodes():
    objs = [box(W, 300, 420, 320, 440), hill((200, 440), (260, 380), (280, 440)), bird("red")]
    tree = build_tree(objs)
    assert [n.members for n in tree] == [(objs[0],)]
    assert tree.node_of(objs[1]) is None


def test_rolling_blocks_are_their_own_class():
    tree = build_tree([ball(W, 300, 430, 10), ball(S, 330, 430, 10), box(W, 310, 400, 330, 420)])
    assert sorted(n.target_class for n in tree) == ["rolling_stone", "rolling_wood", "wood"]


def test_negative_tolerance_is_refused():
    with pytest.raises(ValueError, match="tolerance"):
        build_tree([], tolerance=-1)
    with pytest.raises(KeyError, match="s99"):
        build_tree([box(W, 0, 0, 1, 1)]).find("s99")


def test_the_tree_of_fig_7_3():
    """Our layout of Table 7.1: 19 objects, a complete tree of 19 nodes, 16 after the
    reduction over 9 levels, with the Table's names and types, the parents its x3 column
    implies and the roofs s11, s15, s91."""
    nodes = table_7_1()
    objects = [o for objs in nodes.values() for o in objs]
    assert len(complete_tree(objects)) == 19
    tree = build_tree(objects)
    assert tree.complete_size == 19 and len(tree) == 16 and tree.levels == 9
    assert {n.name: (n.level, n.target_class) for n in tree} == {k: v[:2] for k, v in TABLE_7_1.items()}
    for name, members in nodes.items():
        assert set(map(id, tree.find(name).members)) == set(map(id, members))
    parents = {n.name: {tree[p].name for p in n.parents} for n in tree}
    assert parents == {
        "s11": set(),
        "s12": {"s41"},
        "s13": {"s21", "s22"},
        "s14": {"s41"},
        "s15": set(),
        "s21": {"s31"},
        "s22": {"s31"},
        "s31": {"s41"},
        "s41": {"s51", "s52", "s53"},
        "s51": {"s71"},
        "s52": {"s61"},
        "s53": {"s71"},
        "s61": {"s71"},
        "s71": {"s81"},
        "s81": {"s91"},
        "s91": set(),
    }
    assert {tree[i].name for i in tree.roofs} == {"s11", "s15", "s91"}
