"""The trajectory planner against the formulas of docs/vision.md (section 6) and against the simulator.

The 2014 model is written out independently in ``tests.sim.model`` (the step tables of
docs/vision.md, section 6); numbers come from it, not from the planner.
"""

import dataclasses
import math

import numpy as np
import pytest

from arena.bots.planner import HIGHEST, SPEED_FACTOR, TrajectoryPlanner, reachable_aim, shootable
from arena.sim.birds import Shot, World, bundled_levels, load
from arena.sim.birds.render import screenshot
from arena.vision import segment
from arena.vision.scene import ABType, Scene, SceneObject, Shape, Sling
from tests.sim.model import flight_angle, release_angle, speed

SLING = Sling((113, 382, 12, 57))  # the bundled levels' sling box: scale 69, reference point (119, 389)
S, (RX, RY) = 69, (119, 389)


def spec_search(x, y, t, factor):
    """The 2014 search: thetas from t - 0.1 to t + 0.1 by accumulated 0.001 steps, each
    taken as a flight angle with the speed looked up by itself; the first least error wins."""
    best, best_err, theta = None, 1000.0, t - 0.1
    while theta <= t + 0.1:
        v = speed(theta, factor)
        ux, uy = v * math.cos(theta), v * math.sin(theta)
        err = abs(-0.5 / ux**2 * x * x + uy / ux * x - y)
        if err < best_err:
            best, best_err = theta, err
        theta += 0.001
    return release_angle(best)


def spec_release(target, factor=1.005):
    """Spec section 3, step by step: closed-form first guesses with v = 2.79 * factor, each
    made a release angle, then the search; the high one only below 75 degrees and different."""
    x, y = (target[0] - RX) / S, -(target[1] - RY) / S
    v = 2.79 * factor
    disc = v**4 - (x * x + 2 * y * v * v)
    if disc < 0 or x <= 0:
        return []
    low, high = (
        spec_search(x, y, release_angle(math.atan((v * v + sign * math.sqrt(disc)) / x)), factor) for sign in (-1, 1)
    )
    return [low, high] if high < math.radians(75) and high != low else [low]


def spec_y(release_rad, x, factor=1.005):
    ph = flight_angle(release_rad)
    v = speed(ph, factor)
    xn = (x - RX) / S
    return RY - S * (-0.5 / (v * math.cos(ph)) ** 2 * xn * xn + math.tan(ph) * xn)


TARGETS = [(600, 420), (450, 300), (650, 400), (350, 200), (520, 430), (560, 330), (250, 380)]


@pytest.mark.parametrize("target", TARGETS)
def test_release_angles_are_the_spec_s(target):
    assert TrajectoryPlanner().release_angles(SLING, target) == pytest.approx(spec_release(target), abs=1e-9)


@pytest.mark.parametrize("target", TARGETS)
def test_original_release_points_are_the_2014_planner_s(target):
    """findReleasePoint: 10 sling heights back along each 2014 angle, truncated like Java's (int)."""
    releases = TrajectoryPlanner(original=True).release_points(SLING, target)
    want = [(int(RX - 570 * math.cos(t)), int(RY + 570 * math.sin(t))) for t in spec_release(target)]
    assert [r.point(SLING) for r in releases] == want


@pytest.mark.parametrize("target", TARGETS)
def test_release_points_are_whole_pixel_drags_through_the_target(target):
    planner = TrajectoryPlanner()
    releases = planner.release_points(SLING, target)
    assert 1 <= len(releases) <= 2
    for r, theta in zip(releases, spec_release(target)):
        length = math.hypot(*r.drag)
        assert length == pytest.approx(10 * SLING.bbox[3], abs=1.5)  # original agents drag 10 sling heights
        assert r.angle == pytest.approx(math.atan2(r.drag[1], -r.drag[0]))
        assert abs(r.angle - theta) <= 0.03 + math.sqrt(2) / length  # near the 2014 angle
        assert abs(spec_y(r.angle, target[0]) - target[1]) < 1.0  # the 2014 model's path passes through


def test_ours_hit_where_the_2014_aim_misses():
    """(350, 410) is a target where the 2014 search's release angle crosses a breakpoint:
    its own path, through the 2014 tables, misses by 6.1 px; ours passes within 1 px.
    (575, 310) lies in a gap of the step tables: no release angle at all passes within
    2 px (the nearest path at x = 575 is at y = 316), so we give none."""
    theta = spec_release((350, 410))[0]
    assert abs(spec_y(theta, 350) - 410) > 6.0
    assert abs(spec_y(TrajectoryPlanner().low(SLING, (350, 410)).angle, 350) - 410) < 1.0
    near = min(abs(spec_y(t, 575) - 310) for t in np.arange(0.0, math.pi / 2, 0.0005))
    assert near > 2.0 and TrajectoryPlanner().release_points(SLING, (575, 310)) == []


