"""The Angry Birds server over real sockets on 127.0.0.1, with bytes from the tables of docs/protocol.md."""

import json
import logging
import socket
import struct
import threading
import time

import pytest

from arena.replay.record import read_record
from arena.server.birds import BirdsServer, ServerConfig
from arena.server.game import level_file
from arena.sim.birds import LEVELS, World, load_any
from arena.sim.birds.render import screenshot

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))
SOLUTION = json.loads((LEVELS / "tutorial" / "solutions" / "01-first-shot.json").read_text())


@pytest.fixture
def start(serving):
    """start(**config) -> (host, port) of a running server; all are shut down after the test."""

    def _start(**overrides):
        levels = overrides.pop("levels", TUTORIAL)
        return serving(BirdsServer(ServerConfig(levels=levels, port=0, body_timeout=0.5, **overrides)))

    return _start


class Raw:
    """A bare socket speaking the wire by hand."""

    def __init__(self, address, timeout=10.0):
        self.sock = socket.create_connection(address, timeout=timeout)

    def ask(self, request: bytes, reply_size: int) -> bytes:
        self.sock.sendall(request)
        return self.read(reply_size)

    def read(self, n: int) -> bytes:
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                raise ConnectionError(f"closed after {len(data)} of {n} bytes")
            data += chunk
        return data

    def close(self):
        self.sock.close()


def i32(*v):
    return struct.pack(f">{len(v)}i", *v)


def configure(raw, team=28888):
    return raw.ask(b"\x01" + i32(team), 3)


def win_level_1(raw):
    s = SOLUTION["shots"][0]
    assert raw.ask(bytes([51, 1]), 1) == b"\x01"
    return raw.ask(bytes([31]) + i32(s["fx"], s["fy"], s["dx"], s["dy"], s["t1"], s["t2"]), 1)


@pytest.mark.parametrize(
    "limits, minutes",
    [
        ({"play_seconds": 21 * 180.0}, 63),  # a tournament's round over episode-1: 21 levels x 3 min
        ({"play_seconds": 7 * 180.0}, 21),  # over the tutorial's 7 levels
        ({"play_seconds": 90.5}, 2),  # rounded up to whole minutes
        ({"play_seconds": 3600.0, "time_limit": 30.0}, 30),  # the shorter of the two
        ({"play_seconds": 300 * 60.0}, 127),  # at most 127 (docs/protocol.md, section 10)
    ],
)
def test_configure_announces_a_round_counted_in_simulated_time(start, limits, minutes):
    raw = Raw(start(**limits))
    assert configure(raw) == bytes([1, minutes, len(TUTORIAL)])


def test_configure_state_level_and_screenshot(start):
    raw = Raw(start(round=2))
    assert configure(raw) == bytes([2, 0x7F, len(TUTORIAL)])  # [round][127 min: no time limit][levels]
    assert raw.ask(b"\x0c", 1) == bytes([3])  # LEVEL_SELECTION before a level is loaded
    assert raw.ask(bytes([51, 2]), 1) == b"\x01"  # loadLevel 2
    assert raw.ask(b"\x0c", 1) == bytes([5])  # PLAYING
    assert raw.ask(b"\x0e", 1) == bytes([2])  # getCurrentLevel
    header = raw.ask(b"\x0b", 8)
    assert header == i32(840, 480)
    pixels = raw.read(840 * 480 * 3)
    assert len(pixels) == 840 * 480 * 3
    for zoom_or_click in (34, 35, 36):
        assert raw.ask(bytes([zoom_or_click]), 1) == b"\x01"
    assert raw.ask(b"\x0b", 8) == header and raw.read(840 * 480 * 3) == pixels  # zoom changed nothing
    raw.close()


