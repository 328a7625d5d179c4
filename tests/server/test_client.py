"""bots/client.py against a tiny fake server (127.0.0.1, port 0, one thread) that reads
exact requests and answers golden replies written by hand from docs/protocol.md."""

import socket
import statistics
import threading
import time

import numpy as np
import pytest

from arena.bots.client import (
    BirdsClient,
    Configuration,
    ConnectionClosed,
    GameState,
    Msg,
    Rejected,
    ServerTimeout,
    TimeUp,
)


def hx(text: str) -> bytes:
    return bytes.fromhex(text)


class Stop(Exception):
    """Raised by a reply callable: end the script and close the connection."""


def recv_exactly(conn: socket.socket, n: int) -> bytes:
    data = b""
    while len(data) < n:
        chunk = conn.recv(n - len(data))
        if not chunk:
            raise Stop
        data += chunk
    return data


class FakeServer:
    """Accepts one connection; for each step (request_length, reply) reads exactly
    request_length bytes, then sends reply (bytes) or calls reply(conn). Afterwards it
    records whatever else the client sent until it closed (``trailing``).
    Every socket operation times out after 2 s, so a test can never hang."""

    def __init__(self, script):
        self.script = script
        self.listener = socket.create_server(("127.0.0.1", 0))
        self.listener.settimeout(2.0)
        self.port = self.listener.getsockname()[1]
        self.received: list[bytes] = []
        self.trailing: bytes | None = None
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        try:
            conn, _ = self.listener.accept()
            with conn:
                conn.settimeout(2.0)
                conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                try:
                    for n, reply in self.script:
                        self.received.append(recv_exactly(conn, n))
                        if callable(reply):
                            reply(conn)
                        else:
                            conn.sendall(reply)
                    rest = b""
                    while chunk := conn.recv(65536):
                        rest += chunk
                    self.trailing = rest
                except Stop:
                    pass
        except (ConnectionResetError, BrokenPipeError):
            pass
        except BaseException as e:  # reported by __exit__
            self.error = e

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.thread.join(3.0)
        self.listener.close()
        assert not self.thread.is_alive(), "fake server did not stop"
        if self.error is not None and exc[0] is None:
            raise self.error

    def client(self, timeout: float = 1.0) -> BirdsClient:
        return BirdsClient("127.0.0.1", self.port, timeout=timeout)


# -- golden requests and replies -----------------------------------------------------

CSHOOT = "1f 000000c5 0000014a fffffcd4 00000102 00000000 00000546"  # 197 330 -812 258 0 1350
CFAST = "29 000000c5 0000014a fffffcd4 00000102 00000000 00000546"
PSHOOT = "20 000000c5 0000014a 00000064 00001f59 00000000 00000000"  # 197 330 r=100 8025 0 0
PFAST = "2a 000000c5 0000014a 00000064 00001f59 00000000 00000000"
SEQ = [(Msg.CSHOOT, 197, 330, -812, 258, 0, 1350), (Msg.PSHOOT, 197, 330, 100, 8025, 0, 0)]
SCREEN_3x2 = "00000003 00000002" + "000000 aabbcc 000000" + "112233 000000 000000"
CONFIGURE_3 = ("01 000070d8", "01 00 03")  # team 28888 -> round 1, no limit, 3 levels


def screen_3x2_ok(image):
    return (
        image.shape == (2, 3, 3)
        and image.dtype == np.uint8
        and tuple(image[0, 1]) == (0xAA, 0xBB, 0xCC)
        and tuple(image[1, 0]) == (0x11, 0x22, 0x33)
        and int(image.sum()) == 0xAA + 0xBB + 0xCC + 0x11 + 0x22 + 0x33
    )


