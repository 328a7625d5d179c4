"""The bird flies the 2014 planner's parabola until its first collision (docs/vision.md, section 6).

Expected paths come from ``tests.sim.model``, the 2014 step tables written out from
docs/vision.md, section 6, never from the simulator's or the planner's code.
"""

import math

import numpy as np
import pytest

from arena.sim.birds import Shot, World, from_dict, to_dict
from arena.sim.birds.camera import Camera
from arena.sim.birds.world import DT
from tests.sim.model import L, flight_angle, parabola_rad, speed


def open_level(width):
    """A level with nothing in the air: one pig far right on the ground."""
    height = width * 480 / 840
    return from_dict(
        {
            "format": "arena-birds-level",
            "version": 1,
            "name": "open",
            "world": {"width": width, "height": height, "ground": 1.0},
            "sling": {"x": 0.15 * width, "y": 1.0},
            "birds": ["red"],
            "stars": [5000],
            "pigs": [{"size": "small", "x": width - 0.5, "y": 1.25}],
        }
    )


def drag_at(theta, length):
    """A drag (dx, dy) of this length whose release angle atan2(dy, -dx) is theta exactly
    where a nudge of the last bit of dy gets there (it always does for our angles)."""
    dx, dy = -length * math.cos(theta), length * math.sin(theta)
    for _ in range(8):
        got = math.atan2(dy, -dx)
        if got == theta:
            break
        dy = math.nextafter(dy, math.inf if got < theta else -math.inf)
    return dx, dy


def deviation(world, shot, scale, ref):
    """Largest vertical distance (px) between the simulated path, up to its first contact,
    and the 2014 parabola for the shot's release angle and stretch; and the path length."""
    a, b = parabola_rad(shot.release_angle, shot.drag / (0.4 * scale))
    world.launch(shot)
    for _ in range(round(6 / DT)):
        n = len(world.trajectory)
        world.step()
        if len(world.trajectory) == n:  # the bird has touched something: the path ends
            break
    cam = world.camera
    pts = np.array([cam.to_screen(*p) for p in world.trajectory])
    xn, yn = (pts[:, 0] - ref[0]) / scale, -(pts[:, 1] - ref[1]) / scale
    return float(np.abs(yn - (a * xn**2 + b * xn)).max() * scale), len(pts)


BREAKS = [t for b in L for t in (b, math.nextafter(b, 0), math.nextafter(b, 2), b - 1e-4, b + 1e-4)]
SWEEP = [math.radians(2 + 0.25 * k) for k in range(313)]  # 2..80 degrees


@pytest.mark.parametrize("half", [False, True], ids=["full-drag", "half-drag"])
def test_path_lies_within_1px_of_the_2014_parabola(half):
    level = open_level(21.0)
    cam = Camera.of(level)
    x, y, w, h = cam.sling_box  # docs/vision.md section 5: scale and reference point of the reported box
    s, ref = w + h, (int(x + 0.5 * w), int(y + 0.65 * w))
    assert cam.scale == s and cam.reference_point == ref
    length = 0.2 * s if half else 10 * h  # original agents drag far past full stretch
    worst = 0.0
    for theta in SWEEP + BREAKS + [0.05, 0.1, 0.1299, 1.1971, 1.25, 1.35]:
        shot = Shot(ref[0], ref[1], *drag_at(theta, length))
        if theta in L:
            assert shot.release_angle == theta  # exactly on the breakpoint
        dev, n = deviation(World(level), shot, s, ref)
        assert n >= 5
        worst = max(worst, dev)
    assert worst <= 1.0, f"path leaves the 2014 parabola by {worst:.3f} px"


def test_the_tables_are_steps_on_the_simulated_path():
    """Just below and just above a breakpoint the paths differ by the jump in the tables:
    at L[6] = 0.657 the correction goes from 0.054 to 0.050, so the flight angles differ
    by 0.004 rad (and the speed by V[5] -> V[6] at the flight angle's own breakpoints)."""
    assert flight_angle(math.nextafter(0.657, 0)) == pytest.approx(0.657 - 0.054)
    assert flight_angle(math.nextafter(0.657, 1)) == pytest.approx(0.657 - 0.050)
    assert flight_angle(0.657) == pytest.approx(0.657 - 0.025)
    level = open_level(21.0)
    cam = Camera.of(level)
    slopes = []
    for theta in (math.nextafter(0.657, 0), math.nextafter(0.657, 1)):
        world = World(level)
        v = world.launch(Shot(*cam.reference_point, *drag_at(theta, 10 * cam.sling_box[3]))).body.velocity
        slopes.append(math.atan2(v.y + cam.gravity * DT / 2, v.x))  # launched g dt / 2 low (World.launch)
    assert slopes[1] - slopes[0] == pytest.approx(0.004, abs=1e-9)


def test_flight_time_is_815_ms_per_normalised_unit():
    level = open_level(21.0)
    cam = Camera.of(level)
    world = World(level)
    s, ref = cam.scale, cam.reference_point
    theta = math.radians(45)
    world.launch(Shot(ref[0], ref[1], -10 * s * math.cos(theta), 10 * s * math.sin(theta)))
    ux = speed(flight_angle(theta)) * math.cos(flight_angle(theta))
    for _ in range(round(1 / DT)):  # one simulated second
        world.step()
    px, _ = cam.to_screen(*world.trajectory[-1])
    assert ((px - ref[0]) / s) / ux * 815 == pytest.approx(1000, abs=1.0)


@pytest.mark.parametrize("release_deg", [20.0, 38.0, 55.0])
def test_a_2014_tap_fires_where_its_planner_meant(release_deg):
    """The 2014 tap formula t = ((tap_x - ref.x + 0.4 s cos phi) / s) / ux * 815 (docs/vision.md,
    section 6): a blue bird tapped at that time splits with the bird at tap_x, to within
    one step of flight."""
    level = from_dict({**to_dict(open_level(21.0)), "birds": ["blue"]})
    cam = Camera.of(level)
    s, ref, h = cam.scale, cam.reference_point, cam.sling_box[3]
    theta = math.radians(release_deg)
    phi = flight_angle(theta)
    ux = speed(phi) * math.cos(phi)
    step_px = s * ux * DT / 0.815
    for tap_x in (ref[0] + 150, ref[0] + 300):
        t2 = int(((tap_x - ref[0] + s * 0.4 * math.cos(phi)) / s) / ux * 815)
        world = World(level)
        bird = world.launch(Shot(ref[0], ref[1], *drag_at(theta, 10 * h), 0, t2))
        x_before = cam.to_screen(*bird.body.position)[0]
        while sum(e.kind == "bird" for e in world.entities.values()) == 1:
            x_before = cam.to_screen(*bird.body.position)[0]
            world.step()
        assert x_before - 1 <= tap_x <= x_before + step_px + 1