def test_a_won_level_is_scored_for_the_team_and_the_best_over_teams(start):
    address = start()
    a, b = Raw(address), Raw(address)
    configure(a, 1)
    configure(b, 2)
    assert win_level_1(a) == b"\x01"
    assert a.ask(b"\x0c", 1) == bytes([6])  # WON
    scores_a = struct.unpack(f">{len(TUTORIAL)}i", a.ask(bytes([23]), 4 * len(TUTORIAL)))
    assert scores_a[0] == SOLUTION["score"] and not any(scores_a[1:])
    # the other team has no score of its own, but sees the best over all teams
    assert b.ask(bytes([23]), 4 * len(TUTORIAL)) == i32(*[0] * len(TUTORIAL))
    best = struct.unpack(f">{len(TUTORIAL)}i", b.ask(bytes([13]), 4 * len(TUTORIAL)))
    assert best[0] == SOLUTION["score"]
    assert struct.unpack(">i", a.ask(bytes([65]), 4))[0] == SOLUTION["score"]  # current level score
    # a worse replay does not lower the best
    assert a.ask(bytes([52]), 1) == b"\x01" and a.ask(b"\x0c", 1) == bytes([5])
    assert struct.unpack(f">{len(TUTORIAL)}i", a.ask(bytes([23]), 4 * len(TUTORIAL)))[0] == SOLUTION["score"]
    a.close()
    b.close()


@pytest.mark.parametrize(
    "fx, fy, dx, dy", [(601, 300, -100, 50), (500, 300, 101, 50), (120, 99, -100, 50), (120, 300, -100, -201)]
)
def test_shots_outside_the_bounds_are_rejected(start, fx, fy, dx, dy):
    raw = Raw(start())
    configure(raw)
    raw.ask(bytes([51, 1]), 1)
    assert raw.ask(bytes([31]) + i32(fx, fy, dx, dy, 0, 0), 1) == b"\x00"
    assert raw.ask(bytes([41]) + i32(fx, fy, dx, dy, 0, 0), 1) == b"\x00"
    assert raw.ask(b"\x0c", 1) == bytes([5])  # still playing, nothing was shot
    raw.close()


def test_a_shot_while_not_playing_and_bad_levels_are_rejected(start):
    raw = Raw(start())
    configure(raw)
    assert raw.ask(bytes([31]) + i32(120, 390, -300, 300, 0, 0), 1) == b"\x00"  # no level yet
    assert raw.ask(bytes([51, len(TUTORIAL) + 1]), 1) == b"\x00"
    assert raw.ask(bytes([52]), 1) == b"\x01"  # restart with nothing loaded: loads the current level (1)
    win_level_1(raw)
    assert raw.ask(bytes([31]) + i32(120, 390, -300, 300, 0, 0), 1) == b"\x00"  # WON: no more shots
    raw.close()


def read_to_end(raw) -> bytes:
    """Everything the server still sends until it closes the connection."""
    rest = b""
    while chunk := raw.sock.recv(4096):
        rest += chunk
    return rest


def record_events(folder):
    time.sleep(0.2)  # the server writes the disconnect after the client has gone
    (record,) = folder.glob("*.jsonl")
    return read_record(record).events


# 20 body bytes after an unknown id; read as requests they would hold a configure of team
# 0x7c000000 = 2080374784: 01 7c 00 00 00
UNKNOWN_BODY = bytes.fromhex("00 0c 0c 01 7c 00 00 00 0d 17 33 10 34 0b 0b 0c 01 00 00 00")