# (name, call, [(golden request, golden reply), ...], check of the result)
CALLS = [
    ("configure", lambda c: c.configure(28888), [("01 000070d8", "01 00 15")], lambda r: r == Configuration(1, 0, 21)),
    (
        "configure_mode",
        lambda c: c.configure(28888, mode=1),
        [("01 000070d8 01", "04 1e 08")],
        lambda r: r == Configuration(4, 30, 8),
    ),
    ("screenshot", lambda c: c.screenshot(), [("0b", SCREEN_3x2)], screen_3x2_ok),
    ("state", lambda c: c.state(), [("0c", "05")], lambda r: r is GameState.PLAYING),
    (
        "best_scores",
        lambda c: (c.configure(28888), c.best_scores())[1],
        [CONFIGURE_3, ("0d", "00000000 0000abcd 00010000")],
        lambda r: r == [0, 43981, 65536],
    ),
    (
        "my_scores_unconfigured",
        lambda c: c.my_scores(),
        [("0f", "00000002"), ("17", "0000000a 00000014")],
        lambda r: r == [10, 20],
    ),
    ("current_level", lambda c: c.current_level(), [("0e", "07")], lambda r: r == 7),
    ("level_count", lambda c: c.level_count(), [("0f", "00000015")], lambda r: r == 21),
    ("cshoot", lambda c: c.shoot(197, 330, -812, 258, 0, 1350), [(CSHOOT, "01")], lambda r: r is True),
    ("cfast", lambda c: c.shoot(197, 330, -812, 258, 0, 1350, fast=True), [(CFAST, "00")], lambda r: r is False),
    ("pshoot", lambda c: c.shoot_polar(197, 330, 100, 8025), [(PSHOOT, "01")], lambda r: r is True),
    ("pfast", lambda c: c.shoot_polar(197, 330, 100, 8025, fast=True), [(PFAST, "01")], lambda r: r is True),
    ("seq", lambda c: c.shoot_sequence(SEQ), [("21 02" + CSHOOT + PSHOOT, "01 00")], lambda r: r == [True, False]),
    (
        "seq_fast",
        lambda c: c.shoot_sequence(SEQ, fast=True),
        [("2b 02" + CSHOOT + PSHOOT, "01 01")],
        lambda r: r == [True, True],
    ),
    ("zoom_out", lambda c: c.fully_zoom_out(), [("22", "01")], lambda r: r is True),
    ("zoom_in", lambda c: c.fully_zoom_in(), [("23", "01")], lambda r: r is True),
    ("click", lambda c: c.click_in_centre(), [("24", "01")], lambda r: r is True),
    ("load_level", lambda c: c.load_level(3), [("33 03", "01")], lambda r: r is True),
    ("load_current", lambda c: c.load_level(), [("33 00", "00")], lambda r: r is False),
    (
        "load_level_science_birds",
        lambda c: (c.configure(28888, mode=0), c.load_level(3))[1],
        [("01 000070d8 00", "01 00 15"), ("33 00000003", "01")],
        lambda r: r is True,
    ),
    (
        "my_scores_science_birds",
        lambda c: (c.configure(28888, mode=1), c.my_scores())[1],
        [("01 000070d8 01", "01 7f 15"), ("17", "00000002 0000000a 00000014")],
        lambda r: r == [10, 20],
    ),
    (
        "current_level_science_birds",
        lambda c: (c.configure(28888, mode=1), c.current_level())[1],
        [("01 000070d8 01", "01 7f 15"), ("0e", "00000107")],
        lambda r: r == 263,
    ),
    ("restart", lambda c: c.restart_level(), [("34", "01")], lambda r: r is True),
    ("set_speed", lambda c: c.set_speed(50), [("02 00000032", "01")], lambda r: r is True),
    (
        "ground_truth",
        lambda c: c.ground_truth(),
        [("3d", "00000009" + b"[{}]     ".hex() + SCREEN_3x2)],
        lambda r: r[0] == [{}] and screen_3x2_ok(r[1]),
    ),
    ("level_score", lambda c: c.level_score(), [("41", "0001e240")], lambda r: r == 123456),
]
IDS = [name for name, *_ in CALLS]


def script_of(steps):
    return [(len(hx(req)), hx(rep)) for req, rep in steps]


class SpySocket:
    """Forwards to a real socket, recording every write."""

    def __init__(self, sock):
        self._sock, self.writes = sock, []

    def sendall(self, data):
        self.writes.append(bytes(data))
        return self._sock.sendall(data)

    def send(self, data):
        raise AssertionError("requests must go out with one sendall")

    def __getattr__(self, name):
        return getattr(self._sock, name)


