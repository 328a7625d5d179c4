"""``arena check-agent``: play an Angry Birds agent for a few levels against a real server
and report, in plain words, every breach of the agent contract (bots/agent.py,
docs/your-bot.md), in the spirit of Gymnasium's ``check_env``.

The agent plays through the socket exactly as in ``arena play``, wrapped so that each
call of the contract is checked:

- it can be made, and has a ``name`` and the methods ``level_started``, ``act``, ``observe``;
- ``act`` returns a :class:`~arena.bots.agent.Decision` or None, never raises, and decides
  within ``decision_seconds``;
- a decision's shot is six whole numbers ``(fx, fy, dx, dy, t1, t2)`` whose press point
  ``(fx, fy)`` lies on the 840 x 480 screenshot, with tap times >= 0 (the release point
  ``fx + dx, fy + dy`` may lie beyond it: the 2014 agents drag ten sling heights back);
- ``level_started`` and ``observe`` never raise;
- a learning agent's ``save`` writes a file its class's ``load`` reads back.

A breached call is not passed on (a bad shot is not sent; an exception is caught), so one
run reports every breach, each with the level and shot where it happened.

**Decision time.** The AIBIRDS competition gives about 3 minutes of play a level
(docs/protocol.md, "Rounds and time"). A level has up to 8 birds and each shot's flight and
settling takes some 10 s of that in the real game, which leaves about 10 s a decision: the
default ``decision_seconds``.
"""

from __future__ import annotations

import tempfile
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from arena.agents import CONTRACT, resolve
from arena.bots.agent import Decision, Observation, Outcome
from arena.bots.play import LevelResult, play
from arena.errors import UsageError
from arena.local import local_birds_server
from arena.tournament.config import pack_levels

LEVELS = "tutorial:1-3"
DECISION_SECONDS = 10.0
WIDTH, HEIGHT = 840, 480


@dataclass(frozen=True)
class Breach:
    """One broken rule: what, where (level and shot, or the call) and the detail."""

    rule: str
    where: str
    detail: str = ""

    def line(self) -> str:
        return f"{self.where}: {self.rule}" + (f" ({self.detail})" if self.detail else "")


@dataclass
class Report:
    """What :func:`check_agent` found: the breaches, and how the agent played."""

    agent: str
    breaches: list[Breach] = field(default_factory=list)
    results: list[LevelResult] = field(default_factory=list)
    decisions: int = 0
    slowest: float = 0.0  # seconds

    @property
    def ok(self) -> bool:
        return not self.breaches

    def text(self) -> str:
        won = sum(r.won for r in self.results)
        played = (
            f"{self.agent}: {len(self.results)} level(s) played, {won} won, {self.decisions} decision(s), "
            f"the slowest {self.slowest:.2f} s"
        )
        if self.ok:
            return f"{played}\nok: no breach of the agent contract"
        rules: dict[str, list[Breach]] = {}
        for b in self.breaches:
            rules.setdefault(b.rule, []).append(b)
        lines = [
            f"  - {same[0].line()}" + (f", and {len(same) - 1} more time(s)" if len(same) > 1 else "")
            for same in rules.values()
        ]
        return "\n".join([played, f"{len(self.breaches)} breach(es) of the agent contract:", *lines])


def shot_problem(decision: Any) -> str | None:
    """What is wrong with ``act``'s return value, or None when it is a valid decision.

    >>> shot_problem(Decision((100, 350, -60, 40, 0, 0)))
    >>> shot_problem((100, 350, -60, 40, 0, 0))
    'act must return a Decision or None, not tuple'
    >>> shot_problem(Decision((900, 350, -60, 40, 0, 0)))
    'the press point (900, 350) is outside the 840 x 480 screenshot'
    """
    if not isinstance(decision, Decision):
        return f"act must return a Decision or None, not {type(decision).__name__}"
    shot = decision.shot
    if not (isinstance(shot, tuple) and len(shot) == 6):
        return f"a Decision's shot must be a tuple (fx, fy, dx, dy, t1, t2), not {shot!r}"
    if not all(isinstance(v, int) and not isinstance(v, bool) for v in shot):
        return f"a shot's six values must be whole numbers (int), got {shot!r}"
    fx, fy, _, _, t1, t2 = shot
    if not (0 <= fx < WIDTH and 0 <= fy < HEIGHT):
        return f"the press point ({fx}, {fy}) is outside the {WIDTH} x {HEIGHT} screenshot"
    if t1 < 0 or t2 < 0:
        return f"tap times must be >= 0 ms, got t1 {t1}, t2 {t2}"
    return None


