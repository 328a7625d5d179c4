"""The bird flies the AIBIRDS planner's parabola until its first collision (spec section 3)."""

import math

import pytest

from sim.birds import Shot, World, from_dict
from sim.birds.camera import Camera
from sim.birds.world import DT
from tests.sim.model import CORRECTION, SPEED, interp

def open_level(width):
    """A level with nothing in the air: one pig far right on the ground."""
    height = width * 480 / 840
    return from_dict({"format": "arena-birds-level", "version": 1, "name": "open",
                      "world": {"width": width, "height": height, "ground": 1.0},
                      "sling": {"x": 0.15 * width, "y": 1.0}, "birds": ["red"], "stars": [5000],
                      "pigs": [{"size": "small", "x": width - 0.5, "y": 1.25}]})


@pytest.mark.parametrize("width", [16.0, 21.0, 30.0])
@pytest.mark.parametrize("stretch", [1.0, 0.6])
@pytest.mark.parametrize("release_deg", [10, 22.5, 35, 47, 60, 70])
def test_path_lies_on_the_planner_parabola(width, stretch, release_deg):
    level = open_level(width)
    cam = Camera.of(level)
    # sling box and reference point, spec section 2, from the drawn box and the contract's enlargement
    x, y, w, h = cam.sling_box
    s = w + h
    ref = (int(x + 0.5 * w), int(y + 0.65 * w))  # the planner returns a java.awt.Point
    assert cam.scale == s and cam.reference_point == ref
    drag = 0.4 * s * stretch if stretch < 1 else 10 * h  # original agents drag far past full stretch
    theta = math.radians(release_deg)
    dx, dy = -drag * math.cos(theta), drag * math.sin(theta)
    result = World(level).shoot(Shot(ref[0], ref[1], dx, dy))
    phi = theta - interp(release_deg, CORRECTION)
    v = interp(release_deg, SPEED) * 1.005 * min(1.0, drag / (0.4 * s))
    ux, uy = v * math.cos(phi), v * math.sin(phi)
    a, b = -0.5 / ux**2, uy / ux
    points = result.trajectory
    assert len(points) > 30
    worst = 0.0
    for px, py in points:
        xn, yn = (px - ref[0]) / s, -(py - ref[1]) / s
        worst = max(worst, abs(yn - (a * xn**2 + b * xn)) * s)
    assert worst <= 2.0, f"path leaves the parabola by {worst:.2f} px"


def test_flight_time_is_815_ms_per_normalised_unit():
    level = open_level(21.0)
    cam = Camera.of(level)
    world = World(level)
    s, ref = cam.scale, cam.reference_point
    theta = math.radians(45)
    world.launch(Shot(ref[0], ref[1], -10 * s * math.cos(theta), 10 * s * math.sin(theta)))
    phi = theta - interp(45, CORRECTION)
    ux = interp(45, SPEED) * 1.005 * math.cos(phi)
    for _ in range(round(1 / DT)):  # one simulated second
        world.step()
    px, _ = cam.to_screen(*world.trajectory[-1])
    assert ((px - ref[0]) / s) / ux * 815 == pytest.approx(1000, abs=1.0)
