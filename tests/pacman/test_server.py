"""The Ms. Pac-Man server on 127.0.0.1: golden bytes of the new ids, lock-step play, robustness."""

import json
import socket
import struct
import time

import pytest

from arena.replay.record import read_record
from arena.server import pacman_protocol as pp
from arena.server.pacman import REQUESTS, PacmanConfig, PacmanConnection, PacmanServer, run_clock
from arena.sim.pacman import bundled_maze_paths, bundled_mazes
from arena.sim.pacman.engine import PILL, Game
from arena.sim.pacman.graph import EAST, WEST


def test_golden_bytes():
    assert pp.move(0) == b"\x47\x00" and pp.move(4) == b"\x47\x04"
    assert pp.advance(1) == b"\x48\x00\x00\x00\x01"
    assert pp.advance(256) == b"\x48\x00\x00\x01\x00"
    assert pp.tick_reply(pp.TickResult(2, 260, 3, 1 | 256)) == bytes.fromhex("00000002000001040000000300000101")
    assert pp.decode_tick(bytes.fromhex("00000001000000320000000200000002")) == pp.TickResult(1, 50, 2, 2)
    with pytest.raises(ValueError):
        pp.move(5)
    with pytest.raises(ValueError):
        pp.decode_tick(b"\x00" * 15)


def test_the_table_serves_every_request_of_the_protocol():
    # the protocol's table (server/pacman_protocol.py): ids and body bytes
    bodies = {1: 4, 11: 0, 12: 0, 13: 0, 23: 0, 51: 1, 52: 0, 61: 0, 71: 1, 72: 4, 73: 0}
    assert sorted(pp.PacMsg) == sorted(REQUESTS) == sorted(bodies)
    assert {msg: row.body.size for msg, row in REQUESTS.items()} == bodies
    for msg, row in REQUESTS.items():
        assert row.id == msg and callable(getattr(PacmanConnection, row.handler)), row
    assert [m.value for m in pp.AIBIRDS_KEPT] == [1, 11, 12, 13, 23, 51, 52, 61]  # AIBIRDS ids keep their meaning
    assert pp.PacMsg.CONFIGURE.name == "CONFIGURE" and pp.PacMsg(73) is pp.PacMsg.GET_PACMAN_STATE


@pytest.fixture
def start(serving):
    def _start(**overrides):
        mazes = overrides.pop("mazes", bundled_maze_paths())
        return serving(PacmanServer(PacmanConfig(mazes=mazes, port=0, body_timeout=0.5, **overrides)))

    return _start


class Raw:
    def __init__(self, address):
        self.sock = socket.create_connection(address, timeout=10)

    def ask(self, data: bytes, n: int) -> bytes:
        self.sock.sendall(data)
        buf = b""
        while len(buf) < n:
            chunk = self.sock.recv(n - len(buf))
            if not chunk:
                raise ConnectionError("closed")
            buf += chunk
        return buf

    def json(self, msg=pp.PacMsg.GET_PACMAN_STATE):
        n = struct.unpack(">i", self.ask(bytes([msg]), 4))[0]
        return json.loads(self.ask(b"", n))

    def close(self):
        self.sock.close()


def test_lock_step_game_matches_the_engine(start, tmp_path):
    client = Raw(start(record_dir=tmp_path, seed=5))
    assert client.ask(b"\x01" + struct.pack(">i", 42), 3) == bytes([1, 0x7F, 4])  # 127 min: no time limit
    assert client.ask(b"\x0c", 1) == b"\x05"  # playing
    reply = pp.decode_tick(client.ask(pp.move(WEST), 16))
    assert reply == pp.TickResult(1, 10, 3, PILL)  # pink: a pill west of the start
    local = Game(bundled_mazes(), seed=5)
    local.step(WEST)
    moves = [EAST, 4, 2, 0, 1] * 20
    for d in moves:
        remote = pp.decode_tick(client.ask(pp.move(d), 16))
        ev = local.step(d)
        assert remote == pp.TickResult(local.tick, local.score, local.lives, ev)
    state = client.json()
    assert state["tick"] == local.tick and state["pacman"]["pos"] == list(local.graph.tiles[local.pac])
    assert client.json(pp.PacMsg.GET_SYMBOLIC) == state
    adv = pp.decode_tick(client.ask(pp.advance(5), 16))
    events = 0
    for _ in range(5):
        events |= local.step(4)
    assert adv == pp.TickResult(local.tick, local.score, local.lives, events)
    w, h = struct.unpack(">ii", client.ask(b"\x0b", 8))
    assert (w, h) == (224, 248)
    client.ask(b"", w * h * 3)
    assert client.ask(bytes([51, 2]), 1) == b"\x01"
    assert client.json()["maze"] == "light-blue" and client.json()["tick"] == 0
    assert client.ask(bytes([51, 9]), 1) == b"\x00"
    assert client.ask(bytes([52]), 1) == b"\x01"
    assert len(client.ask(b"\x0d", 16)) == 16 and len(client.ask(b"\x17", 16)) == 16
    client.close()
    time.sleep(0.3)
    lines = [e for f in tmp_path.iterdir() for e in read_record(f).events]
    games = [l for l in lines if l["event"] == "game"]
    assert games[0]["moves"].startswith("13420") and games[0]["seed"] == 5
    assert lines[-1]["event"] == "disconnect"


