"""The tactic ensemble (thesis Sec. 6.3.3): RL-PacMan tables trained with different tactics,
and a UCB1 bandit choosing the tactic to follow.

Each member is RL-PacMan (:class:`TacticPacman`) whose 10 features are read with a
:class:`~bots.pacman.state.Tactic` (thesis, survival, greedy, hunter: bots/pacman/state.py),
trained with the same two phases as the plain agent. The thesis turns "the selection of the
most appropriate strategy" into a multi-armed bandit solved by UCB, "and based on this
strategy the best move is chosen"; it does not say what a pull of an arm is. Two readings,
by ``selection``:

- ``"move"`` (the default): a bandit at each move. Each member proposes its greedy move; when
  they all agree, that is the move, and when no ghost outside the lair is within
  ``calm_distance`` (10) steps, the first member's (``thesis``: with no ghost near, the
  members differ only in their ways to the food, which MCTS leaves to s5 as well).
  Otherwise the arms are the members, and a pull of one is a playout of ``horizon`` (30)
  ticks in the agent's forward model (bots/pacman/forward.py) in which that member's table
  plays every tick, valued in [0, 1] as MCTS values its playouts
  (:func:`~bots.pacman.mcts.playout_value`: 0 if she dies, 1 if she clears the maze, else
  survival, points and closing in on the food). UCB1 (``mean + c * sqrt(ln n / n_k)``, an
  untried member first) spends ``pulls`` (12) playouts; the member with the largest mean
  (the earlier on a tie) is followed for this move. The j-th pull of every member plays the
  same future (the same ghosts' random choices and speed phases: common random numbers), so
  the members are compared on equal terms. Choosing, at every move, among the members by
  their simulated futures is a rollout of several base policies (Chang, Givan and Chong's
  "parallel rollout"): in an exact model it does at least as well as the best member.
- ``"life"``: a bandit over whole lives. At the start of each life :meth:`start_life` picks
  the member of the largest UCB1 value, and :meth:`end_life` rewards it with the life's
  score divided by ``score_scale`` (clipped to 1). The counts and sums persist across games
  and in the ensemble's file. A choice per life can at best equal the best member
  (docs/pacman.md, section 9, measures it below its ``thesis`` member).

As an agent of the contract (bots/pacman/contract.py) the ensemble finds the lives in what
it observes: a life begins at the first move after the last one ended, and ends with a
tick that kills her or with the end of the episode (a game over, a cleared level of a
single-life episode, a time limit); its score is the points scored from its first move on.

Files are versioned ``.npz`` (``format`` "rl-pacman-ensemble", version 1): the tactics'
names, their Q-tables (k x 2048 x 4), the per-life bandit's counts and reward sums, ``c``
and ``score_scale``.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from arena.bots import modelfile
from arena.bots.modelfile import ModelFileError
from arena.bots.pacman.agent import N_ACTIONS, RLPacman, RLPacmanConfig
from arena.bots.pacman.contract import Decision, Observation, Outcome
from arena.bots.pacman.forward import ModelRules, Sim
from arena.bots.pacman.mcts import calm, playout_value, ucb1
from arena.bots.pacman.state import N_STATES, THESIS, Tactic, View, features, tactic_named
from arena.server.pacman_protocol import DEATH

ENSEMBLE_FORMAT, ENSEMBLE_VERSION = "rl-pacman-ensemble", 1
DEFAULT_TACTICS = ("thesis", "survival", "greedy", "hunter")
SELECTIONS = ("move", "life")


@dataclass(frozen=True)
class MoveBandit:
    """The per-move bandit's settings (``selection="move"``, the module docstring)."""

    pulls: int = 12  # playouts a decision, over all the members
    horizon: int = 30  # ticks of a playout
    c: float = 0.7  # UCB1's exploration constant (playout values lie in [0, 1])
    calm_distance: int = 10  # no ghost out of the lair this near: the first member's move, no playout (0: always)
    rules: ModelRules = field(default_factory=ModelRules)

    def __post_init__(self) -> None:
        if self.pulls < 1 or self.horizon < 1:
            raise ValueError(f"MoveBandit: pulls {self.pulls} and horizon {self.horizon} must be at least 1")


