"""The Ms. Pac-Man server: the tile engine behind the AIBIRDS framing (server/pacman_protocol.py).

``arena serve pacman`` listens on port 2005. Each connection plays its own game over the server's maze
cycle; the best score of every team per starting maze is kept for the whole run. Requests are served from
one table, :data:`REQUESTS` (id -> handler, body, reply layout), as the Angry Birds server serves its
dialects (server/dialects.py). Robustness as there: requests are read exactly (the id, then the body within
``body_timeout``), every reply has its fixed size (a refused request gets its layout's "no" form), an
unknown id gets ``[0]`` and ends the connection (its body's length is unknown; server/connection.py), the
team is set once (a configure with another id gets ``[0][0][0]``), score lists hold one entry per maze,
many clients are served at once, and ``record_dir`` gets one JSON-lines record per connection: its header
(server/records.py: the mazes with their text, the rules profile and the ghost policy), each game's seed
and start maze (from its first tick: a game left unplayed is not recorded), every tick's move and result,
and each game's end, enough for ``arena replay`` to re-simulate it with ``sim.pacman.Game``.

The round is the Angry Birds server's (server/round.py): ``round``, ``time_limit`` (minutes; none:
configure reports 127, ``protocol.NO_TIME_LIMIT``) and the roster ``teams``; configure replies
``[round][minutes][mazes]`` or ``[0][0][0]`` for a team id not on the roster, whose connection then has
every request refused; once the time is up every request gets ``[0xFF]``, the game in play ends (and is
recorded, not scored unless over), and clients are dropped ``drop_after`` seconds later.

Lock-step by default: the game waits for the agent. With ``realtime`` a clock thread (:func:`run_clock`)
plays a tick every ``tick_ms`` = 160 ms with the agent's latest move: Ms. Pac-Man's tile step at the Essex
competition's pace (``pacman_protocol.TICK_MS``, docs/pacman.md section 3, "Real time"); a move that comes
later than its tick leaves the previous one in force, as in Essex.
"""

from __future__ import annotations

import json
import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from arena.server import pacman_protocol as pp
from arena.server import protocol as p
from arena.server.connection import GameServer, RecordedConnection, Scoreboard
from arena.server.dialects import ACK, ANGRY_BIRDS_ONLY, NONE, Fixed, Pack, Request, Scores, Screenshot, table
from arena.server.pacman_protocol import PacMsg, TickResult
from arena.server.protocol import GameState
from arena.server.records import record_header
from arena.sim.pacman import MAZES, parse_maze_file, read_maze_file
from arena.sim.pacman.engine import GAME_OVER, GAME_TIMEOUT, NOOP, Game
from arena.sim.pacman.render import Renderer

log = logging.getLogger("arena.server.pacman")
NO_TICK = TickResult(0, 0, 0, 0)  # a rejected move or advance: zeros of the tick reply


@dataclass(frozen=True)
class Tick:
    """The 16-byte tick reply of 71 and 72 (``pacman_protocol.tick_reply``); refused: zeros."""

    def encode(self, result: TickResult) -> bytes:
        return pp.tick_reply(result)

    def refusal(self, levels: int, fields: tuple) -> bytes:
        return pp.tick_reply(NO_TICK)


@dataclass(frozen=True)
class Json:
    """``[len:i32][json]`` (61, 73); refused: ``{}``."""

    def encode(self, text: str) -> bytes:
        return p.json_reply(text)

    def refusal(self, levels: int, fields: tuple) -> bytes:
        return p.json_reply("{}")


#: The protocol as data (server/pacman_protocol.py): per id, the handler below, the body, the reply.
REQUESTS = table(
    Request(PacMsg.CONFIGURE, "configure", Fixed("i"), Pack("BBB")),
    Request(PacMsg.SCREENSHOT, "screenshot", NONE, Screenshot()),
    Request(PacMsg.GET_STATE, "state", NONE, Pack("B")),
    Request(PacMsg.GET_BEST_SCORES, "best_scores", NONE, Scores(counted=False)),
    Request(PacMsg.GET_MY_SCORE, "my_scores", NONE, Scores(counted=False)),
    Request(PacMsg.LOAD_LEVEL, "load_level", Fixed("B"), ACK),
    Request(PacMsg.RESTART_LEVEL, "restart_level", NONE, ACK),
    Request(PacMsg.GET_SYMBOLIC, "symbolic_state", NONE, Json()),
    Request(PacMsg.MOVE, "move", Fixed("B"), Tick()),
    Request(PacMsg.ADVANCE, "advance", Fixed("i"), Tick()),
    Request(PacMsg.GET_PACMAN_STATE, "symbolic_state", NONE, Json()),
)