class Checked:
    """The agent behind a checker: every call of the contract timed, caught and checked."""

    def __init__(self, agent: Any, report: Report, decision_seconds: float):
        self.agent, self.report, self.limit = agent, report, decision_seconds
        self.name = getattr(agent, "name", type(agent).__name__)
        self.level, self.shots = 0, 0

    def _where(self) -> str:
        return f"level {self.level} shot {self.shots + 1}"

    def _call(self, method: str, *args: Any) -> tuple[bool, Any]:
        try:
            return True, getattr(self.agent, method)(*args)
        except Exception as e:
            frame = traceback.extract_tb(e.__traceback__)[-1]
            self.report.breaches.append(
                Breach(
                    f"{method} raised {type(e).__name__}: {e}",
                    self._where(),
                    f"{Path(frame.filename).name}:{frame.lineno}",
                )
            )
            return False, None

    def level_started(self, level: int) -> None:
        self.level, self.shots = level, 0
        self._call("level_started", level)

    def act(self, observation: Observation) -> Decision | None:
        start = time.perf_counter()
        ok, decision = self._call("act", observation)
        seconds = time.perf_counter() - start
        self.report.decisions += 1
        self.report.slowest = max(self.report.slowest, seconds)
        if seconds > self.limit:
            self.report.breaches.append(
                Breach(f"act took {seconds:.1f} s, more than the {self.limit:g} s a decision may take", self._where())
            )
        if not ok or decision is None:
            return None
        problem = shot_problem(decision)
        if problem:
            self.report.breaches.append(Breach(problem, self._where()))
            return None
        return decision

    def observe(self, outcome: Outcome) -> None:
        self.shots += 1
        self._call("observe", outcome)


def check_agent(
    ref: str, levels: str = LEVELS, seed: int = 0, decision_seconds: float = DECISION_SECONDS, model: str | None = None
) -> Report:
    """Play the agent ``ref`` names (arena.agents) on ``levels`` against a server of our own
    on a free port; the report of every breach."""
    report = Report(ref)
    try:
        spec = resolve(ref)
    except UsageError as e:
        report.breaches.append(Breach(str(e), "loading the agent"))
        return report
    report.agent = spec.name
    if spec.game != "birds":
        report.breaches.append(
            Breach(f"{spec.name} is a Ms. Pac-Man agent: check-agent plays Angry Birds levels", "the agent's game")
        )
        return report
    try:
        agent = spec.make(seed, model)
    except Exception as e:
        report.breaches.append(Breach(f"making the agent raised {type(e).__name__}: {e}", "the constructor"))
        return report
    missing = [m for m in CONTRACT if not callable(getattr(agent, m, None))]
    if not isinstance(getattr(agent, "name", None), str):
        missing.append("name (a str)")
    if missing:
        report.breaches.append(
            Breach(
                f"the agent lacks {', '.join(missing)}",
                "the agent",
                f"every agent has a name and the methods {', '.join(CONTRACT)}",
            )
        )
        return report
    paths = pack_levels(levels)
    with local_birds_server(paths, seed=seed) as (host, port):
        report.results = play(
            Checked(agent, report, decision_seconds), host, port, retries=0, patience=2, wait=0.05, log=None
        )
    if callable(getattr(agent, "save", None)):
        _check_save(agent, report)
    return report


def _check_save(agent: Any, report: Report) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "agent.npz"
        try:
            agent.save(path)
            type(agent).load(path)
        except Exception as e:
            report.breaches.append(
                Breach(
                    f"save then {type(agent).__name__}.load raised {type(e).__name__}: {e}", "saving what it learned"
                )
            )
