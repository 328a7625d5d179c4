"""AngryBER as a whole (Algorithm 7.2): the shipped models load and play through a live
server, the chosen target is Eq. 7.3.10's, online learning changes exactly the chosen
regressor by the shot's score, the learned state saves and loads, and retries of a
level explore instead of replaying a lost attempt."""

import math

import numpy as np
import pytest

from arena.bots.agent import Learner, Observation, Outcome
from arena.bots.angryber.agent import AngryBER, shipped_model
from arena.bots.angryber.basis import GaussianBasis
from arena.bots.angryber.ensemble import Ensemble
from arena.bots.angryber.features import variant_features
from arena.bots.play import play
from arena.server.birds import BirdsServer, ServerConfig
from arena.server.protocol import GameState
from arena.sim.birds import LEVELS, World, load_bundled
from arena.sim.birds.render import screenshot
from arena.vision import segment

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))


def observation(pack, name, shots=0):
    frame = screenshot(World(load_bundled(pack, name)))
    return Observation(frame, segment(frame), 1, shots)


@pytest.mark.parametrize("variant", ["angryber1", "angryber2"])
def test_the_shipped_model_is_trained_and_plays_a_live_server(variant, serving):
    agent = AngryBER.load(shipped_model(variant))
    assert isinstance(agent, Learner) and agent.name == variant
    assert agent.ensemble.N > 1000  # ten passes over both episodes (Sec. 7.4)
    host, port = serving(BirdsServer(ServerConfig(levels=TUTORIAL[:2], port=0)))
    before = agent.ensemble.N
    results = play(agent, host, port, levels=[1, 2], log=None)
    assert [r.won for r in results] == [True, True]
    assert agent.ensemble.N == before + sum(r.shots for r in results)  # one update a shot
    assert all(t > 0 for r in results for t in r.decision_ms)  # timed per shot (benchmarks/agents.py measures it)


def test_the_chosen_target_has_the_largest_ucb_value():
    agent = AngryBER.load(shipped_model("angryber2"))
    d = agent.deliberate(observation("episode-1", "19-three-materials").scene)
    assert len(d.targets) >= 3 and d.chosen is not None
    # Eq. 7.3.10 by hand from the regressors' means and plays
    x = variant_features(d.features, "angryber2")
    N = agent.ensemble.N
    for k, t in enumerate(d.targets):
        reg = agent.ensemble.regressor(t.node.target_class, d.bird)
        mean = reg.mu @ agent.ensemble.basis.phi(x[t.node.id])
        want = mean + 3000 * math.sqrt(2 * math.log(N) / reg.n) if reg.n else math.inf
        assert d.ucb[k] == pytest.approx(want, rel=1e-9)
    assert d.ucb[d.chosen] == max(d.ucb)


def test_observe_teaches_the_chosen_regressor_the_shots_score():
    agent = AngryBER.load(shipped_model("angryber2"))
    obs = observation("tutorial", "03-yellow-wood")
    decision = agent.act(obs)
    assert decision is not None and decision.shot[2] < 0  # pulls left
    d = agent.deliberate(obs.scene)
    target = d.targets[d.chosen]
    reg = agent.ensemble.regressor(target.node.target_class, d.bird)
    others = {k: r.n for k, r in agent.ensemble.regressors.items() if r is not reg}
    n, mu = reg.n, reg.mu.copy()
    agent.observe(Outcome(12345, GameState.PLAYING, 12345))
    assert reg.n == n + 1 and not np.allclose(reg.mu, mu)
    assert {k: r.n for k, r in agent.ensemble.regressors.items() if r is not reg} == others
    agent.observe(Outcome(999, GameState.PLAYING, 13344))  # no shot pending: nothing learned
    assert reg.n == n + 1


def test_the_learned_state_saves_and_loads(tmp_path):
    agent = AngryBER.untrained(
        "angryber1", GaussianBasis.load(shipped_model("angryber1").parent / "angryber1-basis.npz")
    )
    obs = observation("tutorial", "01-first-shot")
    for score in (5000, 7000):
        agent.act(obs)
        agent.observe(Outcome(score, GameState.PLAYING, score))
    agent.save(tmp_path / "m.npz")
    back = AngryBER.load(tmp_path / "m.npz")
    assert back.name == "angryber1" and back.ensemble.N == 2
    for key, reg in agent.ensemble.regressors.items():
        assert np.array_equal(back.ensemble.regressors[key].mu, reg.mu)
    assert back.deliberate(obs.scene).chosen == agent.deliberate(obs.scene).chosen


