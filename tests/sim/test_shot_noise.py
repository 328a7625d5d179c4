"""Shot noise: a Gaussian error on each launch's flight angle, from the world's seed."""

import math

import numpy as np
import pytest

from arena.sim.birds import Shot, World
from arena.sim.birds.world import DT
from tests.sim.test_flight import drag_at, open_level

SHOT_DEG = 30.0


def launch_angle(world, shot):
    """The flight angle (degrees) the bird leaves the sling with, undoing the half-step
    of gravity the launch takes off its vertical speed."""
    bird = world.launch(shot)
    vx, vy = bird.body.velocity
    return math.degrees(math.atan2(vy + world.camera.gravity * DT / 2, vx))


@pytest.fixture(scope="module")
def shot():
    dx, dy = drag_at(math.radians(SHOT_DEG), 80)
    return Shot(119, 389, round(dx), round(dy), 0, 0)


def test_no_noise_is_exact_and_the_same_for_every_seed(shot):
    level = open_level(21.0)
    assert len({launch_angle(World(level, seed=s), shot) for s in range(5)}) == 1


def test_the_error_is_gaussian_with_the_given_std(shot):
    """400 seeds at sigma = 0.5 degrees: the sample mean lies within 4 standard errors of
    the exact angle (0.1 degree) and the sample std within 4 of 0.5 (std error
    0.5 / sqrt(2 * 400) = 0.0177)."""
    level = open_level(21.0)
    exact = launch_angle(World(level), shot)
    errors = np.array([launch_angle(World(level, seed=s, shot_noise=0.5), shot) - exact for s in range(400)])
    assert abs(errors.mean()) < 4 * 0.5 / math.sqrt(400)
    assert errors.std(ddof=1) == pytest.approx(0.5, abs=4 * 0.5 / math.sqrt(800))
    again = [launch_angle(World(level, seed=s, shot_noise=0.5), shot) - exact for s in range(3)]
    assert list(errors[:3]) == again  # the seed decides


def test_a_negative_noise_is_refused():
    with pytest.raises(ValueError, match="shot_noise"):
        World(open_level(21.0), shot_noise=-1.0)
