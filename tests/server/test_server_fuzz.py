"""Random byte streams at a live server, in both dialects: it neither crashes nor hangs, and keeps
serving; and the Science Birds dialect's body readers and reply decoders on random bytes."""

import contextlib
import socket
import threading

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from arena.server import sb_protocol as sb
from arena.server.birds import BirdsServer, ServerConfig
from arena.server.dialects import SCIENCE_BIRDS, BadBody
from arena.sim.birds import LEVELS
from tests.server.test_server import Raw, configure

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))[:2]
_server = None


def _address():
    global _server
    if _server is None:
        _server = BirdsServer(ServerConfig(levels=TUTORIAL, port=0, body_timeout=0.2))
        threading.Thread(target=_server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
    return _server.server_address[:2]


# streams that start with a valid request now and then, so the fuzz reaches the handlers
REQUEST_IDS = [1, 2, 11, 12, 13, 14, 15, 23, 31, 32, 33, 34, 35, 36, 41, 42, 43, 51, 52, 61, 65]
streams = st.one_of(
    st.binary(max_size=300),
    st.tuples(st.sampled_from(REQUEST_IDS), st.binary(max_size=120)).map(lambda t: bytes([t[0]]) + t[1]),
)


def _drain(sock: socket.socket, timeout: float) -> None:
    """End our side and read until the server closes: it answers what it can, then drops us."""
    sock.shutdown(socket.SHUT_WR)
    sock.settimeout(timeout)
    while sock.recv(1 << 20):
        continue


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stream=streams, close_early=st.booleans())
def test_random_streams_never_break_the_server(stream, close_early):
    sock = socket.create_connection(_address(), timeout=5)
    try:
        sock.sendall(stream)
        if close_early:
            return
        _drain(sock, 3)
    finally:
        sock.close()
    raw = Raw(_address(), timeout=5)  # and it still serves a well-behaved client
    assert configure(raw)[2] == len(TUTORIAL)
    raw.close()


# the Science Birds dialect: a configure with the mode byte first, then random requests of its table
SB_CONFIGURE = bytes.fromhex("01 00000b48 01")
sb_streams = st.lists(st.tuples(st.sampled_from(sorted(SCIENCE_BIRDS)), st.binary(max_size=40)), max_size=6).map(
    lambda parts: SB_CONFIGURE + b"".join(bytes([k]) + body for k, body in parts)
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stream=st.one_of(sb_streams, st.binary(max_size=200).map(lambda b: SB_CONFIGURE + b)))
def test_random_science_birds_streams_never_break_the_server(stream):
    sock = socket.create_connection(_address(), timeout=5)
    try:
        sock.sendall(stream)
        _drain(sock, 5)
    finally:
        sock.close()
    raw = Raw(_address(), timeout=5)
    assert raw.ask(SB_CONFIGURE, 3)[2] == len(TUTORIAL)
    assert raw.ask(bytes([15]), 4) == len(TUTORIAL).to_bytes(4, "big")
    raw.close()


def _reader(data: bytes):
    view = memoryview(data)

    def read(n: int) -> bytes:
        nonlocal view
        if n > len(view):
            raise ConnectionError(f"{n} bytes wanted, {len(view)} left")
        part, view = bytes(view[:n]), view[n:]
        return part

    return read


@settings(max_examples=200, deadline=None)
@given(msg=st.sampled_from(sorted(SCIENCE_BIRDS)), data=st.binary(max_size=80))
def test_the_dialect_body_readers_return_or_raise_bad_body(msg, data):
    try:
        fields = SCIENCE_BIRDS[msg].body.read(_reader(data))
    except (BadBody, ConnectionError):  # absurd counts, or the body is cut short
        return
    assert isinstance(fields, tuple)


@settings(max_examples=200, deadline=None)
@given(data=st.binary(max_size=64))
def test_the_dialect_reply_decoders_return_or_raise_value_error(data):
    for decode in (sb.decode_state, sb.decode_new_set, sb.decode_gt_payload):
        with contextlib.suppress(ValueError):
            decode(data)


def test_a_deep_ground_truth_is_a_value_error():
    with pytest.raises(ValueError):
        sb.decode_gt_payload(b"[" * 100_000 + b"     ")
