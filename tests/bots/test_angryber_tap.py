"""AngryBER's tap timing (thesis Sec. 7.3.5): the fraction of the way by bird, read back
from the tap time with the planner model written out here (the tap formula of docs/vision.md, section 6:
the bird starts 0.4 s back along its flight, so ``ms`` after release it is at
x = ref.x - 0.4 s cos phi + s ux ms / 815), and the white bird's egg falling onto its
target in the simulator."""

import math
import random

import numpy as np
import pytest

from arena.bots.angryber.tap import tap_time
from arena.bots.planner import TrajectoryPlanner
from arena.sim.birds import World, from_dict, load_bundled, to_dict
from arena.sim.birds.launch import Shot
from arena.sim.birds.render import screenshot
from arena.vision import segment
from arena.vision.scene import Sling

SLING = Sling((113, 382, 12, 57))  # scale 69, reference point (119, 389); sling.x = 113
S, RX, SX = 69, 119, 113
PLANNER = TrajectoryPlanner()
TARGET = (600, 420)
LOW, HIGH = PLANNER.release_points(SLING, TARGET)
HIT = (560, 395)  # a first collision point short of the target


def fraction_of_the_way(ms, release, hit_x):
    """Where the bird is ``ms`` after release, as a fraction of the x distance from the
    sling's left edge to the collision point."""
    x = RX - 0.4 * S * math.cos(release.flight_angle) + S * release.ux * ms / 815
    return (x - SX) / (hit_x - SX)


def fractions(bird, release, hit=HIT, seeds=range(300)):
    out = []
    for seed in seeds:
        ms = tap_time(bird, PLANNER, SLING, release, TARGET, hit, random.Random(seed))
        out.append(fraction_of_the_way(ms, release, (hit or TARGET)[0]))
    return np.array(out)


def test_the_fixture_has_a_direct_and_a_high_release():
    assert LOW.angle <= math.radians(45) < HIGH.angle


@pytest.mark.parametrize("bird", ["red", "black"])
def test_red_and_black_are_not_tapped(bird):
    assert tap_time(bird, PLANNER, SLING, LOW, TARGET, HIT, random.Random(0)) == 0
    assert tap_time(bird, PLANNER, SLING, HIGH, TARGET, None, random.Random(0)) == 0


ONE_MS = 0.002  # a whole ms is < 0.3 px of flight, under 0.002 of the way here


@pytest.mark.parametrize("release", [LOW, HIGH], ids=["direct", "high"])
def test_blue_taps_at_65_to_80_percent_of_the_way_to_the_first_collision(release):
    f = fractions("blue", release)
    assert f.min() >= 0.65 - ONE_MS and f.max() <= 0.80 + ONE_MS
    assert f.min() < 0.66 and f.max() > 0.79  # the whole range is drawn


def test_yellow_taps_at_90_to_95_percent_on_a_high_shot():
    f = fractions("yellow", HIGH)
    assert f.min() >= 0.90 - ONE_MS and f.max() <= 0.95 + ONE_MS
    assert f.min() < 0.91 and f.max() > 0.94


def test_yellow_taps_at_85_to_90_percent_on_a_direct_shot():
    f = fractions("yellow", LOW)
    assert f.min() >= 0.85 - ONE_MS and f.max() <= 0.90 + ONE_MS
    assert f.min() < 0.86 and f.max() > 0.89


def test_without_a_collision_the_way_ends_at_the_target():
    f = fractions("blue", LOW, hit=None)
    assert f.min() >= 0.65 - ONE_MS and f.max() <= 0.80 + ONE_MS


def test_the_draws_follow_the_seed():
    a = [tap_time("blue", PLANNER, SLING, LOW, TARGET, HIT, random.Random(5)) for _ in range(3)]
    assert len(set(a)) == 1
    assert len({tap_time("blue", PLANNER, SLING, LOW, TARGET, HIT, random.Random(s)) for s in range(20)}) > 5


@pytest.mark.parametrize("release", [LOW, HIGH], ids=["direct", "high"])
def test_white_taps_when_the_bird_is_at_the_targets_x(release):
    for target_x in (350.0, 480.0, 575.5):
        ms = tap_time("white", PLANNER, SLING, release, (target_x, 430.0), HIT, random.Random(0))
        x = RX - 0.4 * S * math.cos(release.flight_angle) + S * release.ux * ms / 815
        assert x == pytest.approx(target_x, abs=0.3)


def test_an_unknown_bird_is_an_error():
    with pytest.raises(ValueError, match="green"):
        tap_time("green", PLANNER, SLING, LOW, TARGET, HIT, random.Random(0))


@pytest.mark.parametrize("beyond", [120, 200])
def test_the_white_birds_egg_falls_onto_the_pig_below(beyond):
    """A white bird aimed past a lone pig on the ground, tapped above it: the egg is laid
    within the pig's radius of its centre (x) and the pig dies."""
    level = to_dict(load_bundled("tutorial", "01-first-shot"))
    level.update(birds=["white"], blocks=[], pigs=[{"size": "small", "x": 11.0, "y": 1.25}])
    world = World(from_dict(level))
    scene = segment(screenshot(world))
    (pig,) = scene.pigs
    release = PLANNER.low(scene.sling, (pig.centre[0] + beyond, pig.centre[1]))
    assert PLANNER.y_at(scene.sling, release, pig.centre[0]) < pig.centre[1] - 2 * pig.radius  # flies over it
    ms = tap_time("white", PLANNER, scene.sling, release, pig.centre, None, random.Random(0))
    world.begin_shot(Shot(*scene.sling.reference_point, *release.drag, 0, ms))
    egg = None
    while not world.advance():
        eggs = [e for e in world.entities.values() if e.kind == "egg"]
        if eggs and egg is None:
            egg = world.camera.to_screen(*eggs[0].body.position)
    assert egg is not None
    assert abs(egg[0] - pig.centre[0]) <= pig.radius
    assert world.last_result.pigs_left == 0
