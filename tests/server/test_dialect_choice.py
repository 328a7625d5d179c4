"""A connection's dialect, learnt from the client or pinned (docs/protocol.md, section 2).

Every request here is written by hand from the tables of docs/protocol.md (sections 3 and 4,
"Drag shots"), sent in one write as the real clients send them (section 13 lists them)."""

import logging
import struct
import time

import pytest

from arena.server.birds import BirdsServer, ServerConfig
from arena.server.dialects import AIBIRDS_2014, SCIENCE_BIRDS, SCIENCE_BIRDS_DRAG, DialectChoice, Fixed
from tests.server.test_sb_dialect import SOLUTION, TUTORIAL, N, PhyQ, hx, release
from tests.server.test_server import read_to_end

SHOT = SOLUTION["shots"][0]  # tutorial level 1's winning shot, a 2014 drag
DRAG = struct.pack(">6i", SHOT["fx"], SHOT["fy"], SHOT["dx"], SHOT["dy"], SHOT["t1"], SHOT["t2"]).hex()
RELEASE = struct.pack(">4i", *release(SHOT), SHOT["t1"], SHOT["t2"]).hex()


@pytest.fixture
def client(serving, caplog):
    caplog.set_level(logging.INFO, logger="arena.server")

    def _open(**config):
        server = BirdsServer(ServerConfig(levels=TUTORIAL, port=0, body_timeout=0.5, **config))
        return PhyQ(serving(server))

    return _open


def changes(caplog) -> list[str]:
    """The log's lines of a connection changing its dialect."""
    time.sleep(0.1)  # the server's thread logs as it reads
    return [r.message.split(": ", 1)[1] for r in caplog.records if ": now in " in r.message]


def test_the_drag_table_is_science_birds_with_the_2014_shot_bodies():
    sizes = {n: row.body.size for n, row in SCIENCE_BIRDS_DRAG.items() if isinstance(row.body, Fixed)}
    assert {n: sizes[n] for n in (31, 32, 38, 41, 42)} == {31: 24, 32: 24, 38: 28, 41: 24, 42: 24}
    assert SCIENCE_BIRDS_DRAG.keys() == SCIENCE_BIRDS.keys()
    assert SCIENCE_BIRDS_DRAG[66].body.size == 8  # two f32
    same = set(SCIENCE_BIRDS) - {31, 32, 33, 38, 41, 42, 43, 66}
    assert all(SCIENCE_BIRDS_DRAG[n] == SCIENCE_BIRDS[n] for n in same)  # 51 takes a u32, 14 answers one
    assert SCIENCE_BIRDS_DRAG[33].body == AIBIRDS_2014[33].body


def test_a_science_birds_client_with_six_int_shots_is_served_drags(client, caplog):
    # the early Science Birds Python client: the mode byte, then 25-byte shots
    c = client()
    assert c.ask("01 000070d8 01", 3) == bytes([1, 0x7F, N])
    assert c.ask("33 00000001", 1) == b"\x01"
    assert c.ask("1f" + DRAG, 1) == b"\x01"  # one reply, the 8 last bytes part of the shot
    assert c.ask("0c", 1) == b"\x06"  # WON
    assert c.u32("0e") == 1 and c.u32("41") > 0  # the Science Birds layouts hold: u32 replies
    assert c.u32("35") == 2  # and its requests
    assert c.ask("34", 1) == b"\x01"
    assert c.ask("29" + DRAG, 1) == b"\x01"  # a fast shot of the same layout
    assert c.ask("42" + struct.pack(">ff", 0.25, 0.75).hex(), 1) == b"\x01"  # its novelty report: 8 bytes
    assert c.u32("0f") == N  # in step
    c.close()
    assert changes(caplog) == ["now in the Science Birds dialect with drag shots (request 31 has six ints)"]


def test_a_science_birds_client_with_four_int_shots_keeps_them(client, caplog):
    c = client()
    c.ask("01 000070d8 01", 3)
    assert c.ask("33 00000001", 1) == b"\x01"
    assert c.ask("1f" + RELEASE, 1) == b"\x01"
    assert c.ask("0c", 1) == b"\x06"
    assert c.ask("34", 1) == b"\x01" and c.ask("1f" + RELEASE, 1) == b"\x01"  # still 17 bytes a shot
    c.close()
    assert changes(caplog) == []


