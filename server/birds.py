"""The Angry Birds server: our simulator behind the AIBIRDS wire protocol.

``arena serve birds`` listens on port 2004 like the original ABServer; an agent
written for the 2014 competition connects and plays unmodified. Each connection is
its own game over the server's level pack; the best score of every team on every
level is kept for the whole run. Requests are read exactly (one id byte, then the
body with a timeout); every reply has the size the protocol fixes, so a rejected
request gets the reply's "no" form: ``[0]``, or zeros of the reply's size.

Dialects (server/dialects.py, one table each; docs/protocol.md, section 2): a connection
whose first configure carries the Science Birds mode byte speaks that dialect from then on
(release-point shots, 4-byte levels and counts, the ground truth of server/ground_truth.py,
ids 38, 53, 62-69); any other speaks the 2014 one until it sends an id only Science Birds
knows, and Science Birds from then on. A Science Birds connection whose first shot has six
ints (the early Python client's drag) shoots drags from then on. ``dialect`` pins one of them
instead. Each request's row names its body, its handler below and its reply; the game logic
is shared. An id the connection's dialect does not define gets ``[0]`` (``[-1]`` once the
time is up) and the connection is closed, since its body's length is unknown. The team is
set by the first accepted configure; a configure with another id is refused with
``[0][0][0]``.

Configure's reply (the round's minutes, whether counted by the wall clock or in simulated
seconds of shots; 127 for no time limit), the score lists (one i32 per level of
the pack) and the scoreboard (a win counts once its shot has played out) are as
docs/protocol.md, section 10 says; the log lines as section 12 says.

Timing: by default the world runs in simulated time. A safe shot (31-33) replies
once the world has settled; a fast shot (41-43) replies at once and the shot is
simulated before the next request is read, so every later request sees the settled
world. With ``realtime`` the world advances with the wall clock (times the speed set
by message 2): a safe shot replies after the shot's simulated duration, and after a
fast shot the agent sees the bird fly.
"""

from __future__ import annotations

import logging
import math
import socket
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from arena.server import dialects
from arena.server import protocol as p
from arena.server.connection import GameServer, RecordedConnection, Scoreboard
from arena.server.dialects import AIBIRDS_2014, AUTO, PACMAN_ONLY, BadBody, DialectChoice, GroundTruth, Request
from arena.server.game import BirdsGame
from arena.server.protocol import GameState, Msg
from arena.server.records import record_header
from arena.sim.birds import LEVELS

log = logging.getLogger("arena.server")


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
    dev: bool = False  # Science Birds --dev: sprite-name labels and currentLife, exact 61 and 62
    drop_after: float = 180.0  # s after the time is up until clients are dropped
    watch: int | None = None  # the live page's port (0: a free one; None: no page; server/watch.py)
    dialect: str = AUTO  # a name of server/dialects.py's DIALECTS pins it (docs/protocol.md, section 2)
    # s the first configure waits for a Science Birds mode byte to follow it; 0 takes only a byte
    # already there (for a server whose one client is known, e.g. a tournament's for our own bots)
    mode_byte_wait: float = dialects.MODE_BYTE_WAIT


class BirdsServer(GameServer):
    """``BirdsServer(config).serve_forever()``; ``server_address`` has the bound port;
    :attr:`sim_seconds` the simulated time its shots have played, over every connection."""

    def __init__(self, config: ServerConfig):
        if not config.levels:
            raise ValueError("the server needs at least one level")
        self.config = config
        self.scoreboard = Scoreboard(len(config.levels))
        folder = config.record_dir
        self.record_header = record_header("birds", folder, config.levels, LEVELS, ".json") if folder else None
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
    def time_limit(self) -> float:
        """The round's time in minutes that configure and message 68 announce: the wall-clock limit
        or the simulated play time, the shorter of those set (0: none; docs/protocol.md, section 9)."""
        limits = [m for m in (self.config.time_limit, self.config.play_seconds / 60) if m > 0]
        return min(limits, default=0.0)

    @property
    def play_time_spent(self) -> bool:
        """Whether the shots have played ``config.play_seconds`` (a round counted in simulated time)."""
        return 0 < self.config.play_seconds <= self.sim_seconds


