"""The AIBIRDS wire protocol (docs/protocol.md, sections 1-5): ids, states, byte layouts.

Plain TCP. A request is a 1-byte message id and a fixed body; a reply has a fixed
size that depends on the request. Every int is a 4-byte big-endian signed integer.
This module holds the codec that the servers and the client share: request encoders,
the body length of every request, and reply encoders / decoders. Nothing here does
I/O.

>>> shoot(Msg.CSHOOT, 192, 326, -100, 60, 0, 1200).hex()
'1f000000c000000146ffffff9c0000003c00000000000004b0'
>>> decode_configure(bytes([1, 0, 21]))
Configuration(round=1, time_limit=0, levels=21)
"""

from __future__ import annotations

import json
import math
import struct
from dataclasses import dataclass
from enum import IntEnum
from typing import Any

import numpy as np


class Msg(IntEnum):
    """Message ids of the original ABServer, and the optional Science Birds ones."""

    CONFIGURE = 1
    SET_SPEED = 2  # Science Birds
    SCREENSHOT = 11
    GET_STATE = 12
    GET_BEST_SCORES = 13
    GET_CURRENT_LEVEL = 14
    GET_LEVEL_COUNT = 15  # Science Birds
    GET_MY_SCORE = 23
    CSHOOT = 31
    PSHOOT = 32
    SHOOT_SEQ = 33
    FULLY_ZOOM_OUT = 34
    FULLY_ZOOM_IN = 35
    CLICK_IN_CENTRE = 36
    CFAST_SHOOT = 41
    PFAST_SHOOT = 42
    SHOOT_SEQ_FAST = 43
    LOAD_LEVEL = 51
    RESTART_LEVEL = 52
    GET_SYMBOLIC = 61  # Science Birds: ground truth and screenshot (server/sb_protocol.py)
    GET_LEVEL_SCORE = 65  # Science Birds


class GameState(IntEnum):
    UNKNOWN = 0
    MAIN_MENU = 1
    EPISODE_MENU = 2
    LEVEL_SELECTION = 3
    LOADING = 4
    PLAYING = 5
    WON = 6
    LOST = 7


#: Body bytes after the id of every request of the 2014 dialect, as our client sends them
#: (the server reads by server/dialects.py, whose 2014 table agrees: tests/server). SHOOT_SEQ(_FAST)
#: is variable: ``[n:u8]`` then n x 25 bytes. The Science Birds additions 2, 15, 61 and 65
#: collide with no 2014 id, so a 2014 agent never sends them by mistake, and our own bots use them.
BODY_LENGTH: dict[int, int] = {
    Msg.CONFIGURE: 4,
    Msg.SET_SPEED: 4,
    Msg.SCREENSHOT: 0,
    Msg.GET_STATE: 0,
    Msg.GET_BEST_SCORES: 0,
    Msg.GET_CURRENT_LEVEL: 0,
    Msg.GET_LEVEL_COUNT: 0,
    Msg.GET_MY_SCORE: 0,
    Msg.CSHOOT: 24,
    Msg.PSHOOT: 24,
    Msg.CFAST_SHOOT: 24,
    Msg.PFAST_SHOOT: 24,
    Msg.SHOOT_SEQ: 1,
    Msg.SHOOT_SEQ_FAST: 1,
    Msg.FULLY_ZOOM_OUT: 0,
    Msg.FULLY_ZOOM_IN: 0,
    Msg.CLICK_IN_CENTRE: 0,
    Msg.LOAD_LEVEL: 1,
    Msg.RESTART_LEVEL: 0,
    Msg.GET_SYMBOLIC: 0,
    Msg.GET_LEVEL_SCORE: 0,
}
MAX_SEQUENCE = 16
TIME_UP = b"\xff"  # the reply to every request once the round's time is up
CARTESIAN_SHOTS = (Msg.CSHOOT, Msg.CFAST_SHOOT)
POLAR_SHOTS = (Msg.PSHOOT, Msg.PFAST_SHOOT)
SAFE_SHOTS = (Msg.CSHOOT, Msg.PSHOOT, Msg.SHOOT_SEQ)


