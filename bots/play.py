"""The play driver: an agent plays levels through the AIBIRDS socket, screenshot in, shot out.

After configure the client checks that the server is an Angry Birds one
(:meth:`BirdsClient.check_game`; a Ms. Pac-Man server raises WrongGame at once). For each
requested level: load it, then shot after shot: screenshot, ``vision.segment`` of the parts
the agent ``looks_at`` (an attempt's first screenshot is most often a picture seen before:
:class:`StartScenes` keeps its whole scene), ``agent.act``, a safe shot, then the game state
and the level's score (message 65), told to the agent as an :class:`Outcome` (reward = the
score gained; an agent that ``observes`` nothing is told nothing, and the score of a shot
that leaves the level in play is then asked only for the log). As the 2014 naive agent's,
an attempt begins with its screenshot, the state asked after each shot and each fruitless
screenshot. WON: the next level. LOST: restart, at most ``retries`` times (AngryBER's
training stays on a level until it is won, with such a cap). The agent never stalls: a
screenshot without a sling (a bird still in flight, a zoom), a shot the agent declines
(``act`` returns None) or the server rejects is retried, ``wait`` s apart, until
``patience`` screenshots in a row gave no shot; then the attempt counts as lost and the
level restarts. An attempt also ends after ``MAX_SHOTS`` shots, so every level ends after
at most ``retries + 1`` attempts of bounded length; with a ``shot_budget`` (a competition's
time per level, counted in shots) the level also ends once that many shots are spent, and
with a ``clock`` (seconds of play so far, e.g. the simulated time the server has played)
and ``level_seconds``, once that much of the clock has passed on the level. Play stops
cleanly when the server says the time is up or closes the connection.

**A competition round** (``round_seconds`` and a ``clock``): the agent has that much of the
clock for all the levels together and plays them in the order a level-selection strategy
picks (``selection``, by default :class:`~bots.selection.LevelSelection`), one attempt a
pick: a level picked again at once is restarted, another one loaded. The round ends when
its time is spent or the strategy picks nothing (docs/tournaments-and-replays.md, section 9).

    from arena.bots.naive import NaiveAgent
    from arena.bots.play import play, summary
    results = play(NaiveAgent(seed=0), "127.0.0.1", 2004, levels=[1, 2])
    print(summary(results))
"""

from __future__ import annotations

import hashlib
import statistics
import threading
import time
from collections import OrderedDict
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

from arena.bots.agent import Agent, Observation, Outcome
from arena.bots.client import TEAM, BirdsClient, ConnectionClosed, GameState, ServerTimeout, TimeUp
from arena.bots.selection import LevelSelection
from arena.vision.scene import Scene
from arena.vision.segmentation import PARTS, segment

RETRIES = 3  # restarts after a loss (docs/agents.md, section 2: up to 3)
PATIENCE = 5  # fruitless screenshots before the level restarts
WAIT = 0.2  # s between them
MAX_SHOTS = 50  # shots in one attempt before it counts as lost (no level has so many birds)


@dataclass
class LevelResult:
    """How one level went: the best score of a won attempt (0 if never won), shots and
    attempts taken, and per shot the decision time (screenshot received to shot sent)
    and vision's share of it, in ms."""

    level: int
    best_score: int = 0
    won: bool = False
    shots: int = 0
    attempts: int = 0
    stalls: int = 0  # attempts ended because no shot came
    decision_ms: list[float] = field(default_factory=list)
    vision_ms: list[float] = field(default_factory=list)


class _Stop(Exception):
    """The round is over (time up or connection gone): end play, keep the results."""


def play(
    agent: Agent,
    host: str = "127.0.0.1",
    port: int = 2004,
    team: int = TEAM,
    levels: Iterable[int] | None = None,
    retries: int = RETRIES,
    patience: int = PATIENCE,
    wait: float = WAIT,
    timeout: float | None = 60.0,
    log: Callable[[str], None] | None = print,
    shot_budget: int | None = None,
    clock: Callable[[], float] | None = None,
    level_seconds: float | None = None,
    progress: Callable[[int, int], None] | None = None,
    round_seconds: float | None = None,
    selection: Callable[[list[int]], LevelSelection] = LevelSelection,
) -> list[LevelResult]:
    """Play ``levels`` (1-based; default every level the server has) and return a result
    per level begun, in level order. ``log`` gets a line per shot (None: quiet);
    ``progress(done, total)`` is told the levels done (in a round: begun), first (0, total)
    once the server has said how many it has."""
    if retries < 0 or patience < 1:
        raise ValueError(f"retries must be >= 0 and patience >= 1 (got {retries}, {patience})")
    if clock is not None and (level_seconds is None) == (round_seconds is None):
        raise ValueError("a clock needs either a level's time budget (level_seconds) or a round's (round_seconds)")
    if clock is None and (level_seconds is not None or round_seconds is not None):
        raise ValueError("a time budget needs a clock")
    say = log or (lambda line: None)
    results: list[LevelResult] = []
    client = BirdsClient(host, port, timeout)
    try:
        client.connect()
    except OSError as e:
        raise OSError(f"cannot reach the server at {host}:{port}: {e}") from e
    player = _Player(client, agent, patience, wait, say, logs=log is not None)
    with client:
        try:
            config = client.configure(team)
            client.check_game()
            todo = list(levels) if levels is not None else list(range(1, config.levels + 1))
            bad = [n for n in todo if not 1 <= n <= config.levels]
            if bad:
                raise ValueError(f"levels {bad} are not on the server (it has 1-{config.levels})")
            tell = progress or (lambda done, total: None)
            tell(0, len(todo))
            if round_seconds is not None and clock is not None:
                player.round(results, selection(todo), clock, round_seconds, tell)
                return results
            for done, level in enumerate(todo, 1):
                result = LevelResult(level)
                results.append(result)
                spent = _budget(result, shot_budget, retries, clock, level_seconds)
                player.level(result, retries, spent)
                tell(done, len(todo))
        except TimeUp:
            say("the round's time is up")
        except (ConnectionClosed, ServerTimeout) as e:
            say(f"the server is gone: {e}")
        except _Stop as e:
            say(str(e))
    return results


