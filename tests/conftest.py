"""Fixtures shared by the test packages."""

import threading

import pytest


@pytest.fixture
def serving():
    """``serving(server) -> (host, port)``: runs a socketserver in a thread until the test ends."""
    servers = []

    def _serve(server):
        threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
        servers.append(server)
        return server.server_address[:2]

    yield _serve
    for server in servers:
        server.shutdown()
        server.server_close()
