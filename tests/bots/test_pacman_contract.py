"""The Ms. Pac-Man agent contract (bots/pacman/contract.py): every agent keeps it."""

import json

import numpy as np
import pytest

from arena.bots.pacman.agent import RLPacman, shipped_model
from arena.bots.pacman.baselines import CorridorPacman, RandomPacman
from arena.bots.pacman.contract import Agent, Decision, Learner, Observation, Outcome
from arena.bots.pacman.ensemble import TacticEnsemble, TacticPacman, shipped_ensemble
from arena.bots.pacman.graph import EAST, NORTH, SOUTH, WEST
from arena.bots.pacman.mcts import MCTSConfig, MCTSPacman
from arena.bots.pacman.state import TACTICS
from arena.server.pacman_protocol import DEATH, PILL
from tests.bots.pacman_positions import seen, view

AGENTS = {
    "rl-pacman": lambda: RLPacman.load(shipped_model()),
    "rl-pacman-learning": lambda: RLPacman(seed=0, learning=True),
    "tactic": lambda: TacticPacman(TACTICS["survival"]),
    "mcts": lambda: MCTSPacman(MCTSConfig(iterations=10), seed=0),
    "ensemble": lambda: TacticEnsemble.load(shipped_ensemble()),
    "random": lambda: RandomPacman(seed=0),
    "corridor": lambda: CorridorPacman(seed=0),
}
LEARNERS = {"rl-pacman", "rl-pacman-learning", "tactic", "ensemble"}
# her tile (6, 1) of the ladder heading east, a pill either side, a ghost far off in the other corridor
POSITION = view((6, 1), [((12, 3), WEST, 0)], pills=[(5, 1), (7, 1)], pac_dir=EAST)


@pytest.mark.parametrize("name", AGENTS)
def test_every_agent_keeps_the_contract(name):
    agent = AGENTS[name]()
    assert isinstance(agent, Agent) and isinstance(agent.name, str) and agent.name
    assert isinstance(agent, Learner) == (name in LEARNERS)
    agent.level_started(1)
    decision = agent.act(seen(POSITION))
    assert isinstance(decision, Decision) and decision.direction in (NORTH, WEST, SOUTH, EAST)
    after = seen(POSITION._replace(pac=POSITION.pac + (1 if decision.direction == EAST else 0)), tick=1, score=10)
    agent.observe(Outcome(PILL, after, terminated=False, truncated=False))
    assert isinstance(agent.act(after), Decision)


def test_only_a_learning_rl_pacman_learns_from_its_outcomes():
    player, learner = RLPacman(seed=0), RLPacman(seed=0, learning=True)
    for agent in (player, learner):
        agent.act(seen(POSITION))
        agent.observe(Outcome(DEATH, seen(POSITION, tick=1, lives=0), terminated=True, truncated=False))
    assert (player.q == RLPacman(seed=0).q).all() and player.episodes == 0
    assert learner.episodes == 1 and (learner.q != player.q).sum() == 1  # one (s, a) entry: Eq. 6.3.2
    with pytest.raises(RuntimeError, match="before act"):
        learner.observe(Outcome(0, seen(POSITION), terminated=False, truncated=False))


def test_the_ensemble_ends_a_life_on_a_death_and_at_the_episodes_end():
    table = np.zeros((2048, 4))
    ens = TacticEnsemble(
        [TacticPacman(q=table.copy()), TacticPacman(TACTICS["survival"], q=table.copy())],
        score_scale=1000,
        selection="life",
    )
    ens.level_started(1)
    assert ens.act(seen(POSITION, score=0)).note == "thesis"
    ens.observe(Outcome(DEATH, seen(POSITION, tick=1, score=300, lives=2), terminated=False, truncated=False))
    assert ens.current is None and list(ens.sums) == [0.3, 0.0]
    assert ens.act(seen(POSITION, tick=1, score=300, lives=2)).note == "survival"  # untried first
    ens.observe(Outcome(PILL, seen(POSITION, tick=2, score=800, lives=2), terminated=False, truncated=True))
    assert list(ens.counts) == [1, 1] and list(ens.sums) == pytest.approx([0.3, 0.5])  # 800 - 300 points
    ens.level_started(1)  # no life in progress: nothing more to reward
    assert list(ens.counts) == [1, 1]


def test_an_observation_of_the_servers_symbolic_state():
    from arena.sim.pacman import bundled_mazes
    from arena.sim.pacman.engine import Game

    game = Game(bundled_mazes(), seed=2)
    for _ in range(30):
        game.step(WEST)
    obs = Observation.from_symbolic(json.loads(json.dumps(game.state())))
    assert (obs.tick, obs.level, obs.score, obs.lives) == (30, 0, game.score, game.lives)
    assert obs.view.pac == game.pac and obs.view.pellet.tolist() == list(game.pellet)
    state = game.state()
    del state["lives"]
    with pytest.raises(ValueError, match="lives"):
        Observation.from_symbolic(state)
