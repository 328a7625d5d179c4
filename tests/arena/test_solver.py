"""The level solver: exact state restores, aiming on the planner's parabola, tap times,
star calibration, the search itself and its parallel evaluation."""

from __future__ import annotations

import dataclasses
import math

import pytest

from arena.birds.solver import (
    Budget,
    Evaluator,
    Flight,
    Outcome,
    Solution,
    aim,
    calibrated_stars,
    candidates,
    first_hit,
    replay,
    shot_at,
    solve,
    tap_times,
)
from arena.sim.birds import World, from_dict, load_bundled
from tests.sim import model


def level_doc(pigs, birds=("red",), blocks=(), **extra) -> dict:
    return {
        "version": 1,
        "world": {"width": 21, "height": 12, "ground": 1.0},
        "sling": {"x": 3.0, "y": 1.0},
        "birds": list(birds),
        "stars": [1],
        "pigs": list(pigs),
        "blocks": list(blocks),
        **extra,
    }


OPEN = from_dict(level_doc([{"size": "medium", "x": 13.0, "y": 1.35}], birds=("red", "red")))


def test_shot_at_presses_at_the_reference_point_far_past_full_stretch():
    world = World(OPEN)
    shot = shot_at(world, 45)
    assert (shot.fx, shot.fy) == world.camera.reference_point == (119, 389)
    assert shot.drag >= 0.4 * world.camera.scale  # full speed (launch.STRETCH)
    assert math.degrees(shot.release_angle) == pytest.approx(45, abs=0.1)


def test_aim_finds_a_low_and_a_high_parabola_through_the_target():
    world = World(OPEN)
    low, high = aim(world, (13.0, 1.35))
    assert 5 < low < 45 < high < 80
    drag = 10 * world.camera.sling_box[3]
    for deg in (low, high):
        f = Flight.of(world, math.radians(deg), drag)
        assert f.at(f.time_at(13.0))[1] == pytest.approx(1.35, abs=1e-6)
    assert aim(world, (40.0, 1.0)) == []  # out of reach


def test_the_parabola_is_what_the_bird_flies():
    world = World(OPEN)
    shot = shot_at(world, 30)
    result = world.snapshot().shoot(shot)
    f = Flight.of(world, shot.release_angle, shot.drag)
    for k, (px, py) in enumerate(result.trajectory[:40]):
        x, y = f.at(k * 1 / 60)
        assert world.camera.to_screen(x, y) == pytest.approx((px, py), abs=1e-6)


def test_first_hit_is_when_the_bird_reaches_the_pig():
    world = World(OPEN)
    shot = shot_at(world, aim(world, (13.0, 1.35))[0])
    t = first_hit(world, shot)
    f = Flight.of(world, shot.release_angle, shot.drag)
    # the bird (radius 0.22) touches the pig (radius 0.35) just before its centre would reach the pig's
    assert f.time_at(13.0 - 0.35 - 0.22) - 1 / 60 <= t <= f.time_at(13.0)


def test_tap_times_by_bird():
    def taps(bird):
        """The tap times, and the first hit on the wire's tap clock (ms after release: the
        flight time plus the pull-back 0.4 * 815 / v of the tap formula (docs/vision.md, section 6))."""
        world = World(from_dict(level_doc([{"size": "medium", "x": 13.0, "y": 1.35}], birds=(bird,))))
        deg = aim(world, (13.0, 1.35))[0]
        shot = shot_at(world, deg)
        return tap_times(world, shot), first_hit(world, shot) * 1000 + model.pullback_ms(
            math.degrees(shot.release_angle)
        )

    assert taps("red")[0] == [0]
    (blue, hit) = taps("blue")
    assert blue[0] == round(hit - 300) and all(t < hit for t in blue)  # split before the impact
    black, hit = taps("black")
    assert black[0] == round(hit + 50) and 0 in black  # just after the impact, or the fuse
    white, hit = taps("white")
    assert white[0] < hit  # the egg drops above the pig, before the bird reaches it


def test_candidates_are_distinct_on_the_wire_and_cover_both_trajectories():
    world = World(OPEN)
    shots = [s for s, _ in candidates(world)]
    assert len({(s.dx, s.dy) for s in shots}) == len(shots) >= 50
    degs = [math.degrees(s.release_angle) for s in shots]
    assert min(degs) < 5 and max(degs) > 75


def test_calibrated_stars():
    # tutorial 01: 2 pigs, best 31370 -> 10000, 24000 (75 %), 28000 (90 %)
    assert calibrated_stars(2, 31370) == (10000, 24000, 28000)
    # a low best: 3 pigs, best 17000 -> 15000, 13000 raised to 16000, 15000 raised to 17000
    assert calibrated_stars(3, 17000) == (15000, 16000, 17000)


def test_solve_wins_an_open_pig_with_one_bird_and_the_record_replays():
    solution = solve(OPEN)
    assert solution.won and len(solution.shots) == 1
    assert solution.score >= 5000 + 10000  # the pig and the unused bird
    assert replay(OPEN, solution).score == solution.score
    again = Solution.from_record(solution.record())
    assert again.shots == solution.shots and again.score == solution.score


def test_solve_reports_an_unwinnable_level_within_its_budget():
    # a pig beyond any bird's reach (about 13.5 units from the sling)
    far = from_dict(level_doc([{"size": "small", "x": 20.3, "y": 1.25}], birds=("red",)))
    solution = solve(far, budget=Budget(beams=(1, 2), max_shots=200))
    assert not solution.won and solution.evaluations <= 200 + 80


def test_parallel_evaluation_matches_serial():
    level = load_bundled("tutorial", "06-tnt")
    world = World(level)
    jobs = [((), shot_at(world, deg)) for deg in (10, 20, 30, 40, 50, 60, 70)]
    serial = Evaluator(level).run(jobs)
    with Evaluator(level, workers=2) as ev:
        assert ev.run(jobs) == serial


def test_the_greedy_pass_wins_the_first_tutorial_level_and_replays():
    level = load_bundled("tutorial", "01-first-shot")
    solution = solve(level, 0, Budget(beams=(1,)))
    assert solution.won and replay(level, solution) == Outcome(solution.score, 0, "WON")


@pytest.mark.slow
@pytest.mark.parametrize("pack, name", [("episode-1", "20-stone-keep"), ("episode-2", "12-keep")])
def test_stone_bunkers_need_the_black_bird(pack, name):
    # with its own birds the level is won; with red birds only, the whole budget cannot win it
    level = load_bundled(pack, name)
    assert "black" in level.birds and solve(level).won
    assert not solve(dataclasses.replace(level, birds=("red",) * len(level.birds))).won


@pytest.mark.slow
def test_the_black_bird_opens_the_stone_cold_bunker_in_one_shot():
    # the bunker's roof rests loose on two stone posts: no red bird breaks the stone (90 hit
    # points and more, docs/level-format.md, section 5), but one can shove the roof off the
    # posts and a later one hit the pig beneath; the black bird's blast (x 4 on stone) wins
    # at once, with two birds to spare, where two red birds cannot win
    level = load_bundled("episode-1", "05-stone-cold")
    own = solve(level)
    assert own.won and len(own.shots) == 1 and own.score >= 2 * 5000 + 2 * 10000
    assert not solve(dataclasses.replace(level, birds=("red", "red"))).won
