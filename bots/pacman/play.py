"""Any Ms. Pac-Man agent plays ``arena serve pacman`` through the socket, using only the protocol.

:class:`PacmanClient` speaks the Ms. Pac-Man ids (server/pacman_protocol.py) over the
AIBIRDS framing of :class:`bots.client.BirdsClient`. :func:`play_games` plays games with
an agent of the contract (bots/pacman/contract.py), driven as the engine-side loop drives
it: ``level_started``, then per tick ``act`` on the symbolic state, the move, and ``observe``
with the tick's events and the next state:

- lock-step (the server waits): read the symbolic state (73), decide, move (71), repeat;
- real time (the server ticks every 160 ms, Ms. Pac-Man's tile step at the Essex pace,
  ``pacman_protocol.TICK_SECONDS``, with the latest move): read the state, and whenever its
  tick is new, decide and send the move at once; each decision is timed, and one that took
  longer than a tick is counted as late (the server then plays the previous move). An outcome then carries the
  events the server reported since the previous move, and the first new state after it.

A game ends at game over (its last outcome terminated), at ``max_ticks`` (truncated), or
when the round's time is up: then without a last outcome, as the server answers nothing more.
``on_move(game, result)`` is told after every move and at the end, with the 0-based game and
its result so far (for a progress display: a game lasts until the last life is lost).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

from arena.bots.client import TEAM, BirdsClient, TimeUp, UnknownRequest, WrongGame
from arena.bots.pacman.contract import Agent, Observation, Outcome
from arena.server import pacman_protocol as pp
from arena.server.pacman_protocol import GAME_OVER, LEVEL_CLEAR
from arena.server.protocol import decode_json

MAX_TICKS = 100_000  # a game is ended here if it lasts that long


class PacmanClient(BirdsClient):
    """The agent side of the Ms. Pac-Man protocol (port 2005)."""

    def __init__(self, host: str = "127.0.0.1", port: int = 2005, timeout: float | None = 30.0):
        super().__init__(host, port, timeout)

    def check_game(self) -> None:
        """WrongGame if the server is an Angry Birds server: it does not know the Ms. Pac-Man
        request 73 (getPacmanState; docs/protocol.md, section 12). After a configure."""
        try:
            self.pacman_state()
        except UnknownRequest as e:
            raise WrongGame(
                f"this is an Angry Birds server (it does not know the Ms. Pac-Man request {e.request}, the state); "
                f"is {self.host}:{self.port} the Ms. Pac-Man server (arena serve pacman, port 2005)?"
            ) from None

    def pacman_state(self) -> dict[str, Any]:
        """Id 73: the symbolic state, decoded."""
        head = self._request(bytes([pp.PacMsg.GET_PACMAN_STATE]), 4, "get_pacman_state")
        n = int.from_bytes(head, "big", signed=True)
        if not 0 <= n <= 1 << 24:
            raise ValueError(f"get_pacman_state: a JSON length of {n}")
        return decode_json(head + self._read_exactly(n, "get_pacman_state", self.last_deadline))

    def move(self, direction: int) -> pp.TickResult:
        """Id 71: one tick in lock-step (in real time: the move for the coming ticks)."""
        return pp.decode_tick(self._request(pp.move(direction), pp.TICK_REPLY_BYTES, "move"))

    def advance(self, n: int) -> pp.TickResult:
        return pp.decode_tick(self._request(pp.advance(n), pp.TICK_REPLY_BYTES, "advance"))


@dataclass
class GameResult:
    score: int
    ticks: int
    level: int
    moves: int
    decision_ms: list[float] = field(default_factory=list)
    late: int = 0  # real time: decisions that took longer than a tick
    time_up: bool = False  # the round's time ran out during this game


def play_game(
    agent: Agent,
    client: PacmanClient,
    realtime: bool = False,
    max_ticks: int = MAX_TICKS,
    tick_seconds: float = pp.TICK_SECONDS,
    log: Callable[[str], None] | None = None,
    maze: int = 1,
    on_move: Callable[[GameResult], None] | None = None,
) -> GameResult:
    """Play the connection's current game (begun on 1-based ``maze``) until it is over (or
    ``max_ticks``, or the round's time is up: then the result so far, with ``time_up``);
    ``on_move(result)`` after every move and at the end."""
    result = GameResult(0, 0, 0, 0)
    agent.level_started(maze)
    try:
        return _play(agent, client, result, realtime, max_ticks, tick_seconds, log, on_move)
    except TimeUp:
        result.time_up = True
        return result


def _play(
    agent: Agent,
    client: PacmanClient,
    result: GameResult,
    realtime: bool,
    max_ticks: int,
    tick_seconds: float,
    log: Callable[[str], None] | None,
    on_move: Callable[[GameResult], None] | None,
) -> GameResult:
    last_tick, events, moved = -1, 0, False
    while True:
        state = client.pacman_state()
        result.score, result.ticks, result.level = state["score"], state["tick"], state["level"]
        over, capped = bool(state["game_over"]), state["tick"] >= max_ticks
        if realtime and not (over or capped) and state["tick"] == last_tick:
            time.sleep(tick_seconds / 10)
            continue
        observation = Observation.from_symbolic(state)
        if moved:
            agent.observe(Outcome(events, observation, over, capped and not over))
        if over or capped:
            if on_move:
                on_move(result)
            return result
        t0 = time.perf_counter()
        decision = agent.act(observation)
        spent = time.perf_counter() - t0
        result.decision_ms.append(1000 * spent)
        result.late += spent > tick_seconds
        reply = client.move(pp.NOOP if decision is None else decision.direction)
        result.moves += 1
        last_tick, events, moved = state["tick"], reply.events, True
        if log and reply.events & LEVEL_CLEAR:
            log(f"level cleared at tick {reply.tick}, score {reply.score}")
        if reply.events & GAME_OVER:  # the final score, should the time be up before the next state
            result.score, result.ticks = reply.score, reply.tick
        if on_move:
            on_move(result)


def play_games(
    agent: Agent,
    host: str,
    port: int,
    games: int = 1,
    team: int = TEAM,
    maze: int = 1,
    realtime: bool = False,
    max_ticks: int = MAX_TICKS,
    log: Callable[[str], None] | None = None,
    on_move: Callable[[int, GameResult], None] | None = None,
    tick_seconds: float = pp.TICK_SECONDS,
) -> list[GameResult]:
    """``games`` games of ``agent``, each a new game from ``maze`` (1-based, loadLevel), in real
    time against a server whose tick lasts ``tick_seconds``; ``on_move(k, result)`` after every
    move of game k (0-based)."""
    out: list[GameResult] = []
    client = PacmanClient(host, port)
    try:
        client.connect()
    except OSError as e:
        raise OSError(f"cannot reach the server at {host}:{port}: {e}") from e
    with client:
        client.configure(team)
        try:
            client.check_game()
        except TimeUp:
            return out
        for k in range(games):
            try:
                loaded = client.load_level(maze)
            except TimeUp:
                break
            if not loaded:
                raise ValueError(f"the server has no maze {maze}")
            moved = partial(on_move, k) if on_move else None
            out.append(play_game(agent, client, realtime, max_ticks, tick_seconds, log, maze, moved))
            r = out[-1]
            if log:
                log(
                    f"game {k + 1}: score {r.score}, {r.ticks} ticks, level {r.level + 1}"
                    + (" (the round's time is up)" if r.time_up else "")
                )
            if r.time_up:
                break
    return out


def summary(results: list[GameResult], realtime: bool = False) -> str:
    """The games' scores and the decision times (median, p99; late decisions in real time)."""
    times = sorted(t for r in results for t in r.decision_ms)
    if not times:
        return f"{len(results)} games"
    p99 = times[min(len(times) - 1, int(0.99 * len(times)))]
    return (
        f"{len(results)} games, average score {statistics.fmean(r.score for r in results):.0f}, "
        f"max {max(r.score for r in results)}; decision {statistics.median(times):.2f} ms median, "
        f"{p99:.2f} ms p99" + (f", {sum(r.late for r in results)} late" if realtime else "")
    )
