"""Random byte streams at a live server: it neither crashes nor hangs, and keeps serving."""

import socket
import threading

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from server.birds import BirdsServer, ServerConfig
from sim.birds import LEVELS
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
streams = st.one_of(st.binary(max_size=300),
                    st.tuples(st.sampled_from(REQUEST_IDS), st.binary(max_size=120)).map(lambda t: bytes([t[0]]) + t[1]))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stream=streams, close_early=st.booleans())
def test_random_streams_never_break_the_server(stream, close_early):
    sock = socket.create_connection(_address(), timeout=5)
    try:
        sock.sendall(stream)
        if close_early:
            return
        sock.shutdown(socket.SHUT_WR)
        sock.settimeout(3)
        while sock.recv(65536):  # the server answers what it can, then drops us at the stream's end
            pass
    finally:
        sock.close()
    raw = Raw(_address(), timeout=5)  # and it still serves a well-behaved client
    assert configure(raw)[2] == len(TUTORIAL)
    raw.close()
