"""Batched dynamics (step_batch), evaluate_batch and the batched LSPI greedy policy."""

import math
from dataclasses import replace

import numpy as np
import pytest

from arena.rl.core import batched, evaluate_batch, run_episode
from arena.rl.domains import GYMNASIUM, THESIS, InvertedPendulum, MountainCar, PendulumConfig, angular_acceleration
from arena.rl.features import RBFGrid, StateAction, pendulum_features
from arena.rl.lstd import greedy_policy


class FixedDraw:
    """A stand-in generator whose uniform draw is a given number: injects the scalar step's noise."""

    def __init__(self, value: float):
        self.value = value

    def uniform(self, low, high):
        assert low <= self.value <= high
        return self.value


def scalar_steps(env, states, actions, noise):
    out = []
    for s, a, e in zip(states, actions, noise):
        env.reset(state=s)
        env.rng = FixedDraw(e)
        step = env.step(int(a))
        out.append((*step.state, step.reward, step.terminated))
    return np.array(out, dtype=float)


@pytest.mark.parametrize(
    "make, box, width",
    [
        (InvertedPendulum, ([-1.5, -3.0], [1.5, 3.0]), 10.0),
        (lambda: MountainCar(THESIS), ([-1.2, -0.07], [0.5, 0.07]), 0.2),
        (lambda: MountainCar(GYMNASIUM), ([-1.2, -0.07], [0.6, 0.07]), 0.0),
    ],
)
def test_batched_step_equals_scalar_step_for_the_same_noise(make, box, width):
    env, rng = make(), np.random.default_rng(0)
    n = 300
    states = rng.uniform(*box, size=(n, 2))
    states[:20, 0] = -1.2  # at the left wall, moving left (the car stops there)
    states[:20, 1] = -0.05
    actions = rng.integers(3, size=n)
    noise = rng.uniform(-width, width, size=n)
    expected = scalar_steps(env, states, actions, noise)
    next_states, rewards, terminated = env.step_batch(states, actions, None, noise=noise)
    np.testing.assert_allclose(next_states, expected[:, :2], rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(rewards, expected[:, 2])
    np.testing.assert_array_equal(terminated, expected[:, 3].astype(bool))
    assert terminated.any() and not terminated.all()


def test_batched_step_draws_its_noise_from_the_generator_within_the_bounds():
    # with noise from rng the result is the one for noise rng.uniform(-w, w, N), which lies between
    # the results for the bounds -w and +w: near upright theta_dot' decreases with the force u
    env = InvertedPendulum()
    states = np.random.default_rng(1).uniform(-0.3, 0.3, size=(2000, 2))
    actions = np.random.default_rng(2).integers(3, size=2000)
    drawn, _, _ = env.step_batch(states, actions, np.random.default_rng(7))
    same, _, _ = env.step_batch(states, actions, None, noise=np.random.default_rng(7).uniform(-10, 10, 2000))
    np.testing.assert_array_equal(drawn, same)
    low, _, _ = env.step_batch(states, actions, None, noise=np.full(2000, 10.0))
    high, _, _ = env.step_batch(states, actions, None, noise=np.full(2000, -10.0))
    assert np.all(low[:, 1] <= drawn[:, 1]) and np.all(drawn[:, 1] <= high[:, 1])

    # mountain car: away from the clips u' = u + 0.001 (a + noise) - 0.0025 cos(3 p), so the noise is readable
    car = MountainCar(THESIS)
    states = np.column_stack([np.full(20000, -0.5), np.zeros(20000)])
    actions = np.ones(20000, dtype=int)
    nxt, _, _ = car.step_batch(states, actions, np.random.default_rng(3))
    noise = (nxt[:, 1] + 0.0025 * math.cos(-1.5)) / 0.001
    assert noise.min() >= -0.2 - 1e-9 and noise.max() <= 0.2 + 1e-9
    assert noise.min() < -0.199 and noise.max() > 0.199 and abs(noise.mean()) < 0.005
    assert abs(noise.var() - 0.4**2 / 12) < 1e-3  # the variance of U[-0.2, 0.2]


def test_batched_dynamics_closed_forms():
    c = PendulumConfig()
    u = np.array([-50.0, 0.0, 50.0])
    # at theta = theta_dot = 0: theta_ddot = -alpha u / (4 l / 3 - alpha m l), alpha = 1/10
    np.testing.assert_allclose(angular_acceleration(np.zeros(3), np.zeros(3), u, c, np), -0.1 * u / (2 / 3 - 0.1))
    # upright and at rest without force: the equilibrium, exactly
    nxt, rewards, fallen = InvertedPendulum(replace(c, force_noise=0.0)).step_batch(np.zeros((1, 2)), [1], None)
    assert nxt.tolist() == [[0.0, 0.0]] and rewards.tolist() == [0.0] and fallen.tolist() == [False]
    # mountain car from (-0.5, 0), full throttle, no noise: u = 0.001 - 0.0025 cos(-1.5)
    car = MountainCar(GYMNASIUM)
    nxt, rewards, done = car.step_batch(np.array([[-0.5, 0.0], [-1.19, -0.05], [0.49, 0.02]]), [2, 0, 2], None)
    du = 0.001 - 0.0025 * math.cos(-1.5)
    np.testing.assert_allclose(nxt[0], [-0.5 + du, du])
    assert nxt[1].tolist() == [-1.2, 0.0]  # clipped at the left wall, stopped
    assert done.tolist() == [False, False, True] and rewards.tolist() == [-1.0, -1.0, -1.0]


def test_start_states_follow_the_start_distributions():
    rng = np.random.default_rng(4)
    s = InvertedPendulum().start_states(5000, rng)
    assert s.shape == (5000, 2) and np.abs(s).max() <= 0.1 and np.abs(s).max() > 0.099
    s = MountainCar(THESIS).start_states(5000, rng)
    assert s[:, 0].min() >= -1.2 and s[:, 0].max() <= 0.5 and np.abs(s[:, 1]).max() <= 0.07
    assert abs(s[:, 0].mean() - (-0.35)) < 0.02  # the middle of [-1.2, 0.5]
    s = MountainCar(GYMNASIUM).start_states(100, rng)
    assert s[:, 0].min() >= -0.6 and s[:, 0].max() <= -0.4 and np.all(s[:, 1] == 0.0)


def pendulum_bang_bang(states):
    """Push against the fall: +50 N when theta + 0.3 theta_dot > 0, else -50 N."""
    return np.where(states[:, 0] + 0.3 * states[:, 1] > 0, 2, 0)


def pendulum_no_force(states):
    return np.ones(len(states), dtype=int)


def car_pump(states):
    """Throttle along the velocity (energy pumping)."""
    return np.where(states[:, 1] >= 0, 2, 0)


@pytest.mark.parametrize(
    "make, policy, box",
    [
        (lambda: InvertedPendulum(PendulumConfig(force_noise=0.0, max_steps=150)), pendulum_no_force, [0.5, 1.0]),
        (lambda: InvertedPendulum(PendulumConfig(force_noise=0.0, max_steps=150)), pendulum_bang_bang, [0.5, 1.0]),
        (lambda: MountainCar(replace(THESIS, action_noise=0.0, max_steps=300)), car_pump, None),
    ],
)
def test_evaluate_batch_steps_equal_the_scalar_loop_on_a_noise_free_domain(make, policy, box):
    env, rng = make(), np.random.default_rng(5)
    starts = env.start_states(25, rng) if box is None else rng.uniform(-np.array(box), box, size=(25, 2))
    result = evaluate_batch(env, policy, 25, seed=0, starts=starts)
    scalar = [run_episode(env, lambda s: int(policy(np.asarray(s)[None])[0]), start=s) for s in starts]
    assert result.steps.tolist() == [r.steps for r in scalar]
    assert result.terminated.tolist() == [r.terminated for r in scalar]
    np.testing.assert_allclose(result.total_reward, [r.total_reward for r in scalar])
    np.testing.assert_allclose(result.discounted_return, [r.discounted_return for r in scalar])


def test_evaluate_batch_lengths_returns_and_caps():
    env = InvertedPendulum(PendulumConfig(force_noise=0.0, max_steps=200))
    starts = np.array([[0.0, 0.0], [0.1, 0.0], [0.05, 0.0]])
    r = evaluate_batch(env, pendulum_no_force, 3, seed=0, starts=starts)
    # at the equilibrium with no force it never falls: the cap; off it, it falls (theta grows like cosh)
    assert r.steps[0] == 200 and not r.terminated[0] and r.total_reward[0] == 0.0
    assert r.terminated[1:].all() and r.steps[1] < r.steps[2] < 200
    # the one reward -1 on the step that falls, discounted by gamma^(T - 1)
    np.testing.assert_allclose(r.discounted_return[1:], -(0.95 ** (r.steps[1:] - 1)))
    assert evaluate_batch(env, pendulum_no_force, 3, seed=0, starts=starts, max_steps=5).steps.tolist() == [5] * 3


def test_evaluate_batch_is_seeded():
    env = InvertedPendulum(PendulumConfig(max_steps=300))
    a = evaluate_batch(env, pendulum_bang_bang, 40, seed=11)
    b = evaluate_batch(env, pendulum_bang_bang, 40, seed=11)
    c = evaluate_batch(env, pendulum_no_force, 40, seed=12)
    assert a.steps.tolist() == b.steps.tolist() and a.steps.tolist() != c.steps.tolist()


def test_batch_input_errors_name_the_problem():
    env = InvertedPendulum()
    with pytest.raises(ValueError, match="N x 2"):
        env.step_batch(np.zeros(2), [1], None)
    with pytest.raises(ValueError, match=r"in 0\.\.2"):
        env.step_batch(np.zeros((2, 2)), [1, -1], None)
    with pytest.raises(ValueError, match="integers"):
        MountainCar().step_batch(np.zeros((2, 2)), [1.0, 0.0], None)
    with pytest.raises(ValueError, match="at least 1"):
        evaluate_batch(env, pendulum_no_force, 0)
    with pytest.raises(ValueError, match="N x 2"):
        pendulum_features().base.batch(np.zeros(2))


def test_rbf_batch_rows_are_the_features_of_each_state():
    rbf = RBFGrid.grid([(-1.0, 1.0), (0.0, 2.0)], [2, 3], sigma=[0.5, 1.0], constant=True)
    states = np.vstack([rbf.centres[:2], np.random.default_rng(6).uniform(-1, 2, size=(5, 2))])
    phi = rbf.batch(states)
    assert phi.shape == (7, 7) and np.all(phi[:, 0] == 1.0)
    assert phi[0, 1] == 1.0 and phi[1, 2] == 1.0  # a state on a centre: that RBF is exp(0) = 1
    d = (states[:, None, :] - rbf.centres[None]) / rbf.sigma  # Eq. 1.2.7 by hand
    np.testing.assert_allclose(phi[:, 1:], np.exp(-0.5 * (d**2).sum(axis=2)), rtol=1e-14)
    np.testing.assert_allclose(phi, [rbf(s) for s in states], rtol=1e-14)


def test_batched_lspi_greedy_action_equals_the_scalar_one():
    features = pendulum_features()
    rng = np.random.default_rng(8)
    states = rng.uniform([-math.pi / 2, -3.0], [math.pi / 2, 3.0], size=(2000, 2))
    for _ in range(5):
        policy = greedy_policy(features, rng.normal(size=features.dim))
        scalar = [policy(s) for s in states]
        assert policy.actions(states).tolist() == scalar
        assert batched(policy)(states).tolist() == scalar
    # Q(s, a) = phi(s, a)^T w row by row
    w = rng.normal(size=features.dim)
    q = features.q_values_batch(states[:50], w)
    np.testing.assert_allclose(q, [[features(s, a) @ w for a in range(3)] for s in states[:50]], rtol=1e-12)


def test_batched_falls_back_to_one_call_per_row():
    policy = batched(lambda s: int(s[0] > 0))
    assert policy(np.array([[1.0, 0.0], [-1.0, 0.0]])).tolist() == [1, 0]


def test_state_action_batch_on_features_without_a_batch_method():
    from arena.rl.features import OneHot

    sa = StateAction(OneHot(4), 2)
    w = np.arange(8.0)
    np.testing.assert_array_equal(sa.q_values_batch([0, 3], w), [[0.0, 4.0], [3.0, 7.0]])
