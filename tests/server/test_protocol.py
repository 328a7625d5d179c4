"""The codec of server/protocol.py against golden bytes written by hand from
docs/protocol.md, sections 3 and 5 (our encoders are compared with the literals, never
the other way round), plus a fuzz test of every decoder."""

import inspect
import json
import signal
from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arena.server import protocol as p
from arena.server.protocol import Configuration, GameState, Msg


def hx(text: str) -> bytes:
    return bytes.fromhex(text)


# -- golden requests -----------------------------------------------------------------

# cshoot fx=197 fy=330 dx=-812 dy=258 t1=0 t2=1350 (-812 = 0xfffffcd4)
CSHOOT_BODY = "000000c5 0000014a fffffcd4 00000102 00000000 00000546"
# pshoot fx=197 fy=330 r=100 theta=8025 (0x1f59) t1=0 t2=0
PSHOOT_BODY = "000000c5 0000014a 00000064 00001f59 00000000 00000000"


def test_configure():
    assert p.configure(28888) == hx("01 000070d8")
    assert p.configure(1) == hx("01 00000001")
    assert p.configure(-2) == hx("01 fffffffe")


def test_configure_science_birds_mode_byte():
    assert p.configure(28888, mode=1) == hx("01 000070d8 01")
    assert p.configure(28888, mode=0) == hx("01 000070d8 00")


@pytest.mark.parametrize(
    "msg, golden",
    [
        (Msg.SCREENSHOT, "0b"),
        (Msg.GET_STATE, "0c"),
        (Msg.GET_BEST_SCORES, "0d"),
        (Msg.GET_CURRENT_LEVEL, "0e"),
        (Msg.GET_LEVEL_COUNT, "0f"),
        (Msg.GET_MY_SCORE, "17"),
        (Msg.FULLY_ZOOM_OUT, "22"),
        (Msg.FULLY_ZOOM_IN, "23"),
        (Msg.CLICK_IN_CENTRE, "24"),
        (Msg.RESTART_LEVEL, "34"),
        (Msg.GET_SYMBOLIC, "3d"),
        (Msg.GET_LEVEL_SCORE, "41"),
    ],
)
def test_zero_body_requests(msg, golden):
    assert p.simple(msg) == hx(golden)
    assert p.BODY_LENGTH[msg] == 0


@pytest.mark.parametrize("msg", [Msg.CONFIGURE, Msg.CSHOOT, Msg.SHOOT_SEQ, Msg.LOAD_LEVEL])
def test_simple_refuses_requests_with_a_body(msg):
    with pytest.raises(ValueError):
        p.simple(msg)


def test_message_ids_match_the_table():
    table = {
        1: "CONFIGURE",
        2: "SET_SPEED",
        11: "SCREENSHOT",
        12: "GET_STATE",
        13: "GET_BEST_SCORES",
        14: "GET_CURRENT_LEVEL",
        15: "GET_LEVEL_COUNT",
        23: "GET_MY_SCORE",
        31: "CSHOOT",
        32: "PSHOOT",
        33: "SHOOT_SEQ",
        34: "FULLY_ZOOM_OUT",
        35: "FULLY_ZOOM_IN",
        36: "CLICK_IN_CENTRE",
        41: "CFAST_SHOOT",
        42: "PFAST_SHOOT",
        43: "SHOOT_SEQ_FAST",
        51: "LOAD_LEVEL",
        52: "RESTART_LEVEL",
        61: "GET_SYMBOLIC",
        65: "GET_LEVEL_SCORE",
    }
    assert {m.value: m.name for m in Msg} == table


def test_body_lengths():
    assert p.BODY_LENGTH[Msg.CONFIGURE] == 4
    assert p.BODY_LENGTH[Msg.SET_SPEED] == 4
    for msg in (Msg.CSHOOT, Msg.PSHOOT, Msg.CFAST_SHOOT, Msg.PFAST_SHOOT):
        assert p.BODY_LENGTH[msg] == 24
    assert p.BODY_LENGTH[Msg.SHOOT_SEQ] == p.BODY_LENGTH[Msg.SHOOT_SEQ_FAST] == 1
    assert p.BODY_LENGTH[Msg.LOAD_LEVEL] == 1
    assert p.MAX_SEQUENCE == 16


