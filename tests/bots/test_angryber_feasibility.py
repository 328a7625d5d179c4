"""Feasibility of tree nodes as targets (thesis Sec. 7.3.3) on hand-built scenes, the Table
7.1 layout, and real screenshots of the bundled levels."""

import pytest

from arena.bots.angryber.feasibility import EGG_DROP_RADII, feasible_targets, other_trajectory, vertical_span
from arena.bots.angryber.tree import build_tree
from arena.bots.planner import TrajectoryPlanner
from arena.sim.birds import World, bundled_levels, load
from arena.sim.birds.render import screenshot
from arena.vision import segment
from arena.vision.scene import ABType, Scene
from tests.bots.angryber_scenes import FEASIBLE_7_1, GROUND, SLING, S, W, ball, bird, box, hill, table_7_1

PLANNER = TrajectoryPlanner()


def targets(objects, hills=(), colour="red", radius=6.0):
    """{the member objects' ids: target} of a scene's feasible nodes, and the scene."""
    scene = Scene(SLING, GROUND, hills=tuple(hills), objects=tuple(objects), sling_bird=bird(colour, radius))
    found = feasible_targets(build_tree(objects), scene, PLANNER)
    return {id(m): t for t in found for m in t.node.members}, scene


def test_table_7_1_feasible_set():
    """Fig. 7.7: F = {s11, s12, s41, s51, s61, s71, s81, s91}, every one by the direct shot.
    (The layout is at the thesis' scale: a bird of radius 3 px.)"""
    objects = [o for objs in table_7_1().values() for o in objs]
    scene = Scene(SLING, GROUND, objects=tuple(objects), sling_bird=bird("red", 3.0))
    found = feasible_targets(build_tree(objects), scene, PLANNER)
    assert {t.node.name for t in found} == FEASIBLE_7_1
    assert {t.trajectory for t in found} == {"low"}


def test_a_hill_blocks_the_direct_shot_and_the_high_one_is_taken():
    pig = ball(ABType.PIG, 560, 430, 10)
    mound = hill((400, 440), (440, 350), (480, 440))
    found, scene = targets([pig], [mound])
    assert PLANNER.first_hit(scene, PLANNER.low(SLING, pig.centre)).object is mound  # the hill is in the way
    assert found[id(pig)].trajectory == "high" and found[id(pig)].release == PLANNER.high(SLING, pig.centre)
    found, _ = targets([pig])
    assert found[id(pig)].trajectory == "low"  # without the hill the direct shot has priority


def test_the_other_trajectory_of_a_target():
    """A pig in the open is reached both ways: its low target's other trajectory is the high
    release to the same aim, and the high one's is the low again. Behind a hill on the low
    path, its high target has no other trajectory."""
    pig = ball(ABType.PIG, 560, 430, 10)
    found, scene = targets([pig])
    low = found[id(pig)]
    high = other_trajectory(low, scene, PLANNER)
    assert high is not None and high.trajectory == "high" and high.release == PLANNER.high(SLING, pig.centre)
    assert high.release.angle > low.release.angle and high.aim == low.aim
    back = other_trajectory(high, scene, PLANNER)
    assert back is not None and back.release == low.release
    mound = hill((400, 440), (440, 350), (480, 440))
    found, scene = targets([pig], [mound])
    assert other_trajectory(found[id(pig)], scene, PLANNER) is None


def test_a_pig_behind_a_hill_on_both_paths_is_infeasible():
    pig = ball(ABType.PIG, 560, 430, 10)
    wall = hill((500, 440), (500, 200), (530, 200), (530, 440))
    found, _ = targets([pig], [wall])
    assert id(pig) not in found


def test_a_sheltered_pig_stays_feasible():
    left, roof, pig = box(W, 480, 410, 486, 440), box(W, 480, 404, 520, 410), ball(ABType.PIG, 500, 430, 10)
    found, scene = targets([left, box(W, 514, 410, 520, 440), roof, pig])
    assert PLANNER.first_hit(scene, PLANNER.low(SLING, pig.centre)).object is left  # the wall is in the way
    assert PLANNER.first_hit(scene, PLANNER.high(SLING, pig.centre)).object is roof  # and the roof
    assert found[id(pig)].trajectory == "low"
    assert id(left) in found and id(roof) in found


def test_a_pig_walled_in_front_but_open_above_takes_the_high_shot():
    """A wall shelters the pig from the direct shot only: the high shot reaches it with
    nothing in the way, so that one is taken (the shelter rule keeps a pig a target only
    when no trajectory reaches it clear)."""
    wall, pig = box(S, 440, 380, 450, 440), ball(ABType.PIG, 530, 430, 10)
    found, scene = targets([wall, pig])
    assert PLANNER.first_hit(scene, PLANNER.low(SLING, pig.centre)).object is wall
    assert PLANNER.first_hit(scene, PLANNER.high(SLING, pig.centre)).object is pig
    assert found[id(pig)].trajectory == "high"


def test_a_block_behind_another_is_infeasible():
    """Wood behind a stone wall under a stone roof, with a pig further right."""
    wall, wood, roof = box(S, 470, 360, 480, 440), box(W, 490, 420, 510, 440), box(S, 465, 350, 530, 360)
    pig = ball(ABType.PIG, 620, 430, 10)
    found, _ = targets([wall, wood, roof, pig])
    assert id(wood) not in found
    assert id(wall) in found and id(roof) in found and id(pig) in found


def test_nothing_right_of_the_rightmost_pig_or_rolling_block():
    pig, wood = ball(ABType.PIG, 450, 430, 10), box(W, 600, 420, 620, 440)
    found, scene = targets([pig, wood])
    assert PLANNER.first_hit(scene, PLANNER.low(SLING, (610, 430))).object is wood  # reachable
    assert id(wood) not in found
    found, _ = targets([pig, wood, ball(S, 700, 430, 10)])  # a rolling stone further right
    assert id(wood) in found


