"""What every Angry Birds agent is to ``arena play`` and the tournament: a small object that
turns what it sees into a shot and learns from what the shot earned.

An agent sees only what an AIBIRDS competitor sees: the screenshot (and the Scene our
vision makes of it), the level number and the score the server reports. It never sees
the simulator. The driver (``bots.play``) asks :meth:`Agent.act` for a shot, plays it
through the socket in safe mode, and tells the agent the outcome with
:meth:`Agent.observe`; :meth:`Agent.level_started` marks a new attempt at a level. An agent
that reads only some parts of the Scene may say which in a ``looks_at`` attribute (a subset of
``vision.segmentation.PARTS``): the driver's vision then looks for only those (and the sling
and the birds, always); without one, for everything. An agent whose :meth:`Agent.observe` does
nothing may say so with ``observes = False``: the driver then tells it no outcome (and need not
ask the score of a shot that leaves the level in play).

>>> class Lazy:
...     name = "lazy"
...     def level_started(self, level): pass
...     def act(self, observation): return None
...     def observe(self, outcome): pass
>>> isinstance(Lazy(), Agent)
True
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np

from arena.server.protocol import GameState
from arena.vision.scene import Point, Scene


@dataclass(frozen=True)
class Observation:
    """What the agent sees before a shot: the screenshot, our vision's Scene of it (at least the
    parts the agent ``looks_at``), the level (1-based) and how many shots this attempt at the
    level has taken."""

    frame: np.ndarray
    scene: Scene
    level: int
    shots: int


@dataclass(frozen=True)
class Decision:
    """A shot for the wire, ``(fx, fy, dx, dy, t1, t2)`` in screenshot pixels and ms, with
    what it aims at and a one-line note for the log (e.g. "pig at (612, 380), low")."""

    shot: tuple[int, int, int, int, int, int]
    target: Point | None = None
    note: str = ""


@dataclass(frozen=True)
class Outcome:
    """What a shot earned: the level score gained (the thesis' reward), the game state after
    it and the level's score so far."""

    reward: int
    state: GameState
    score: int


@runtime_checkable
class Agent(Protocol):
    name: str

    def level_started(self, level: int) -> None:
        """A (new or repeated) attempt at ``level`` begins."""

    def act(self, observation: Observation) -> Decision | None:
        """The next shot, or None when the agent cannot shoot from this screenshot."""

    def observe(self, outcome: Outcome) -> None:
        """Learn from the last shot's outcome (a non-learning agent ignores it)."""


@runtime_checkable
class Learner(Agent, Protocol):
    """An agent whose learned state carries across levels, runs and tournaments (one file)."""

    def save(self, path: str | Path) -> None: ...

    @classmethod
    def load(cls, path: str | Path) -> Learner: ...