def test_cshoot_negative_dx():
    data = p.shoot(Msg.CSHOOT, 197, 330, -812, 258, 0, 1350)
    assert data == hx("1f" + CSHOOT_BODY)
    assert len(data) == 25


def test_cfast_shoot():
    assert p.shoot(Msg.CFAST_SHOOT, 197, 330, -812, 258, 0, 1350) == hx("29" + CSHOOT_BODY)


def test_cshoot_with_release_delay():
    # t1 = 50 ms, t2 = 0
    assert p.shoot(Msg.CSHOOT, 100, 200, -30, 40, 50, 0) == hx(
        "1f 00000064 000000c8 ffffffe2 00000028 00000032 00000000"
    )


def test_pshoot_keeps_theta_hundredths():
    assert p.shoot(Msg.PSHOOT, 197, 330, 100, 8025, 0, 0) == hx("20" + PSHOOT_BODY)
    assert p.shoot(Msg.PFAST_SHOOT, 197, 330, 100, 8025, 0, 0) == hx("2a" + PSHOOT_BODY)


def test_pshoot_negative_theta():
    # theta -4500 = 0xffffee6c, t2 = 700 = 0x2bc
    assert p.shoot(Msg.PSHOOT, 197, 330, 100, -4500, 0, 700) == hx(
        "20 000000c5 0000014a 00000064 ffffee6c 00000000 000002bc"
    )


def test_shoot_refuses_other_ids():
    with pytest.raises(ValueError):
        p.shoot(Msg.SHOOT_SEQ, 1, 2, 3, 4, 5, 6)


def test_shoot_refuses_ints_out_of_range():
    with pytest.raises(ValueError):
        p.shoot(Msg.CSHOOT, 2**31, 0, 0, 0, 0, 0)


SEQ = [(Msg.CSHOOT, 197, 330, -812, 258, 0, 1350), (Msg.PSHOOT, 197, 330, 100, 8025, 0, 0)]


def test_shoot_sequence_two_shots():
    data = p.shoot_sequence(SEQ)
    assert data == hx("21 02" + "1f" + CSHOOT_BODY + "20" + PSHOOT_BODY)
    assert len(data) == 2 + 2 * 25


def test_shoot_sequence_fast():
    assert p.shoot_sequence(SEQ, fast=True) == hx("2b 02" + "1f" + CSHOOT_BODY + "20" + PSHOOT_BODY)


def test_shoot_sequence_refuses_malformed_shots():
    with pytest.raises(ValueError):
        p.shoot_sequence([(Msg.CSHOOT, 1, 2, 3, 4, 5)])


def test_load_level():
    assert p.load_level(3) == hx("33 03")
    assert p.load_level(0) == hx("33 00")
    assert p.load_level(21) == hx("33 15")


def test_load_level_science_birds_four_bytes():
    assert p.load_level(3, wide=True) == hx("33 00000003")
    assert p.load_level(300, wide=True) == hx("33 0000012c")
    with pytest.raises(ValueError):
        p.load_level(300)  # does not fit the original u8


def test_set_speed():
    assert p.set_speed(50) == hx("02 00000032")


# -- polar shots ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "r, theta, expected",
    [
        (100, 4500, (-70, 70)),  # 100 cos 45 = 70.71 -> 70
        (100, -4500, (-70, -70)),  # -70.71 truncates toward zero: -70, not -71
        (100, 8025, (-16, 98)),  # cos 80.25 = 0.16935, sin = 0.98556; whole degrees would give -17
        (50, 8025, (-8, 49)),  # 8.467, 49.28
        (250, -1234, (-244, -53)),  # 244.22, -53.43; whole degrees (-12) would give -51
        (100, 9000, (0, 100)),  # cos 90 is 6e-15 in floating point -> 0
        (100, 0, (-100, 0)),
    ],
)
def test_polar_to_drag_by_hand(r, theta, expected):
    assert p.polar_to_drag(r, theta) == expected


def test_polar_to_drag_floating_point_like_java():
    # 100 sin 30 deg is 49.99999999999999 in doubles: Java's (int) and ours give 49
    # (checked against javac/Math.toRadians + Math.sin), not the exact 50.
    assert p.polar_to_drag(100, 3000) == (-86, 49)
    assert p.polar_to_drag(100, -3000) == (-86, -49)