def test_low_then_high_and_high_below_75_degrees():
    planner = TrajectoryPlanner()
    pairs = 0
    for target in TARGETS:
        rs = planner.release_points(SLING, target)
        if len(rs) == 2:
            pairs += 1
            low, high = rs
            assert low.angle < high.angle < HIGHEST
            assert planner.low(SLING, target) == low and planner.high(SLING, target) == high
    assert pairs >= 3  # most of these targets have both solutions


@pytest.mark.parametrize("target", [(830, 430), (800, 100), (2000, 400), (100, 300), (RX, 300)])
def test_out_of_reach_targets_give_nothing(target):
    assert TrajectoryPlanner().release_points(SLING, target) == []


def test_tap_time_formula():
    planner = TrajectoryPlanner()
    r = planner.low(SLING, (600, 420))
    phi = flight_angle(r.angle)
    ux = speed(phi) * math.cos(phi)
    for p in (0.0, 0.5, 0.65, 0.9):
        tap_x = int(SLING.bbox[0] + p * (600 - SLING.bbox[0]))  # spec: tap_x = sling.x + p (target.x - sling.x)
        want = int(((tap_x - RX + S * 0.4 * math.cos(phi)) / S) / ux * 815)
        assert planner.tap_time(SLING, r, (600, 420), p) == want
        assert planner.tap_time_at_x(SLING, r, tap_x) == want


def test_time_at_x_is_the_simulators_tap_clock():
    """Half a simulated second after the bird leaves the reference point, the tap clock
    reads 500 ms plus the pull-back, 0.4 * 815 / v ms (docs/vision.md section 6's tap formula)."""
    level = load(bundled_levels("tutorial")[0])
    world = World(level)
    sling = segment(screenshot(world)).sling
    planner = TrajectoryPlanner()
    r = planner.low(sling, (500, 300))
    world.launch(Shot(*r.shot(sling)))
    for _ in range(30):
        world.step()
    x, _ = world.camera.to_screen(*world.trajectory[-1])
    assert planner.time_at_x(sling, r, x) == pytest.approx(500.0 + 0.4 * 815 / r.speed, abs=1e-6)


def model_points(planner_factor, release, xs):
    return [(x, spec_y(release.angle, x, planner_factor)) for x in xs]


def test_refit_recovers_the_speed_factor():
    planner = TrajectoryPlanner()
    r = planner.low(SLING, (600, 420))
    for true in (0.95, 1.0, 1.03, 1.08):
        pts = model_points(true, r, range(140, 560, 10))
        assert planner.refit(SLING, r, pts).speed_factor == pytest.approx(true, abs=0.002)


def test_refit_ignores_bounces_and_clamps_to_10_percent():
    planner = TrajectoryPlanner()
    r = planner.low(SLING, (600, 420))
    pts = model_points(1.02, r, range(140, 500, 10)) + [(510, 300), (520, 320), (530, 250)]
    assert planner.refit(SLING, r, pts).speed_factor == pytest.approx(1.02, abs=0.003)
    assert planner.refit(SLING, r, model_points(1.5, r, range(140, 400, 10))).speed_factor == pytest.approx(1.005 * 1.1)
    assert planner.refit(SLING, r, model_points(0.6, r, range(140, 400, 10))).speed_factor == pytest.approx(1.005 * 0.9)
    assert planner.refit(SLING, r, pts[:2]) is planner


def block(x, y, w=30.0, h=10.0, kind=ABType.WOOD):
    return SceneObject(kind, Shape.RECT, (x, y), (w, h))


def test_first_hit_finds_the_first_object_on_the_path():
    planner = TrajectoryPlanner()
    r = planner.low(SLING, (600, 420))
    x1, x2 = 400.0, 520.0
    y1, y2 = planner.y_at(SLING, r, x1), planner.y_at(SLING, r, x2)
    on1, on2, below = block(x1, y1), block(x2, y2), block(x1, y1 + 30)
    pig = SceneObject(ABType.PIG, Shape.CIRCLE, (x2 + 40, planner.y_at(SLING, r, x2 + 40)), (20.0, 20.0), radius=10.0)
    scene = Scene(SLING, 440, objects=(below, on2, pig, on1))
    hit = planner.first_hit(scene, r, radius=0.0)
    assert hit.object is on1 and hit.point[0] == pytest.approx(x1 - 15, abs=1.0)
    assert planner.first_hit(Scene(SLING, 440, objects=(below, pig, on2)), r, radius=0.0).object is on2
    assert planner.first_hit(Scene(SLING, 440, objects=(pig,)), r, radius=0.0).object is pig
    assert planner.first_hit(Scene(SLING, 440, objects=(below,)), r, radius=0.0) is None