@pytest.mark.parametrize(
    "configure_request, unknown, dialect",
    [
        (b"\x01" + i32(28888), 99, "auto"),  # an id of no dialect
        (b"\x01" + i32(28888), 62, "2014"),  # Science Birds ground truth without screenshot: not a 2014 id
        (b"\x01" + i32(28888) + b"\x01", 13, "auto"),  # best scores: removed from the Science Birds dialect
        (b"\x01" + i32(28888) + b"\x01", 70, "auto"),  # batch ground truth (v0.5.1+), not served
        (b"\x01" + i32(28888), 0, "auto"),
        (b"\x01" + i32(28888), 255, "auto"),
    ],
    ids=["2014-99", "2014-62", "science-birds-13", "science-birds-70", "2014-0", "2014-255"],
)
def test_an_unknown_id_gets_one_0_and_the_connection_ends_unread(
    start, tmp_path, caplog, configure_request, unknown, dialect
):
    raw = Raw(start(record_dir=tmp_path, dialect=dialect))
    assert raw.ask(configure_request, 3) == bytes([1, 0x7F, len(TUTORIAL)])
    raw.sock.sendall(bytes([unknown]) + UNKNOWN_BODY)
    assert read_to_end(raw) == b"\x00"  # exactly one [0], then the end of the stream
    raw.close()
    events = record_events(tmp_path)
    assert [e["event"] for e in events] == ["connect", "configure", "unknown_id", "disconnect"]
    assert events[2]["id"] == unknown and events[2]["team"] == 28888
    assert events[-1]["team"] == 28888
    assert any("team 28888" in r.message and f"id {unknown}:" in r.message for r in caplog.records)


def test_an_unknown_id_before_configure_ends_the_connection_too(start):
    address = start()
    raw = Raw(address)
    raw.sock.sendall(b"\x03" + UNKNOWN_BODY)
    assert read_to_end(raw) == b"\x00"
    raw.close()
    assert configure(Raw(address))[2] == len(TUTORIAL)  # the server serves on


def test_a_second_configure_keeps_the_team(start, tmp_path, caplog):
    address = start(record_dir=tmp_path)
    raw = Raw(address)
    assert configure(raw, 1) == bytes([1, 0x7F, len(TUTORIAL)])
    assert configure(raw, 2) == b"\x00\x00\x00"  # as a refused configure
    assert configure(raw, 1) == bytes([1, 0x7F, len(TUTORIAL)])  # the same team again changes nothing
    assert win_level_1(raw) == b"\x01"
    raw.close()
    events = record_events(tmp_path)
    configures = [(e["team"], e["accepted"]) for e in events if e["event"] == "configure"]
    assert configures == [(1, True), (2, False), (1, True)]
    assert events[-1]["team"] == 1 and events[-1]["my_scores"][0] == SOLUTION["score"]
    assert any("team 1 " in r.message and "team id 2 refused" in r.message for r in caplog.records)
    n = len(TUTORIAL)
    team_1, team_2 = Raw(address), Raw(address)
    configure(team_1, 1)
    configure(team_2, 2)
    assert struct.unpack(f">{n}i", team_1.ask(bytes([23]), 4 * n))[0] == SOLUTION["score"]
    assert team_2.ask(bytes([23]), 4 * n) == bytes(4 * n)  # team 2 never played
    team_1.close()
    team_2.close()


def test_a_second_science_birds_configure_is_read_whole(start):
    raw = Raw(start())
    assert raw.ask(b"\x01" + i32(7) + b"\x00", 3)[2] == len(TUTORIAL)
    assert raw.ask(b"\x01" + i32(8) + b"\x01", 3) == b"\x00\x00\x00"  # the mode byte 01 is no configure
    assert raw.ask(bytes([51]) + i32(2), 1) == b"\x01"  # in step
    assert raw.ask(bytes([14]), 4) == i32(2)
    raw.close()


def test_a_refused_science_birds_configure_still_sets_the_dialect(start):
    raw = Raw(start(teams={28888}))
    assert raw.ask(b"\x01" + i32(4242) + b"\x01", 3) == b"\x00\x00\x00"
    assert raw.ask(bytes([51]) + i32(1), 1) == b"\x00"  # refused, and its 4-byte level read whole
    assert raw.ask(bytes([23]), 4 + 4 * len(TUTORIAL)) == i32(len(TUTORIAL), *[0] * len(TUTORIAL))
    assert raw.ask(bytes([14]), 4) == i32(0)  # refused: zeros of the dialect's reply size
    assert raw.ask(b"\x01" + i32(28888) + b"\x01", 3) == bytes([1, 0x7F, len(TUTORIAL)])
    assert raw.ask(bytes([51]) + i32(3), 1) == b"\x01"
    assert raw.ask(bytes([14]), 4) == i32(3)
    raw.close()


