"""The 2014 planner's full-speed envelope (docs/vision.md, section 6), with numbers worked by hand.

The world is 21 x 12 units with the sling at (3, 1): 40 px per unit, screen
``px = 40 x``, ``py = 480 - 40 y``; the sling box gives ``s = 69`` and the reference
point (119, 389) (``sim/birds/camera.py``). The planner's speed is
``v = 1.005 * 2.79 = 2.80395``: ``v^2 = 7.86213560``, ``v^4 = 61.81317623``.
"""

import pytest

from arena.sim.birds.camera import Camera
from arena.sim.birds.level import Level, Pig, Sling, World
from arena.sim.birds.reach import ENVELOPE_SPEED, discriminant, pig_reach, unreachable_pigs

CAMERA = Camera.fit(World(21.0, 12.0, 1.0), Sling(3.0, 1.0))


def level(*pigs: Pig) -> Level:
    return Level("reach", World(21.0, 12.0, 1.0), Sling(3.0, 1.0), ("red",), (1,), pigs=pigs)


def test_the_planner_speed_and_the_camera_the_numbers_assume():
    assert ENVELOPE_SPEED == pytest.approx(2.80395, abs=1e-12)
    assert (CAMERA.scale, CAMERA.reference_point, CAMERA.ppu) == (69, (119, 389), 40.0)


def test_a_pig_inside_the_envelope():
    # centre (9.95, 2.775) = (398, 369) px: x_n = 279/69, y_n = 20/69
    # v^4 - (x_n^2 + 2 y_n v^2) = 61.81318 - 16.34972 - 4.55776 = 40.90570
    r = pig_reach(0, Pig("small", 9.95, 2.775), CAMERA)
    assert r.screen == pytest.approx((398, 369))
    assert (r.x_n, r.y_n) == pytest.approx((4.0434783, 0.2898551))
    assert r.discriminant == pytest.approx(40.90570, abs=1e-5) and r.reachable


def test_a_pig_outside_the_envelope():
    # centre (16.5, 3.9) = (660, 324) px, the old tutorial/07 pig: x_n = 541/69, y_n = 65/69
    # 61.81318 - 61.47469 - 14.81272 = -14.47423
    r = pig_reach(3, Pig("small", 16.5, 3.9), CAMERA)
    assert (r.x_n, r.y_n) == pytest.approx((7.8405797, 0.9420290))
    assert r.discriminant == pytest.approx(-14.47423, abs=1e-5) and not r.reachable
    text = r.describe()
    for part in ("pigs[3] (small)", "(16.5, 3.9)", "(660, 324) px", "x_n 7.8406", "y_n 0.9420", "-14.4742"):
        assert part in text


def test_the_range_at_sling_height_is_v_squared():
    # at y_n = 0 the envelope reaches x_n = v^2 = 7.8621, i.e. 119 + 69 * 7.8621 = 661.5 px
    assert discriminant(ENVELOPE_SPEED**2, 0.0) == pytest.approx(0.0, abs=1e-12)
    near, far = pig_reach(0, Pig("small", 16.5, 2.275), CAMERA), pig_reach(1, Pig("small", 16.6, 2.275), CAMERA)
    assert near.y_n == far.y_n == 0.0
    assert near.discriminant == pytest.approx(61.81318 - (541 / 69) ** 2, abs=1e-5) and near.reachable  # 0.33848
    assert far.discriminant == pytest.approx(61.81318 - (545 / 69) ** 2, abs=1e-5) and not far.reachable  # -0.57466


def test_a_pig_at_or_behind_the_sling_has_no_forward_shot():
    # (2.0, 1.25) = (80, 430) px: x_n = -39/69 < 0 although the discriminant is positive (70.837)
    r = pig_reach(0, Pig("small", 2.0, 1.25), CAMERA)
    assert r.x_n == pytest.approx(-39 / 69) and r.discriminant == pytest.approx(70.83711, abs=1e-5)
    assert not r.reachable
    assert "behind the sling" in r.describe()


def test_unreachable_pigs_lists_only_those_out_of_reach_in_level_order():
    out = unreachable_pigs(level(Pig("small", 16.5, 3.9), Pig("small", 9.95, 2.775), Pig("medium", 2.0, 1.35)))
    assert [r.index for r in out] == [0, 2]
    assert unreachable_pigs(level(Pig("small", 9.95, 2.775))) == []
