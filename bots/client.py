"""The agent side of the AIBIRDS protocol (docs/protocol.md, sections 1-5).

All our bots talk to a server (ours or an original ABServer) only through
:class:`BirdsClient`. Every request goes out in one ``sendall``; every reply is read
exactly, its first byte checked for the time-up signal.

    from arena.bots.client import BirdsClient, GameState, TimeUp

    with BirdsClient("127.0.0.1", 2004) as client:
        config = client.configure(28888)          # Configuration(round=1, time_limit=127, levels=21)
        client.load_level(1)
        image = client.screenshot()               # (480, 840, 3) uint8, RGB
        if client.state() is GameState.PLAYING:
            client.shoot(192, 326, -100, 60, 0, 1200)
        print(client.my_scores())

Errors: :class:`Rejected` (configure refused), :class:`TimeUp` (the round is over),
:class:`ConnectionClosed` (:class:`UnknownRequest` if the server did not know the request),
:class:`ServerTimeout`, :class:`WrongGame` (:meth:`BirdsClient.check_game`: a server of the
other game); a malformed reply raises ValueError. After ConnectionClosed or ServerTimeout the
connection is closed (the byte stream can no longer be trusted); after TimeUp it stays
usable (every reply is then 0xFF).
"""

from __future__ import annotations

import socket
import time
from collections.abc import Sequence
from typing import Any, Self

import numpy as np

from arena.server import protocol as p
from arena.server import sb_protocol as sb
from arena.server.protocol import Configuration, GameState, Msg

__all__ = [
    "BirdsClient",
    "Configuration",
    "GameState",
    "Msg",
    "ConnectionClosed",
    "ServerTimeout",
    "TimeUp",
    "Rejected",
    "TEAM",
    "UnknownRequest",
    "WrongGame",
]

TEAM = 28888  # the sample agent's team id (docs/agents.md, section 2)


class ConnectionClosed(ConnectionError):
    """The server closed the connection (or it was never opened); ``received`` is how many
    bytes of the reply in progress had come (None: no reply was being read)."""

    def __init__(self, message: str, received: int | None = None):
        super().__init__(message)
        self.received = received


class UnknownRequest(ConnectionClosed):
    """The server answered a request with the single byte ``00`` and closed the connection,
    where the reply has more bytes: what our servers do with an id they do not define
    (docs/protocol.md, section 1). ``request`` is the request's id."""

    def __init__(self, request: int, what: str):
        super().__init__(f"{what}: the server does not know request {request}: it answered 00 and closed")
        self.request = request


class WrongGame(ConnectionError):
    """The server is of the other game: it does not know a request only this game has
    (docs/protocol.md, section 12)."""


class ServerTimeout(TimeoutError):
    """A reply did not arrive in full within the client's timeout."""


class TimeUp(ConnectionError):
    """The round's time is up: the server answered with the single byte 0xFF.

    No valid reply starts with 0xFF, so the first byte of every reply is checked.
    The connection stays in sync (the server sends nothing else) but is of no more use.
    """


class Rejected(ValueError):
    """The server rejected the team id (configure answered ``[0][0][0]``)."""


MAX_JSON = 1 << 28  # a sanity bound on the length prefix of a ground truth
MAX_LEVELS = 1 << 16  # and on the count prefix of a Science Birds score list