@pytest.mark.parametrize("realtime", [False, True])
def test_a_win_by_a_fast_shot_is_scored_though_the_client_leaves_at_once(start, realtime):
    address = start(realtime=realtime)
    player = Raw(address)
    configure(player, 5)
    assert player.ask(bytes([51, 1]), 1) == b"\x01"
    s = SOLUTION["shots"][0]
    assert player.ask(bytes([41]) + i32(s["fx"], s["fy"], s["dx"], s["dy"], 0, 0), 1) == b"\x01"
    player.close()  # gone before the bird lands (in real time) or right after it has
    n = len(TUTORIAL)
    same_team = Raw(address)
    configure(same_team, 5)
    deadline = time.monotonic() + 5
    while (mine := struct.unpack(f">{n}i", same_team.ask(bytes([23]), 4 * n)))[0] == 0:
        assert time.monotonic() < deadline, "the win never reached the scoreboard"
        time.sleep(0.05)
    assert mine == (SOLUTION["score"],) + (0,) * (n - 1)
    assert struct.unpack(f">{n}i", same_team.ask(bytes([13]), 4 * n))[0] == SOLUTION["score"]
    same_team.close()


def test_score_lists_have_one_entry_per_level_of_the_pack(start):
    pack = TUTORIAL[:3]
    raw = Raw(start(levels=pack))
    assert configure(raw) == bytes([1, 0x7F, 3])
    assert win_level_1(raw) == b"\x01"
    for msg in (13, 23):  # 3 levels: 12 bytes, the next byte is the reply to the next request
        assert raw.ask(bytes([msg]), 12) == i32(SOLUTION["score"], 0, 0)
        assert raw.ask(b"\x0c", 1) == bytes([6])
    raw.close()


def test_shoot_sequences(start):
    raw = Raw(start())
    configure(raw)
    raw.ask(bytes([51, 2]), 1)  # three blue birds
    shot = bytes([31]) + i32(119, 389, -400, 300, 0, 0)
    bad = bytes([11]) + i32(119, 389, -400, 300, 0, 0)
    polar = bytes([32]) + i32(119, 389, 500, 3550, 0, 0)
    assert raw.ask(bytes([33, 3]) + shot + bad + polar, 3) == b"\x01\x00\x01"
    too_many = bytes([33, 17]) + shot * 17
    assert raw.ask(too_many, 1) == b"\x00"
    assert raw.ask(b"\x0c", 1) in (bytes([5]), bytes([6]), bytes([7]))  # the stream is still in step
    raw.close()


def test_fast_shots_reply_at_once_and_the_next_request_sees_the_settled_world(start):
    raw = Raw(start())
    configure(raw)
    raw.ask(bytes([51, 1]), 1)
    s = SOLUTION["shots"][0]
    assert raw.ask(bytes([41]) + i32(s["fx"], s["fy"], s["dx"], s["dy"], 0, 0), 1) == b"\x01"
    assert raw.ask(b"\x0c", 1) == bytes([6])  # WON once simulated
    raw.close()


def test_a_stalled_half_message_is_dropped_without_disturbing_others(start):
    address = start()
    staller, player = Raw(address), Raw(address)
    staller.sock.sendall(bytes([31]) + i32(120, 390)[:6])  # 7 of 25 bytes, then nothing
    configure(player)
    t0 = time.monotonic()
    assert player.ask(bytes([51, 1]), 1) == b"\x01" and time.monotonic() - t0 < 0.4
    staller.sock.settimeout(3)
    assert staller.sock.recv(1) == b""  # dropped after the 0.5 s body timeout
    assert player.ask(b"\x0c", 1) == bytes([5])
    staller.close()
    player.close()