def _budget(
    result: LevelResult,
    shot_budget: int | None,
    retries: int,
    clock: Callable[[], float] | None,
    level_seconds: float | None,
) -> Callable[[], bool]:
    """Whether the level's budget is spent: its shots, and its time on ``clock`` from now."""
    shots = MAX_SHOTS * (retries + 1) if shot_budget is None else shot_budget
    if clock is None or level_seconds is None:
        return lambda: result.shots >= shots
    start = clock()
    return lambda: result.shots >= shots or clock() - start >= level_seconds


@dataclass
class _Player:
    """An agent at a server: how long it waits for a shot (``patience`` screenshots ``wait`` s
    apart) and where its lines go (``say``; ``logs``: somewhere)."""

    client: BirdsClient
    agent: Agent
    patience: int
    wait: float
    say: Callable[[str], None]
    logs: bool = True
    first: tuple[np.ndarray, Scene] | None = None  # the last attempt's first screenshot and its scene

    @property
    def observes(self) -> bool:
        """Whether the agent is told the outcome of its shots (bots/agent.py): unless it says not."""
        return bool(getattr(self.agent, "observes", True))

    @property
    def looks_at(self) -> frozenset[str]:
        """The parts of a scene the agent reads (bots/agent.py): everything unless it says."""
        return frozenset(getattr(self.agent, "looks_at", PARTS))

    def see_first(self, frame: np.ndarray) -> Scene:
        """The scene of an attempt's first screenshot: the last attempt's if the pixels are the same
        (a restart), else :data:`STARTS`'."""
        if self.first is None or not np.array_equal(self.first[0], frame):
            self.first = (frame, STARTS.scene(frame))
        return self.first[1]

    def level(self, result: LevelResult, retries: int, spent: Callable[[], bool]) -> None:
        """The level of ``result``: attempts until it is won, ``retries`` restarts are used or the budget is spent."""
        client, level = self.client, result.level
        if not client.load_level(level):
            raise _Stop(f"the server refused to load level {level}")
        while result.attempts <= retries and not result.won and not spent():
            result.attempts += 1
            if result.attempts > 1 and not client.restart_level():
                raise _Stop(f"the server refused to restart level {level}")
            self.play_attempt(result, spent)

    def play_attempt(self, result: LevelResult, spent: Callable[[], bool]) -> tuple[bool, int]:
        """The attempt ``result.attempts`` at the loaded level: the agent told, played (:meth:`attempt`),
        the result's win and best score kept; whether it was won, and its score."""
        self.agent.level_started(result.level)
        state, score = self.attempt(result, spent)
        won = state is GameState.WON
        if won:
            result.won, result.best_score = True, max(result.best_score, score)
        self.say(f"level {result.level} attempt {result.attempts}: {state.name}, score {score}")
        return won, score

    def round(
        self,
        results: list[LevelResult],
        selection: LevelSelection,
        clock: Callable[[], float],
        seconds: float,
        tell: Callable[[int, int], None],
    ) -> None:
        """A competition round of ``seconds`` on ``clock``: attempt after attempt at the level
        ``selection`` picks, until it picks none or the time is spent; a result per level begun."""
        client, current, end = self.client, None, clock() + seconds
        by_level: dict[int, LevelResult] = {}
        try:
            while (level := selection.next_level(end - clock())) is not None:
                result = by_level.get(level)
                if result is None:
                    result = by_level[level] = LevelResult(level)
                    results.append(result)
                    tell(len(results), len(selection.books))
                if not (client.restart_level() if level == current else client.load_level(level)):
                    raise _Stop(f"the server refused to {'restart' if level == current else 'load'} level {level}")
                current = level
                start, shots = clock(), result.shots
                result.attempts += 1
                won, score = self.play_attempt(result, lambda: clock() >= end)
                selection.attempted(level, won, score, result.shots - shots, clock() - start)
        finally:  # also when the server says the time is up
            results.sort(key=lambda r: r.level)

    def attempt(self, result: LevelResult, spent: Callable[[], bool]) -> tuple[GameState, int]:
        """One attempt at the level, to WON, LOST, a stall or the level's budget spent;
        the final state and score."""
        client, agent, say = self.client, self.agent, self.say
        shots, score, fruitless = 0, 0, 0
        state = GameState.PLAYING  # just loaded: the first screenshot tells, as the 2014 agent's does
        while shots < MAX_SHOTS and not spent():
            if state in (GameState.WON, GameState.LOST):
                return state, client.level_score()
            if state is not GameState.PLAYING:  # a menu: the 2014 agent reloads the level
                client.load_level(result.level)
                agent.level_started(result.level)
                shots, score = 0, 0
            frame = client.screenshot()
            seen = time.perf_counter()
            scene = self.see_first(frame) if shots == 0 else segment(frame, self.looks_at)
            vision_done = time.perf_counter()
            decision = agent.act(Observation(frame, scene, result.level, shots)) if scene.sling else None
            if decision is not None:
                sent = time.perf_counter()
                if client.shoot(*decision.shot):
                    fruitless = 0
                    shots += 1
                    result.shots += 1
                    result.decision_ms.append((sent - seen) * 1000)
                    result.vision_ms.append((vision_done - seen) * 1000)
                    state = client.state()
                    ended = state in (GameState.WON, GameState.LOST)
                    if ended or self.observes or self.logs:  # no one reads the score of a shot that played on
                        new_score = client.level_score()  # asked after the state: final if that is WON or LOST
                        if self.observes:
                            agent.observe(Outcome(new_score - score, state, new_score))
                        say(
                            f"level {result.level} attempt {result.attempts} shot {shots}: {decision.note} -> "
                            f"+{new_score - score} = {new_score}, {state.name} "
                            f"({result.decision_ms[-1]:.0f} ms, vision {result.vision_ms[-1]:.0f} ms)"
                        )
                        score = new_score
                    if ended:
                        return state, score
                    continue
            fruitless += 1
            why = "no sling" if scene.sling is None else "no shot" if decision is None else "shot rejected"
            if fruitless >= self.patience:
                say(f"level {result.level} attempt {result.attempts}: {why} {fruitless} times, restarting")
                result.stalls += 1
                return GameState.LOST, score
            time.sleep(self.wait)
            state = client.state()  # a win may have come late
        if state in (GameState.WON, GameState.LOST):  # a late win after the budget's last wait
            return state, client.level_score()
        return GameState.LOST, score


