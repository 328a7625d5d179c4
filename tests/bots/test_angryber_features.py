"""The node features x1..x4 (thesis Sec. 7.3.2): hand computation and Table 7.1."""

import math

import numpy as np
import pytest

from arena.bots.angryber.features import features, variant_features
from arena.bots.angryber.tree import build_tree
from arena.vision.scene import ABType
from tests.bots.angryber_scenes import TABLE_7_1, I, W, ball, box, table_7_1

PIG_X1 = 10 * math.pi * 100  # a pig of radius 10, c = 10


def by_name(tree, x):
    return {n.name: x[n.id] for n in tree}


def test_features_of_a_small_tree_by_hand():
    """Two posts (6 x 40) under a plank (40 x 6) with a pig (r = 10) on it; a second pig on
    the ground. Centres: posts (303, 420), (337, 420); plank (320, 397); pigs (320, 384)
    and (380, 430)."""
    left, right, plank = box(W, 300, 400, 306, 440), box(W, 334, 400, 340, 440), box(W, 300, 394, 340, 400)
    top_pig, ground_pig = ball(ABType.PIG, 320, 384, 10), ball(ABType.PIG, 380, 430, 10)
    tree = build_tree([left, right, plank, top_pig, ground_pig])
    x = features(tree)
    row = {o: x[tree.node_of(o).id] for o in (left, right, plank, top_pig, ground_pig)}
    post_to_pig = math.hypot(17, 36)  # to the pig on the plank (the other is 77.6 and 44.2 px away)
    assert row[left] == pytest.approx([240, post_to_pig / 100, 240 + PIG_X1, post_to_pig / 200])
    assert row[right] == pytest.approx([240, post_to_pig / 100, 240 + PIG_X1, post_to_pig / 200])
    assert row[plank] == pytest.approx([240, 13 / 100, PIG_X1, 13 / 200])
    pig_to_pig = math.hypot(60, 46) / 100  # a pig's x2: the nearest other pig
    assert row[top_pig] == pytest.approx([PIG_X1, pig_to_pig, 0, 0])
    assert row[ground_pig] == pytest.approx([PIG_X1, pig_to_pig, 0, 0])


def test_cumulative_weight_counts_every_path_up():
    """A plank on two posts on a floor: the floor's x3 counts the plank once through each
    post, (180 + 240) + (180 + 240) = 840 (the set of its ancestors weighs 600)."""
    floor, left, right, plank = (
        box(W, 300, 430, 340, 440),
        box(W, 300, 400, 306, 430),
        box(W, 334, 400, 340, 430),
        box(W, 300, 394, 340, 400),
    )
    tree = build_tree([floor, left, right, plank])
    x = features(tree)
    assert x[tree.node_of(floor).id, 2] == pytest.approx(840)
    assert x[tree.node_of(left).id, 2] == pytest.approx(240)
    assert x[:, 1].tolist() == [1.0] * 4  # no pig at all: as far as the threshold


def test_tnt_weighs_ten_times_and_distances_clip_at_one():
    tnt = box(ABType.TNT, 500, 420, 520, 440)
    far_pig = ball(ABType.PIG, 700, 430, 10)
    tall, cap = box(W, 200, 40, 210, 440), box(I, 200, 30, 210, 40)  # centres 205 px apart
    tree = build_tree([tnt, far_pig, tall, cap])
    x = by_name(tree, features(tree))
    name = {o: tree.node_of(o).name for o in (tnt, far_pig, tall, cap)}
    assert x[name[tnt]][0] == pytest.approx(4000) and x[name[tnt]][1] == 1.0  # 190 px from the pig
    assert x[name[tall]][3] == 1.0 and x[name[tall]][2] == pytest.approx(100)


def test_variants_pick_their_columns():
    x = np.arange(12.0).reshape(3, 4)
    assert variant_features(x, "angryber1").tolist() == [[0, 1, 2], [4, 5, 6], [8, 9, 10]]
    assert variant_features(x, "angryber2").tolist() == [[0, 1, 3], [4, 5, 7], [8, 9, 11]]
    with pytest.raises(ValueError, match="angryber3"):
        variant_features(x, "angryber3")
    assert features(build_tree([])).shape == (0, 4)


def test_table_7_1_weights_and_cumulative_weights():
    """x1 and x3 of all 16 nodes of Table 7.1, exactly: x1 from the layout's areas, x3
    from the tree alone (each x3 the sum over the parents p of x1(p) + x3(p))."""
    tree = build_tree([o for objs in table_7_1().values() for o in objs])
    x = by_name(tree, features(tree))
    for name, (_, _, x1, _, x3, _) in TABLE_7_1.items():
        assert x[name][0] == pytest.approx(x1, abs=1e-6), name
        assert x[name][2] == pytest.approx(x3, abs=1e-6), name


def test_table_7_1_distances():
    """What the Table pins of x2 and x4 beyond the layout: the roofs' x4 = 0; s81, 13 px
    under s91, has x4 = 0.065 as in the Table; the Table's equal pairs are equal (s12 and
    s14 to within its 0.005), x4 grows down the chain s91 .. s13 as in the Table, and s52,
    just under the pig, is the non-pig nearest to it. The Table's pig x2 (0.170, with one
    pig in the scene) is not reproduced: ours is 1, no other pig."""
    tree = build_tree([o for objs in table_7_1().values() for o in objs])
    x = by_name(tree, features(tree))
    for roof in ("s11", "s15", "s91"):
        assert x[roof][2] == 0 and x[roof][3] == 0
    assert x["s81"][3] == pytest.approx(0.065)
    assert x["s12"][3] == pytest.approx(x["s14"][3], abs=0.005) and x["s51"][3] == pytest.approx(x["s53"][3])
    assert x["s21"][3] == pytest.approx(x["s22"][3], abs=0.005)
    assert x["s11"][1] == pytest.approx(x["s15"][1]) and x["s12"][1] == pytest.approx(x["s14"][1])
    chain = ["s91", "s81", "s71", "s61", "s52", "s41", "s31", "s21", "s13"]
    assert [TABLE_7_1[n][5] for n in chain] == sorted(TABLE_7_1[n][5] for n in chain)
    assert np.all(np.diff([x[n][3] for n in chain]) > 0)
    others = {n: v[1] for n, v in x.items() if n != "s61"}
    table = {n: v[3] for n, v in TABLE_7_1.items() if n != "s61"}
    assert min(others, key=others.get) == "s52" == min(table, key=table.get)
    assert x["s61"][1] == 1.0
