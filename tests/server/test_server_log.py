"""What the Angry Birds server logs (docs/protocol.md, section 12): a line per connect,
configure, level played and disconnect at INFO, every request at DEBUG, and a client of
the other game named as such."""

import logging
import re
import time

import pytest

from arena.bots.client import BirdsClient
from arena.bots.naive import NaiveAgent
from arena.bots.play import play
from arena.server import pacman_protocol as pp
from arena.server.birds import BirdsServer, ServerConfig
from arena.sim.birds import LEVELS

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))
TEAM = 28888


@pytest.fixture
def start(serving):
    def _start(levels=TUTORIAL[:2]):
        return serving(BirdsServer(ServerConfig(levels=levels, port=0, body_timeout=0.5)))

    return _start


def server_lines(caplog, level=logging.INFO, until="disconnected", wait=2.0):
    """The server's log lines at ``level`` once one containing ``until`` has come (the server
    logs the disconnect after the client has gone)."""
    end = time.monotonic() + wait
    while time.monotonic() < end and not any(until in r.getMessage() for r in caplog.records):
        time.sleep(0.02)
    return [r.getMessage() for r in caplog.records if r.name.startswith("arena.server") and r.levelno == level]


def test_a_naive_agent_s_two_levels_are_five_lines(start, caplog):
    caplog.set_level(logging.INFO, logger="arena.server")
    host, port = start()
    results = play(NaiveAgent(seed=0), host, port, TEAM, [1, 2], log=None)
    lines = server_lines(caplog)
    assert len(lines) == 5, lines  # connect, configure, a line per level, disconnect: no line per shot
    assert re.fullmatch(r"connection 1 from 127\.0\.0\.1:\d+", lines[0])
    assert re.fullmatch(
        r"team 28888 \(connection 1\) from 127\.0\.0\.1:\d+: configured, the 2014 AIBIRDS dialect", lines[1]
    )
    for line, r in zip(lines[2:4], results):
        # the score and shots the client saw, as the server tells them
        outcome = "won" if r.won else "lost"
        assert line == f"team 28888 (connection 1): level {r.level} {outcome}, score {r.best_score}, {r.shots} shots"
    won = [r for r in results if r.won]
    total = sum(r.best_score for r in won)
    assert re.fullmatch(
        rf"team 28888 \(connection 1\) from 127\.0\.0\.1:\d+: disconnected; "
        rf"levels won: {len(won)}, total score {total}",
        lines[4],
    )


def test_a_level_left_unplayed_and_a_science_birds_client(start, caplog):
    caplog.set_level(logging.INFO, logger="arena.server")
    host, port = start()
    with BirdsClient(host, port) as client:
        client.configure(7, mode=1)
        assert client.load_level(1) and client.load_level(2) and client.restart_level()
    lines = server_lines(caplog)
    assert lines[1].endswith("configured, the Science Birds dialect")
    assert lines[2:4] == [
        "team 7 (connection 1): level 1 left, score 0, 0 shots",  # another level loaded
        "team 7 (connection 1): level 2 left, score 0, 0 shots",  # restarted
    ]
    assert lines[4].startswith("team 7 (connection 1): level 2 left")  # the client gone
    assert "disconnected; levels won: 0, total score 0" in lines[5]


def test_verbose_logs_every_request(start, caplog):
    caplog.set_level(logging.DEBUG, logger="arena.server")
    host, port = start()
    with BirdsClient(host, port) as client:
        client.configure(TEAM)
        client.load_level(2)
        client.state()
    requests = [line for line in server_lines(caplog, logging.DEBUG) if ": request " in line]
    assert requests == [
        "team None (connection 1): request 1 configure(28888,)",
        "team 28888 (connection 1): request 51 load_level(2,)",
        "team 28888 (connection 1): request 12 state",
    ]


@pytest.mark.parametrize("request_id", [pp.PacMsg.MOVE, pp.PacMsg.ADVANCE, pp.PacMsg.GET_PACMAN_STATE])
def test_a_ms_pac_man_request_is_named_as_a_client_of_the_wrong_game(start, caplog, request_id):
    host, port = start()
    with BirdsClient(host, port) as client:
        client.configure(TEAM)
        client.sock.sendall(bytes([request_id]))
        assert (
            client.sock.recv(8) == b"\x00" and client.sock.recv(8) == b""
        )  # 00, then the end: the rule of any unknown id
    (line,) = server_lines(caplog, logging.WARNING, until="wrong game")
    assert line.startswith(f"team 28888 (connection 1): unknown request id {request_id}: answered 00 and closed")
    assert line.endswith(f"({request_id.name.lower()}, a request of Ms. Pac-Man: a client of the wrong game)")
