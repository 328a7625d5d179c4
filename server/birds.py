"""The Angry Birds server: our simulator behind the AIBIRDS wire protocol.

``arena serve birds`` listens on port 2004 like the original ABServer; an agent
written for the 2014 competition connects and plays unmodified. Each connection is
its own game over the server's level pack; the best score of every team on every
level is kept for the whole run. Requests are read exactly (one id byte, then the
body with a timeout); every reply has the size the protocol fixes, so a rejected
request gets the reply's "no" form: ``[0]``, or zeros of the reply's size.

Dialects: a connection whose first configure carries the Science Birds mode byte
speaks that dialect (5-byte configure, 4-byte loadLevel, 14 answered with an i32, 23
with ``[n:i32]`` before the n scores) from then on; any other speaks the 2014 one. An id the connection's dialect does not define gets ``[0]``
(``[-1]`` once the time is up) and the connection is closed, since its body's length
is unknown. The team is set by the
first accepted configure; a configure with another id is refused with ``[0][0][0]``.

Configure replies ``[round][minutes][levels]``: with no time limit the minutes byte is
127 (``protocol.NO_TIME_LIMIT``), not the original's 0, which agents take as no time
left; a limit is rounded up to whole minutes and capped at 127. Score lists (13, 23)
hold one i32 per level of the served pack, as the 2014 server does: an agent that
expects 21 entries needs a 21-level pack. A won level's score goes on the scoreboard
as soon as the winning shot has played out, whatever kind of shot it was.

Timing: by default the world runs in simulated time. A safe shot (31-33) replies
once the world has settled; a fast shot (41-43) replies at once and the shot is
simulated before the next request is read, so every later request sees the settled
world. With ``realtime`` the world advances with the wall clock (times the speed set
by message 2): a safe shot replies after the shot's simulated duration, and after a
fast shot the agent sees the bird fly.
"""

from __future__ import annotations

import json
import logging
import select
import socket
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from server import protocol as p
from server.connection import GameServer, RecordedConnection, Scoreboard
from server.game import BirdsGame
from server.protocol import GameState, Msg

log = logging.getLogger("arena.server")

MODE_BYTE_WAIT = 0.02  # s: how long configure waits for a Science Birds mode byte


@dataclass
class ServerConfig:
    levels: list[Path]
    host: str = "127.0.0.1"
    port: int = 2004
    time_limit: float = 0.0  # minutes (fractions allowed); 0 = no limit
    round: int = 1
    teams: set[int] | None = None  # the roster; None = every team id
    realtime: bool = False
    record_dir: Path | None = None
    seed: int = 0
    shot_noise: float = 0.0  # degrees: the std of each launch's flight-angle error (0: exact)
    play_seconds: float = 0.0  # simulated seconds of shots after which the time is up, as at time_limit (0: none)
    body_timeout: float = 10.0  # s to receive a request's body once its id has arrived
    drop_after: float = 180.0  # s after the time is up until clients are dropped


class BirdsServer(GameServer):
    """``BirdsServer(config).serve_forever()``; ``server_address`` has the bound port;
    :attr:`sim_seconds` the simulated time its shots have played, over every connection."""

    def __init__(self, config: ServerConfig):
        if not config.levels:
            raise ValueError("the server needs at least one level")
        self.config = config
        self.scoreboard = Scoreboard(len(config.levels))
        self._played = 0.0
        self._played_lock = threading.Lock()
        super().__init__((config.host, config.port), Connection, config)

    @property
    def sim_seconds(self) -> float:
        """Seconds of world time the accepted shots took, release to settled (each shot's
        ``sim_seconds`` in the record), summed over the server's run."""
        with self._played_lock:
            return self._played

    def played(self, seconds: float) -> None:
        """A shot has played out in ``seconds`` of world time."""
        with self._played_lock:
            self._played += seconds

    @property
    def play_time_spent(self) -> bool:
        """Whether the shots have played ``config.play_seconds`` (a round counted in simulated time)."""
        return 0 < self.config.play_seconds <= self.sim_seconds