class Connection(RecordedConnection):
    """One client: its game, its record file, its request loop."""

    server: BirdsServer
    other_game = PACMAN_ONLY

    def setup(self) -> None:
        self.config = self.server.config
        c = self.config
        self.open_record(c.record_dir, "", self.server.record_header, seed=c.seed, shot_noise=c.shot_noise)
        self.choice = DialectChoice(c.dialect)
        self.game = BirdsGame(c.levels, c.seed, c.realtime, c.shot_noise, stream=self.number)
        self.log_connect()

    def finish(self) -> None:
        self.game.settle()  # a shot in flight still counts
        self.log_level_end(left=True)
        scores = self.server.scoreboard.team(self.team)
        self.record("disconnect", team=self.team, my_scores=scores)
        self.log_disconnect(f"levels won: {sum(s > 0 for s in scores)}, total score {sum(scores)}")
        self.close_record()

    def log_level_end(self, left: bool = False) -> None:
        if line := self.game.level_end(left):
            log.info("%s: %s", self.who, line)

    def time_up(self) -> bool:
        """The round's time is up, by the wall clock or by the simulated play time."""
        return super().time_up() or self.server.play_time_spent

    def reject(self, msg: int, why: str) -> None:
        log.warning("%s: %s rejected: %s", self.who, _name(msg), why)

    # -- the request loop ---------------------------------------------------------

    @property
    def dialect(self) -> dict[int, Request]:
        """The connection's table, as far as it is known (the module docstring)."""
        return self.choice.table

    @property
    def dialect_name(self) -> str:
        return self.choice.title

    def follows(self, msg: int) -> bool:
        """An id the 2014 dialect lacks turns the connection Science Birds, if it is a Science Birds id."""
        return self.choice.follow(msg) and self.dialect_changed(f"request {msg} is one of Science Birds")

    def dialect_changed(self, why: str) -> bool:
        log.info("%s: now in %s (%s)", self.who, self.dialect_name, why)
        return True

    def handle(self) -> None:
        sock = self.request
        for msg, row in self.requests():
            try:
                row, fields = self._read_request(sock, row)
            except (TimeoutError, ConnectionError) as e:
                log.warning("%s: dropped in the body of %s: %s", self.who, _name(msg), e)
                return
            except BadBody as e:
                log.warning("%s: %s: %s", self.who, _name(msg), e)
                self.end_on_unknown_id(msg)
                return
            self.log_request(row, fields)
            reply = p.TIME_UP if self.time_up() else self.dispatch(row, fields)
            try:
                sock.sendall(reply)
            except OSError as e:  # the client's choice (or its kill at the round's end), not a fault
                log.info("%s: gone before the reply to %s: %s", self.who, _name(msg), e)
                return
            self.game.after_reply()  # a fast shot is simulated now, after its reply

    def _read_request(self, sock: socket.socket, row: Request) -> tuple[Request, tuple]:
        """The request's row and body fields, read exactly within ``body_timeout`` by the row's
        layout. The first configure is read as the 2014 one, and a mode byte following it at
        once as a second field; a first shot with two more ints is a drag (its row changes)."""
        deadline = time.monotonic() + self.config.body_timeout
        first = row.id == Msg.CONFIGURE and not self.choice.configured
        fields = (AIBIRDS_2014[Msg.CONFIGURE] if first else row).body.read(lambda n: self.read_exactly(n, deadline))
        if first and dialects.mode_byte_follows(sock, self.config.mode_byte_wait):
            fields += (self.read_exactly(1, deadline)[0],)
        if self.choice.shot_layout(row.id, sock) and self.dialect_changed(f"request {row.id} has six ints"):
            row = self.dialect[row.id]
            fields += dialects.Fixed("2i").read(lambda n: self.read_exactly(n, deadline))
        return row, fields

    def dispatch(self, row: Request, fields: tuple) -> bytes:
        """The reply to a request: its handler's value in the row's reply layout, or the
        layout's refusal for a connection without an admitted team."""
        if row.id != Msg.CONFIGURE and not self.admitted:
            self.reject(row.id, "not configured with a listed team id")
            return row.reply.refusal(len(self.config.levels), fields)
        return row.reply.encode(getattr(self, row.handler)(row.id, *fields))

    # -- requests of both dialects --------------------------------------------------

    def configure(self, msg: int, team: int, mode: int | None = None) -> tuple[int, ...]:
        self.choice.configure(mode)  # the stream's shape, even if the team is refused
        if not (self.keeps_team(team) and self.admit(team, mode=mode)):
            return tuple(p.REFUSED_CONFIGURE)
        return tuple(p.configure_reply(self.server.round.number, self.server.time_limit, len(self.config.levels)))

    def set_speed(self, msg: int, speed: int) -> int:
        self.game.speed = max(1, speed)
        return 1

    def screenshot(self, msg: int) -> bytes:
        return self.show(self.game.screenshot())

    def state(self, msg: int) -> int:
        return self.game.state

    def best_scores(self, msg: int) -> list[int]:
        return self.server.scoreboard.best()

    def my_scores(self, msg: int) -> list[int]:
        return self.server.scoreboard.team(self.team)

    def current_level(self, msg: int) -> int:
        return self.game.level_number

    def level_count(self, msg: int) -> int:
        return len(self.config.levels)

    def level_score(self, msg: int) -> int:
        return self.game.level_score()

    def zoom_or_click(self, msg: int) -> int:
        return 1  # accepted; the picture does not change

    def load_level(self, msg: int, level: int) -> int:
        return self.load(level)

    def restart_level(self, msg: int) -> int:
        return self.load(self.game.level_number, restart=True)

    def ground_truth(self, msg: int) -> tuple[list[dict], bytes]:
        """61-64: 63 and 64 are noisy; so are 61 and 62 unless the server runs with ``dev``.
        The screenshot is rendered only for the ids whose reply carries it (61, 63)."""
        noisy = msg in (63, 64) or not self.config.dev
        reply = self.dialect[msg].reply
        frame = self.game.screenshot() if isinstance(reply, GroundTruth) and reply.screenshot else b""
        return self.game.ground_truth(self.config.dev, noisy), frame

    # -- the 2014 dialect: a shot is the drag from a focus point ----------------------

    def drag_shot(self, msg: int, fx: int, fy: int, a: int, b: int, t1: int, t2: int) -> int:
        dx, dy = p.polar_to_drag(a, b) if msg in p.POLAR_SHOTS else (a, b)
        return self.shot(msg, fx, fy, dx, dy, t1, t2)

    def drag_sequence(self, msg: int, shots: list[tuple[int, ...]]) -> list[int]:
        return self.sequence(msg, shots, self.drag_shot)

    # -- the Science Birds dialect: a shot is the release point ----------------------

    def release_drag(self, msg: int, x: int, y: int) -> tuple[int, int, int, int]:
        """(fx, fy, dx, dy): from the sling's reference point to the release point (31, 41),
        or polar (32, 42: x is theta in hundredths of a degree, y is r in px, docs/protocol.md message 32)."""
        fx, fy = self.game.reference_point
        dx, dy = p.polar_to_drag(y, x) if msg in p.POLAR_SHOTS else (x - fx, y - fy)
        return fx, fy, dx, dy

    def release_shot(self, msg: int, x: int, y: int, t1: int, t2: int) -> int:
        return self.shot(msg, *self.release_drag(msg, x, y), t1, t2)

    def release_sequence(self, msg: int, shots: list[tuple[int, ...]]) -> list[int]:
        return self.sequence(msg, shots, self.release_shot)

    def record_shot(self, msg: int, x: int, y: int, t1: int, t2: int, every: int) -> list[list[dict]]:
        """38: the shot and a ground truth every ``every`` steps; none if it is not executed."""
        return self.record_drag_shot(msg, *self.release_drag(Msg.CSHOOT, x, y), t1, t2, every)

    def record_drag_shot(
        self, msg: int, fx: int, fy: int, dx: int, dy: int, t1: int, t2: int, every: int
    ) -> list[list[dict]]:
        """38 of the drag shots: as :meth:`record_shot`, the shot given as a drag from (fx, fy)."""
        why = f"a ground truth every {every} frames" if every < 1 else self.game.shot_problem(fx, fy, dx, dy)
        asked = _shot_asked(msg, fx, fy, dx, dy, t1, t2)
        if why:
            self._refuse_shot(msg, asked, why)
            return []
        dev = self.config.dev
        return self.game.record_shot(fx, fy, dx, dy, t1, t2, every, dev, not dev, self._shot_done(asked))

    def load_next_level(self, msg: int) -> int:
        """53: the level after the current one, level 1 if none is loaded or after the last, as the
        game does with no attempt limit (docs/protocol.md, message 53); the level's number."""
        level = self.game.level_number + 1 if self.game.world is not None else 1
        return self.load(level if level <= len(self.config.levels) else 1) and self.game.level_number

    def novelty_likelihood(
        self, msg: int, novel: float, not_novel: float, ids: list[int], level: int, description: str
    ) -> int:
        self.record(
            "novelty_likelihood",
            novel=novel,
            not_novel=not_novel,
            ids=ids,
            novelty_level=level,
            description=description,
        )
        return 1

    def novelty_likelihood_pair(self, msg: int, novel: float, not_novel: float) -> int:
        """66 of the drag-shot client: the two likelihoods, no ids, level or description."""
        return self.novelty_likelihood(msg, novel, not_novel, [], 0, "")

    def novelty_description(self, msg: int, description: str) -> int:
        self.record("novelty_description", description=description)
        return 1

    def ready_for_new_set(self, msg: int) -> tuple[int, ...]:
        """68 without an evaluation harness (docs/protocol.md, message 68): the round's time limit in
        seconds, the pack's size, training mode, a set, no novelty information."""
        return (math.ceil(self.server.time_limit * 60), 0, len(self.config.levels), 0, 0, 0, 0)

    def novelty_info(self, msg: int) -> int:
        return 0  # no novelty yet

    # -- the game logic both dialects share ------------------------------------------

    def load(self, level: int, restart: bool = False) -> int:
        level = level or self.game.level_number
        if not 1 <= level <= len(self.config.levels):
            self.reject(
                Msg.RESTART_LEVEL if restart else Msg.LOAD_LEVEL, f"no level {level} (1..{len(self.config.levels)})"
            )
            return 0
        self.log_level_end(left=True)
        self.game.load(level)
        log.debug("%s: level %d %s", self.who, level, "restarted" if restart else "loaded")
        self.record(
            "restart" if restart else "load_level",
            level=level,
            seed=self.game.world_seed,
            shot_noise=self.config.shot_noise,
        )
        return 1

    def keep_score(self) -> None:
        """A won level's score goes on the scoreboard, once, as the winning shot ends."""
        if self.team is not None and self.game.state == GameState.WON and not self.game.score_kept:
            best = self.server.scoreboard.record(self.team, self.game.level_number, self.game.level_score())
            self.game.score_kept = True
            self.record("score", level=self.game.level_number, score=self.game.level_score(), best=best)

    def _refuse_shot(self, msg: int, asked: dict[str, object], why: str) -> int:
        self.reject(msg, why)
        self.record("shot", level=self.game.level_number, **asked, accepted=False, reason=why)
        return 0

    def _shot_done(self, asked: dict[str, object]):
        """What happens once an accepted shot has played out: record, play time, score."""

        def done(result) -> None:
            self.record(
                "shot",
                level=self.game.level_number,
                **asked,
                accepted=True,
                score=result.score,
                outcome=result.outcome,
                destroyed=len(result.destroyed),
                sim_seconds=round(result.sim_seconds, 4),
            )
            self.server.played(result.sim_seconds)
            self.keep_score()
            self.log_level_end()

        return done

    def shot(self, msg: int, fx: int, fy: int, dx: int, dy: int, t1: int, t2: int) -> int:
        """A shot from (fx, fy) dragged by (dx, dy): 1 if valid and started (a safe one
        played out before this returns), 0 if refused."""
        why = self.game.shot_problem(fx, fy, dx, dy)
        asked = _shot_asked(msg, fx, fy, dx, dy, t1, t2)
        if why:
            return self._refuse_shot(msg, asked, why)
        self.game.shoot(fx, fy, dx, dy, t1, t2, msg in p.SAFE_SHOTS, self._shot_done(asked))
        return 1

    def sequence(self, msg: int, shots: list[tuple[int, ...]], single) -> list[int]:
        """33/43: each shot (``single`` of the dialect) from the settled world, one ack each."""
        if len(shots) > p.MAX_SEQUENCE:
            self.reject(msg, f"{len(shots)} shots in a sequence (at most {p.MAX_SEQUENCE})")
            return [0]
        fast, acks = msg == Msg.SHOOT_SEQ_FAST, []
        for k, (inner, *ints) in enumerate(shots):
            if inner not in (Msg.CSHOOT, Msg.PSHOOT):
                self.reject(msg, f"shot {k + 1} of the sequence has id {inner} (31 or 32 expected)")
                acks.append(0)
                continue
            self.game.finish_pending()  # each shot starts from the settled world
            acks.append(single(inner + 10 if fast else inner, *ints))  # 31 -> 41, 32 -> 42
        return acks


def _shot_asked(msg: int, fx: int, fy: int, dx: int, dy: int, t1: int, t2: int) -> dict[str, object]:
    """A shot record's fields for the shot asked for: the message, a drag from (fx, fy) by (dx, dy), taps t1, t2."""
    return {"msg": _name(msg), "fx": fx, "fy": fy, "dx": dx, "dy": dy, "t1": t1, "t2": t2}


def _name(msg: int) -> str:
    try:
        return Msg(msg).name.lower()
    except ValueError:
        return f"id {msg}"


def serve(config: ServerConfig) -> None:
    """Run the server until interrupted (KeyboardInterrupt, after the server is closed)."""
    BirdsServer(config).serve_round("birds", f"{len(config.levels)} levels")