@pytest.fixture
def spy(monkeypatch):
    spies = []
    real = socket.create_connection

    def create_connection(*args, **kwargs):
        spies.append(SpySocket(real(*args, **kwargs)))
        return spies[-1]

    monkeypatch.setattr(socket, "create_connection", create_connection)
    return spies


@pytest.mark.parametrize("name, call, steps, check", CALLS, ids=IDS)
def test_golden_request_and_reply(spy, name, call, steps, check):
    with FakeServer(script_of(steps)) as server, server.client() as client:
        result = call(client)
    assert check(result), result
    golden = [hx(req) for req, _ in steps]
    assert server.received == golden
    assert server.trailing == b""  # nothing more than the golden bytes
    assert spy[0].writes == golden  # each request in one sendall


STATELESS = [
    c
    for c in CALLS
    if c[0]
    not in (
        "configure_mode",
        "my_scores_unconfigured",
        "load_level_science_birds",
        "my_scores_science_birds",
        "current_level_science_birds",
    )
]


def test_many_requests_on_one_connection(spy):
    steps = [step for _, _, steps, _ in STATELESS for step in steps]
    with FakeServer(script_of(steps)) as server:
        client = server.client()
        with client:
            assert client.sock.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY)
            for _, call, _, check in STATELESS:
                assert check(call(client))
        assert client.sock is None
    assert spy[0].writes == [hx(req) for req, _ in steps]
    assert server.trailing == b""


# -- time up, rejection ----------------------------------------------------------------


@pytest.mark.parametrize("name, call, steps, check", CALLS, ids=IDS)
def test_time_up_on_every_request(name, call, steps, check):
    *before, (last, _) = steps  # the last request of the call is answered 0xFF
    with FakeServer(script_of(before) + [(len(hx(last)), b"\xff")]) as server, server.client() as client:
        with pytest.raises(TimeUp):
            call(client)
    assert server.received[-1] == hx(last)
    assert server.trailing == b""


def test_time_up_leaves_the_stream_in_sync():
    script = [(1, b"\xff"), (1, b"\xff"), (1, hx("06"))]
    with FakeServer(script) as server, server.client() as client:
        with pytest.raises(TimeUp, match="screenshot"):
            client.screenshot()
        with pytest.raises(TimeUp):
            client.my_scores()  # the level count request itself is answered 0xFF
        assert client.state() is GameState.WON
    assert server.received == [hx("0b"), hx("0f"), hx("0c")]
    assert issubclass(TimeUp, ConnectionError)


def test_rejected_configure():
    with FakeServer([(5, hx("00 00 00"))]) as server, server.client() as client:
        with pytest.raises(Rejected) as info:
            client.configure(28888)
        assert isinstance(info.value, ValueError)
        assert client.configuration is None
    assert server.received == [hx("01 000070d8")]


# -- exact reads -----------------------------------------------------------------------


def dribble(data: bytes, cuts, pause: float):
    def reply(conn):
        pieces = [data[a:b] for a, b in zip([0, *cuts], [*cuts, len(data)])]
        for piece in pieces:
            conn.sendall(piece)
            time.sleep(pause)

    return reply


def screenshot_reply(image: np.ndarray) -> bytes:
    h, w, _ = image.shape
    return w.to_bytes(4, "big") + h.to_bytes(4, "big") + image.tobytes()


def test_screenshot_in_many_small_chunks():
    rng = np.random.default_rng(7)
    image = rng.integers(0, 256, (480, 840, 3), dtype=np.uint8)
    data = screenshot_reply(image)
    cuts = sorted({1, 2, 5, 8, 9, *rng.integers(10, len(data), 80).tolist()})  # split the header too
    with FakeServer([(1, dribble(data, cuts, 0.001))]) as server, server.client() as client:
        got = client.screenshot()
    assert got.shape == (480, 840, 3) and got.dtype == np.uint8
    assert np.array_equal(got, image)
    got[0, 0] = 1  # a writable array of our own


def test_tiny_screenshot_byte_by_byte():
    data = hx(SCREEN_3x2)
    with FakeServer([(1, dribble(data, range(1, len(data)), 0.001)), (1, hx("05"))]) as server:
        with server.client() as client:
            assert screen_3x2_ok(client.screenshot())
            assert client.state() is GameState.PLAYING


