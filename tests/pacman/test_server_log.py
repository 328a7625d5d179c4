"""What the Ms. Pac-Man server logs (docs/protocol.md, section 12): a line per connect,
configure, game played and disconnect at INFO, and a client of the other game named as such."""

import json
import logging
import re
import socket
import struct
import time

import pytest

from arena.server import pacman_protocol as pp
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.pacman import bundled_maze_paths


@pytest.fixture
def address(serving):
    return serving(PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0, body_timeout=0.5)))


def ask(sock, request: bytes, n: int) -> bytes:
    sock.sendall(request)
    data = b""
    while len(data) < n and (chunk := sock.recv(n - len(data))):
        data += chunk
    return data


def server_lines(caplog, level, until, wait=2.0):
    end = time.monotonic() + wait
    while time.monotonic() < end and not any(until in r.getMessage() for r in caplog.records):
        time.sleep(0.02)
    return [r.getMessage() for r in caplog.records if r.name.startswith("arena.server") and r.levelno == level]


def test_a_game_played_to_its_end_is_one_line(address, caplog):
    caplog.set_level(logging.INFO, logger="arena.server")
    with socket.create_connection(address, timeout=10) as sock:
        assert ask(sock, b"\x01" + struct.pack(">i", 42), 3) == bytes([1, 0x7F, 4])
        assert ask(sock, bytes([51, 2]), 1) == b"\x01"  # the first game, unplayed, gives way to one from maze 2
        end = pp.decode_tick(ask(sock, pp.advance(pp.MAX_ADVANCE), 16))  # she stands still until the game ends
        assert end.events & pp.GAME_OVER
        n = int.from_bytes(ask(sock, b"\x49", 4), "big")  # getPacmanState: [len] then the JSON
        state = json.loads(ask(sock, b"", n))
    lines = server_lines(caplog, logging.INFO, "disconnected")
    assert len(lines) == 4, lines
    assert re.fullmatch(r"connection 1 from 127\.0\.0\.1:\d+", lines[0])
    assert lines[1].endswith("configured, the Ms. Pac-Man protocol") and lines[1].startswith("team 42 (connection 1)")
    assert re.fullmatch(
        rf"team 42 \(connection 1\): game 1 from maze 2 ended \(game over\): "
        rf"score {end.score}, {end.tick} ticks, level {state['level'] + 1}",
        lines[2],
    )
    assert (state["score"], state["tick"]) == (end.score, end.tick)
    assert lines[3].endswith(f"disconnected; games played: 1, total of the best scores {end.score}")


@pytest.mark.parametrize("request_id, name", [(15, "level_count"), (31, "drag_shot"), (65, "level_score")])
def test_an_angry_birds_request_is_named_as_a_client_of_the_wrong_game(address, caplog, request_id, name):
    with socket.create_connection(address, timeout=10) as sock:
        ask(sock, b"\x01" + struct.pack(">i", 42), 3)
        assert ask(sock, bytes([request_id]), 8) == b"\x00"  # 00, then the end of the stream
    (line,) = server_lines(caplog, logging.WARNING, "wrong game")
    assert line == (
        f"team 42 (connection 1): unknown request id {request_id}: answered 00 and closed "
        f"({name}, a request of Angry Birds: a client of the wrong game)"
    )
