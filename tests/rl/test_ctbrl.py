"""arena.rl.ctbrl (thesis Alg. 5.1): the context tree's inference, sampling and the pendulum."""

import itertools
import math

import numpy as np
import pytest

from arena.rl.bayes import LinearGaussianPrior
from arena.rl.core import Transition, rollout_transitions, run_episode, uniform_policy
from arena.rl.ctbrl import ContextTree, CTBRLAgent, CTBRLConfig, DynamicsTrees
from arena.rl.domains.pendulum import InvertedPendulum
from arena.rl.lbrl import PENDULUM_BOX, pendulum_outcome, pendulum_value_features

PRIOR_1D = LinearGaussianPrior(2, 1, precision=1e-2, scale=1e-2)


def sine_data(n, rng):
    """Fig. 5.2: s ~ U[-pi, pi], s' ~ N(sin s, 0.1) (variance 0.1)."""
    s = rng.uniform(-math.pi, math.pi, n)
    return s, np.sin(s) + math.sqrt(0.1) * rng.standard_normal(n)


def test_stopping_probabilities_along_any_path_sum_to_one_after_updates():
    rng = np.random.default_rng(0)
    tree = ContextTree(2, LinearGaussianPrior(3, 2))
    for _ in range(300):
        s = rng.uniform(-1, 1, 2)
        tree.observe(s, np.tanh(3 * s) + 0.1 * rng.standard_normal(2))
    lengths = []
    for s in rng.uniform(-1.2, 1.2, (50, 2)):
        probs = [p for _, p in tree.context_probabilities(s)]
        lengths.append(len(probs))
        assert min(probs) >= 0 and sum(probs) == pytest.approx(1.0, abs=1e-12)
    assert max(lengths) >= 4
    assert any(0.01 < math.exp(lw) < 0.99 for lw in tree.log_w[1:])  # the weights did move


def evidence(X, Y):
    """The closed-form log evidence of PRIOR_1D's model on (X, Y), by the chain rule of predictives."""
    model, total = PRIOR_1D.model(), 0.0
    for x, y in zip(X, Y):
        total += model.predictive(x).logpdf(np.atleast_1d(y))
        model = model.update(x, np.atleast_1d(y))
    return total, model


def test_sequential_inference_equals_brute_force_over_all_prunings():
    # a fixed tree of 5 points (from the cover tree's docstring plus two): the observations all
    # lie on the path root -> 2 -> 3 -> 3.4, the case in which Eq. 5.2.1 is exact Bayes
    # (Dimitrakakis 2010, Theorem 1); node 8 is off the path and must drop out of the sum
    ct = ContextTree(1, PRIOR_1D)
    for x in (0.0, 8.0, 2.0, 3.0, 3.4):
        ct.add_point([x])
    rng = np.random.default_rng(3)
    S = rng.uniform(3.3, 3.5, 12)
    Y = np.sin(2 * S) + 0.3 * rng.standard_normal(12)
    path = [n.index for n in ct.path([S[0]])]
    assert len(path) == 4 and all([n.index for n in ct.path([s])] == path for s in S)
    sequential = sum(ct.observe([s], [y], grow=False) for s, y in zip(S, Y))
    X = np.column_stack([S, np.ones_like(S)])
    fits = {i: evidence(X, Y) for i in path}
    depth = [n.depth for n in ct.tree.nodes]
    others = [i for i in range(len(ct)) if i != 0]
    terms, means = [], []
    x_test = np.array([3.45, 1.0])
    for stops in itertools.product([0, 1], repeat=len(others)):
        stop = {0: 1, **dict(zip(others, stops))}
        log_prior = sum(math.log(2.0 ** -depth[i] if stop[i] else 1 - 2.0 ** -depth[i]) for i in others)
        context = [i for i in path if stop[i]][-1]  # the deepest stopping node of the (shared) path
        terms.append(log_prior + fits[context][0])
        means.append(float((fits[context][1].M @ x_test)[0]))
    terms = np.array(terms)
    brute = np.logaddexp.reduce(terms)
    assert sequential == pytest.approx(brute, abs=1e-9)
    posterior = np.exp(terms - brute)
    assert ct.predictive_mean([[3.45]])[0, 0] == pytest.approx(float(posterior @ means), abs=1e-10)


@pytest.mark.parametrize("n", [300, pytest.param(1000, marks=pytest.mark.slow)])
def test_the_tree_fits_a_sine_far_better_than_one_linear_model(n):
    # the best linear fit of sin on U[-pi, pi] is (3 / pi^2) s (sin is odd, E[s sin s] = 1,
    # E[s^2] = pi^2 / 3), with MSE 1/2 - 3/pi^2 = 0.196; measured (seed 0): the tree's
    # predictive mean 0.009 at 1000 points (0.02 at 300), a single rl.bayes model on [s, 1] 0.197
    rng = np.random.default_rng(0)
    S, Y = sine_data(n, rng)
    ct = ContextTree(1, PRIOR_1D)
    for s, y in zip(S, Y):
        ct.observe([s], [y])
    grid = np.linspace(-math.pi, math.pi, 401)
    tree_mse = np.mean((ct.predictive_mean(grid[:, None])[:, 0] - np.sin(grid)) ** 2)
    linear = PRIOR_1D.model().update(np.vstack([S, np.ones_like(S)]), Y[None])
    linear_mse = np.mean(((linear.M @ np.vstack([grid, np.ones_like(grid)]))[0] - np.sin(grid)) ** 2)
    assert linear_mse == pytest.approx(0.5 - 3 / math.pi**2, abs=0.01)
    assert tree_mse < 0.05 < 0.15 < linear_mse  # at least a factor 4 better