def test_a_client_gone_in_the_middle_of_a_shot_leaves_the_server_healthy(start, caplog):
    """...and quiet: leaving is the client's choice (a tournament kills a program at the round's
    end), so it is logged as information, not as a warning on a tournament's stderr."""
    caplog.set_level(logging.INFO, logger="arena.server")
    address = start()
    raw = Raw(address)
    configure(raw)
    raw.ask(bytes([51, 3]), 1)
    raw.sock.sendall(bytes([31]) + i32(119, 389, -400, 300, 0, 900))
    raw.sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))  # a reset: the reply fails
    raw.close()  # gone before the reply
    other = Raw(address)
    assert configure(other)[2] == len(TUTORIAL)
    assert other.ask(bytes([51, 3]), 1) == b"\x01"
    other.close()
    assert not [r.message for r in caplog.records if r.levelno >= logging.WARNING]


def test_64_clients_play_at_once_each_in_their_own_game(start):
    address = start()
    errors, results = [], {}

    def play(k):
        try:
            raw = Raw(address, timeout=60)
            configure(raw, 1000 + k)
            level = 1 + k % len(TUTORIAL)
            assert raw.ask(bytes([51, level]), 1) == b"\x01"
            assert raw.ask(bytes([31]) + i32(119, 389, -300 - k, 200 + 3 * k, 0, 0), 1) == b"\x01"
            results[k] = (raw.ask(bytes([14]), 1)[0], raw.ask(b"\x0c", 1)[0])
            raw.close()
        except Exception as e:  # noqa: BLE001 - collected and reported below
            errors.append((k, repr(e)))

    threads = [threading.Thread(target=play, args=(k,)) for k in range(64)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    assert not errors
    assert all(results[k][0] == 1 + k % len(TUTORIAL) for k in range(64))
    assert all(results[k][1] in (5, 6, 7) for k in range(64))


def test_time_up_answers_ff_then_drops(start):
    raw = Raw(start(time_limit=0.3 / 60, drop_after=0.5))  # 0.3 s round
    assert configure(raw) == bytes([1, 1, len(TUTORIAL)])  # the limit rounds up to whole minutes
    time.sleep(0.4)
    assert raw.ask(b"\x0b", 1) == b"\xff"
    assert raw.ask(bytes([51, 1]), 1) == b"\xff"
    raw.sock.settimeout(5)
    assert raw.sock.recv(1) == b""  # dropped 0.5 s after the time is up
    raw.close()


def test_the_team_roster(start):
    address = start(teams={28888})
    stranger = Raw(address)
    assert configure(stranger, 4242) == b"\x00\x00\x00"
    assert stranger.ask(bytes([51, 1]), 1) == b"\x00"
    assert stranger.ask(b"\x0b", 8) == i32(0, 0)  # refused: an empty screenshot
    assert stranger.ask(bytes([13]), 4 * len(TUTORIAL)) == i32(*[0] * len(TUTORIAL))
    member = Raw(address)
    assert configure(member, 28888) == bytes([1, 0x7F, len(TUTORIAL)])
    assert member.ask(bytes([51, 1]), 1) == b"\x01"
    stranger.close()
    member.close()


def test_every_connection_writes_a_record_a_replay_can_use(start, tmp_path):
    raw = Raw(start(record_dir=tmp_path))
    configure(raw, 28888)
    win_level_1(raw)
    raw.ask(bytes([31]) + i32(700, 389, -300, 300, 0, 0), 1)  # rejected: the level is won
    raw.close()
    time.sleep(0.2)
    (record,) = tmp_path.glob("*.jsonl")
    record = read_record(record)
    events = record.events
    kinds = [e["event"] for e in events]
    assert kinds == ["connect", "configure", "load_level", "shot", "score", "shot", "disconnect"]
    load = events[2]
    assert record.level_file(load["level"]).name == "01-first-shot.json" and load["seed"] == 0
    shot = events[3]
    s = SOLUTION["shots"][0]
    assert (shot["fx"], shot["fy"], shot["dx"], shot["dy"], shot["t2"]) == (s["fx"], s["fy"], s["dx"], s["dy"], s["t2"])
    assert shot["accepted"] and shot["outcome"] == "WON" and shot["score"] == SOLUTION["score"]
    assert events[5]["accepted"] is False and "WON" in events[5]["reason"]
    assert events[-1]["my_scores"][0] == SOLUTION["score"]


def test_realtime_runs_the_world_with_the_wall_clock(start):
    raw = Raw(start(realtime=True))
    configure(raw)
    raw.ask(bytes([51, 1]), 1)
    assert raw.ask(bytes([2]) + i32(4), 1) == b"\x01"  # 4 x real time
    s = SOLUTION["shots"][0]
    t0 = time.monotonic()
    assert raw.ask(bytes([41]) + i32(s["fx"], s["fy"], s["dx"], s["dy"], 0, 0), 1) == b"\x01"
    assert time.monotonic() - t0 < 0.2  # a fast shot answers at once
    assert raw.ask(b"\x0c", 1) == bytes([5])  # the bird is still flying
    first = raw.ask(b"\x0b", 8) + raw.read(840 * 480 * 3)
    time.sleep(0.15)
    second = raw.ask(b"\x0b", 8) + raw.read(840 * 480 * 3)
    assert first != second  # the world moved on between the two screenshots
    deadline = time.monotonic() + 10
    while raw.ask(b"\x0c", 1) != bytes([6]):
        assert time.monotonic() < deadline
        time.sleep(0.05)
    elapsed = time.monotonic() - t0
    raw.ask(bytes([52]), 1)
    t0 = time.monotonic()
    assert raw.ask(bytes([31]) + i32(s["fx"], s["fy"], s["dx"], s["dy"], 0, 0), 1) == b"\x01"
    safe = time.monotonic() - t0  # a safe shot replies once the shot is over, in real time
    assert 0.5 * elapsed < safe < 2 * elapsed + 0.5 and safe > 0.3


def screenshot_pixels(raw):
    assert raw.ask(b"\x0b", 8) == i32(840, 480)
    return raw.read(840 * 480 * 3)


@pytest.mark.parametrize("shot_noise", [0.0, 1.0])
def test_a_restarted_level_shows_the_picture_of_a_fresh_world(start, shot_noise):
    """The starting picture is drawn once a process (server/game.py, LevelFile); whatever was shot
    and whichever seed the load drew, a restart shows the pixels a fresh world of the level renders."""
    level = load_any(TUTORIAL[0])
    fresh = screenshot(World(level, seed=12345))
    address = start(shot_noise=shot_noise)
    raw, other = Raw(address), Raw(address)
    configure(raw)
    assert win_level_1(raw) == b"\x01"
    after_shot = screenshot_pixels(raw)
    assert raw.ask(bytes([52]), 1) == b"\x01"  # restartLevel
    restarted = screenshot_pixels(raw)
    configure(other)
    assert other.ask(bytes([51, 1]), 1) == b"\x01"
    assert restarted == screenshot_pixels(other) == fresh.tobytes() != after_shot
    raw.close()
    other.close()


def test_a_level_file_is_read_once_while_it_is_unchanged(tmp_path):
    path = tmp_path / "level.json"
    path.write_bytes(TUTORIAL[0].read_bytes())
    first = level_file(path)
    assert level_file(path) is first and first.level == load_any(TUTORIAL[0])
    path.write_bytes(TUTORIAL[1].read_bytes())  # another size: read again
    assert level_file(path).level == load_any(TUTORIAL[1]) != first.level