class Connection(RecordedConnection):
    """One client: its game, its record file, its request loop."""

    server: BirdsServer

    def setup(self) -> None:
        self.config = self.server.config
        self.open_record(self.config.record_dir, "")
        self.science_birds: bool | None = None  # the dialect, set by the first configure
        self.game = BirdsGame(self.config.levels, self.config.seed, self.config.realtime, self.config.shot_noise,
                              stream=self.number)
        self.record("connect", peer=f"{self.client_address[0]}:{self.client_address[1]}",
                    levels=[str(path) for path in self.config.levels], seed=self.config.seed,
                    shot_noise=self.config.shot_noise)

    def finish(self) -> None:
        self.game.settle()  # a shot in flight still counts
        self.record("disconnect", team=self.team, my_scores=self.server.scoreboard.team(self.team))
        self.close_record()

    def time_up(self) -> bool:
        """The round's time is up, by the wall clock or by the simulated play time."""
        return super().time_up() or self.server.play_time_spent

    def reject(self, msg: int, why: str) -> None:
        log.warning("team %s (connection %d): %s rejected: %s", self.team, self.number, _name(msg), why)

    # -- the request loop ---------------------------------------------------------

    def handle(self) -> None:
        sock = self.request
        while True:
            msg = self.read_id()
            if msg is None:
                return
            try:
                body = self._read_body(sock, msg)
            except (TimeoutError, ConnectionError) as e:
                log.warning("team %s (connection %d): dropped in the body of %s: %s", self.team, self.number,
                            _name(msg), e)
                return
            if body is None:
                self.end_on_unknown_id(msg, p.TIME_UP if self.time_up() else b"\x00")
                return
            reply = p.TIME_UP if self.time_up() else self.dispatch(msg, body)
            try:
                sock.sendall(reply)
            except OSError as e:
                log.warning("team %s (connection %d): gone before the reply to %s: %s", self.team, self.number,
                            _name(msg), e)
                return
            self.game.after_reply()  # a fast shot is simulated now, after its reply

    def _read_body(self, sock: socket.socket, msg: int) -> bytes | None:
        """The request's body, read exactly within ``body_timeout`` by the connection's
        dialect; None for an id the dialect does not define."""
        lengths = p.SCIENCE_BIRDS_BODY_LENGTH if self.science_birds else p.BODY_LENGTH
        if msg not in lengths:
            return None
        deadline = time.monotonic() + self.config.body_timeout
        body = self.read_exactly(lengths[msg], deadline)
        if msg in (Msg.SHOOT_SEQ, Msg.SHOOT_SEQ_FAST):
            body += self.read_exactly(body[0] * p.SHOT_BYTES, deadline)
        elif msg == Msg.CONFIGURE and self.science_birds is None and _mode_byte_follows(sock):
            body += self.read_exactly(1, deadline)
        return body

    # -- requests -----------------------------------------------------------------

    def dispatch(self, msg: int, body: bytes) -> bytes:
        game = self.game
        if msg == Msg.CONFIGURE:
            return self.configure(body)
        if not self.admitted:
            self.reject(msg, "not configured with a listed team id")
            return _refusal(msg, body, len(self.config.levels), bool(self.science_birds))
        if msg == Msg.SCREENSHOT:
            return game.screenshot()
        if msg == Msg.GET_STATE:
            return bytes([game.state])
        if msg == Msg.GET_BEST_SCORES:
            return p.scores_reply(self.server.scoreboard.best())
        if msg == Msg.GET_MY_SCORE:
            return p.my_scores_reply(self.server.scoreboard.team(self.team), bool(self.science_birds))
        if msg == Msg.GET_CURRENT_LEVEL:
            return p.current_level_reply(game.level_number, bool(self.science_birds))
        if msg == Msg.GET_LEVEL_COUNT:
            return p.i32(len(self.config.levels))
        if msg in (Msg.FULLY_ZOOM_OUT, Msg.FULLY_ZOOM_IN, Msg.CLICK_IN_CENTRE):
            return b"\x01"  # accepted; the picture does not change
        if msg == Msg.SET_SPEED:
            game.speed = max(1, p.read_i32s(body)[0])
            return b"\x01"
        if msg in p.CARTESIAN_SHOTS + p.POLAR_SHOTS:
            return bytes([self.shot(msg, p.read_i32s(body), safe=msg in p.SAFE_SHOTS)])
        if msg in (Msg.SHOOT_SEQ, Msg.SHOOT_SEQ_FAST):
            return self.sequence(msg, body)
        if msg == Msg.LOAD_LEVEL:
            level = body[0] if len(body) == 1 else p.read_i32s(body)[0]
            return bytes([self.load(level)])
        if msg == Msg.RESTART_LEVEL:
            return bytes([self.load(game.level_number, restart=True)])
        if msg == Msg.GET_SYMBOLIC:
            return p.json_reply(json.dumps(game.symbolic()))
        if msg == Msg.GET_LEVEL_SCORE:
            return p.i32(game.level_score())
        raise AssertionError(f"no handler for {msg}")

    def configure(self, body: bytes) -> bytes:
        team = p.read_i32s(body[:4])[0]
        mode = body[4] if len(body) == 5 else None
        if self.science_birds is None:  # the stream's shape, even if the team is refused
            self.science_birds = mode is not None
        if not (self.keeps_team(team) and self.admit(team, mode=mode)):
            return p.REFUSED_CONFIGURE
        return self.server.round.configure_reply(len(self.config.levels))

    def load(self, level: int, restart: bool = False) -> int:
        level = level or self.game.level_number
        if not 1 <= level <= len(self.config.levels):
            self.reject(Msg.RESTART_LEVEL if restart else Msg.LOAD_LEVEL, f"no level {level} (1..{len(self.config.levels)})")
            return 0
        self.game.load(level)
        self.record("restart" if restart else "load_level", level=level, file=str(self.config.levels[level - 1]),
                    sha256=self.game.level_sha256, seed=self.game.world_seed, shot_noise=self.config.shot_noise)
        return 1

    def keep_score(self) -> None:
        """A won level's score goes on the scoreboard, once, as the winning shot ends."""
        if self.team is not None and self.game.state == GameState.WON and not self.game.score_kept:
            best = self.server.scoreboard.record(self.team, self.game.level_number, self.game.level_score())
            self.game.score_kept = True
            self.record("score", level=self.game.level_number, score=self.game.level_score(), best=best)

    def shot(self, msg: int, fields: list[int], safe: bool) -> int:
        fx, fy, a, b, t1, t2 = fields
        dx, dy = p.polar_to_drag(a, b) if msg in p.POLAR_SHOTS else (a, b)
        why = self.game.shot_problem(fx, fy, dx, dy)
        if why:
            self.reject(msg, why)
            self.record("shot", level=self.game.level_number, msg=_name(msg), fx=fx, fy=fy, dx=dx, dy=dy, t1=t1,
                        t2=t2, accepted=False, reason=why)
            return 0

        def done(result) -> None:
            self.record("shot", level=self.game.level_number, msg=_name(msg), fx=fx, fy=fy, dx=dx, dy=dy, t1=t1,
                        t2=t2, accepted=True, score=result.score, outcome=result.outcome,
                        destroyed=len(result.destroyed), sim_seconds=round(result.sim_seconds, 4))
            self.server.played(result.sim_seconds)
            self.keep_score()

        self.game.shoot(fx, fy, dx, dy, t1, t2, safe, done)
        return 1

    def sequence(self, msg: int, body: bytes) -> bytes:
        n = body[0]
        if n > p.MAX_SEQUENCE:
            self.reject(msg, f"{n} shots in a sequence (at most {p.MAX_SEQUENCE})")
            return b"\x00"
        replies = []
        for k in range(n):
            part = body[1 + k * p.SHOT_BYTES: 1 + (k + 1) * p.SHOT_BYTES]
            inner = part[0]
            if inner not in (Msg.CSHOOT, Msg.PSHOOT):
                self.reject(msg, f"shot {k + 1} of the sequence has id {inner} (31 or 32 expected)")
                replies.append(0)
                continue
            fast = msg == Msg.SHOOT_SEQ_FAST
            inner_msg = (Msg.CFAST_SHOOT if inner == Msg.CSHOOT else Msg.PFAST_SHOOT) if fast else inner
            self.game.finish_pending()  # each shot starts from the settled world
            replies.append(self.shot(inner_msg, p.read_i32s(part[1:]), safe=not fast))
        return bytes(replies)