def test_a_drag_shot_recording_ground_truths_has_seven_ints(client):
    c = client()
    c.ask("01 000070d8 01", 3)
    c.ask("33 00000001", 1)
    c.send(hx("26" + DRAG + "0000000a"))  # a ground truth every 10 frames
    (count,) = struct.unpack(">I", c.read(4))
    assert count > 0
    for _ in range(count):
        c.gt()
    assert c.ask("0c", 1) == b"\x06"
    c.close()


def test_a_2014_configure_then_a_science_birds_request_turns_science_birds(client, caplog):
    # BamBirds in its Science Birds mode: the 2014 configure, the level count, then 53
    c = client()
    assert c.ask("01 000070d8", 3) == bytes([1, 0x7F, N])
    assert c.ask("0f", 4) == struct.pack(">i", N)
    assert c.u32("35") == 1  # served, not closed
    assert c.u32("0e") == 1  # the Science Birds reply: a u32
    assert c.ask("1f" + RELEASE, 1) == b"\x01"  # a release-point shot
    assert c.ask("0c", 1) == b"\x06"
    c.close()
    assert changes(caplog) == ["now in the Science Birds dialect (request 53 is one of Science Birds)"]


def test_a_2014_client_stays_2014(client):
    c = client()
    c.ask("01 000070d8", 3)
    assert c.ask("33 01", 1) == b"\x01" and c.ask("0e", 1) == b"\x01"  # u8 level, u8 reply
    assert c.ask("1f" + DRAG, 1) == b"\x01" and c.ask("0c", 1) == b"\x06"
    assert len(c.ask("0d", 4 * N)) == 4 * N  # 13, a 2014-only id, still served
    c.close()


def test_pinned_2014_closes_on_53(client):
    c = client(dialect="2014")
    c.ask("01 000070d8", 3)
    c.send(hx("35"))
    assert read_to_end(c) == b"\x00"
    c.close()


def test_pinned_science_birds_takes_a_configure_without_a_mode_byte(client):
    c = client(dialect="science-birds")
    assert c.ask("01 000070d8", 3) == bytes([1, 0x7F, N])
    assert c.ask("33 00000001", 1) == b"\x01" and c.u32("0e") == 1
    assert c.ask("1f" + RELEASE, 1) == b"\x01" and c.ask("0c", 1) == b"\x06"
    c.close()


def test_pinned_drags_with_a_mode_byte(client):
    c = client(dialect="science-birds-drag")
    c.ask("01 000070d8 00", 3)
    assert c.ask("33 00000001", 1) == b"\x01"
    assert c.ask("1f" + DRAG, 1) == b"\x01" and c.ask("0c", 1) == b"\x06"
    c.close()


def test_a_pinned_choice_does_not_follow():
    choice = DialectChoice("2014")
    choice.configure(1)
    assert choice.name == "2014" and not choice.follow(53)
    auto = DialectChoice()
    auto.configure(None)
    assert auto.follow(53) and auto.name == "science-birds"
    assert not auto.follow(99)
    with pytest.raises(ValueError):
        DialectChoice("science-birds-0.9")


def test_the_first_configure_waits_for_a_mode_byte_as_long_as_configured(client):
    # a 2014 configure (no mode byte) is answered once the wait is over, with no wait at once; a mode
    # byte sent in the configure's own write is there all the same (docs/protocol.md, section 2)
    wait = 0.5

    def answered_in(c) -> float:
        start = time.monotonic()
        assert c.ask("01 000070d8", 3) == bytes([1, 0x7F, N])
        c.close()
        return time.monotonic() - start

    assert answered_in(client(mode_byte_wait=wait)) >= wait
    assert answered_in(client(mode_byte_wait=0.0)) < wait
    c = client(mode_byte_wait=0.0)
    c.ask("01 000070d8 01", 3)
    assert c.ask("33 00000001", 1) == b"\x01" and c.u32("0e") == 1  # Science Birds: a u32 current level
    c.close()