def test_close_mid_reply():
    def half(conn):
        conn.sendall(hx("00000348 000001e0") + bytes(1000))
        raise Stop

    with FakeServer([(1, half)]) as server, server.client() as client:
        with pytest.raises(ConnectionClosed, match="screenshot"):
            client.screenshot()
        assert client.sock is None
        with pytest.raises(ConnectionClosed):
            client.state()


def test_close_before_reply():
    def close(conn):
        raise Stop

    with FakeServer([(1, close)]) as server, server.client() as client:
        with pytest.raises(ConnectionClosed, match="get_state"):
            client.state()
    assert issubclass(ConnectionClosed, ConnectionError)


def wait_for_close(conn):
    """Stall: answer nothing until the client gives up (or 2 s pass)."""
    try:
        conn.recv(1)
    except TimeoutError:
        pass
    raise Stop


def test_stalled_server_times_out():
    def part(conn):
        conn.sendall(hx("000003"))  # 3 bytes of the header, then silence
        wait_for_close(conn)

    with FakeServer([(1, part)]) as server, server.client(timeout=0.2) as client:
        start = time.monotonic()
        with pytest.raises(ServerTimeout, match="screenshot"):
            client.screenshot()
        assert 0.15 < time.monotonic() - start < 1.0
        assert client.sock is None  # the stream cannot be trusted any more
    assert issubclass(ServerTimeout, TimeoutError)


def test_silent_server_times_out():
    with FakeServer([(1, wait_for_close)]) as server, server.client(timeout=0.2) as client:
        start = time.monotonic()
        with pytest.raises(ServerTimeout, match="get_state"):
            client.state()
        assert time.monotonic() - start < 1.0


def test_timeout_bounds_the_whole_reply():
    """A server dripping one byte every 50 ms never trips a per-recv timeout of 0.2 s;
    the client's deadline covers the whole reply."""

    def drip(conn):
        conn.sendall(hx("00000348 000001e0"))
        for _ in range(40):
            conn.sendall(b"\x00")
            time.sleep(0.05)

    with FakeServer([(1, drip)]) as server, server.client(timeout=0.2) as client:
        start = time.monotonic()
        with pytest.raises(ServerTimeout):
            client.screenshot()
        assert time.monotonic() - start < 0.6


# -- argument checks -------------------------------------------------------------------


@pytest.mark.parametrize(
    "shots", [[SEQ[0]] * 17, [], [(Msg.CFAST_SHOOT, 1, 2, 3, 4, 5, 6)], [(Msg.CSHOOT, 1, 2, 3, 4, 5)]]
)
def test_bad_sequences_are_refused_before_sending(shots):
    with FakeServer([]) as server, server.client() as client, pytest.raises(ValueError):
        client.shoot_sequence(shots)
    assert server.trailing == b""


def test_sixteen_shots_are_fine():
    request = hx("21 10" + CSHOOT * 16)
    with FakeServer([(len(request), bytes([1, 0] * 8))]) as server, server.client() as client:
        assert client.shoot_sequence([SEQ[0]] * 16) == [True, False] * 8
    assert server.received == [request]


def test_not_connected():
    client = BirdsClient("127.0.0.1", 1)
    with pytest.raises(ConnectionClosed):
        client.state()


# -- speed -----------------------------------------------------------------------------

SCREENSHOTS = 50


def test_screenshot_speed():
    image = np.random.default_rng(1).integers(0, 256, (480, 840, 3), dtype=np.uint8)
    reply = screenshot_reply(image)
    with FakeServer([(1, reply)] * (SCREENSHOTS + 1)) as server, server.client() as client:
        client.screenshot()  # warm up
        times = []
        for _ in range(SCREENSHOTS):
            start = time.perf_counter()
            got = client.screenshot()
            times.append(time.perf_counter() - start)
    assert np.array_equal(got, image)
    median = statistics.median(times)
    print(
        f"\nscreenshot() 840x480 over loopback: median {median * 1e3:.3f} ms, "
        f"min {min(times) * 1e3:.3f} ms, max {max(times) * 1e3:.3f} ms"
    )
    assert median < 0.005