def _refusal(msg: int, body: bytes, levels: int, science_birds: bool) -> bytes:
    """The "no" form of a request's reply, of the size the client expects."""
    if msg == Msg.SCREENSHOT:
        return p.i32(0, 0)
    if msg == Msg.GET_BEST_SCORES:
        return p.scores_reply([0] * levels)
    if msg == Msg.GET_MY_SCORE:
        return p.my_scores_reply([0] * levels, science_birds)
    if msg == Msg.GET_CURRENT_LEVEL:
        return p.current_level_reply(0, science_birds)
    if msg in (Msg.GET_LEVEL_COUNT, Msg.GET_LEVEL_SCORE):
        return p.i32(0)
    if msg == Msg.GET_SYMBOLIC:
        return p.json_reply("{}")
    if msg in (Msg.SHOOT_SEQ, Msg.SHOOT_SEQ_FAST):
        return bytes(body[0]) if body[0] <= p.MAX_SEQUENCE else b"\x00"
    return b"\x00"


def _mode_byte_follows(sock: socket.socket) -> bool:
    """Whether a Science Birds mode byte (0 or 1) follows a configure at once. A 2014
    client sends nothing more before the reply, so a byte there belongs to configure."""
    if not select.select([sock], [], [], MODE_BYTE_WAIT)[0]:
        return False
    peek = sock.recv(1, socket.MSG_PEEK)
    return bool(peek) and peek[0] in (0, 1)


def _name(msg: int) -> str:
    try:
        return Msg(msg).name.lower()
    except ValueError:
        return f"id {msg}"


def serve(config: ServerConfig) -> None:
    """Run the server until interrupted."""
    with BirdsServer(config) as server:
        host, port = server.server_address[:2]
        log.info("arena birds server on %s:%d, %d levels, round %d%s", host, port, len(config.levels), config.round,
                 f", {config.time_limit} min" if config.time_limit else "")
        try:
            server.serve_forever()
        except KeyboardInterrupt:
            pass