@pytest.mark.parametrize("n_samples", [200, pytest.param(2000, marks=pytest.mark.slow)])
def test_sampled_contexts_follow_the_context_probabilities(n_samples):
    rng = np.random.default_rng(1)
    S, Y = sine_data(60, rng)
    ct = ContextTree(1, PRIOR_1D)
    for s, y in zip(S, Y):
        ct.observe([s], [y])
    queries = np.array([[-2.0], [0.3], [2.5]])
    expected = [dict((n.index, p) for n, p in ct.context_probabilities(q)) for q in queries]
    counts = [dict() for _ in queries]
    for _ in range(n_samples):
        sampled = ct.sample(rng)
        nodes = ct.tree.deepest(queries)
        for k, node in enumerate(nodes):
            c = int(sampled.context[node])
            counts[k][c] = counts[k].get(c, 0) + 1
    for exp, got in zip(expected, counts):
        assert set(got) <= set(exp)
        for i, p in exp.items():  # 4.5 binomial standard deviations
            assert abs(got.get(i, 0) / n_samples - p) <= 4.5 * math.sqrt(p * (1 - p) / n_samples) + 1e-3


def test_sampled_mdp_predicts_with_the_chosen_contexts_linear_model():
    rng = np.random.default_rng(2)
    S, Y = sine_data(300, rng)
    ct = ContextTree(1, PRIOR_1D)
    for s, y in zip(S, Y):
        ct.observe([s], [y])
    sampled = ct.sample(rng)
    states = rng.uniform(-3, 3, (40, 1))
    for state, mean in zip(states, sampled.mean(states)):
        context = int(sampled.context[ct.path(state)[-1].index])
        A = sampled.designs[sampled._slot[context]]
        assert mean == pytest.approx(A @ np.append(state, 1.0))
    draws = sampled.next_states(np.repeat(states[:1], 4000, axis=0), 1, rng)[0, :, 0]
    assert draws.mean() == pytest.approx(sampled.mean(states[:1])[0, 0], abs=0.05)


def test_bad_input_raises_value_errors():
    with pytest.raises(ValueError, match="state_dim"):
        ContextTree(0, PRIOR_1D)
    with pytest.raises(ValueError, match="prior"):
        ContextTree(2, PRIOR_1D)
    with pytest.raises(ValueError, match="zeta"):
        ContextTree(1, PRIOR_1D, zeta=1.0)
    with pytest.raises(ValueError, match="zeta"):
        CTBRLConfig(gamma=0.95, zeta=0.5)
    with pytest.raises(ValueError, match="prior_precision"):
        CTBRLConfig(gamma=0.95, prior_precision=0.0)
    ct = ContextTree(1, PRIOR_1D)
    with pytest.raises(ValueError, match="shape"):
        ct.observe([0.0, 1.0], [0.0])
    with pytest.raises(ValueError, match="next state"):
        ct.observe([0.0], [np.nan])
    with pytest.raises(ValueError, match="actions"):
        DynamicsTrees(1, 2, CTBRLConfig(gamma=0.9)).update([Transition(np.zeros(1), 2, 0.0, np.zeros(1))])


def offline_pendulum_steps(seed, config, max_steps=None):
    env = InvertedPendulum()
    data = rollout_transitions(env, uniform_policy(3, seed=seed), 20, seed=seed, max_steps=40)
    policy = CTBRLAgent.offline_policy(
        data, 3, pendulum_outcome, pendulum_value_features(), config, seed=seed, box=PENDULUM_BOX
    )
    return run_episode(env, policy, seed=1000 + seed, max_steps=max_steps).steps


def test_offline_ctbrl_keeps_the_pendulum_up_at_smoke_scale():
    # 20 uniformly random rollouts of horizon 40 (about 180 transitions); a random policy falls
    # within about 10 steps
    assert offline_pendulum_steps(0, CTBRLConfig(gamma=0.95, n_states=1000, api_iterations=10), 300) == 300


@pytest.mark.slow
def test_offline_ctbrl_balances_the_pendulum_for_some_seeds():
    # measured: 3 of seeds 0-9 balance for 3000 steps with the default prior 1e-6 (2 of 10 at 1e-2)
    steps = [offline_pendulum_steps(seed, CTBRLConfig(gamma=0.95)) for seed in range(10)]
    assert sum(s == 3000 for s in steps) >= 1, steps


@pytest.mark.slow
def test_online_ctbrl_balances_the_pendulum_within_a_few_episodes():
    # measured (episode lengths): seed 0 [19, 14, 3000, 3000, 3000, 3000], seed 1 [18, 120, 3000, ...],
    # seed 2 [8, 18, 12, 1232, 35, 3000]; about a minute per balancing seed
    for seed in range(2):
        agent = CTBRLAgent(
            2, 3, pendulum_outcome, pendulum_value_features(), CTBRLConfig(gamma=0.95), seed=seed, box=PENDULUM_BOX
        )
        steps = [run_episode(InvertedPendulum(), agent, seed=100 * seed + k).steps for k in range(6)]
        assert steps[-1] == 3000, (seed, steps)