# -- golden replies ------------------------------------------------------------------


def test_configure_reply():
    assert p.configure_reply(1, 0, 21) == hx("01 7f 15")  # no time limit: 127 minutes
    assert p.configure_reply(4, 30, 8) == hx("04 1e 08")
    assert p.configure_reply(2, 0.1, 8) == hx("02 01 08")  # rounded up to whole minutes
    assert p.REFUSED_CONFIGURE == hx("00 00 00")
    assert p.decode_configure(hx("01 00 15")) == Configuration(round=1, time_limit=0, levels=21)
    assert p.decode_configure(hx("03 1e 08")) == Configuration(round=3, time_limit=30, levels=8)
    assert p.decode_configure(hx("00 00 00")) == Configuration(0, 0, 0)


def test_the_2014_table_reads_the_bodies_our_client_sends():
    from arena.server.dialects import AIBIRDS_2014, Fixed

    sizes = {msg: row.body.size for msg, row in AIBIRDS_2014.items() if isinstance(row.body, Fixed)}
    assert sizes == {msg: n for msg, n in p.BODY_LENGTH.items() if msg not in (Msg.SHOOT_SEQ, Msg.SHOOT_SEQ_FAST)}


def test_configure_reply_time_byte_reads_the_same_signed_and_unsigned():
    # Java agents hold the reply in a signed byte[]: 128..255 would read as negative
    assert p.configure_reply(2, 127, 21) == hx("02 7f 15")
    assert p.configure_reply(2, 128, 21) == hx("02 7f 15")
    assert p.configure_reply(2, 600, 300) == hx("02 7f ff")


# a 3 x 2 image: black but for pixel (x=1, y=0) = aabbcc and pixel (x=0, y=1) = 112233
SCREEN_3x2 = "00000003 00000002" + "000000 aabbcc 000000" + "112233 000000 000000"


def test_screenshot_reply_row_major_rgb():
    image = np.zeros((2, 3, 3), np.uint8)
    image[0, 1] = (0xAA, 0xBB, 0xCC)  # [y, x]
    image[1, 0] = (0x11, 0x22, 0x33)
    data = p.screenshot_reply(image)
    assert data == hx(SCREEN_3x2)
    pixels = data[8:]
    assert pixels[3:6] == hx("aabbcc")  # (x=1, y=0) at offset 3
    assert pixels[9:12] == hx("112233")  # (x=0, y=1) at offset 3w


def test_screenshot_reply_of_a_mirrored_view():
    # a view of the pixels (here mirrored left-right) is sent in its own row-major order
    image = np.arange(18, dtype=np.uint8).reshape(2, 3, 3)  # pixel (x, y) is 3 (3y + x) .. 3 (3y + x) + 2
    data = p.screenshot_reply(image[:, ::-1])
    assert data[:8] == hx("00000003 00000002")
    assert data[8:] == bytes([6, 7, 8, 3, 4, 5, 0, 1, 2, 15, 16, 17, 12, 13, 14, 9, 10, 11])


def test_decode_screenshot():
    data = hx(SCREEN_3x2)
    assert p.decode_screenshot_header(data[:8]) == (3, 2)
    image = p.decode_screenshot(3, 2, data[8:])
    assert image.shape == (2, 3, 3) and image.dtype == np.uint8
    assert tuple(image[0, 1]) == (0xAA, 0xBB, 0xCC)
    assert tuple(image[1, 0]) == (0x11, 0x22, 0x33)
    assert int(image.sum()) == 0xAA + 0xBB + 0xCC + 0x11 + 0x22 + 0x33


def test_screenshot_header_840x480():
    assert p.decode_screenshot_header(hx("00000348 000001e0")) == (840, 480)
    image = np.zeros((480, 840, 3), np.uint8)
    data = p.screenshot_reply(image)
    assert data[:8] == hx("00000348 000001e0")
    assert len(data) == 8 + 840 * 480 * 3


def test_screenshot_header_rejects_nonsense():
    for bad in ("ffffffff 000001e0", "00000348", "00100000 00000001"):
        with pytest.raises(ValueError):
            p.decode_screenshot_header(hx(bad))