class BirdsClient:
    def __init__(self, host: str = "127.0.0.1", port: int = 2004, timeout: float | None = 30.0):
        self.host, self.port, self.timeout = host, port, timeout
        self.sock: socket.socket | None = None
        self.configuration: Configuration | None = None
        self.science_birds = False  # configured with a mode byte: 4-byte loadLevel, i32 level, counted scores
        self._levels: int | None = None
        self.last_deadline: float | None = None  # of the request in flight

    # -- connection ------------------------------------------------------------------

    def connect(self) -> Self:
        if self.sock is None:
            self.sock = socket.create_connection((self.host, self.port), timeout=self.timeout)
            self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        return self

    def close(self) -> None:
        sock, self.sock = self.sock, None
        if sock is not None:
            sock.close()

    def __enter__(self) -> Self:
        return self.connect()

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- exact I/O -------------------------------------------------------------------

    def _send(self, request: bytes, what: str) -> None:
        if self.sock is None:
            raise ConnectionClosed(f"{what}: not connected")
        try:
            self.sock.settimeout(self.timeout)  # _fill may have left a shorter one
            self.sock.sendall(request)  # one write per request: original servers need it
        except TimeoutError as e:
            self.close()
            raise ServerTimeout(f"{what}: sending timed out after {self.timeout} s") from e
        except OSError as e:
            self.close()
            raise ConnectionClosed(f"{what}: {e}") from e

    def _fill(self, view: memoryview, what: str, deadline: float | None) -> None:
        """Receive exactly len(view) bytes into view, before the deadline."""
        sock, got, n = self.sock, 0, len(view)
        if sock is None:
            raise ConnectionClosed(f"{what}: not connected")
        try:
            while got < n:
                if deadline is not None:
                    left = deadline - time.monotonic()
                    if left <= 0:
                        raise TimeoutError
                    sock.settimeout(left)
                k = sock.recv_into(view[got:], n - got)
                if k == 0:
                    raise ConnectionClosed(f"{what}: server closed the connection after {got} of {n} bytes", got)
                got += k
        except TimeoutError as e:
            self.close()
            raise ServerTimeout(f"{what}: no full reply within {self.timeout} s ({got} of {n} bytes)") from e
        except ConnectionClosed:
            self.close()
            raise
        except OSError as e:  # reset by peer and the like
            self.close()
            raise ConnectionClosed(f"{what}: {e}") from e

    def _deadline(self) -> float | None:
        return None if self.timeout is None else time.monotonic() + self.timeout

    def _read_exactly(self, n: int, what: str = "reply", deadline: float | None = None) -> bytearray:
        """Exactly n bytes (loops on recv_into), within the timeout or by the deadline."""
        buf = bytearray(n)
        self._fill(memoryview(buf), what, self._deadline() if deadline is None else deadline)
        return buf

    def _request(self, request: bytes, n: int, what: str) -> bytes:
        """Send a request, read its n-byte reply; TimeUp if it starts with 0xFF.
        The whole reply must arrive within the timeout (self.last_deadline)."""
        self._send(request, what)
        buf = bytearray(n)
        self.last_deadline = deadline = self._deadline()
        if n:
            view = memoryview(buf)
            self._fill(view[:1], what, deadline)
            if buf[0] == p.TIME_UP[0]:
                raise TimeUp(f"{what}: the round's time is up")
            try:
                self._fill(view[1:], what, deadline)
            except ConnectionClosed as e:
                if buf[0] == 0 and e.received == 0:  # 00 and the end of the stream
                    raise UnknownRequest(request[0], what) from e
                raise
        return bytes(buf)

    def _simple(self, msg: Msg, n: int) -> bytes:
        return self._request(p.simple(msg), n, msg.name.lower())

    # -- requests --------------------------------------------------------------------

    def configure(self, team_id: int, mode: int | None = None) -> Configuration:
        """Message 1. ``mode`` (Science Birds: 0 competition, 1 training) adds a 5th byte."""
        config = p.decode_configure(self._request(p.configure(team_id, mode), 3, "configure"))
        if config == Configuration(0, 0, 0):
            raise Rejected(f"the server rejected team id {team_id}")
        self.configuration, self.science_birds = config, mode is not None
        self._levels = config.levels or None
        return config

    def check_game(self) -> None:
        """WrongGame if the server is a Ms. Pac-Man server: it does not know the Angry Birds
        request 15 (level count), which both our Angry Birds dialects serve (docs/protocol.md,
        section 12). After a configure; the 2014 ABServer does not serve 15 either."""
        try:
            self.level_count()
        except UnknownRequest as e:
            raise WrongGame(
                f"this is a Ms. Pac-Man server (it does not know the Angry Birds request {e.request}, the level "
                f"count); is {self.host}:{self.port} the Angry Birds server (arena serve birds, port 2004)?"
            ) from None

    def screenshot(self) -> np.ndarray:
        """Message 11: an (h, w, 3) uint8 RGB image, origin top-left."""
        return self._image(self._simple(Msg.SCREENSHOT, 8), "screenshot")

    def _image(self, header: bytes, what: str) -> np.ndarray:
        """The pixels after a screenshot's ``[w][h]`` header, as (h, w, 3) uint8 RGB."""
        w, h = p.decode_screenshot_header(header)
        pixels = np.empty((h, w, 3), np.uint8)  # received into as it is: not zeroed first, never copied
        self._fill(pixels.reshape(-1).data, what, self.last_deadline)
        return pixels

    def state(self) -> GameState:
        return p.decode_state(self._simple(Msg.GET_STATE, 1))

    def _scores(self, msg: Msg) -> list[int]:
        n = self._levels if self._levels is not None else self.level_count()
        return p.read_i32s(self._simple(msg, 4 * n))

    def best_scores(self) -> list[int]:
        """Message 13: the best score any team reached, per level (0 = unsolved)."""
        return self._scores(Msg.GET_BEST_SCORES)

    def my_scores(self) -> list[int]:
        """Message 23: this team's best score per level ([n:i32] first in Science Birds)."""
        if not self.science_birds:
            return self._scores(Msg.GET_MY_SCORE)
        n = p.decode_i32(self._simple(Msg.GET_MY_SCORE, 4))
        if not 0 <= n <= MAX_LEVELS:
            raise ValueError(f"implausible level count {n} in a score list")
        return p.read_i32s(bytes(self._read_exactly(4 * n, "get_my_score", self.last_deadline)))

    def current_level(self) -> int:
        """Message 14: a byte, or an i32 in the Science Birds dialect."""
        if self.science_birds:
            return p.decode_i32(self._simple(Msg.GET_CURRENT_LEVEL, 4))
        return p.decode_u8(self._simple(Msg.GET_CURRENT_LEVEL, 1))

    def level_count(self) -> int:
        """Message 15 (Science Birds); the result is remembered for the score lists."""
        n = p.decode_i32(self._simple(Msg.GET_LEVEL_COUNT, 4))
        if n < 0:
            raise ValueError(f"negative level count {n}")
        self._levels = n
        return n

    def _shot(self, msg: Msg, a: int, b: int, c: int, d: int, t1: int, t2: int) -> bool:
        if self.science_birds:
            raise ValueError("a Science Birds connection shoots by release point, not by the 2014 drag")
        return p.decode_ack(self._request(p.shoot(msg, a, b, c, d, t1, t2), 1, msg.name.lower()))

    def shoot(self, fx: int, fy: int, dx: int, dy: int, t1: int = 0, t2: int = 0, fast: bool = False) -> bool:
        """Cartesian shot (31, or 41 if fast): press at (fx, fy), release at (fx+dx, fy+dy)."""
        return self._shot(Msg.CFAST_SHOOT if fast else Msg.CSHOOT, fx, fy, dx, dy, t1, t2)

    def shoot_polar(
        self, fx: int, fy: int, r: int, theta_hundredths: int, t1: int = 0, t2: int = 0, fast: bool = False
    ) -> bool:
        """Polar shot (32, or 42 if fast); theta in hundredths of a degree."""
        return self._shot(Msg.PFAST_SHOOT if fast else Msg.PSHOOT, fx, fy, r, theta_hundredths, t1, t2)

    def shoot_sequence(self, shots: Sequence[Sequence[int]], fast: bool = False) -> list[bool]:
        """Message 33 (43 if fast): shots are (Msg.CSHOOT or Msg.PSHOOT, six ints), 1..16."""
        if not 1 <= len(shots) <= p.MAX_SEQUENCE:
            raise ValueError(f"a sequence has 1 to {p.MAX_SEQUENCE} shots, got {len(shots)}")
        if any(len(s) != 7 or s[0] not in (Msg.CSHOOT, Msg.PSHOOT) for s in shots):
            raise ValueError("each shot is (Msg.CSHOOT or Msg.PSHOOT, fx, fy, a, b, t1, t2)")
        request = p.shoot_sequence([tuple(s) for s in shots], fast)
        what = "shoot_seq_fast" if fast else "shoot_seq"
        return p.decode_acks(self._request(request, len(shots), what))

    def fully_zoom_out(self) -> bool:
        return p.decode_ack(self._simple(Msg.FULLY_ZOOM_OUT, 1))

    def fully_zoom_in(self) -> bool:
        return p.decode_ack(self._simple(Msg.FULLY_ZOOM_IN, 1))

    def click_in_centre(self) -> bool:
        return p.decode_ack(self._simple(Msg.CLICK_IN_CENTRE, 1))

    def load_level(self, level: int = 0) -> bool:
        """Message 51 (0 = the current level); 4-byte level if configured with a mode."""
        request = p.load_level(level, wide=self.science_birds)
        return p.decode_ack(self._request(request, 1, "load_level"))

    def restart_level(self) -> bool:
        return p.decode_ack(self._simple(Msg.RESTART_LEVEL, 1))

    def set_speed(self, speed: int) -> bool:
        """Message 2 (Science Birds): simulation speed."""
        return p.decode_ack(self._request(p.set_speed(speed), 1, "set_speed"))

    def ground_truth(self) -> tuple[list[dict[str, Any]], np.ndarray]:
        """Message 61 (Science Birds): the ground-truth FeatureCollection (``[len:u32]``,
        JSON, a 5-character trailer) and the screenshot after it."""
        n = p.decode_i32(self._simple(Msg.GET_SYMBOLIC, 4))
        if not 5 <= n <= MAX_JSON:
            raise ValueError(f"implausible ground-truth length {n}")
        truth = sb.decode_gt_payload(bytes(self._read_exactly(n, "get_symbolic", self.last_deadline)))
        return truth, self._image(bytes(self._read_exactly(8, "get_symbolic", self.last_deadline)), "get_symbolic")

    def level_score(self) -> int:
        """Message 65 (Science Birds): the score of the level being played."""
        return p.decode_i32(self._simple(Msg.GET_LEVEL_SCORE, 4))
