"""The naive agent's choices on hand-built scenes, against docs/agents.md section 2 (the baseline) and
docs/vision.md section 6 (the reach of the planner and the tap formula), written out here."""

import math

import numpy as np
import pytest

from arena.bots.agent import Agent, Observation
from arena.bots.naive import TAP_PERCENT, NaiveAgent, tap_percent
from arena.bots.planner import TrajectoryPlanner
from arena.vision.scene import ABType, Scene, SceneObject, Shape, Sling

SLING = Sling((113, 382, 12, 57))  # scale 69, reference point (119, 389)
S, (RX, RY) = 69, (119, 389)
FRAME = np.zeros((480, 840, 3), np.uint8)
BIRDS = {
    "red": ABType.RED_BIRD,
    "yellow": ABType.YELLOW_BIRD,
    "blue": ABType.BLUE_BIRD,
    "black": ABType.BLACK_BIRD,
    "white": ABType.WHITE_BIRD,
}
NEAR, NEAR2 = (600, 420), (480, 400)  # in reach
FAR, FAR_HIGH = (800, 430), (790, 250)  # out of reach


def spec_reachable(point, factor=1.005):
    """Spec section 3: reachable iff v^4 - (x^2 + 2 y v^2) >= 0, v = 2.79 * factor."""
    x, y = (point[0] - RX) / S, -(point[1] - RY) / S
    v = 2.79 * factor
    return x > 0 and v**4 - (x * x + 2 * y * v * v) >= 0


def pig(centre):
    return SceneObject(ABType.PIG, Shape.CIRCLE, centre, (20.0, 20.0), radius=10.0)


def scene(pigs, bird="red", trajectory=()):
    bird_obj = SceneObject(BIRDS[bird], Shape.CIRCLE, (119.0, 380.0), (12.0, 12.0), radius=6.0) if bird else None
    return Scene(
        sling=SLING, ground=440, objects=tuple(pig(p) for p in pigs), sling_bird=bird_obj, trajectory=tuple(trajectory)
    )


def act(agent, sc, shots=0):
    return agent.act(Observation(FRAME, sc, 1, shots))


def release_angle(decision):
    _, _, dx, dy, _, _ = decision.shot
    return math.atan2(dy, -dx)


def test_the_fixture_pigs_are_in_and_out_of_reach_by_the_spec():
    assert spec_reachable(NEAR) and spec_reachable(NEAR2)
    assert not spec_reachable(FAR) and not spec_reachable(FAR_HIGH)


def test_it_is_an_agent():
    assert isinstance(NaiveAgent(), Agent)


@pytest.mark.parametrize("seed", range(5))
def test_first_shot_of_a_level_is_the_high_trajectory(seed):
    agent = NaiveAgent(seed=seed)
    agent.level_started(1)
    decision = act(agent, scene([NEAR]))
    assert decision.target == NEAR
    high = TrajectoryPlanner().high(SLING, NEAR)
    assert decision.shot == (RX, RY, *high.drag, 0, 0)
    assert release_angle(decision) > math.radians(45)  # a high shot at this pig is steep
    agent.level_started(1)  # a new attempt: high again
    assert release_angle(act(agent, scene([NEAR]))) > math.radians(45)


def test_later_shots_are_high_one_in_six():
    agent = NaiveAgent(seed=3)
    act(agent, scene([NEAR]))
    n = 1200
    high = 0
    for _ in range(n):
        agent.previous_target = None  # no nudge: the same two release points every time
        high += release_angle(act(agent, scene([NEAR]))) > math.radians(45)
    sd = math.sqrt(n * (1 / 6) * (5 / 6))
    assert abs(high - n / 6) < 4 * sd


def test_a_pig_within_10_px_of_the_previous_target_moves_the_aim_10_px():
    agent = NaiveAgent(seed=7)
    first = act(agent, scene([NEAR]))
    assert first.target == NEAR
    for _ in range(20):
        target = act(agent, scene([(NEAR[0] + 3, NEAR[1])])).target  # 3 px from the last target
        d = math.dist(target, (NEAR[0] + 3, NEAR[1]))
        # 10 px in a random direction, each offset truncated to a pixel: (8, 4) is the
        # shortest offset a unit vector truncates to, sqrt(80) = 8.94 px
        assert math.sqrt(80) - 1e-9 <= d <= 10 + 1e-9
        agent.previous_target = NEAR


def test_random_pigs_are_each_chosen():
    chosen = {act(NaiveAgent(seed=s), scene([NEAR, NEAR2])).target for s in range(30)}
    assert chosen == {NEAR, NEAR2}