@dataclass
class PacmanConfig:
    mazes: list[Path]
    host: str = "127.0.0.1"
    port: int = 2005
    realtime: bool = False
    tick_ms: float = pp.TICK_MS  # a tick's wall-clock time in real time: 160 ms, the Essex pace
    record_dir: Path | None = None
    seed: int = 0
    rules: str = "thesis"
    ghosts: str = "thesis"
    round: int = 1
    time_limit: float = 0.0  # minutes (fractions allowed); 0 = no limit
    teams: set[int] | None = None  # the roster; None = every team id
    body_timeout: float = 10.0
    drop_after: float = 180.0  # s after the time is up until clients are dropped
    watch: int | None = None  # the live page's port (0: a free one; None: no page; server/watch.py)


class PacmanServer(GameServer):
    """``PacmanServer(config).serve_forever()``; ``server_address`` has the bound port."""

    def __init__(self, config: PacmanConfig):
        if not config.mazes:
            raise ValueError("the server needs at least one maze")
        self.config = config
        self.maze_texts = [read_maze_file(m) for m in config.mazes]
        self.mazes = [parse_maze_file(text, m) for text, m in zip(self.maze_texts, config.mazes)]  # validated now
        self.scoreboard = Scoreboard(len(self.mazes))
        self.record_header = None
        if config.record_dir:
            header = record_header(
                "pacman", config.record_dir, config.mazes, MAZES, ".txt", rules=config.rules, ghosts=config.ghosts
            )
            for entry, text in zip(header["levels"], self.maze_texts):
                entry["text"] = text  # a replay plays the mazes that were played, whatever became of their files
            self.record_header = header
        super().__init__((config.host, config.port), PacmanConnection, config)