def test_robustness(start):
    address = start()
    client = Raw(address)
    assert client.ask(pp.move(3)[:1] + b"\x09", 16) == bytes(16)  # a bad direction: zeros of the reply
    assert client.ask(pp.advance(0), 16) == bytes(16)
    assert client.ask(pp.move(3), 16)[:4] == b"\x00\x00\x00\x01"  # still playing
    # a client that stops mid-body is dropped after the body timeout; others are served meanwhile
    half = socket.create_connection(address, timeout=5)
    half.sendall(b"\x48\x00")
    other = Raw(address)
    assert other.ask(b"\x0c", 1) == b"\x05"
    half.settimeout(3)
    assert half.recv(1) == b""
    for c in (client, other):
        c.close()
    half.close()


# 20 body bytes after an unknown id; read as requests they would hold a configure of team
# 0x7c000000 = 2080374784: 01 7c 00 00 00
UNKNOWN_BODY = bytes.fromhex("00 0c 0c 01 7c 00 00 00 0d 17 47 03 47 03 0c 0c 01 00 00 00")


@pytest.mark.parametrize("unknown", [99, 31, 0, 255])  # 31: an Angry Birds shot, no Pac-Man id
def test_an_unknown_id_gets_one_0_and_the_connection_ends_unread(start, tmp_path, caplog, unknown):
    client = Raw(start(record_dir=tmp_path))
    assert client.ask(b"\x01" + struct.pack(">i", 42), 3) == bytes([1, 0x7F, 4])
    client.sock.sendall(bytes([unknown]) + UNKNOWN_BODY)
    rest = b""
    while chunk := client.sock.recv(4096):
        rest += chunk
    assert rest == b"\x00"  # exactly one [0], then the end of the stream
    client.close()
    time.sleep(0.2)
    (record,) = tmp_path.iterdir()
    events = read_record(record).events
    assert [(e["team"], e["id"]) for e in events if e["event"] == "unknown_id"] == [(42, unknown)]
    assert [e["team"] for e in events if e["event"] == "configure"] == [42]
    assert events[-1]["event"] == "disconnect" and events[-1]["team"] == 42
    assert any("team 42" in r.message and f"id {unknown}:" in r.message for r in caplog.records)


def test_an_unknown_id_once_the_time_is_up_gets_ff_and_the_connection_ends(start):
    client = Raw(start(time_limit=0.2 / 60, drop_after=5))
    time.sleep(0.3)
    client.sock.sendall(bytes([99]) + UNKNOWN_BODY)
    rest = b""
    while chunk := client.sock.recv(4096):
        rest += chunk
    assert rest == b"\xff"
    client.close()


def test_a_second_configure_keeps_the_team(start, tmp_path):
    address = start(record_dir=tmp_path, mazes=bundled_maze_paths()[:1])
    client = Raw(address)
    assert client.ask(b"\x01" + struct.pack(">i", 1), 3) == bytes([1, 0x7F, 1])
    assert client.ask(b"\x01" + struct.pack(">i", 2), 3) == b"\x00\x00\x00"  # as a refused configure
    assert pp.decode_tick(client.ask(pp.advance(pp.MAX_ADVANCE), 16)).lives == 0  # the ghosts end the game
    score = pp.decode_tick(client.ask(pp.advance(1), 16)).score
    assert score > 0
    client.close()
    team_1, team_2 = Raw(address), Raw(address)
    team_1.ask(b"\x01" + struct.pack(">i", 1), 3)
    team_2.ask(b"\x01" + struct.pack(">i", 2), 3)
    assert team_1.ask(b"\x17", 4) == struct.pack(">i", score)  # one entry: a one-maze cycle
    assert team_2.ask(b"\x17", 4) == bytes(4)
    assert team_1.ask(b"\x0c", 1) == b"\x05"  # and the stream is in step
    for c in (team_1, team_2):
        c.close()


def test_the_real_time_pace_is_the_essex_pace():
    """Essex: 40 ms a tick, 4 ticks a tile; so a tile step every 160 ms, 6.25 tiles a second."""
    assert (pp.ESSEX_TICK_MS, pp.ESSEX_TICKS_PER_TILE, pp.TICK_MS, pp.TICK_SECONDS) == (40, 4, 160, 0.16)
    assert PacmanConfig(mazes=bundled_maze_paths()).tick_ms == 160


