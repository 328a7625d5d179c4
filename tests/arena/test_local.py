"""A game server of our own for the length of a block (arena/local.py): it serves every connection
made in the block, each in a thread of its own, and no longer listens once the block has ended."""

import socket

import pytest

from arena.bots.client import BirdsClient
from arena.local import birds_server
from arena.sim.birds import bundled_levels


def test_a_local_server_serves_its_block_and_then_is_gone():
    levels = bundled_levels("tutorial")[:2]
    with birds_server(levels) as server:
        host, port = server.server_address[:2]
        with BirdsClient(host, port, timeout=5) as first, BirdsClient(host, port, timeout=5) as second:
            assert first.configure(28888).levels == second.configure(28889).levels == 2  # served side by side
            assert first.load_level(2) and first.current_level() == 2 and second.current_level() == 1
    with pytest.raises(ConnectionRefusedError):
        socket.create_connection((host, port), timeout=5)