class PacmanConnection(RecordedConnection):
    """One client: its game, its record file, its request loop (and its clock in real time)."""

    server: PacmanServer
    dialect = REQUESTS
    dialect_name = "the Ms. Pac-Man protocol"
    other_game = ANGRY_BIRDS_ONLY

    def setup(self) -> None:
        self.config = self.server.config
        c = self.config
        self.open_record(c.record_dir, "pacman-", self.server.record_header, realtime=c.realtime)
        self.lock = threading.Lock()
        self.games = 0  # games played (recorded) so far: the next game's seed is the server's seed plus this
        self.latest_move = NOOP
        self.pending = 0  # events since the last tick reply (real time)
        self.renderer: Renderer | None = None
        self.log_connect()
        self.new_game(0)
        self.closed = threading.Event()
        if self.config.realtime:
            threading.Thread(target=self._clock, daemon=True).start()

    def finish(self) -> None:
        self.closed.set()
        with self.lock:
            self.end_game("disconnect")
        scores = self.server.scoreboard.team(self.team)
        self.record("disconnect", team=self.team, my_scores=scores)
        self.log_disconnect(f"games played: {self.games}, total of the best scores {sum(scores)}")
        self.close_record()

    # -- games --------------------------------------------------------------------

    def new_game(self, start_maze: int) -> None:
        """A new game from 0-based ``start_maze`` with the connection's next seed. It enters
        the record with its first tick: a game left before any tick (the one every connection
        starts with, replaced by the client's first load) is no game, and its seed is the next's."""
        seed = self.config.seed + self.games
        self.game = Game(
            self.server.mazes, rules=self.config.rules, ghosts=self.config.ghosts, seed=seed, start_maze=start_maze
        )
        self.moves: list[int] = []
        self.unrecorded: list[list[int]] = []  # [tick, move, score, lives, events] not yet in the record
        self.kept = False
        self.in_record = False  # its new_game event is written (at its first tick)

    def end_game(self, why: str) -> None:
        """Record the game's moves; a finished game's score goes on the scoreboard. A game
        without a tick played leaves no trace."""
        game = self.game
        if self.kept or not self.in_record:
            return
        self.kept = True
        self.record_ticks()
        best = None
        if game.game_over and self.team is not None:
            best = self.server.scoreboard.record(self.team, game.start_maze + 1, game.score)
        self.record(
            "game",
            why=why,
            seed=game.seed,
            start_maze=game.start_maze + 1,
            score=game.score,
            ticks=game.tick,
            level=game.level,
            game_over=game.game_over,
            best=best,
            moves="".join(map(str, self.moves)),
        )
        log.info(
            "%s: game %d from maze %d ended (%s): score %d, %d ticks, level %d",
            self.who,
            self.games,
            game.start_maze + 1,
            why.replace("_", " "),
            game.score,
            game.tick,
            game.level + 1,
        )

    def play(self, direction: int) -> int:
        """One tick (the lock is held)."""
        if self.game.game_over:
            return 0
        if not self.in_record:
            self.in_record = True
            self.games += 1
            self.record("new_game", seed=self.game.seed, start_maze=self.game.start_maze + 1)
        self.moves.append(direction)
        ev = self.game.step(direction)
        if self.record_file or self.server.watch is not None:
            self.unrecorded.append([self.game.tick, direction, self.game.score, self.game.lives, ev])
        if ev & GAME_OVER:
            self.end_game("game_over")
        return ev

    def record_ticks(self) -> None:
        """The ticks played since the last call, as one ``ticks`` event (the lock is held)."""
        if self.unrecorded:
            self.record("ticks", ticks=self.unrecorded)
            self.unrecorded = []
        self.offer_frame(self._frame)  # for the live page, from a client that may never ask for one

    def _clock(self) -> None:
        run_clock(round(self.config.tick_ms * 1_000_000), self._clock_tick, self.closed.wait)

    def _clock_tick(self) -> bool:
        """Real time: one tick with the latest move; False once the round's time is up."""
        with self.lock:
            if self.time_up():
                self.end_game("time_up")
                return False
            self.pending |= self.play(self.latest_move)
            self.record_ticks()
            return True

    def tick_result(self, events: int) -> TickResult:
        g = self.game
        return TickResult(g.tick, g.score, g.lives, events)

    # -- the request loop ---------------------------------------------------------

    def handle(self) -> None:
        for msg, row in self.requests():
            try:
                fields = self.read_body(row)
            except (TimeoutError, ConnectionError, OSError) as e:
                log.warning("connection %d: dropped in the body of id %d: %s", self.number, msg, e)
                return
            self.log_request(row, fields)
            if self.time_up():
                with self.lock:
                    self.end_game("time_up")
                reply = p.TIME_UP
            else:
                reply = self.dispatch(row, fields)
                with self.lock:
                    self.record_ticks()  # the ticks this request played, before the agent sees them
            try:
                self.request.sendall(reply)
            except OSError:
                return

    def read_body(self, row: Request) -> tuple:
        """The request's body fields, read exactly within ``body_timeout``."""
        deadline = time.monotonic() + self.config.body_timeout
        return row.body.read(lambda n: self.read_exactly(n, deadline))

    def dispatch(self, row: Request, fields: tuple) -> bytes:
        """The reply to a request: its handler's value in the row's reply layout, or the
        layout's refusal (of the same size) before a configure with a listed team id."""
        if row.id != PacMsg.CONFIGURE and not self.admitted:
            log.warning("connection %d: id %d refused: not configured with a listed team id", self.number, row.id)
            return row.reply.refusal(len(self.server.mazes), fields)
        return row.reply.encode(getattr(self, row.handler)(row.id, *fields))

    # -- the requests (the handlers of REQUESTS) -------------------------------------

    def configure(self, msg: int, team: int) -> tuple[int, ...]:
        if not (self.keeps_team(team) and self.admit(team)):
            return tuple(p.REFUSED_CONFIGURE)
        return tuple(self.server.round.configure_reply(len(self.server.mazes)))

    def best_scores(self, msg: int) -> list[int]:
        return self.server.scoreboard.best()

    def my_scores(self, msg: int) -> list[int]:
        return self.server.scoreboard.team(self.team)

    def screenshot(self, msg: int) -> bytes:
        with self.lock:
            return self.show(self._frame())

    def _frame(self) -> bytes:  # the lock is held
        self.renderer = self.renderer or Renderer()
        return p.screenshot_reply(self.renderer.render(self.game))

    def state(self, msg: int) -> int:
        """12: playing until the game is over; then won if the game's time cap ended it with a life left."""
        with self.lock:
            game = self.game
            if not game.game_over:
                return GameState.PLAYING
            return GameState.WON if game.events & GAME_TIMEOUT and game.lives > 0 else GameState.LOST

    def symbolic_state(self, msg: int) -> str:
        """61 and 73: the engine's symbolic state as JSON."""
        with self.lock:
            return json.dumps(self.game.state())

    def load_level(self, msg: int, maze: int) -> int:
        """51: a new game from 1-based ``maze`` (0: the current game's start maze); 0 if there is none."""
        n_mazes = len(self.server.mazes)
        if not 0 <= maze <= n_mazes:
            log.warning("connection %d: no maze %d (1..%d)", self.number, maze, n_mazes)
            return 0
        with self.lock:
            self.end_game("load" if msg == PacMsg.LOAD_LEVEL else "restart")
            self.new_game(maze - 1 if maze else self.game.start_maze)
            self.pending = 0
        return 1

    def restart_level(self, msg: int) -> int:
        return self.load_level(msg, 0)

    def move(self, msg: int, direction: int) -> TickResult:
        """71: one tick (lock-step), or the move for the coming ticks (real time); a direction
        above 4 gets zeros."""
        if direction > NOOP:
            log.warning("connection %d: direction %d (0-4)", self.number, direction)
            return NO_TICK
        with self.lock:
            if self.config.realtime:
                self.latest_move = direction
                events, self.pending = self.pending, 0
                return self.tick_result(events)
            return self.tick_result(self.play(direction))

    def advance(self, msg: int, n: int) -> TickResult:
        """72: n ticks keeping the direction (lock-step), or a wait for n ticks (real time);
        n outside 1..MAX_ADVANCE gets zeros."""
        if not 1 <= n <= pp.MAX_ADVANCE:
            return NO_TICK
        if self.config.realtime:
            return self._wait_ticks(n)
        with self.lock:
            events = 0
            for _ in range(n):
                if self.game.game_over:
                    break
                events |= self.play(NOOP)
            return self.tick_result(events)

    def _wait_ticks(self, n: int) -> TickResult:
        """Real time: reply after n more ticks (or at game over) with the events since the last reply."""
        target, tick = self.game.tick + n, self.config.tick_ms / 1000
        deadline = time.monotonic() + n * tick + 1.0
        while self.game.tick < target and not self.game.game_over and time.monotonic() < deadline:
            time.sleep(tick / 2)
        with self.lock:
            events, self.pending = self.pending, 0
            return self.tick_result(events)


def run_clock(
    period_ns: int,
    tick: Callable[[], bool],
    wait: Callable[[float], bool],
    now_ns: Callable[[], int] = time.monotonic_ns,
) -> None:
    """Call ``tick()`` at ``start + k * period_ns`` (k = 1, 2, ...; ``start`` the call's time on
    ``now_ns``) until it returns False or ``wait(seconds)`` returns True (the connection closed).
    The schedule is exact: a late tick does not delay the next, and ticks due while the thread
    was held up are played at once."""
    start, k = now_ns(), 1
    while True:
        ahead = start + k * period_ns - now_ns()
        if ahead > 0:
            if wait(ahead / 1e9):
                return
            continue
        if not tick():
            return
        k += 1


def serve(config: PacmanConfig) -> None:
    """Run the server until interrupted."""
    clock = "real time" if config.realtime else "lock-step"
    PacmanServer(config).serve_round("pacman", f"{len(config.mazes)} mazes, {config.rules}, {clock}")
