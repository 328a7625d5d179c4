"""What every Ms. Pac-Man agent is to the play loops: a small object that turns what it sees
into a move and learns from what the move earned (the Ms. Pac-Man side of bots/agent.py).

An agent sees what a client of ``arena serve pacman`` sees: the symbolic state (id 73)
read as a :class:`~bots.pacman.state.View` (the maze graph, her tile and direction, the
ghosts, the pellets), with the tick, level, score and lives. It never sees the engine.
Two loops drive every agent the same way, the socket's (:func:`bots.pacman.play.play_game`)
and the engine's (``arena.pacman.episodes.run_episode``, training and the thesis' tables):

1. :meth:`Agent.level_started` as an episode begins (a game, or one single-life episode);
2. :meth:`Agent.act` for the move of the coming tick (None: keep going, the move 4);
3. the tick is played, then :meth:`Agent.observe` with its :class:`Outcome`: the tick's
   events, the observation after it, and whether the episode ended there.

An agent that learns (:class:`Learner`) does so in ``observe`` and keeps what it learned in
one file: RL-PacMan (SARSA(lambda), Eqs. 6.3.2-6.3.5, while its ``learning`` is set), the
tactic ensemble (its bandit, life after life).

>>> class Lazy:
...     name = "lazy"
...     def level_started(self, level): pass
...     def act(self, observation): return None
...     def observe(self, outcome): pass
>>> isinstance(Lazy(), Agent)
True
>>> Decision(3).direction, Decision(3, "east, to the pill").note
(3, 'east, to the pill')
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

from arena.bots.pacman.state import View, view_from_symbolic


@dataclass(frozen=True)
class Observation:
    """What the agent sees before a tick: the :class:`View`, the game's tick, its level
    (0-based: levels cleared or timed out so far), the score and the lives left."""

    view: View
    tick: int
    level: int
    score: int
    lives: int

    @classmethod
    def from_symbolic(cls, state: dict[str, Any]) -> Observation:
        """The observation of the server's symbolic state (id 73); ValueError if it is malformed."""
        try:
            return cls(
                view_from_symbolic(state),
                int(state["tick"]),
                int(state["level"]),
                int(state["score"]),
                int(state["lives"]),
            )
        except KeyError as e:
            raise ValueError(f"symbolic state: missing {e}") from None


@dataclass(frozen=True)
class Decision:
    """The move for the wire (0 north, 1 west, 2 south, 3 east, 4 keep going) and a one-line
    note for the log (e.g. the tactic that chose it)."""

    direction: int
    note: str = ""


@dataclass(frozen=True)
class Outcome:
    """What a tick brought: its events (the tick reply's bit mask, server/pacman_protocol.py),
    the observation after it, and whether the episode ended there (``terminated``: game
    over, or a single-life episode's level cleared) or was cut short (``truncated``: a
    time limit, the level's in a single-life episode or the loop's tick cap)."""

    events: int
    observation: Observation
    terminated: bool
    truncated: bool

    @property
    def done(self) -> bool:
        return self.terminated or self.truncated


@runtime_checkable
class Agent(Protocol):
    name: str

    def level_started(self, level: int) -> None:
        """An episode begins on maze ``level`` (1-based, as loadLevel counts them)."""

    def act(self, observation: Observation) -> Decision | None:
        """The move for the coming tick, or None to keep going."""

    def observe(self, outcome: Outcome) -> None:
        """Learn from the tick after the last :meth:`act` (a non-learning agent ignores it)."""


@runtime_checkable
class Learner(Agent, Protocol):
    """An agent whose learned state carries across episodes, runs and tournaments (one file)."""

    def save(self, path: str | Path) -> None: ...

    @classmethod
    def load(cls, path: str | Path) -> Learner: ...


__all__ = ["Agent", "Decision", "Learner", "Observation", "Outcome"]
