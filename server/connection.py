"""What the game servers share: a thread per connection, numbered connections that
never crash the server, exact reads with a deadline, a JSON-lines record per
connection (its header line, server/records.py, then its events), flushed per event
(a killed server loses nothing already played), the round (its clock and roster,
server/round.py) and the scoreboard of each team's best score per level.

Two rules of the request stream hold for every game server:

- An id the connection's dialect does not define has a body of unknown length, so no
  byte after it can be read as a request: the connection answers ``[0]`` once (``[0xFF]``
  once the round's time is up), logs and records the team id and the raw id, and closes
  (:meth:`RecordedConnection.requests`, :meth:`end_on_unknown_id`), unless the id moves
  the connection into a dialect that defines it (:meth:`RecordedConnection.follows`).
- A connection's team is fixed by its first accepted configure; a configure with
  another team id is refused and logged (:meth:`keeps_team`).

An unknown id that is a request of the other game (:attr:`RecordedConnection.other_game`:
a shot on the Ms. Pac-Man server, a move on the Angry Birds one) is answered and closed
the same way; its log line says that the client is of the wrong game. The log lines
(loggers "arena.server" and "arena.server.pacman", docs/protocol.md, section 12): INFO a line
per connect, configure, level or game ended and disconnect; DEBUG every request.

A server whose config has a ``watch`` port serves the live page there (server/watch.py):
every recorded event, record file or not, and every screenshot sent (:meth:`RecordedConnection.show`)
is handed to it without waiting.
"""

from __future__ import annotations

import contextlib
import json
import logging
import reprlib
import socket
import socketserver
import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from arena.server.protocol import TIME_UP
from arena.server.round import Round
from arena.server.watch import Watch, start_page

if TYPE_CHECKING:
    from arena.server.dialects import OtherGame, Request

log = logging.getLogger("arena.server")
IDLE_POLL = 1.0  # s: how often an idle connection checks the round's clock


class GameServer(socketserver.ThreadingTCPServer):
    """``server_address`` has the bound port; ``started`` is the monotonic start time, when
    the ``round`` of ``config`` (its ``round``, ``time_limit``, ``teams``, ``drop_after``) begins;
    ``watch`` is what the live page shows when ``config.watch`` is a port (None: no page)."""

    allow_reuse_address = True
    daemon_threads = True
    server_address: tuple[str, int]  # an IPv4 server (TCPServer's address family): host, bound port

    def __init__(self, address: tuple[str, int], handler: type[socketserver.BaseRequestHandler], config):
        self.started = time.monotonic()
        self.round = Round.of(config, self.started)
        self.watch_port: int | None = config.watch
        self.watch = Watch() if self.watch_port is not None else None
        self._connections = 0
        self._lock = threading.Lock()
        super().__init__(address, handler)

    def next_connection(self) -> int:
        with self._lock:
            self._connections += 1
            return self._connections

    def handle_error(self, request, client_address) -> None:  # never crash on a connection
        log.exception("connection %s failed", client_address)

    def serve_round(self, game: str, what: str) -> None:
        """Announce the server (its ``game``, address, ``what`` it serves, the round) and serve until
        interrupted (KeyboardInterrupt, after the server is closed; the caller says what the records kept)."""
        with self:
            host, port = self.server_address[:2]
            limit = f", {self.round.time_limit} min" if self.round.time_limit else ""
            log.info("arena %s server on %s:%d, %s, round %d%s", game, host, port, what, self.round.number, limit)
            page = start_page(self.watch, game, host, self.watch_port or 0) if self.watch else None
            if page:
                log.info("the live page on %s", page.url)
            try:
                self.serve_forever()
            finally:
                if page:
                    page.shutdown()


UNKNOWN_ID_DRAIN = 0.5  # s: the longest a closing connection discards its client's unread bytes