def i32(*values: int) -> bytes:
    """Big-endian signed 32-bit ints (ValueError if one does not fit)."""
    try:
        return struct.pack(f">{len(values)}i", *values)
    except struct.error as e:
        raise ValueError(f"not a list of 32-bit ints: {values!r} ({e})") from None


def read_i32s(data: bytes) -> list[int]:
    if len(data) % 4:
        raise ValueError(f"{len(data)} bytes is not a whole number of i32")
    return list(struct.unpack(f">{len(data) // 4}i", data))


# -- requests (what a client sends) --------------------------------------------------


def configure(team_id: int, mode: int | None = None) -> bytes:
    """``[1][team_id]``; Science Birds clients append ``[mode:u8]``."""
    return bytes([Msg.CONFIGURE]) + i32(team_id) + (b"" if mode is None else bytes([mode]))


def simple(msg: Msg) -> bytes:
    """A request with no body (screenshot, state, scores, zoom, click, restart...)."""
    if BODY_LENGTH.get(msg) != 0:
        raise ValueError(f"{msg!r} has a body")
    return bytes([msg])


def shoot(msg: Msg, a: int, b: int, c: int, d: int, t1: int, t2: int) -> bytes:
    """A shot: cartesian ``(fx, fy, dx, dy, t1, t2)`` or polar ``(fx, fy, r, theta, t1, t2)``,
    theta in hundredths of a degree."""
    if msg not in CARTESIAN_SHOTS + POLAR_SHOTS:
        raise ValueError(f"{msg!r} is not a single shot")
    return bytes([msg]) + i32(a, b, c, d, t1, t2)


def shoot_sequence(shots: list[tuple[int, ...]], fast: bool = False) -> bytes:
    """``[33 or 43][n]`` then n x ``[31 or 32][6 x i32]``; each shot is (msg, six ints)."""
    head = Msg.SHOOT_SEQ_FAST if fast else Msg.SHOOT_SEQ
    if any(len(s) != 7 for s in shots):
        raise ValueError("each shot of a sequence is (msg, six ints)")
    body = b"".join(bytes([s[0]]) + i32(*s[1:]) for s in shots)
    return bytes([head, len(shots)]) + body


def load_level(level: int, wide: bool = False) -> bytes:
    """``[51][level:u8]`` (0 = the current level); Science Birds sends a 4-byte level."""
    return bytes([Msg.LOAD_LEVEL]) + (i32(level) if wide else bytes([level]))


def set_speed(speed: int) -> bytes:
    return bytes([Msg.SET_SPEED]) + i32(speed)


SHOT_X_MAX = 600  # fx and fx + dx at most this, screenshot px (the 2014 ABServer's bounds)
SHOT_Y_MIN = 100  # fy and fy + dy at least this


def shot_out_of_bounds(fx: int, fy: int, dx: int, dy: int) -> str | None:
    """Why a shot's press or release point lies outside the 2014 ABServer's bounds
    (docs/protocol.md, section 7), or None when both are inside.

    >>> shot_out_of_bounds(119, 389, -480, -308)
    'fy = 389, fy + dy = 81: both must be >= 100'
    """
    if fx > SHOT_X_MAX or fx + dx > SHOT_X_MAX:
        return f"fx = {fx}, fx + dx = {fx + dx}: both must be <= {SHOT_X_MAX}"
    if fy < SHOT_Y_MIN or fy + dy < SHOT_Y_MIN:
        return f"fy = {fy}, fy + dy = {fy + dy}: both must be >= {SHOT_Y_MIN}"
    return None


def polar_to_drag(r: int, theta_hundredths: int) -> tuple[int, int]:
    """The original's polar shot: dx = -(int)(r cos theta), dy = (int)(r sin theta),
    keeping theta's hundredths (the 2014 server truncated to whole degrees)."""
    theta = math.radians(theta_hundredths / 100)
    return -int(r * math.cos(theta)), int(r * math.sin(theta))


# -- replies (what a server sends) ---------------------------------------------------


@dataclass(frozen=True)
class Configuration:
    round: int
    time_limit: int  # minutes; NO_TIME_LIMIT (127) from our servers when the round has none
    levels: int


