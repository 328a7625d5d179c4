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


def write_table(path, q: np.ndarray, config: str = "{}") -> None:
    """An rl-pacman model file with the Q table ``q`` and the hyper-parameters ``config``."""
    np.savez(path, format=np.str_("rl-pacman"), version=np.int64(1), q=q, episodes=np.int64(0), config=np.str_(config))


@pytest.mark.parametrize(
    "write, match",
    [
        (lambda path: None, "no such file"),
        (lambda path: path.write_bytes(b"not a zip"), "not a readable"),
        (lambda path: np.savez(path, format=np.str_("angryber"), version=np.int64(1)), "'angryber' file"),
        (lambda path: write_table(path, np.zeros((10, 4))), "shape"),
        (lambda path: write_table(path, np.zeros((2048, 4)), '{"beta": 1}'), "hyper-parameters"),
    ],
    ids=["missing", "junk", "other-format", "small-table", "unknown-key"],
)
def test_bad_model_files(tmp_path, write, match):
    path = tmp_path / "model.npz"
    write(path)
    with pytest.raises(ModelFileError, match=match):
        RLPacman.load(path)


def test_the_shipped_table_loads():
    agent = RLPacman.load(shipped_model())
    assert agent.episodes == 1800