class RecordedConnection(socketserver.BaseRequestHandler, ABC):
    """A connection with a number, a team, exact reads and an optional record file."""

    server: GameServer
    record_file = None
    team: int | None = None  # set by the first accepted configure

    @property
    @abstractmethod
    def dialect(self) -> Mapping[int, Any]:
        """The connection's table, request id -> its row: each server's own rows
        (server/dialects.py for Angry Birds, server/pacman.py for Ms. Pac-Man)."""

    @property
    @abstractmethod
    def dialect_name(self) -> str:
        """The dialect by name, for the log ("2014 AIBIRDS", "Science Birds", "Ms. Pac-Man")."""

    @property
    @abstractmethod
    def other_game(self) -> OtherGame:
        """The requests of the other game that this server does not define."""

    # -- the log --------------------------------------------------------------------

    @property
    def who(self) -> str:
        """How a log line names the connection: its team (None before a configure) and number."""
        return f"team {self.team} (connection {self.number})"

    @property
    def peer(self) -> str:
        return f"{self.client_address[0]}:{self.client_address[1]}"

    def log_connect(self) -> None:
        log.info("connection %d from %s", self.number, self.peer)

    def log_request(self, row: Request, fields: tuple) -> None:
        """Verbose: one DEBUG line per request, its id, handler and body fields (shortened)."""
        if log.isEnabledFor(logging.DEBUG):
            log.debug("%s: request %d %s%s", self.who, row.id, row.handler, reprlib.repr(fields) if fields else "")

    def log_disconnect(self, summary: str) -> None:
        log.info("%s from %s: disconnected; %s", self.who, self.peer, summary)

    def open_record(self, folder: Path | None, kind: str, header: dict | None, **connect) -> None:
        """Number the connection and open its record in ``folder`` (None: no record): the
        ``header`` line (server/records.py), then the first event, "connect", with the client's
        address (``peer``) and ``connect``. The file appears with its header already in it
        (written aside, then renamed), so a reader never sees a record without one."""
        self.number = self.server.next_connection()
        self.request.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        if folder is not None and header is not None:
            folder.mkdir(parents=True, exist_ok=True)
            path = folder / f"{time.strftime('%Y%m%d-%H%M%S')}-{kind}c{self.number:03d}.jsonl"
            aside = path.with_name(path.name + ".new")
            aside.write_text(json.dumps(header) + "\n", encoding="utf-8")
            aside.replace(path)
            self.record_file = open(path, "a", encoding="utf-8")  # noqa: SIM115 (closed with the connection)
            self._record_lock = threading.Lock()
        self.record("connect", peer=self.peer, **connect)

    def record(self, event: str, **fields) -> None:
        """One JSON line per event, flushed at once (whole lines, from any thread); the live page
        gets it too."""
        if self.server.watch is not None:
            self.server.watch.event(self.number, event, fields)
        if self.record_file:
            line = {"t": round(time.monotonic() - self.server.started, 4), "event": event, **fields}
            with self._record_lock:
                self.record_file.write(json.dumps(line) + "\n")
                self.record_file.flush()

    def show(self, reply: bytes) -> bytes:
        """A screenshot reply on its way to the client: handed to the live page (kept only
        while a page is open), and returned."""
        if self.server.watch is not None:
            self.server.watch.frame(self.number, reply)
        return reply

    def offer_frame(self, frame: Callable[[], bytes]) -> None:
        """For a server that renders a frame only for the live page: ``frame()`` handed to it
        when a page is open and wants one now (a few a second), else not even made."""
        watch = self.server.watch
        if watch is not None and watch.wants_frame(self.number):
            watch.frame(self.number, frame())

    def close_record(self) -> None:
        if self.record_file:
            self.record_file.close()

    # -- the round ----------------------------------------------------------------

    def time_up(self) -> bool:
        return self.server.round.time_up()

    @property
    def admitted(self) -> bool:
        """Whether this connection may play: configured with a listed team, or no roster."""
        return self.server.round.admits(self.team)

    def admit(self, team: int, **fields) -> bool:
        """configure: ``team`` becomes this connection's team if the roster lists it; recorded either way."""
        if not self.server.round.admits(team):
            log.warning("connection %d: team id %d is not on the roster", self.number, team)
            self.record("configure", team=team, accepted=False)
            return False
        self.team = team
        log.info("%s from %s: configured, %s", self.who, self.peer, self.dialect_name)
        self.record("configure", team=team, accepted=True, **fields)
        return True

    def read_id(self) -> int | None:
        """Wait for the next request's id; None when the client is gone or the round is over."""
        sock = self.request
        while True:
            if self.server.round.over():
                log.info("team %s (connection %d): dropped, the round is over", self.team, self.number)
                return None
            sock.settimeout(IDLE_POLL)
            try:
                data = sock.recv(1)
            except TimeoutError:
                continue
            except OSError:
                return None
            return data[0] if data else None

    def requests(self) -> Iterator[tuple[int, Any]]:
        """Each request's id and its row of :attr:`dialect`, as they arrive, until the client
        is gone or the round is over. An id the dialect does not define ends the stream here
        (the module's first rule), unless the connection :meth:`follows` the client into a
        dialect that has it: the caller's loop simply ends."""
        while (msg := self.read_id()) is not None:
            row = self.dialect.get(msg)
            if row is None and self.follows(msg):
                row = self.dialect.get(msg)
            if row is None:
                self.end_on_unknown_id(msg, TIME_UP if self.time_up() else b"\x00")
                return
            yield msg, row

    def follows(self, msg: int) -> bool:
        """Whether the id ``msg``, unknown to the connection's dialect, moves it to a dialect that
        knows it (the Angry Birds server's 2014 connections, server/birds.py); by default not."""
        return False

    def read_exactly(self, n: int, deadline: float) -> bytes:
        """Exactly n bytes by the monotonic ``deadline``: TimeoutError or ConnectionError otherwise."""
        sock, buf = self.request, bytearray()
        while len(buf) < n:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise TimeoutError(f"{len(buf)} of {n} bytes in time")
            sock.settimeout(remaining)
            chunk = sock.recv(n - len(buf))
            if not chunk:
                raise ConnectionError(f"closed after {len(buf)} of {n} bytes")
            buf += chunk
        return bytes(buf)

    def end_on_unknown_id(self, msg: int, reply: bytes = b"\x00") -> None:
        """Answer an unknown id ``msg`` with ``reply`` and end the stream; handle() must return.

        Nothing after the id is interpreted: the unread bytes are discarded (for at most
        UNKNOWN_ID_DRAIN s) so that the close is a clean end of stream after the reply,
        not a reset that could destroy the reply on the way. An id of :attr:`other_game` is
        logged as a client of the wrong game."""
        other = self.other_game
        name = other.requests.get(msg)
        wrong = f" ({name}, a request of {other.name}: a client of the wrong game)" if name else ""
        log.warning("%s: unknown request id %d: answered %s and closed%s", self.who, msg, reply.hex(), wrong)
        self.record("unknown_id", team=self.team, id=msg)
        sock = self.request
        with contextlib.suppress(OSError):  # the client is gone: the close follows all the same
            sock.sendall(reply)
            sock.shutdown(socket.SHUT_WR)
            end = time.monotonic() + UNKNOWN_ID_DRAIN
            while (left := end - time.monotonic()) > 0:
                sock.settimeout(left)
                if not sock.recv(65536):
                    break

    def keeps_team(self, team: int) -> bool:
        """Whether a configure with ``team`` leaves the connection's team as it is (True for the
        first configure and for a repeat of the same id). A configure that would change the
        team is logged and recorded here; the caller answers it as a refused configure."""
        if self.team is None or team == self.team:
            return True
        log.warning(
            "team %s (connection %d): configure with team id %d refused: the team is set", self.team, self.number, team
        )
        self.record("configure", team=team, accepted=False, reason=f"already configured as team {self.team}")
        return False


class Scoreboard:
    """Each team's best score per level for the whole server run (thread-safe)."""

    def __init__(self, levels: int):
        self.levels = levels
        self._best: dict[int, list[int]] = {}
        self._lock = threading.Lock()

    def record(self, team: int, level: int, score: int) -> int:
        """Keep ``score`` for ``team`` on 1-based ``level`` if it beats the best; return the best."""
        with self._lock:
            row = self._best.setdefault(team, [0] * self.levels)
            row[level - 1] = max(row[level - 1], score)
            return row[level - 1]

    def team(self, team: int | None) -> list[int]:
        """``team``'s best per level (all 0 for a connection not yet configured)."""
        if team is None:
            return [0] * self.levels
        with self._lock:
            return list(self._best.get(team, [0] * self.levels))

    def best(self) -> list[int]:
        with self._lock:
            return [max([row[k] for row in self._best.values()], default=0) for k in range(self.levels)]
