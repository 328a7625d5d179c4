"""The engine's episode loop (arena/pacman/episodes.py) and the socket's (bots/pacman/play.py) drive
every Ms. Pac-Man agent the same way: the same calls, the same observations, the same game."""

import pytest

from arena.bots.pacman.agent import RLPacman, shipped_model
from arena.bots.pacman.baselines import CorridorPacman, RandomPacman
from arena.bots.pacman.ensemble import TacticEnsemble, shipped_ensemble
from arena.bots.pacman.mcts import MCTSConfig, MCTSPacman
from arena.bots.pacman.play import play_games
from arena.pacman.episodes import run_episode
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.pacman import bundled_maze_paths, bundled_mazes
from arena.sim.pacman.engine import Game

AGENTS = {
    "rl-pacman": lambda: RLPacman.load(shipped_model(), seed=4),
    "mcts": lambda: MCTSPacman(MCTSConfig(iterations=5), seed=4),
    "ensemble": lambda: TacticEnsemble.load(shipped_ensemble(), seed=4),
    "random": lambda: RandomPacman(seed=4),
    "corridor": lambda: CorridorPacman(seed=4),
}
TICKS = 80


class Recorded:
    """An agent as it is, with every call the loop makes to it written down."""

    def __init__(self, agent):
        self.agent, self.name, self.calls = agent, agent.name, []

    def level_started(self, level):
        self.calls.append(("level_started", level))
        self.agent.level_started(level)

    def act(self, observation):
        decision = self.agent.act(observation)
        self.calls.append(("act", observation.tick, observation.score, observation.lives, decision))
        return decision

    def observe(self, outcome):
        o = outcome.observation
        self.calls.append(("observe", outcome.events, o.tick, o.score, o.lives, outcome.terminated, outcome.truncated))
        self.agent.observe(outcome)


@pytest.fixture(scope="module")
def mazes():
    return bundled_mazes()


@pytest.mark.parametrize("name", AGENTS)
def test_both_loops_drive_an_agent_alike(name, serving, mazes):
    host, port = serving(PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0, seed=40)))
    remote = Recorded(AGENTS[name]())
    (result,) = play_games(remote, host, port, games=1, max_ticks=TICKS)
    local = Recorded(AGENTS[name]())
    episode = run_episode(local, Game(mazes, seed=40), one_level=False, max_ticks=TICKS)  # the first game played
    assert remote.calls == local.calls
    assert (result.score, result.ticks) == (episode.score, episode.steps)
    calls = local.calls
    assert calls[0] == ("level_started", 1) and [c[0] for c in calls[1:]] == ["act", "observe"] * episode.steps
    acts, outcomes = calls[1::2], calls[2::2]
    assert [a[1] for a in acts] == list(range(episode.steps)) and [o[2] for o in outcomes] == list(
        range(1, episode.steps + 1)
    )
    assert all(not (o[5] or o[6]) for o in outcomes[:-1]) and outcomes[-1][5] + outcomes[-1][6] == 1  # one end