#: the 2014 game states, 0-7 (docs/protocol.md section 6)
GAME_STATES = ["UNKNOWN", "MAIN_MENU", "EPISODE_MENU", "LEVEL_SELECTION", "LOADING", "PLAYING", "WON", "LOST"]


def test_state_reply():
    assert p.decode_state(hx("05")) is GameState.PLAYING
    assert p.decode_state(hx("00")) is GameState.UNKNOWN
    assert [p.decode_state(bytes([k])).name for k in range(8)] == GAME_STATES
    with pytest.raises(ValueError):
        p.decode_state(hx("08"))


def test_scores_reply_level_k_at_offset_4_k_minus_1():
    golden = hx("00000000 0000abcd 00010000")  # levels 1..3: 0, 43981, 65536
    assert p.scores_reply([0, 43981, 65536]) == golden
    scores = p.read_i32s(golden)
    assert scores == [0, 43981, 65536]
    for k, score in enumerate(scores, start=1):
        assert int.from_bytes(golden[4 * (k - 1) : 4 * k], "big", signed=True) == score


def test_acks():
    assert p.decode_ack(hx("01")) is True
    assert p.decode_ack(hx("00")) is False
    assert p.decode_acks(hx("01 00 01")) == [True, False, True]
    with pytest.raises(ValueError):
        p.decode_ack(hx("02"))


def test_time_up_byte():
    assert p.TIME_UP == hx("ff")


def test_i32_replies():
    assert p.decode_i32(hx("00000015")) == 21  # level count
    assert p.decode_i32(hx("0001e240")) == 123456  # level score
    assert p.decode_u8(hx("0e")) == 14  # current level


def test_symbolic_json_reply():
    golden = hx("00000007") + b'{"a":1}'
    assert p.json_reply('{"a":1}') == golden
    assert p.decode_json(golden) == {"a": 1}
    text = json.dumps({"pigs": [{"x": 1.5, "y": 2}], "name": "é"}, ensure_ascii=False)
    encoded = text.encode("utf-8")
    assert p.json_reply(text)[:4] == len(encoded).to_bytes(4, "big")  # length in bytes
    assert p.decode_json(p.json_reply(text)) == json.loads(text)
    with pytest.raises(ValueError):
        p.decode_json(hx("00000008") + b'{"a":1}')  # length does not match


# -- every decoder returns or raises ValueError --------------------------------------

DECODERS = sorted(
    name for name, f in vars(p).items() if inspect.isfunction(f) and (name.startswith("decode_") or name == "read_i32s")
)


@contextmanager
def no_hang(seconds: float = 2.0):
    def alarm(*_):
        raise AssertionError(f"decoder hung for more than {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def call_decoder(name: str, data: bytes, w: int, h: int) -> None:
    f = getattr(p, name)
    with no_hang():
        try:
            if name == "decode_screenshot":
                f(w, h, data)
            else:
                f(data)
        except ValueError:
            pass


def test_decoders_are_known():
    assert "decode_configure" in DECODERS and "decode_json" in DECODERS
    for name in DECODERS:
        params = inspect.signature(getattr(p, name)).parameters
        assert len(params) == (3 if name == "decode_screenshot" else 1), (
            f"{name}: teach test_protocol.call_decoder its arguments"
        )


small = st.integers(-4, 40)
payloads = st.one_of(
    st.binary(max_size=64),
    # well-framed JSON lengths with random contents
    st.binary(max_size=60).map(lambda b: len(b).to_bytes(4, "big") + b),
    st.sampled_from(
        [
            b"",
            b"\xff",
            b"\x00\x00\x00\x01[",
            b"\x00\x00\x00\x00",
            b"\x00\x00\x03\x48\x00\x00\x01\xe0",
            b"\xff\xff\xff\xff\x00\x00\x00\x00",
        ]
    ),
)


@pytest.mark.parametrize("name", DECODERS)
@settings(max_examples=60, deadline=None, database=None)
@given(data=payloads, w=small, h=small)
def test_decoders_return_or_raise_value_error(name, data, w, h):
    call_decoder(name, data, w, h)
    call_decoder(name, bytearray(data), w, h)


def test_decoders_survive_deep_json():
    deep = b"[" * 100_000
    call_decoder("decode_json", len(deep).to_bytes(4, "big") + deep, 0, 0)
