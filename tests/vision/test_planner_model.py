"""The 2014 planner's step tables (docs/vision.md, section 6), value by value.

Every expected number is read off the table of docs/vision.md by hand: L (breakpoints, rad),
C (corrections, rad), V (speeds) and the scale factor 1.005.
"""

import math

import pytest

from arena.vision import planner_model as m

below, above = (lambda b: math.nextafter(b, 0)), (lambda b: math.nextafter(b, 2))


@pytest.mark.parametrize(
    "theta, correction",
    [
        (0.05, 0.025),
        (0.1299, 0.025),  # below L[0] = 0.130: C[12]
        (0.130, 0.025),
        (above(0.130), 0.052),  # on L[0]: C[12]; just above: C[0]
        (0.2, 0.052),
        (below(0.215), 0.052),
        (0.215, 0.025),
        (above(0.215), 0.057),
        (0.5, 0.056),  # 0.476 < 0.5 < 0.567: C[4]
        (below(0.657), 0.054),
        (0.657, 0.025),
        (above(0.657), 0.050),
        (below(1.197), 0.029),
        (1.197, 0.025),
        (above(1.197), 0.025),
        (1.4, 0.025),  # at and beyond L[12]: C[12]
    ],
)
def test_release_to_flight_and_back_step_by_the_same_search(theta, correction):
    assert m.flight_angle(theta) == pytest.approx(theta - correction, abs=1e-15)
    assert m.release_angle(theta) == pytest.approx(theta + correction, abs=1e-15)


@pytest.mark.parametrize(
    "phi, v",
    [
        (0.0, 2.900),
        (0.1299, 2.900),
        (0.130, 2.900),
        (below(0.215), 2.900),  # V[0] up to L[1]
        (0.215, 2.880),
        (0.3, 2.866),
        (0.4, 2.838),
        (below(0.657), 2.800),
        (0.657, 2.790),
        (0.74, 2.790),
        (0.741, 2.773),
        (1.0, 2.745),
        (below(1.197), 2.735),
        (1.197, 2.730),
        (1.5, 2.730),
    ],
)
def test_speed_is_looked_up_by_the_flight_angle(phi, v):
    assert m.speed(phi) == pytest.approx(v * 1.005, abs=1e-12)
    assert m.speed(phi, factor=1.0) == pytest.approx(v, abs=1e-12)


def test_tables_vectorise_like_scalars():
    import numpy as np

    edges = np.array(m.BREAKPOINTS)  # every breakpoint and the floats either side of it
    thetas = np.concatenate([[0.05, 0.5, 1.2, 1.5], edges, np.nextafter(edges, 0), np.nextafter(edges, 2)])
    assert list(m.flight_angle(thetas)) == [m.flight_angle(float(t)) for t in thetas]
    assert list(m.release_angle(thetas)) == [m.release_angle(float(t)) for t in thetas]
    assert list(m.speed(thetas)) == [m.speed(float(t)) for t in thetas]
    assert list(m.speed(thetas, 0.93)) == [m.speed(float(t), 0.93) for t in thetas]


def test_launch_speed_scales_with_a_short_drag():
    # release 0.5 rad: flight 0.444 (C[4]), speed V[3] = 2.838 (0.381 <= 0.444 < 0.476)
    s = 69
    assert m.launch_speed(0.5, drag=570, scale=s) == pytest.approx(2.838 * 1.005)
    assert m.launch_speed(0.5, drag=0.2 * s, scale=s) == pytest.approx(2.838 * 1.005 / 2)


def test_envelope_at_full_speed():
    v2 = (1.005 * 2.79) ** 2
    assert m.discriminant(3.0, 1.0) == pytest.approx(v2 * v2 - (9 + 2 * v2))
    assert m.reachable(3.0, 1.0)
    assert not m.reachable(8.0, 1.0)  # beyond the flat range v^2 = 7.862
    assert not m.reachable(-1.0, 0.0)  # behind the reference point
    assert m.reachable(v2 - 1e-9, 0.0) and not m.reachable(v2 + 1e-6, 0.0)  # range v^2 on the flat


def test_launch_angles_low_then_high_and_none_out_of_reach():
    """The search itself is pinned step by step in tests/bots/test_planner.py."""
    for x, y in [(5.0, 1.0), (6.5, -1.0), (7.0, 0.0)]:
        low, high = m.launch_angles(x, y)
        assert low < high < math.radians(75)
    for x, y in [(3.0, -0.5), (2.0, 2.0), (0.5, -2.0)]:  # the high solution is 75 degrees or more
        assert len(m.launch_angles(x, y)) == 1
    assert m.launch_angles(9.0, 0.0) == [] and m.launch_angles(0.0, 1.0) == []


def test_release_point_truncates_like_java():
    # ref (119, 389), sling height 57: 570 px back along 0.7 rad
    assert m.release_point((119, 389), 57, 0.7) == (int(119 - 570 * math.cos(0.7)), int(389 + 570 * math.sin(0.7)))
    assert m.release_point((119, 389), 57, 0.7) == (-316, 756)  # -316.96 truncates towards zero
