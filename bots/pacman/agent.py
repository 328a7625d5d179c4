"""RL-PacMan (thesis Sec. 6.3): tabular SARSA(lambda) on the 10-feature state.

The agent maps a :class:`~bots.pacman.state.View` to its state index (0..2047) and
learns with :class:`rl.td.TabularSarsaLambda` (Eqs. 6.3.2-6.3.5, replacing traces);
the reward is Table 6.2, built from a tick's events (:func:`reward`). It is an agent of
the Ms. Pac-Man contract (bots/pacman/contract.py): with ``learning`` it acts
epsilon-greedily and learns in ``observe`` (Algorithm 6.1), else it plays greedily.

    agent = RLPacman.load(shipped_model())           # the table trained on pink: plays greedily
    agent = RLPacman(seed=0, learning=True)          # learns: act, then observe the outcome
    decision = agent.act(observation)
    agent.observe(outcome)
    agent.save("qtable.npz")

Measured on our engine (thesis ghosts): with epsilon 0.05 the second phase unlearns
following s5 in threatened states (34 % pink completion, against 46 % with epsilon 0 and 52 %
for the phase-1 table alone), so the default is epsilon 0: exploration then comes from the
initial table's ties and from the ghosts' randomness. The shipped table is exactly
``arena train rl-pacman -o bots/pacman/models/rl-pacman.npz`` (defaults, seed 0;
docs/pacman.md, section 6).

Model files are versioned ``.npz`` (``format`` "rl-pacman", version 1): the Q-table
(2048 x 4), the hyper-parameters and the episodes learned.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np

from arena.bots import modelfile
from arena.bots.modelfile import ModelFileError
from arena.bots.pacman.contract import Decision, Observation, Outcome
from arena.bots.pacman.state import N_STATES, View, features
from arena.rl.core import Transition
from arena.rl.td import TabularSarsaLambda, TDConfig
from arena.server.pacman_protocol import DEATH, GHOST_EATEN, PILL, POWER_PILL, WALL

N_ACTIONS = 4  # north, west, south, east
MODEL_FORMAT, MODEL_VERSION = "rl-pacman", 1


@dataclass(frozen=True)
class RLPacmanConfig:
    """Every hyper-parameter of RL-PacMan: learning (Sec. 6.4) and the reward table (Table 6.2).

    ``epsilon`` is the exploration rate of epsilon-greedy (the thesis gives no value),
    multiplied by ``epsilon_decay`` after every episode. Algorithm 6.1 starts from an
    arbitrary Q0; ours (:func:`initial_q`) leans towards s5: an all-zero table would make
    every action not yet tried in a state look better than the tried ones (the rewards are
    mostly negative), so the greedy policy would pick untried moves in rare, dangerous states."""

    alpha: float = 0.01
    gamma: float = 0.99
    lam: float = 0.8
    epsilon: float = 0.0  # measured: 0.05 learns a worse table on our engine (see the module notes)
    epsilon_decay: float = 1.0
    reward_step: float = -0.5  # a move that ate nothing
    reward_lose: float = -35.0  # eaten by a non-scared ghost
    reward_wall: float = -100.0  # the requested direction is a wall
    reward_ghost: float = 1.2  # ate a scared ghost
    reward_pill: float = 1.2  # ate a pill or a power pill
    prior: float = 10.0  # Q0(s, a) = 0 for a = s5 (the target's direction), -prior otherwise

    def td(self) -> TDConfig:
        return TDConfig(
            alpha=self.alpha,
            lam=self.lam,
            gamma=self.gamma,
            trace="replacing",
            epsilon=self.epsilon,
            epsilon_decay=self.epsilon_decay,
        )


def initial_q(prior: float) -> np.ndarray:
    """Q0: 0 for the action that follows s5 (the state's target direction), -``prior`` otherwise."""
    q = np.full((N_STATES, N_ACTIONS), -float(prior))
    q[np.arange(N_STATES), np.arange(N_STATES) // 512] = 0.0
    return q


def reward(events: int, config: RLPacmanConfig = RLPacmanConfig()) -> float:
    """Table 6.2 for one tick's events: +1.2 for a pill or a power pill (the thesis counts
    power pills among the pills), +1.2 for a scared ghost eaten, -35 for being caught,
    -100 for a move into a wall, -0.5 for a step that ate nothing; the terms add up.

    >>> reward(PILL), reward(0), reward(WALL), reward(DEATH), reward(PILL | GHOST_EATEN)
    (1.2, -0.5, -100.5, -35.5, 2.4)
    """
    r = 0.0
    ate = events & (PILL | POWER_PILL | GHOST_EATEN)
    if events & (PILL | POWER_PILL):
        r += config.reward_pill
    if events & GHOST_EATEN:
        r += config.reward_ghost
    if not ate:
        r += config.reward_step
    if events & DEATH:
        r += config.reward_lose
    if events & WALL:
        r += config.reward_wall
    return r


def rewards(events: np.ndarray, config: RLPacmanConfig = RLPacmanConfig()) -> np.ndarray:
    """:func:`reward` of each tick's events in ``events`` (an array of event masks), the same floats.

    >>> rewards(np.array([PILL, 0, WALL, DEATH, PILL | GHOST_EATEN])).tolist()
    [1.2, -0.5, -100.5, -35.5, 2.4]
    """
    events = np.asarray(events)
    r = np.zeros(events.shape)
    r += np.where(events & (PILL | POWER_PILL), config.reward_pill, 0.0)
    r += np.where(events & GHOST_EATEN, config.reward_ghost, 0.0)
    r += np.where(events & (PILL | POWER_PILL | GHOST_EATEN), 0.0, config.reward_step)
    r += np.where(events & DEATH, config.reward_lose, 0.0)
    r += np.where(events & WALL, config.reward_wall, 0.0)
    return r


class RLPacman:
    """The agent (the contract's :class:`~bots.pacman.contract.Learner`): act / observe,
    learning while ``learning`` is set, greedy play otherwise; save / load."""

    name = "rl-pacman"

    def __init__(
        self,
        config: RLPacmanConfig = RLPacmanConfig(),
        seed: int | None = 0,
        q: np.ndarray | None = None,
        episodes: int = 0,
        learning: bool = False,
    ):
        self.config = config
        q = initial_q(config.prior) if q is None else q
        self.learner = TabularSarsaLambda(N_STATES, N_ACTIONS, config.td(), seed=seed, q=q)
        self.learner.episodes = episodes
        self.learning = learning
        self._state: int | None = None
        self._action: int | None = None

    @property
    def q(self) -> np.ndarray:
        return self.learner.q

    @property
    def episodes(self) -> int:
        return self.learner.episodes

    @staticmethod
    def state_index(view: View) -> int:
        return features(view).row

    def greedy(self, view: View) -> int:
        """The greedy action (ties at random), no learning."""
        return self.learner.greedy(self.state_index(view))

    def level_started(self, level: int) -> None:
        """Nothing to prepare: an episode's trace is cleared by its last :meth:`observe`."""

    def act(self, observation: Observation) -> Decision:
        """Learning: the epsilon-greedy action (SARSA's a' once a transition has been
        observed), remembered for :meth:`observe`; else the greedy action."""
        if not self.learning:
            return Decision(self.greedy(observation.view))
        self._state = self.state_index(observation.view)
        self._action = self.learner.act(self._state)
        return Decision(self._action)

    def observe(self, outcome: Outcome) -> None:
        """Learning: the update for the tick that followed the last :meth:`act` (Algorithm 6.1,
        lines 6-10), with Table 6.2's reward of its events."""
        if not self.learning:
            return
        if self._state is None or self._action is None:
            raise RuntimeError("observe() before act()")
        nxt = self.state_index(outcome.observation.view)
        self.learner.observe(
            Transition(
                self._state,
                self._action,
                reward(outcome.events, self.config),
                nxt,
                outcome.terminated,
                outcome.truncated,
            )
        )
        self._state = None

    # -- model files ----------------------------------------------------------------

    def save(self, path: str | Path) -> None:
        modelfile.write(
            path,
            MODEL_FORMAT,
            MODEL_VERSION,
            {"q": self.q, "episodes": np.int64(self.episodes), "config": np.str_(json.dumps(asdict(self.config)))},
        )

    @classmethod
    def load(cls, path: str | Path, seed: int | None = 0, learning: bool = False) -> RLPacman:
        """A saved agent (playing, unless ``learning``); a bad file raises :class:`ModelFileError`
        naming the file and the problem."""
        entries = modelfile.read(path, MODEL_FORMAT, MODEL_VERSION)
        q = modelfile.entry(entries, "q", (N_STATES, N_ACTIONS), path)
        episodes = int(modelfile.entry(entries, "episodes", (), path, "i"))
        raw = str(modelfile.entry(entries, "config", (), path, "U"))
        try:
            values = json.loads(raw)
            known = {f.name for f in fields(RLPacmanConfig)}
            if not isinstance(values, dict) or set(values) - known:
                raise ValueError(f"unknown keys {sorted(set(values) - known)}")
            config = RLPacmanConfig(**values)
        except (ValueError, TypeError) as e:
            raise ModelFileError(f"{path}: entry 'config' is not RL-PacMan's hyper-parameters ({e})") from None
        return cls(config, seed=seed, q=q, episodes=episodes, learning=learning)


def shipped_model() -> Path:
    """The Q-table trained on pink that ships with the package (``arena train rl-pacman``)."""
    return Path(__file__).parent / "models" / "rl-pacman.npz"