def test_a_plank_carrying_a_post_is_aimed_at_its_open_end():
    """The paths to the plank's centre both meet the stone post first; aimed a quarter of
    its width from the left end, the direct shot meets the plank."""
    plank, post = box(W, 380, 400, 500, 404), box(S, 410, 330, 470, 400)
    found, scene = targets([plank, post, ball(ABType.PIG, 540, 430, 10)])
    for release in PLANNER.release_points(SLING, (440, 402)):
        assert PLANNER.first_hit(scene, release).object is post
    assert found[id(plank)].aim == (410, 402) and found[id(plank)].trajectory == "low"


def test_the_white_bird_aims_its_egg():
    """A wood block under a stone slab: the red bird reaches it, the white bird's egg would
    fall on the slab. A pig under a wooden plank: the egg's fall counts only hills, so it
    stays feasible. A pig under a hill's overhang: not for the egg (the red bird's direct
    shot still reaches it)."""
    hidden, slab = box(W, 400, 420, 420, 440), box(S, 400, 410, 425, 420)
    free, plank = box(W, 500, 420, 520, 440), box(W, 540, 400, 580, 406)
    pig_under_plank, pig_under_hill = ball(ABType.PIG, 560, 430, 10), ball(ABType.PIG, 650, 430, 10)
    overhang = hill((600, 380), (700, 380), (700, 370), (600, 370))
    objects = [hidden, slab, free, plank, pig_under_plank, pig_under_hill]
    red, _ = targets(objects, [overhang], "red")
    white, scene = targets(objects, [overhang], "white")
    assert id(hidden) in red and id(hidden) not in white
    assert id(pig_under_hill) in red and id(pig_under_hill) not in white
    for o in (slab, free, plank, pig_under_plank):
        target = white[id(o)]
        x, top = target.node.centre[0], target.node.extent[1]
        assert target.egg and target.aim == (x, top - EGG_DROP_RADII * 6.0)
        assert PLANNER.y_at(SLING, target.release, x) == pytest.approx(target.aim[1], abs=2.0)
        obstacles = scene.hills if o is pig_under_plank else None  # for a pig only hills obstruct
        hit = PLANNER.first_hit(scene, target.release, objects=obstacles)
        assert hit is None or hit.point[0] >= x  # the bird is over the node before it touches anything


def test_vertical_span():
    assert vertical_span(box(W, 0, 10, 20, 30), 5) == (10, 30)
    assert vertical_span(box(W, 0, 10, 20, 30), 25) is None
    assert vertical_span(ball(W, 0, 0, 5), 3) == pytest.approx((-4, 4))
    assert vertical_span(hill((0, 40), (20, 0), (40, 40)), 10) == pytest.approx((20, 40))


def test_no_sling_no_targets():
    objects = [ball(ABType.PIG, 450, 430, 10)]
    assert feasible_targets(build_tree(objects), Scene(None, GROUND, objects=tuple(objects))) == []


@pytest.mark.parametrize(
    "name",
    [
        "episode-1/10-over-the-hill",
        "episode-1/21-grand-finale",
        "episode-2/01-frost-line",
        "episode-2/05-floating-islands",
        "episode-2/19-glass-castle",
        "episode-2/21-poached-eggs",
    ],
)
def test_real_screenshots(name):
    """A bundled level as the agent sees it: the tree holds every block, pig and TNT once,
    every pig is a node of its own, some node is feasible, and every target's release,
    checked against the whole scene, meets its node first (pigs: no hill first), and the
    shortcuts of the search lose no target."""
    episode, level = name.split("/")
    path = next(p for p in bundled_levels(episode) if p.stem == level)
    scene = segment(screenshot(World(load(path))))
    tree = build_tree(scene.objects)
    held = [m for n in tree for m in n.members]
    assert sorted(map(id, held)) == sorted(id(o) for o in scene.objects if o.target_class)
    pigs = [n for n in tree if n.target_class == "pig"]
    assert len(pigs) == len(scene.pigs) > 0 and all(len(n.members) == 1 for n in pigs)
    found = feasible_targets(tree, scene, PLANNER)
    assert found
    for t in found:
        if not t.egg:
            assert meets_first(scene, t.release, t.node), t.node.name
    if scene.sling_bird.colour != "white":
        assert [(t.node.id, t.release) for t in found] == slow_targets(tree, scene)


def meets_first(scene, release, node):
    """The path, asked of the whole scene (pigs: of the hills), touches the node no later
    than anything else."""
    objects = (*scene.hills, *node.members) if node.target_class == "pig" else None
    first = PLANNER.first_hit(scene, release, objects=objects)
    own = PLANNER.first_hit(scene, release, objects=node.members)
    return own is not None and first.point[0] == own.point[0]


def slow_targets(tree, scene):
    """The direct-shot rule asked of the whole scene for every path (no shortcuts)."""
    limit = max(n.extent[2] for n in tree if n.target_class in ("pig", "rolling_stone", "rolling_wood"))
    out = []
    for node in tree:
        if node.extent[0] >= limit:
            continue
        x0, y0, x1, y1 = node.extent
        aims = [node.centre] + ([(x0 + (x1 - x0) / 4, (y0 + y1) / 2)] if x1 - x0 > y1 - y0 else [])
        paths = [r for k in (0, 1) for a in aims for r in PLANNER.release_points(scene.sling, a)[k : k + 1]]
        for release in paths:
            if meets_first(scene, release, node):
                out.append((node.id, release))
                break
    return out
