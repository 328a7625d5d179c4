"""The one registry of every game's agents, and the loader of a user's own.

An agent is named in three ways wherever arena takes one (``arena play``, ``arena
tournament --bots``, ``arena check-agent``, the demo):

- one of ours by name: ``naive``, ``angryber1``, ``angryber2`` (Angry Birds), ``rl-pacman``,
  ``mcts``, ``ensemble`` (Ms. Pac-Man);
- a Python file, ``path/to/bot.py`` or ``path/to/bot.py:ClassName``;
- a class in an importable module, ``package.module:ClassName``.

Without ``:ClassName`` a file must define exactly one agent class: one with the contract's
methods (``act``, ``observe``, ``level_started``; bots/agent.py, or bots/pacman/contract.py
for a class that says ``game = "pacman"``; docs/your-bot.md). The class is made with
``seed=`` when its constructor takes a seed, and from a model file with its ``load``
class method when ``--model`` names one.

>>> spec = resolve("naive")
>>> spec.name, spec.game
('naive', 'birds')
>>> resolve("nobody")
Traceback (most recent call last):
...
arena.errors.UsageError: unknown agent 'nobody': ours are ... or a file path/to/bot.py[:Class], or package.module:Class
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from arena.bots.agent import Agent
from arena.bots.angryber.agent import AngryBER, shipped_model
from arena.bots.naive import NaiveAgent
from arena.bots.pacman.agent import RLPacman
from arena.bots.pacman.agent import shipped_model as shipped_model_pacman
from arena.bots.pacman.ensemble import TacticEnsemble, shipped_ensemble
from arena.bots.pacman.mcts import MCTSConfig, MCTSPacman
from arena.errors import UsageError

CONTRACT = ("act", "observe", "level_started")  # the methods every agent has (bots/agent.py)
GAMES = ("birds", "pacman")


@dataclass(frozen=True)
class AgentSpec:
    """How to make one agent: its name, its game and ``make(seed, model, **options) -> agent``
    (``options``: the game's agent options, e.g. MCTS's ``iterations``; others ignore them)."""

    name: str
    game: str  # "birds" or "pacman"
    make: Callable[..., Any]
    about: str = ""  # one line for the help


def _naive(seed: int, model: str | None, **_: Any) -> Agent:
    if model is not None:
        raise UsageError("--model: the naive agent learns nothing and reads no model file")
    return NaiveAgent(seed=seed)


def _angryber(variant: str) -> Callable[[int, str | None], Agent]:
    def make(seed: int, model: str | None, **_: Any) -> Agent:
        agent = AngryBER.load(model or shipped_model(variant), seed=seed)
        if agent.name != variant:
            raise UsageError(f"--model {model}: an {agent.name} model, not {variant}")
        return agent

    return make


def _rl_pacman(seed: int, model: str | None, **_: Any) -> RLPacman:
    return RLPacman.load(model or shipped_model_pacman(), seed=seed)


def _mcts(
    seed: int, model: str | None, iterations: int = 0, budget_ms: float = 30.0, act: str = "direct", **_: Any
) -> MCTSPacman:
    """MCTS; with ``act="table"`` RL-PacMan's Q-table (``model``, default the shipped one) acts on its target."""
    table = RLPacman.load(model or shipped_model_pacman()).q if act == "table" else None
    return MCTSPacman(MCTSConfig(iterations=iterations, budget_ms=budget_ms, act=act), seed, table)


def _ensemble(seed: int, model: str | None, selection: str = "move", **_: Any) -> TacticEnsemble:
    return TacticEnsemble.load(model or shipped_ensemble(), seed=seed, selection=selection)


AGENTS: dict[str, AgentSpec] = {
    "naive": AgentSpec("naive", "birds", _naive, "the AIBIRDS 2014 naive agent: a random pig, low or high shot"),
    "angryber1": AgentSpec(
        "angryber1", "birds", _angryber("angryber1"), "AngryBER with the thesis' first feature set (Ch. 7)"
    ),
    "angryber2": AgentSpec(
        "angryber2", "birds", _angryber("angryber2"), "AngryBER with the second feature set (Ch. 7)"
    ),
    "rl-pacman": AgentSpec("rl-pacman", "pacman", _rl_pacman, "SARSA(lambda) on the 10-feature state (Ch. 6)"),
    "mcts": AgentSpec("mcts", "pacman", _mcts, "RL-PacMan's target (feature s5) chosen by tree search"),
    "ensemble": AgentSpec("ensemble", "pacman", _ensemble, "RL-PacMan tables by tactic; UCB1 picks one a move"),
}