@pytest.mark.parametrize("seed", range(10))
def test_an_out_of_reach_pig_gives_way_to_a_reachable_one(seed):
    agent = NaiveAgent(seed=seed)
    for shots in range(4):
        decision = act(agent, scene([FAR, NEAR, FAR_HIGH]), shots)
        assert math.dist(decision.target, NEAR) <= 10  # the reachable pig (perhaps nudged)
        assert decision.shot[2] < 0


@pytest.mark.parametrize("seed", range(5))
def test_nothing_in_reach_shoots_the_farthest_reachable_point_towards_the_pigs(seed):
    agent = NaiveAgent(seed=seed)
    decision = act(agent, scene([FAR, FAR_HIGH]))
    cx, cy = (FAR[0] + FAR_HIGH[0]) / 2, (FAR[1] + FAR_HIGH[1]) / 2
    tx, ty = decision.target
    # on the ray from the reference point through the centroid, ...
    cross = (tx - RX) * (cy - RY) - (ty - RY) * (cx - RX)
    assert abs(cross) / math.dist((RX, RY), (cx, cy)) < 1e-6
    assert (tx - RX) * (cx - RX) > 0
    # ... inside the 2014 planner's reach, within 10 px of its edge (the planner's speeds near 45
    # degrees are below the 2.79 of its reach test, docs/vision.md section 6), and 1 px further along the ray
    # the planner has no release point
    unit = ((cx - RX) / math.dist((RX, RY), (cx, cy)), (cy - RY) / math.dist((RX, RY), (cx, cy)))
    assert spec_reachable((tx, ty))
    assert not spec_reachable((tx + 10 * unit[0], ty + 10 * unit[1]))
    planner = TrajectoryPlanner()
    assert planner.release_points(SLING, (tx + unit[0], ty + unit[1])) == []
    # the shot pulls left and its path passes through that point
    _, _, dx, dy, _, _ = decision.shot
    assert dx < 0
    assert abs(planner.y_at(SLING, planner.release(SLING, dx, dy), tx) - ty) <= 2.0


def test_no_pig_or_no_sling_means_no_shot():
    agent = NaiveAgent()
    assert act(agent, scene([])) is None
    assert act(agent, Scene(objects=(pig(NEAR),))) is None


@pytest.mark.parametrize(
    "bird, lo, hi",
    [("red", 0, 0), ("yellow", 65, 89), ("white", 50, 69), ("black", 0, 0), ("blue", 65, 84), ("", 60, 60)],
)
def test_tap_percent_ranges_by_bird(bird, lo, hi):
    import random

    rng = random.Random(11)
    drawn = {tap_percent(bird, rng) for _ in range(3000)}
    assert drawn == set(range(lo, hi + 1))  # every whole percent of the range, nothing else


def test_tap_table_is_the_spec_table():
    assert TAP_PERCENT == {"red": (0, 0), "yellow": (65, 89), "white": (50, 69), "black": (0, 0), "blue": (65, 84)}


def spec_tap_ms(target_x, percent, dx, dy):
    """Spec section 3: tap_x = sling.x + p (target.x - sling.x), truncated to a pixel;
    t = ((tap_x - ref.x + s 0.4 cos phi) / s) / ux * 815, the flight angle and speed
    from the planner's model of the drag."""
    release = TrajectoryPlanner().release(SLING, dx, dy)
    tap_x = int((int(target_x) - 113) * percent / 100 + 113)
    return int(((tap_x - RX + S * 0.4 * math.cos(release.flight_angle)) / S) / release.ux * 815)


@pytest.mark.parametrize("bird", ["red", "yellow", "white", "black", "blue", ""])
def test_tap_times_follow_the_spec_formula_by_bird(bird):
    for seed in range(40):
        decision = act(NaiveAgent(seed=seed), scene([NEAR], bird=bird or None))
        _, _, dx, dy, t1, t2 = decision.shot
        assert t1 == 0
        if bird in ("red", "black"):
            assert t2 == 0
            continue
        lo, hi = TAP_PERCENT.get(bird, (60, 60))
        assert t2 in {spec_tap_ms(NEAR[0], p, dx, dy) for p in range(lo, hi + 1)}


def test_trajectory_dots_of_the_last_shot_refit_the_speed_factor():
    agent = NaiveAgent(seed=0)
    decision = act(agent, scene([NEAR]))
    _, _, dx, dy, _, _ = decision.shot
    faster = TrajectoryPlanner(speed_factor=1.05)  # the bird really flew 1.05 / 1.005 faster
    dots = faster.path(SLING, faster.release(SLING, dx, dy), x_max=500, step=15)
    act(agent, scene([NEAR], trajectory=dots))
    assert agent.planner.speed_factor == pytest.approx(1.05, abs=0.002)
