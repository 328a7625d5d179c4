"""RL-PacMan plays ``arena serve pacman`` through the socket, using only the protocol.

:class:`PacmanClient` speaks the Ms. Pac-Man ids (server/pacman_protocol.py) over the
AIBIRDS framing of :class:`bots.client.BirdsClient`. :func:`play_games` plays games:

- lock-step (the server waits): read the symbolic state (73), decide, move (71), repeat;
- real time (the server ticks 25 times a second with the latest move): read the state,
  and whenever its tick is new, decide and send the move at once; each decision is timed,
  and one that took longer than a tick is counted as late.

The agent is anything with ``greedy(view) -> direction`` (RL-PacMan, a search agent).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Callable, Protocol

from arena.bots.client import TEAM, BirdsClient, TimeUp
from arena.bots.pacman.agent import GAME_OVER, LEVEL_CLEAR
from arena.bots.pacman.state import View, view_from_symbolic
from arena.server import pacman_protocol as pp
from arena.server.protocol import decode_json



class Player(Protocol):
    def greedy(self, view: View) -> int: ...


class PacmanClient(BirdsClient):
    """The agent side of the Ms. Pac-Man protocol (port 2005)."""

    def __init__(self, host: str = "127.0.0.1", port: int = 2005, timeout: float | None = 30.0):
        super().__init__(host, port, timeout)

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


def play_game(player: Player, client: PacmanClient, realtime: bool = False, max_ticks: int = 100_000,
              tick_seconds: float = 0.04, log: Callable[[str], None] | None = None) -> GameResult:
    """Play the connection's current game until it is over (or ``max_ticks``, or the round's
    time is up: then the result so far, with ``time_up``)."""
    result = GameResult(0, 0, 0, 0)
    try:
        return _play(player, client, result, realtime, max_ticks, tick_seconds, log)
    except TimeUp:
        result.time_up = True
        return result


def _play(player: Player, client: PacmanClient, result: GameResult, realtime: bool, max_ticks: int,
          tick_seconds: float, log: Callable[[str], None] | None) -> GameResult:
    last_tick = -1
    while True:
        state = client.pacman_state()
        result.score, result.ticks, result.level = state["score"], state["tick"], state["level"]
        if state["game_over"] or state["tick"] >= max_ticks:
            return result
        if realtime and state["tick"] == last_tick:
            time.sleep(tick_seconds / 10)
            continue
        t0 = time.perf_counter()
        action = player.greedy(view_from_symbolic(state))
        spent = time.perf_counter() - t0
        result.decision_ms.append(1000 * spent)
        result.late += spent > tick_seconds
        reply = client.move(action)
        result.moves += 1
        last_tick = state["tick"]
        if log and reply.events & LEVEL_CLEAR:
            log(f"level cleared at tick {reply.tick}, score {reply.score}")
        if not realtime and reply.events & GAME_OVER:
            result.score, result.ticks = reply.score, reply.tick
            return result


def play_games(player: Player, host: str, port: int, games: int = 1, team: int = TEAM, maze: int = 1,
               realtime: bool = False, max_ticks: int = 100_000,
               log: Callable[[str], None] | None = None) -> list[GameResult]:
    """``games`` games, each a new game from ``maze`` (1-based, loadLevel)."""
    out = []
    with PacmanClient(host, port) as client:
        client.configure(team)
        for k in range(games):
            try:
                loaded = client.load_level(maze)
            except TimeUp:
                break
            if not loaded:
                raise ValueError(f"the server has no maze {maze}")
            out.append(play_game(player, client, realtime, max_ticks, log=log))
            r = out[-1]
            if log:
                log(f"game {k + 1}: score {r.score}, {r.ticks} ticks, level {r.level + 1}"
                    + (" (the round's time is up)" if r.time_up else ""))
            if r.time_up:
                break
    return out