def ticks_on(wait, now, count):
    played = []

    def tick():
        played.append(now())
        return len(played) < count

    run_clock(160_000_000, tick, wait, now)
    return played


def test_the_clock_plays_a_tile_step_every_160_ms_exactly():
    now = [0]

    def wait(seconds):  # a punctual thread
        now[0] += round(seconds * 1e9)
        return False

    assert ticks_on(wait, lambda: now[0], 25) == [160_000_000 * k for k in range(1, 26)]  # 25 tiles in 4 s
    now[0] = 0

    def late(seconds):  # a thread that wakes 30 ms late every time, and once 0.5 s late
        now[0] += round(seconds * 1e9) + (500_000_000 if 1_000_000_000 <= now[0] < 1_160_000_000 else 30_000_000)
        return False

    played = ticks_on(late, lambda: now[0], 50)
    assert all(160_000_000 * k <= t < 160_000_000 * k + 530_000_000 for k, t in enumerate(played, 1))
    assert played[-1] < 50 * 160_000_000 + 160_000_000  # no drift: 50 tiles in 8 s, the late ticks caught up
    # the stall (from 1.15 s to 1.78 s) held up ticks 8 to 11 (due at 1.28 ... 1.76 s): played at once
    assert played[6:12] == [1_150_000_000] + [1_780_000_000] * 4 + [1_950_000_000] and len(set(played)) == 47
    assert ticks_on(lambda seconds: True, lambda: now[0], 10) == []  # a closed connection stops it


def test_realtime_ticks_with_the_latest_move(start):
    client = Raw(start(realtime=True, tick_ms=10))
    client.ask(pp.move(WEST), 16)
    reply = pp.decode_tick(client.ask(pp.advance(10), 16))
    assert reply.tick >= 10 and reply.score >= 10
    client.close()


def test_the_team_roster_refuses_unlisted_teams(start):
    address = start(teams={28888}, round=3)
    stranger = Raw(address)
    assert stranger.ask(b"\x01" + struct.pack(">i", 4242), 3) == b"\x00\x00\x00"
    assert stranger.ask(pp.move(WEST), 16) == bytes(16)  # refused: zeros of the tick reply
    assert stranger.ask(b"\x0b", 8) == bytes(8)  # an empty screenshot
    assert stranger.ask(b"\x0d", 16) == bytes(16)  # four mazes, no scores
    assert stranger.ask(bytes([51, 2]), 1) == b"\x00"
    assert stranger.json() == {}
    member = Raw(address)
    assert member.ask(b"\x01" + struct.pack(">i", 28888), 3) == bytes([3, 127, 4])  # no time limit: 127
    assert pp.decode_tick(member.ask(pp.move(WEST), 16)) == pp.TickResult(1, 10, 3, PILL)
    for c in (stranger, member):
        c.close()


def test_time_up_answers_ff_then_drops(start, tmp_path):
    client = Raw(start(time_limit=0.3 / 60, drop_after=0.5, record_dir=tmp_path))  # a 0.3 s round
    assert client.ask(b"\x01" + struct.pack(">i", 7), 3) == bytes([1, 1, 4])  # rounded up to whole minutes
    assert pp.decode_tick(client.ask(pp.move(WEST), 16)).tick == 1
    time.sleep(0.4)
    assert client.ask(pp.move(WEST), 1) == b"\xff"
    assert client.ask(b"\x0c", 1) == b"\xff"
    client.sock.settimeout(5)
    assert client.sock.recv(1) == b""  # dropped 0.5 s after the time is up
    client.close()
    time.sleep(0.2)
    (record,) = tmp_path.glob("*.jsonl")
    games = [e for e in read_record(record).events if e["event"] == "game"]
    assert [(g["why"], g["ticks"], g["moves"]) for g in games] == [("time_up", 1, "1")]


def test_realtime_play_stops_when_the_time_is_up(start, tmp_path):
    client = Raw(start(realtime=True, tick_ms=10, time_limit=0.3 / 60, drop_after=5, record_dir=tmp_path))
    client.ask(pp.move(WEST), 16)
    time.sleep(0.7)
    assert client.ask(b"\x0c", 1) == b"\xff"
    client.close()
    time.sleep(0.2)
    (record,) = tmp_path.glob("*.jsonl")
    (game,) = [e for e in read_record(record).events if e["event"] == "game"]
    # 100 ticks/s for the 0.3 s of the round, not for the 0.7 s the client stayed
    assert game["why"] == "time_up" and 0 < game["ticks"] <= 45
