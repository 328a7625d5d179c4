"""N SARSA(lambda) learners on one table (rl.td.ParallelTabularSarsaLambda): one learner is
TabularSarsaLambda to the bit, learners on disjoint states are independent learners, learners
in one state add their updates."""

import numpy as np
import pytest

from arena.rl.core import Transition
from arena.rl.td import ParallelTabularSarsaLambda, TabularSarsaLambda, TDConfig

STATES, ACTIONS = 12, 3


def episodes(rng: np.random.Generator, count: int, offset: int = 0):
    """Random episodes over ``STATES`` states from ``offset``: (state, reward, next, terminated, truncated)
    steps, 5 to 60 long (longer than the traces' first 16 slots), a third of them cut short."""
    for _ in range(count):
        length, cut = int(rng.integers(5, 60)), rng.random() < 0.3
        s = offset + int(rng.integers(STATES))
        steps = []
        for t in range(length):
            nxt = offset + int(rng.integers(STATES))
            last = t == length - 1
            steps.append((s, float(rng.normal()), nxt, last and not cut, last and cut))
            s = nxt
        yield steps


def config(trace: str) -> TDConfig:
    return TDConfig(alpha=0.1, gamma=0.95, lam=0.8, epsilon=0.0, trace=trace)


@pytest.mark.parametrize("trace", ["replacing", "accumulating"])
def test_one_learner_is_tabular_sarsa_to_the_bit(trace):
    q0 = np.random.default_rng(1).normal(size=(STATES, ACTIONS))  # no ties: greedy draws nothing at random
    single = TabularSarsaLambda(STATES, ACTIONS, config(trace), seed=0, q=q0)
    base = TabularSarsaLambda(STATES, ACTIONS, config(trace), seed=0, q=q0)
    parallel = ParallelTabularSarsaLambda(base, 1)
    one = np.array([0])
    for steps in episodes(np.random.default_rng(2), 40):
        for s, r, nxt, term, trunc in steps:
            a = single.act(s)
            assert parallel.act(one, np.array([s]))[0] == a
            single.observe(Transition(s, a, r, nxt, term, trunc))
            parallel.observe(
                one, np.array([s]), np.array([a]), np.array([r]), np.array([nxt]), *np.array([[term], [trunc]])
            )
    assert np.array_equal(base.q, single.q) and base.episodes == single.episodes == 40
    assert parallel.trace.shape[1] > 16  # the slots grew past their first 16


def test_learners_on_disjoint_states_learn_as_independent_learners():
    """Two learners, one on states 0-11 and one on 12-23, stepping together: each half of the
    shared table ends as a learner alone on it would leave it, episodes of any lengths interleaved."""
    q0 = np.random.default_rng(4).normal(size=(2 * STATES, ACTIONS))
    alone = [TabularSarsaLambda(2 * STATES, ACTIONS, config("replacing"), seed=0, q=q0) for _ in range(2)]
    base = TabularSarsaLambda(2 * STATES, ACTIONS, config("replacing"), seed=0, q=q0)
    parallel = ParallelTabularSarsaLambda(base, 2)
    streams = [
        [step for steps in episodes(np.random.default_rng(5 + k), 20, k * STATES) for step in steps] for k in range(2)
    ]
    for t in range(max(map(len, streams))):
        who = np.array([k for k in range(2) if t < len(streams[k])])
        s, r, nxt, term, trunc = (np.array(column) for column in zip(*(streams[k][t] for k in who)))
        actions = parallel.act(who, s)
        for k, a, step in zip(who, actions, zip(s, r, nxt, term, trunc)):
            assert alone[k].act(int(step[0])) == a
            alone[k].observe(
                Transition(int(step[0]), int(a), float(step[1]), int(step[2]), bool(step[3]), bool(step[4]))
            )
        parallel.observe(who, s, actions, r, nxt, term, trunc)
    assert np.array_equal(base.q[:STATES], alone[0].q[:STATES])
    assert np.array_equal(base.q[STATES:], alone[1].q[STATES:])
    assert base.episodes == 40


def test_learners_in_one_state_add_their_updates():
    """Three learners take (0, 0) to the absorbing state with rewards 1, 2, 4 from Q = 0: each delta
    is its reward (from the table before the step), and Q(0, 0) = alpha (1 + 2 + 4)."""
    base = TabularSarsaLambda(2, 2, TDConfig(alpha=0.1, gamma=1.0, lam=0.0, epsilon=0.0), seed=0)
    three = ParallelTabularSarsaLambda(base, 3)
    three.observe(
        np.arange(3),
        np.zeros(3, int),
        np.zeros(3, int),
        np.array([1.0, 2.0, 4.0]),
        np.ones(3, int),
        *np.ones((2, 3), bool),
    )
    assert base.q[0, 0] == pytest.approx(0.7) and base.episodes == 3 and not three.trace.any()


def test_ties_are_broken_at_random_and_epsilon_explores():
    base = TabularSarsaLambda(2, 4, TDConfig(epsilon=0.0), seed=0, q=[[1.0, 0.0, 1.0, 1.0], [0.0, 5.0, 0.0, 0.0]])
    learners = ParallelTabularSarsaLambda(base, 1)
    counts = np.bincount(learners.behaviour(np.zeros(30_000, int)), minlength=4)
    assert counts[1] == 0 and np.allclose(counts[[0, 2, 3]] / 30_000, 1 / 3, atol=0.02)
    base.epsilon = 0.2
    share = np.mean(learners.behaviour(np.ones(30_000, int)) != 1)
    assert share == pytest.approx(0.2 * 3 / 4, abs=0.01)  # a uniform action is the greedy one a quarter of the time
