"""Every domain against steps computed by hand from the constants of docs/rl.md, section 3."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from arena.rl.core import run_episode, uniform_policy
from arena.rl.domains import (
    GYMNASIUM,
    THESIS,
    BoyanChain,
    InvertedPendulum,
    MountainCar,
    PendulumConfig,
    PuddleConfig,
    PuddleWorld,
    angular_acceleration,
    spike_features,
)

NOISELESS_CAR = dataclasses.replace(THESIS, action_noise=0.0)


def test_mountain_car_step_by_hand():
    car = MountainCar(GYMNASIUM)
    car.reset(state=(-0.5, 0.0))
    step = car.step(2)
    u = 0.001 - 0.0025 * 0.0707372016677029  # cos(-1.5) = 0.0707372...
    assert step.state == pytest.approx([-0.5 + u, u], abs=1e-12)
    assert (step.reward, step.terminated, step.truncated) == (-1.0, False, False)


def test_mountain_car_velocity_clip_goal_and_left_wall():
    car = MountainCar(NOISELESS_CAR)
    car.reset(state=(0.4, 0.07))
    assert car.step(2).state == pytest.approx([0.47, 0.07])  # 0.07 + 0.001 - 0.0025 cos(1.2) > 0.07
    car.reset(state=(0.45, 0.06))
    step = car.step(2)  # u = 0.061 - 0.0025 cos(1.35) = 0.0604524; p = 0.5104524 clipped to 0.5
    assert step.state == pytest.approx([0.5, 0.0604524], abs=1e-7)
    assert step.terminated and step.reward == 0.0  # thesis: 0 at the goal
    car.reset(state=(-1.19, -0.05))
    assert car.step(0).state.tolist() == [-1.2, 0.0]  # the car stops at the left wall


def test_mountain_car_thesis_noise_start_and_cap():
    car = MountainCar(THESIS)
    car.reset(seed=3)
    effective = []
    for _ in range(2000):
        car.reset(state=(-0.5, 0.0))
        u = car.step(1).state[1]
        effective.append((u + 0.0025 * math.cos(-1.5)) / 0.001)  # the throttle a + noise
    assert -0.2 <= min(effective) < -0.19 and 0.19 < max(effective) <= 0.2
    starts = np.array([car.reset() for _ in range(2000)])
    assert starts[:, 0].min() < -1.15 and starts[:, 0].max() > 0.45
    assert starts[:, 1].min() < -0.065 and starts[:, 1].max() > 0.065
    result = run_episode(MountainCar(THESIS), lambda s: 1, seed=0, start=(-0.5, 0.0))
    assert result.steps == 1000 and not result.terminated and result.total_reward == -1000


def test_mountain_car_gymnasium_start_and_cap():
    car = MountainCar(GYMNASIUM)
    starts = np.array([car.reset(seed=i) for i in range(200)])
    assert np.all((starts[:, 0] >= -0.6) & (starts[:, 0] <= -0.4)) and np.all(starts[:, 1] == 0)
    assert run_episode(car, lambda s: 1, seed=0).steps == 200


def test_pendulum_acceleration_by_hand():
    assert angular_acceleration(0.1, 0.0, 0.0) == pytest.approx(1.7234995076, rel=1e-9)
    assert angular_acceleration(0.3, 1.0, 0.0) == pytest.approx(4.9841266427, rel=1e-9)
    assert angular_acceleration(0.0, 0.0, 50.0) == pytest.approx(-5.0 / (2 / 3 - 0.1), rel=1e-12)


def test_pendulum_step_matches_an_ode_solver():
    config = dataclasses.replace(PendulumConfig(), force_noise=0.0)
    pendulum = InvertedPendulum(config)
    pendulum.reset(state=(0.2, -0.3))
    step = pendulum.step(2)
    ref = solve_ivp(
        lambda t, y: [y[1], angular_acceleration(y[0], y[1], 50.0)], (0, 0.1), [0.2, -0.3], rtol=1e-11, atol=1e-12
    ).y[:, -1]
    assert step.state == pytest.approx(ref, abs=1e-6)  # RK4, h = 0.01: error O(h^4)
    assert (step.reward, step.terminated) == (0.0, False)


def test_pendulum_falls_with_reward_minus_one_and_caps_at_3000():
    pendulum = InvertedPendulum()
    result = run_episode(pendulum, lambda s: 1, seed=0, start=(1.5, 1.0))
    assert result.terminated and result.total_reward == -1.0 and abs(pendulum.state[0]) >= math.pi / 2
    still = InvertedPendulum(dataclasses.replace(PendulumConfig(), force_noise=0.0))
    result = run_episode(still, lambda s: 1, start=(0.0, 0.0))  # the equilibrium stays put
    assert result.steps == 3000 and not result.terminated and result.total_reward == 0.0
    starts = np.array([pendulum.reset(seed=i) for i in range(100)])
    assert np.abs(starts).max() <= 0.1


@pytest.mark.parametrize("n", [13, 98])
def test_boyan_chain_values_are_minus_two_s(n):
    chain = BoyanChain(n)
    assert chain.true_values() == pytest.approx(-2.0 * np.arange(n), abs=1e-9)
    assert chain.true_values()[-1] == -2 * (n - 1)


def test_boyan_chain_steps_and_thesis_wording():
    chain = BoyanChain(13)
    assert chain.reset() == 12
    assert chain.step(1)[:3] == (10, -3.0, False)
    chain.reset(state=2)
    assert chain.step(0)[:3] == (1, -3.0, False)
    assert chain.step(1)[:3] == (0, -2.0, True)
    thesis = BoyanChain(13, thesis=True)
    thesis.reset(state=2)
    assert thesis.step(1)[:3] == (1, -2.0, False) and thesis.step(0)[:3] == (0, 0.0, True)
    expected = np.array([0.0, 0.0] + [-2.0 * s + 2 for s in range(2, 13)])
    assert thesis.true_values() == pytest.approx(expected)


def test_spike_features_represent_the_values_exactly():
    phi = spike_features(13, 4)
    assert phi[[12, 8, 4, 0]] == pytest.approx(np.eye(4))
    assert phi @ np.array([-24.0, -16.0, -8.0, 0.0]) == pytest.approx(-2.0 * np.arange(13))


def test_puddle_world_steps_by_hand():
    world = PuddleWorld(dataclasses.replace(PuddleConfig(), noise=0.0))
    world.reset(state=(0.2, 0.2))
    step = world.step(2)  # right, far from the puddles
    assert step.state == pytest.approx([0.25, 0.2]) and step.reward == -1.0
    world.reset(state=(0.5, 0.5))
    step = world.step(0)  # up to (0.5, 0.55): 0.05 from the vertical puddle's axis
    assert step.state == pytest.approx([0.5, 0.55]) and step.reward == pytest.approx(-1.0 - 400 * 0.05)
    world.reset(state=(0.45, 0.7))
    assert world.step(0).reward == pytest.approx(-81.0)  # (0.45, 0.75) lies on both segments
    world.reset(state=(0.0, 0.5))
    assert world.step(3).state == pytest.approx([0.0, 0.5])  # clipped at the wall
    world.reset(state=(0.95, 0.9))
    step = world.step(0)
    assert step.terminated and step.state.sum() == pytest.approx(1.9)


def test_puddle_world_noise_and_starts():
    world = PuddleWorld()
    world.reset(seed=1)
    moves = []
    for _ in range(2000):
        world.reset(state=(0.5, 0.2))
        moves.append(world.step(2).state - [0.5, 0.2])
    moves = np.array(moves)
    assert moves[:, 0].mean() == pytest.approx(0.05, abs=1e-3)
    assert moves.std(axis=0) == pytest.approx([0.01, 0.01], rel=0.1)
    starts = np.array([world.reset() for _ in range(500)])
    assert np.all(starts.sum(axis=1) < 1.9) and starts.min() >= 0 and starts.max() <= 1


def test_seeded_episodes_repeat():
    for make in (lambda: MountainCar(THESIS), InvertedPendulum, PuddleWorld):
        a = run_episode(make(), uniform_policy(make().n_actions, seed=5), seed=11)
        b = run_episode(make(), uniform_policy(make().n_actions, seed=5), seed=11)
        assert a == b