def test_a_model_of_another_shape_is_refused():
    basis = GaussianBasis(np.zeros((2, 4)), np.ones((2, 4)))  # four features: no variant has them
    with pytest.raises(ValueError, match="4 features"):
        AngryBER(Ensemble(basis, variant="angryber2"))
    with pytest.raises(ValueError, match="not an AngryBER variant"):
        AngryBER(Ensemble(GaussianBasis(np.zeros((2, 3)), np.ones((2, 3))), variant="naive"))


def way(decision):
    """The trajectory a decision's note names ("s17 tnt at (572, 429), high, ...")."""
    return decision.note.split("), ")[1].split(",")[0]


def different(a, b):
    """Another node (more than 15 px away), or the same node by the other trajectory."""
    return math.dist(a.target, b.target) > 15 or way(a) != way(b)


def test_a_retry_does_not_shoot_the_same_node_the_same_way_first_again():
    agent = AngryBER.load(shipped_model("angryber2"), seed=3)
    obs = observation("episode-1", "19-three-materials")
    agent.level_started(1)
    first = agent.act(obs)
    agent.observe(Outcome(100, GameState.LOST, 100))
    agent.level_started(1)  # the same level again: a retry
    second = agent.act(obs)
    assert different(first, second)  # not the same shot jittered
    agent.level_started(2)  # a level not tried before: the UCB choice, unmoved
    d = agent.deliberate(obs.scene)
    assert agent.act(obs).target == d.targets[d.chosen].aim
    agent.observe(Outcome(100, GameState.LOST, 100))
    agent.level_started(1)  # back to level 1 after another (a competition round): its third attempt
    third = agent.act(obs)
    assert different(third, first) and different(third, second)


def test_with_no_feasible_node_it_still_shoots_at_a_pig():
    """episode-2/10-valley's pig behind the second hill, alone: both paths to it meet the
    hill first, so no node is feasible (Sec. 7.3.3); the agent shoots at the pig anyway."""
    agent = AngryBER.load(shipped_model("angryber2"))
    scene = observation("episode-2", "10-valley").scene
    far_pig = max(scene.pigs, key=lambda p: p.centre[0])
    lone = type(scene)(scene.sling, scene.ground, scene.hills, (far_pig,), scene.sling_bird, scene.queue)
    assert agent.deliberate(lone).chosen is None
    decision = agent.act(Observation(np.zeros((480, 840, 3), np.uint8), lone, 1, 0))
    assert decision.shot[2] < 0 and decision.target == far_pig.centre
    assert decision.note.startswith("pig (no feasible node)")


def test_split_by_trajectory_each_node_is_offered_by_both_shots_and_the_shot_one_learns():
    shipped = AngryBER.load(shipped_model("angryber2"))
    assert not shipped.ensemble.by_trajectory  # a model file without trajectories is the thesis' 35 arms
    agent = AngryBER.untrained("angryber2", shipped.ensemble.basis, by_trajectory=True)
    obs = observation("episode-2", "12-keep")
    plain, d = shipped.deliberate(obs.scene), agent.deliberate(obs.scene)
    ways = {(t.node.id, t.trajectory) for t in d.targets}
    assert len(ways) == len(d.targets)  # no node offered twice by the same trajectory
    assert {t.node.id for t in d.targets} == {t.node.id for t in plain.targets}  # the same feasible nodes
    assert {"low", "high"} <= {t.trajectory for t in d.targets} and len(d.targets) > len(plain.targets)
    assert agent.act(obs) is not None
    target = d.targets[d.chosen]
    agent.observe(Outcome(20_000, GameState.PLAYING, 20_000))
    played = {k for k, r in agent.ensemble.regressors.items() if r.n}
    assert played == {(target.node.target_class, d.bird, target.trajectory)}