#: The configure reply's time byte when the round has no time limit, and the most it ever
#: says. The original server sends 0 for "no limit", which agents read as no time left.
#: Java agents keep the reply in a signed ``byte[]``, where 128..255 read as negative
#: (255 would be -1, also the time-up byte), so 127 is the largest value every client
#: reads the same: 2 h 7 min, "plenty".
NO_TIME_LIMIT = 127
REFUSED_CONFIGURE = b"\x00\x00\x00"


def configure_reply(round_: int, time_limit: float, levels: int) -> bytes:
    """``[round][minutes][levels]``; ``time_limit`` in minutes (0: none), rounded up, at most
    NO_TIME_LIMIT."""
    minutes = NO_TIME_LIMIT if time_limit <= 0 else min(math.ceil(time_limit), NO_TIME_LIMIT)
    return bytes([round_ & 0xFF, minutes, min(levels, 255)])


def decode_configure(data: bytes) -> Configuration:
    if len(data) != 3:
        raise ValueError(f"a configure reply has 3 bytes, got {len(data)}")
    return Configuration(data[0], data[1], data[2])


def screenshot_reply(image: np.ndarray) -> bytes:
    """``[w][h]`` then w*h*3 bytes RGB, row-major, origin top-left (the pixels copied once)."""
    h, w, _ = image.shape
    return b"".join((i32(w, h), np.ascontiguousarray(image, dtype=np.uint8).data))


def decode_screenshot_header(data: bytes) -> tuple[int, int]:
    if len(data) != 8:
        raise ValueError(f"a screenshot header has 8 bytes, got {len(data)}")
    w, h = read_i32s(data)
    if not (0 <= w <= 8192 and 0 <= h <= 8192):
        raise ValueError(f"implausible screenshot size {w} x {h}")
    return w, h


def decode_screenshot(w: int, h: int, pixels: bytes) -> np.ndarray:
    if w < 0 or h < 0:
        raise ValueError(f"negative screenshot size {w} x {h}")
    if len(pixels) != w * h * 3:
        raise ValueError(f"a {w} x {h} screenshot has {w * h * 3} bytes, got {len(pixels)}")
    return np.frombuffer(pixels, dtype=np.uint8).reshape(h, w, 3).copy()


def scores_reply(scores: list[int]) -> bytes:
    """13 and 23 of the 2014 dialect (and the Ms. Pac-Man server's): one i32 per level, no count."""
    return i32(*scores)


def json_reply(text: str) -> bytes:
    data = text.encode("utf-8")
    return i32(len(data)) + data


def decode_i32(data: bytes) -> int:
    """One i32 reply (level count 15, level score 65, the length of a JSON reply)."""
    if len(data) != 4:
        raise ValueError(f"an i32 reply has 4 bytes, got {len(data)}")
    return read_i32s(data)[0]


def decode_u8(data: bytes) -> int:
    """A 1-byte number reply (the current level, 14)."""
    if len(data) != 1:
        raise ValueError(f"a 1-byte reply has 1 byte, got {len(data)}")
    return data[0]


def decode_state(data: bytes) -> GameState:
    value = decode_u8(data)
    if value not in GameState._value2member_map_:
        raise ValueError(f"unknown game state {value}")
    return GameState(value)


def decode_acks(data: bytes) -> list[bool]:
    """``[1]`` accepted / ``[0]`` rejected, one byte per request (n bytes for a sequence)."""
    if any(b > 1 for b in data):
        raise ValueError(f"an acknowledgement is 0 or 1, got {bytes(data).hex()}")
    return [b == 1 for b in data]


def decode_ack(data: bytes) -> bool:
    if len(data) != 1:
        raise ValueError(f"an acknowledgement has 1 byte, got {len(data)}")
    return decode_acks(data)[0]


def decode_json(data: bytes) -> Any:
    """``[len:i32][json bytes]`` (symbolic state, 61) -> the decoded JSON value."""
    if len(data) < 4 or decode_i32(data[:4]) != len(data) - 4:
        raise ValueError("a JSON reply is [len:i32] then exactly len bytes")
    try:
        return json.loads(bytes(data[4:]).decode("utf-8"))
    except RecursionError:  # absurdly deep nesting
        raise ValueError("JSON nested too deeply") from None
