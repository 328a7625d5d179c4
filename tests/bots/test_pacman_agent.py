"""RL-PacMan's reward table (Table 6.2), its initial table, and its model files."""

import numpy as np
import pytest

from arena.bots.modelfile import ModelFileError
from arena.bots.pacman import agent as ag
from arena.bots.pacman.agent import RLPacman, RLPacmanConfig, initial_q, reward, shipped_model


def test_the_wire_event_bits_are_the_engines():
    from arena.server import pacman_protocol as pp
    from arena.sim.pacman import engine

    names = [name.upper() for name in engine.EVENT_NAMES]
    assert [getattr(pp, n) for n in names] == [getattr(engine, n) for n in names] == [1 << k for k in range(10)]


@pytest.mark.parametrize(
    "events, expected",
    [
        (0, -0.5),  # a step into empty space
        (ag.PILL, 1.2),
        (ag.POWER_PILL, 1.2),  # a power pill is a pill
        (ag.GHOST_EATEN, 1.2),
        (ag.PILL | ag.GHOST_EATEN, 2.4),
        (ag.DEATH, -35.5),  # caught on a step that ate nothing
        (ag.WALL, -100.5),  # the requested way is a wall; she kept going and ate nothing
        (ag.WALL | ag.PILL, -98.8),
    ],
)
def test_table_6_2(events, expected):
    assert reward(events) == pytest.approx(expected)


def test_hyper_parameters_are_the_thesis():
    c = RLPacmanConfig()
    assert (c.alpha, c.gamma, c.lam) == (0.01, 0.99, 0.8)
    assert (c.reward_step, c.reward_lose, c.reward_wall, c.reward_ghost, c.reward_pill) == (-0.5, -35, -100, 1.2, 1.2)


def test_initial_table_leans_towards_the_target_direction():
    q = initial_q(10.0)
    assert q.shape == (2048, 4)
    assert q[3 * 512 + 7].tolist() == [-10, -10, -10, 0]  # s5 = east
    assert q[5].tolist() == [0, -10, -10, -10]


def test_save_load_round_trip(tmp_path):
    agent = RLPacman(RLPacmanConfig(epsilon=0.2), seed=1)
    agent.learner.q[17, 2] = 3.5
    agent.learner.episodes = 12
    path = tmp_path / "q.npz"
    agent.save(path)
    back = RLPacman.load(path)
    assert np.array_equal(back.q, agent.q) and back.episodes == 12 and back.config.epsilon == 0.2


def test_bad_model_files(tmp_path):
    with pytest.raises(ModelFileError, match="no such file"):
        RLPacman.load(tmp_path / "none.npz")
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip")
    with pytest.raises(ModelFileError, match="not a readable"):
        RLPacman.load(junk)
    other = tmp_path / "other.npz"
    np.savez(other, format=np.str_("angryber"), version=np.int64(1))
    with pytest.raises(ModelFileError, match="'angryber' file"):
        RLPacman.load(other)
    small = tmp_path / "small.npz"
    np.savez(
        small,
        format=np.str_("rl-pacman"),
        version=np.int64(1),
        q=np.zeros((10, 4)),
        episodes=np.int64(0),
        config=np.str_("{}"),
    )
    with pytest.raises(ModelFileError, match="shape"):
        RLPacman.load(small)
    keys = tmp_path / "keys.npz"
    np.savez(
        keys,
        format=np.str_("rl-pacman"),
        version=np.int64(1),
        q=np.zeros((2048, 4)),
        episodes=np.int64(0),
        config=np.str_('{"beta": 1}'),
    )
    with pytest.raises(ModelFileError, match="hyper-parameters"):
        RLPacman.load(keys)


def test_the_shipped_table_loads():
    agent = RLPacman.load(shipped_model())
    assert agent.episodes == 1800