class TacticPacman(RLPacman):
    """RL-PacMan whose state is read with ``tactic`` (learning and playing as RL-PacMan)."""

    def __init__(
        self,
        tactic: Tactic = THESIS,
        config: RLPacmanConfig = RLPacmanConfig(),
        seed: int | None = 0,
        q: np.ndarray | None = None,
        episodes: int = 0,
        learning: bool = False,
    ):
        super().__init__(config, seed=seed, q=q, episodes=episodes, learning=learning)
        self.tactic = tactic
        self.name = f"rl-pacman-{tactic.name}"

    def state_index(self, view: View) -> int:  # type: ignore[override]
        return features(view, self.tactic).row


class TacticEnsemble:
    """Members by tactic and a UCB1 bandit over them, choosing at each move or for each life
    (``selection``, the module docstring); an agent of the contract. ``c``, ``score_scale``,
    ``counts`` and ``sums`` are the per-life bandit's, ``bandit`` the per-move one's, ``seed``
    that of the playouts' futures."""

    name = "ensemble"

    def __init__(
        self,
        members: Sequence[TacticPacman],
        c: float = 2**0.5,
        score_scale: float = 5000.0,
        counts: np.ndarray | None = None,
        sums: np.ndarray | None = None,
        selection: str = "move",
        bandit: MoveBandit = MoveBandit(),
        seed: int | None = 0,
    ):
        if not members:
            raise ValueError("a tactic ensemble needs at least one member")
        if score_scale <= 0:
            raise ValueError(f"score_scale {score_scale}: must be positive")
        if selection not in SELECTIONS:
            raise ValueError(f"selection {selection!r}: one of {', '.join(SELECTIONS)}")
        self.selection, self.bandit, self.rng = selection, bandit, random.Random(seed)
        self.members = list(members)
        self.c, self.score_scale = float(c), float(score_scale)
        k = len(self.members)
        self.counts = np.zeros(k, np.int64) if counts is None else np.asarray(counts, np.int64).copy()
        self.sums = np.zeros(k) if sums is None else np.asarray(sums, float).copy()
        if self.counts.shape != (k,) or self.sums.shape != (k,):
            raise ValueError(f"counts and sums need one value per member ({k})")
        self.followed = np.zeros(k, np.int64)  # per member, the moves it was followed where they disagreed
        self.current: int | None = None
        self._life_start = self._score = 0  # the score at the life's first move, and the latest

    @property
    def tactics(self) -> list[str]:
        return [m.tactic.name for m in self.members]

    def choose(self) -> int:
        """The member UCB1 picks: an untried one first (in order), else the largest UCB1 value."""
        untried = np.flatnonzero(self.counts == 0)
        if len(untried):
            return int(untried[0])
        n = int(self.counts.sum())
        values = [ucb1(s / c, n, int(c), self.c) for s, c in zip(self.sums, self.counts)]
        return int(np.argmax(values))

    def start_life(self) -> str:
        """Pick the tactic for the life that begins; its name."""
        self.current = self.choose()
        return self.tactics[self.current]

    def end_life(self, score: float) -> None:
        """The life that ends scored ``score`` points: the current member's reward."""
        if self.current is None:
            raise RuntimeError("end_life() without start_life()")
        self.counts[self.current] += 1
        self.sums[self.current] += min(1.0, max(0.0, score / self.score_scale))
        self.current = None

    def level_started(self, level: int) -> None:
        """A life left open by an episode that ended unseen ends with the score last observed."""
        self._end_life()

    def pull(self, member: TacticPacman, start: Sim, future: int, food: list[int], d0: int) -> float:
        """One playout of ``member``'s table from ``start`` in the future seeded ``future``; its value."""
        sim = start.copy()
        sim.rng = random.Random(future)
        sim.gacc = [int(sim.rng.random() * 100) for _ in sim.gacc]  # the View has no speed phases
        for _ in range(self.bandit.horizon):
            if sim.dead or sim.cleared:
                break
            sim.step(member.greedy(sim.view()))
        return playout_value(sim, food, d0, self.bandit.horizon)

    def move_choice(self, view: View) -> tuple[int, int]:
        """The per-move bandit (the module docstring): the member followed and its move."""
        bandit, k = self.bandit, len(self.members)
        if calm(view, bandit.calm_distance):
            return 0, self.members[0].greedy(view)
        moves = [m.greedy(view) for m in self.members]
        if len(set(moves)) == 1:
            return 0, moves[0]
        start = Sim(view, bandit.rules)
        food = np.flatnonzero(view.pellet).tolist()
        d0 = min((start.t.dist[start.pac][n] for n in food), default=0)
        futures: list[int] = []
        counts, sums = [0] * k, [0.0] * k
        for n in range(bandit.pulls):
            untried = [i for i in range(k) if counts[i] == 0]
            i = (
                untried[0]
                if untried
                else max(range(k), key=lambda j: ucb1(sums[j] / counts[j], n, counts[j], bandit.c))
            )
            if counts[i] == len(futures):
                futures.append(self.rng.getrandbits(64))
            sums[i] += self.pull(self.members[i], start, futures[counts[i]], food, d0)
            counts[i] += 1
        best = max(range(k), key=lambda j: (sums[j] / counts[j] if counts[j] else -1.0, -j))
        self.followed[best] += 1
        return best, moves[best]

    def act(self, observation: Observation) -> Decision:
        """The per-move bandit's choice, or the current life's member's greedy move (a life
        starts when none is in progress)."""
        if self.selection == "move":
            best, move = self.move_choice(observation.view)
            return Decision(move, self.tactics[best])
        if self.current is None:
            self.start_life()
            self._life_start = observation.score
        self._score = observation.score
        current = self.current
        assert current is not None  # start_life() chose it
        return Decision(self.members[current].greedy(observation.view), self.tactics[current])

    def observe(self, outcome: Outcome) -> None:
        """A tick that kills her, or the episode's last, ends the life with its score."""
        self._score = outcome.observation.score
        if outcome.events & DEATH or outcome.done:
            self._end_life()

    def _end_life(self) -> None:
        if self.current is not None:
            self.end_life(self._score - self._life_start)

    # -- files ---------------------------------------------------------------------

    def save(self, path: str | Path) -> None:
        modelfile.write(
            path,
            ENSEMBLE_FORMAT,
            ENSEMBLE_VERSION,
            {
                "tactics": np.array(self.tactics),
                "q": np.stack([m.q for m in self.members]),
                "counts": self.counts,
                "sums": self.sums,
                "c": np.float64(self.c),
                "score_scale": np.float64(self.score_scale),
            },
        )

    @classmethod
    def load(
        cls, path: str | Path, seed: int | None = 0, selection: str = "move", bandit: MoveBandit = MoveBandit()
    ) -> TacticEnsemble:
        """A saved ensemble, choosing by ``selection``; a bad file raises :class:`ModelFileError`
        naming the file and the problem."""
        entries = modelfile.read(path, ENSEMBLE_FORMAT, ENSEMBLE_VERSION)
        names = modelfile.entry(entries, "tactics", (-1,), path, "U")
        k = len(names)
        q = modelfile.entry(entries, "q", (k, N_STATES, N_ACTIONS), path)
        counts = modelfile.entry(entries, "counts", (k,), path, "i")
        sums = modelfile.entry(entries, "sums", (k,), path)
        try:
            tactics = [tactic_named(str(n)) for n in names]
        except ValueError as e:
            raise ModelFileError(f"{path}: entry 'tactics': {e}") from None
        members = [TacticPacman(t, seed=seed, q=q[i].copy()) for i, t in enumerate(tactics)]
        return cls(
            members,
            float(modelfile.entry(entries, "c", (), path)),
            float(modelfile.entry(entries, "score_scale", (), path)),
            counts,
            sums,
            selection,
            bandit,
            seed,
        )


def shipped_ensemble() -> Path:
    """The ensemble trained on pink that ships with the package (``arena train rl-pacman-ensemble``)."""
    return Path(__file__).parent / "models" / "rl-pacman-ensemble.npz"


__all__ = ["DEFAULT_TACTICS", "SELECTIONS", "MoveBandit", "TacticEnsemble", "TacticPacman", "shipped_ensemble"]