class StartScenes:
    """The scenes of the attempts' first screenshots, by the frame's SHA-1 (a cache key, twice as
    fast as SHA-256 on a 1.2 MB frame; no adversary picks the pixels), the last ``size``
    distinct ones: a level's starting picture comes again at every restart and in every run of a
    tournament, and segmenting is a function of the pixels alone. Thread-safe."""

    def __init__(self, size: int = 256):
        self.size = size
        self._scenes: OrderedDict[bytes, Scene] = OrderedDict()
        self._lock = threading.Lock()

    def scene(self, frame: np.ndarray) -> Scene:
        """``vision.segment(frame)``, or the scene it gave for the same pixels before."""
        pixels = np.ascontiguousarray(frame)
        digest = hashlib.sha1(f"{pixels.shape} {pixels.dtype.str}".encode(), usedforsecurity=False)
        digest.update(pixels.data)
        key = digest.digest()
        with self._lock:
            scene = self._scenes.get(key)
            if scene is not None:
                self._scenes.move_to_end(key)
                return scene
        scene = segment(frame)
        with self._lock:
            self._scenes[key] = scene
            while len(self._scenes) > self.size:
                self._scenes.popitem(last=False)
        return scene


STARTS = StartScenes()  # the play loop's, for every game played in this process


def summary(results: list[LevelResult]) -> str:
    """A plain-text table: per level the best score, won, shots, attempts, median decision
    and vision ms; then the totals."""
    rows = [("level", "score", "won", "shots", "attempts", "decision ms", "vision ms")]
    for r in results:
        rows.append(
            (
                str(r.level),
                str(r.best_score),
                "yes" if r.won else "no",
                str(r.shots),
                str(r.attempts),
                _median(r.decision_ms),
                _median(r.vision_ms),
            )
        )
    decisions = [t for r in results for t in r.decision_ms]
    visions = [t for r in results for t in r.vision_ms]
    rows.append(
        (
            "total",
            str(sum(r.best_score for r in results)),
            f"{sum(r.won for r in results)}/{len(results)}",
            str(sum(r.shots for r in results)),
            str(sum(r.attempts for r in results)),
            _median(decisions),
            _median(visions),
        )
    )
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.rjust(w) for cell, w in zip(row, widths)) for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    lines.insert(len(lines) - 1, lines[1])
    return "\n".join(lines)


def _median(values: list[float]) -> str:
    return f"{statistics.median(values):.1f}" if values else "-"
