"""arena.rl.lbrl (thesis Alg. 4.1): the per-action posteriors, Thompson samples, the pendulum."""

import numpy as np
import pytest

from arena.rl.bayes import LinearGaussianPrior
from arena.rl.core import Transition, rollout_transitions, run_episode, uniform_policy
from arena.rl.domains.pendulum import InvertedPendulum
from arena.rl.lbrl import (
    PENDULUM_BOX,
    DynamicsPosterior,
    LBRLAgent,
    LBRLConfig,
    pendulum_outcome,
    pendulum_value_features,
)

# a linear-Gaussian system with known dynamics: s' = A_a [s, 1] + e, e ~ N(0, V)
TRUE_A = [np.array([[0.9, 0.1, 0.0], [-0.2, 0.8, 0.5]]), np.array([[1.0, 0.0, -0.3], [0.0, 0.5, 0.0]])]
TRUE_V = np.array([[0.04, 0.01], [0.01, 0.02]])


def toy_transitions(n, rng):
    out = []
    L = np.linalg.cholesky(TRUE_V)
    for _ in range(n):
        s, a = rng.uniform(-1, 1, 2), int(rng.integers(2))
        out.append(Transition(s, a, 0.0, TRUE_A[a] @ np.append(s, 1.0) + L @ rng.standard_normal(2)))
    return out


def test_per_action_models_equal_rl_bayes_fitted_on_that_actions_transitions():
    data = toy_transitions(200, np.random.default_rng(0))
    posterior = DynamicsPosterior(2, 2)
    posterior.update(data[:70])
    posterior.update(data[70:])
    for a in range(2):
        mine = [t for t in data if t.action == a]
        X = np.array([np.append(t.state, 1.0) for t in mine]).T
        Y = np.array([t.next_state for t in mine]).T
        ref = LinearGaussianPrior(3, 2).model().update(X, Y)
        model = posterior.models[a]
        np.testing.assert_allclose(model.M, ref.M, atol=1e-10)
        np.testing.assert_allclose(model.C, ref.C, atol=1e-10)
        np.testing.assert_allclose(model.W, ref.W, atol=1e-10)
        assert model.n == ref.n == 4 + len(mine)


def test_thompson_samples_concentrate_on_the_true_dynamics():
    rng = np.random.default_rng(1)
    errors = {}
    for n in (50, 5000):
        posterior = DynamicsPosterior(2, 2)
        posterior.update(toy_transitions(n, rng))
        samples = [posterior.sample(rng) for _ in range(50)]
        errors[n] = max(np.abs(mdp.designs[a] - TRUE_A[a]).max() for mdp in samples for a in range(2))
        v_err = max(np.abs(mdp.covariances[a] - TRUE_V).max() for mdp in samples for a in range(2))
    # posterior sd of A ~ sigma / sqrt(N / 2 per action * E[x^2] = 1/3): 0.2 / sqrt(833) = 0.007 at 5000
    assert errors[5000] < 0.05 < errors[50]
    assert v_err < 0.01  # sd of V_11 ~ 0.04 sqrt(2 / 2500) = 0.0011


def test_config_rejects_an_unknown_evaluation():
    with pytest.raises(ValueError, match="evaluation"):
        LBRLConfig(gamma=0.95, evaluation="td")


def balancing_rate(seeds, episodes, evaluation="lstd"):
    env, steps = InvertedPendulum(), []
    for seed in seeds:
        data = rollout_transitions(env, uniform_policy(3, seed=seed), episodes, seed=seed, max_steps=40)
        policy = LBRLAgent.offline_policy(
            data,
            3,
            pendulum_outcome,
            pendulum_value_features(),
            LBRLConfig(gamma=0.95, evaluation=evaluation),
            seed=seed,
            box=PENDULUM_BOX,
        )
        steps.append(run_episode(env, policy, seed=1000 + seed).steps)
    return np.mean(np.array(steps) == 3000)


def test_offline_lbrl_finds_balancing_pendulum_policies_at_smoke_scale():
    # 20 uniformly random rollouts of horizon 40 (Sec. 4.3): a random policy falls within about
    # 10 steps, so every 3000-step episode is the ADP policy's; measured: 5 of 10 seeds balance
    assert balancing_rate(range(10), 20) >= 0.3


def test_online_lbrl_acts_and_replans_every_episode():
    env = InvertedPendulum()
    agent = LBRLAgent(
        2,
        3,
        pendulum_outcome,
        pendulum_value_features(),
        LBRLConfig(gamma=0.95, n_states=500),
        seed=0,
        box=PENDULUM_BOX,
    )
    first = run_episode(env, agent, seed=0)
    assert agent.policy is not None and agent.posterior.models[0].n > 4
    policies = [agent.policy]
    for _ in range(3):
        run_episode(env, agent)
        policies.append(agent.policy)
    assert len({id(p) for p in policies}) == 4 and first.steps < 3000  # the list keeps all four alive


@pytest.mark.slow
def test_online_lbrl_balances_the_pendulum_within_ten_episodes():
    # measured: seeds 0, 1, 2 balance from episodes 2, 3 and 5 on (about 6 s per seed)
    for seed in range(3):
        env = InvertedPendulum()
        agent = LBRLAgent(
            2, 3, pendulum_outcome, pendulum_value_features(), LBRLConfig(gamma=0.95), seed=seed, box=PENDULUM_BOX
        )
        steps = [run_episode(env, agent, seed=100 * seed + k).steps for k in range(10)]
        assert steps[-1] == 3000, (seed, steps)