def test_first_hit_counts_the_birds_radius():
    planner = TrajectoryPlanner()
    r = planner.low(SLING, (600, 420))
    x = 400.0
    near = block(x, planner.y_at(SLING, r, x) + 5 + 8, w=4, h=16)  # top edge 5 px below the path
    scene = Scene(SLING, 440, objects=(near,))
    assert planner.first_hit(scene, r, radius=0.0) is None
    assert planner.first_hit(scene, r, radius=8.0).object is near


def test_first_hit_stops_at_the_ground():
    planner = TrajectoryPlanner()
    r = planner.low(SLING, (600, 420))
    beyond = block(700, 430)  # on the ground past the landing point
    assert planner.first_hit(Scene(SLING, 440, objects=(beyond,)), r, radius=0.0) is None


def test_simulated_impacts_hit_unobstructed_targets():
    """200 random unobstructed targets across the tutorial levels: the bird, shot with the
    planner's release from the Scene vision sees, passes within 3 px of the target (>= 95 %)."""
    rng = np.random.default_rng(5)
    planner = TrajectoryPlanner()
    levels = [load(p) for p in bundled_levels("tutorial")]
    scenes = [segment(screenshot(World(lvl))) for lvl in levels]
    errors = []
    while len(errors) < 200:
        k = int(rng.integers(len(levels)))
        scene = scenes[k]
        radius = scene.sling_bird.radius
        tx = rng.uniform(scene.sling.reference_point[0] + 40, 830)
        ty = rng.uniform(40, scene.ground - radius - 6)
        r = planner.low(scene.sling, (tx, ty)) if rng.random() < 0.5 else planner.high(scene.sling, (tx, ty))
        if r is None:
            continue
        hit = planner.first_hit(scene, r)
        if hit is not None and hit.point[0] <= tx + 3:
            continue  # obstructed
        world = World(levels[k])
        world.launch(Shot(*r.shot(scene.sling)))
        cam = world.camera
        while cam.to_screen(*world.trajectory[-1])[0] < tx and len(world.trajectory) < 2000:
            n = len(world.trajectory)
            world.step()
            if len(world.trajectory) == n:  # the bird has hit something: the path ends
                break
        pts = np.array([cam.to_screen(*p) for p in world.trajectory])
        i = int(np.searchsorted(pts[:, 0], tx))
        if 0 < i < len(pts):
            (x0, y0), (x1, y1) = pts[i - 1], pts[i]
            errors.append(abs(y0 + (y1 - y0) * (tx - x0) / (x1 - x0) - ty))
        else:
            errors.append(math.inf)
    errors = np.array(errors)
    assert (errors <= 3.0).mean() >= 0.95, f"{(errors <= 3).mean():.1%} within 3 px"


def test_refit_from_the_trajectory_dots_vision_sees():
    """After a real shot the screenshot shows the path's dots; refitting on them finds the
    simulator's speed factor (1.005) again, starting from a wrong one."""
    level = load(bundled_levels("tutorial")[0])
    world = World(level)
    sling = segment(screenshot(world)).sling
    wrong = TrajectoryPlanner(speed_factor=0.95)
    r = TrajectoryPlanner().low(sling, (450, 250))
    world.shoot(Shot(*r.shot(sling)))
    dots = segment(screenshot(world)).trajectory
    assert len(dots) >= 10
    assert wrong.refit(sling, wrong.release(sling, *r.drag), dots).speed_factor == pytest.approx(
        SPEED_FACTOR, abs=0.004
    )


def test_only_releases_the_server_accepts_are_shootable():
    """The 2014 server refuses a release point above y = 100 or right of x = 600 (docs/protocol.md,
    section 7): from the reference point (119, 389) a drag of dy < -289 px is refused."""
    planner = TrajectoryPlanner()
    assert shootable(SLING, planner.release(SLING, -480, 308))
    assert not shootable(SLING, planner.release(SLING, -480, -308))  # 389 - 308 = 81 < 100
    assert shootable(SLING, planner.release(SLING, -480, -289))  # 389 - 289 = 100
    assert not shootable(SLING, planner.release(SLING, 30, 100))  # pulls right
    below = (RX + 25, RY + 60)  # close and below the sling: its low release drags up, out of bounds
    releases = planner.release_points(SLING, below)
    assert releases and not shootable(SLING, releases[0])
    found = reachable_aim(planner, SLING, [below], [below])
    assert found is None or all(shootable(SLING, r) for r in found[1])


def test_remembered_release_points_are_the_computed_ones_in_a_list_of_their_own():
    planner, sling = TrajectoryPlanner(), SLING
    for target in [(600, 420), (600.0, 420.0), (450.5, 300.25), (900, 100)]:
        asked = planner.release_points(sling, target)
        assert asked == planner.computed_release_points(sling, target)
        asked.clear()  # the caller's list: what is remembered is untouched
        assert planner.release_points(sling, target) == planner.computed_release_points(sling, target)
    refit = dataclasses.replace(planner, speed_factor=1.05)  # another planner: its own answers
    assert refit.release_points(sling, (600, 420)) != planner.release_points(sling, (600, 420))