USER_AGENT = re.compile(r"\S+\.py(:[A-Za-z_]\w*)?|[A-Za-z_][\w.]*:[A-Za-z_]\w*")


def is_user_agent(ref: str) -> bool:
    """Whether ``ref`` names a user's agent, ``path/to/bot.py[:Class]`` or ``module:Class``.

    >>> [is_user_agent(r) for r in ("./my_bot.py", "bots/x.py:Mine", "pkg.mod:Bot", "naive", "b X {host}:{port}")]
    [True, True, True, False, False]
    """
    return USER_AGENT.fullmatch(ref) is not None


def resolve(ref: str) -> AgentSpec:
    """The agent ``ref`` names: one of ours, ``path/to/bot.py[:Class]`` or ``module:Class``."""
    if ref in AGENTS:
        return AGENTS[ref]
    if not is_user_agent(ref):
        raise UsageError(
            f"unknown agent {ref!r}: ours are {', '.join(sorted(AGENTS))}; "
            "or a file path/to/bot.py[:Class], or package.module:Class"
        )
    cls = load_class(ref)
    game = getattr(cls, "game", "birds")
    if game not in GAMES:
        raise UsageError(f"agent {ref!r}: game = {game!r}, not one of {', '.join(GAMES)}")
    return AgentSpec(
        getattr(cls, "name", cls.__name__),
        game,
        lambda seed, model, **_: make_user_agent(cls, seed, model),
        (inspect.getdoc(cls) or "").split("\n")[0],
    )


def make_agent(ref: str, seed: int = 0, model: str | None = None, **options: Any) -> Any:
    """A fresh agent from its name, file or class (see the module doc)."""
    return resolve(ref).make(seed, model, **options)


def load_class(ref: str) -> type:
    """The agent class ``path/to/bot.py[:Class]`` or ``package.module:Class`` names."""
    where, sep, name = ref.rpartition(":")
    if not sep:
        where, name = ref, ""
    if where.endswith(".py"):
        module = _load_file(Path(where))
    else:
        try:
            module = importlib.import_module(where)
        except ImportError as e:
            raise UsageError(f"agent {ref!r}: cannot import {where!r}: {e}") from e
    if name:
        cls = getattr(module, name, None)
        if not inspect.isclass(cls):
            raise UsageError(f"agent {ref!r}: {module.__name__} has no class {name!r}")
        return cls
    found = [
        c
        for _, c in inspect.getmembers(module, inspect.isclass)
        if c.__module__ == module.__name__ and all(callable(getattr(c, m, None)) for m in CONTRACT)
    ]
    if len(found) != 1:
        names = ", ".join(c.__name__ for c in found) or "none"
        raise UsageError(
            f"agent {ref!r}: the file must define exactly one agent class (with "
            f"{', '.join(CONTRACT)}); it defines {names}: name one as {ref}:ClassName"
        )
    return found[0]


def _load_file(path: Path) -> Any:
    """Import a Python file as a module of its own (its folder on the path, for its imports)."""
    if not path.is_file():
        raise UsageError(f"agent file {path} does not exist")
    name = f"arena_user_agent_{path.stem}"
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise UsageError(f"agent file {path}: not a Python file")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses and pickling look their module up
    folder = str(path.resolve().parent)
    sys.path.insert(0, folder)
    try:
        spec.loader.exec_module(module)
    except Exception as e:
        del sys.modules[name]
        raise UsageError(f"agent file {path}: importing it failed: {type(e).__name__}: {e}") from e
    finally:
        sys.path.remove(folder)
    return module


def make_user_agent(cls: type, seed: int, model: str | None) -> Any:
    """A user's agent: ``cls.load(model)`` with a model file, else ``cls(seed=seed)`` or ``cls()``."""
    if model is not None:
        load = getattr(cls, "load", None)
        if not callable(load):
            raise UsageError(f"--model: {cls.__name__} has no load(path) class method")
        return load(model)
    try:
        takes_seed = "seed" in inspect.signature(cls).parameters
    except (TypeError, ValueError):
        takes_seed = False
    return cls(seed=seed) if takes_seed else cls()
