"""The Science Birds / Phy-Q dialect's codec (docs/protocol.md, sections 4-8).

What differs from the 2014 codec in server/protocol.py: configure carries a mode byte,
levels and counts are 4-byte ints, a shot is the absolute release point
``[x][y][t1][t2]`` (four i32), the game states run 0-13, and the ground truth is a
block ``[len:u32]`` + JSON + a 5-character trailer (five spaces, docs/protocol.md section 8).
Nothing here does I/O.

>>> release_shot(31, 120, 400, 0, 0).hex()
'1f00000078000001900000000000000000'
>>> gt_block([{"type": "FeatureCollection", "features": []}])[:4].hex()
'00000031'
"""

from __future__ import annotations

import json
import struct
from enum import IntEnum
from typing import Any

from arena.server.protocol import GameState, i32

TRAILER = b"     "  # the 5 characters after each ground-truth JSON (docs/protocol.md section 8: five spaces)
EMPTY_GROUND_TRUTH: list[dict] = [{"type": "FeatureCollection", "features": []}]
MAX_GT_FRAMES = 300  # the most ground truths one shot-and-record (38) returns (CL v0.5.2)
RELEASE_SHOTS = (31, 32, 41, 42)  # cartesian safe, polar safe, cartesian fast, polar fast


class State(IntEnum):
    """The game states of the dialect (reply to 12, docs/protocol.md section 6): the 2014 ones, 0-7
    (:class:`server.protocol.GameState`), then the Science Birds additions 8-13."""

    UNKNOWN = GameState.UNKNOWN.value
    MAIN_MENU = GameState.MAIN_MENU.value
    EPISODE_MENU = GameState.EPISODE_MENU.value
    LEVEL_SELECTION = GameState.LEVEL_SELECTION.value
    LOADING = GameState.LOADING.value
    PLAYING = GameState.PLAYING.value
    WON = GameState.WON.value
    LOST = GameState.LOST.value
    NEWTESTSET = 8
    NEWTRAININGSET = 9
    RESUMETRAINING = 10
    NEWTRIAL = 11
    REQUESTNOVELTYLIKELIHOOD = 12
    EVALUATION_TERMINATED = 13


def u32(*values: int) -> bytes:
    """Big-endian unsigned 32-bit ints (ValueError if one does not fit)."""
    try:
        return struct.pack(f">{len(values)}I", *values)
    except struct.error as e:
        raise ValueError(f"not a list of unsigned 32-bit ints: {values!r} ({e})") from None


# -- requests ------------------------------------------------------------------------


def configure(agent_id: int, mode: int) -> bytes:
    """``[1][u32 agent_id][u8 mode]``: mode 0 competition, 1 training."""
    return bytes([1]) + u32(agent_id) + bytes([mode])


def release_shot(msg: int, x: int, y: int, t1: int, t2: int) -> bytes:
    """31/41: the release point (x, y) in screen pixels; 32/42: (theta, r) instead."""
    if msg not in RELEASE_SHOTS:
        raise ValueError(f"{msg} is not a single shot of the dialect (31, 32, 41, 42)")
    return bytes([msg]) + i32(x, y, t1, t2)


def record_shot(x: int, y: int, t1: int, t2: int, every: int) -> bytes:
    """38: a release-point shot recording a ground truth every ``every`` frames."""
    return bytes([38]) + i32(x, y, t1, t2, every)


def novelty_likelihood(novel: float, not_novel: float, ids: list[int], level: int, description: str) -> bytes:
    """66: ``[f32][f32][i32 n][n x i32][i32 level][i32 len][len bytes]``."""
    text = description.encode("utf-8")
    return bytes([66]) + struct.pack(">ffi", novel, not_novel, len(ids)) + i32(*ids) + i32(level, len(text)) + text


def novelty_description(description: str) -> bytes:
    """67: ``[u32 len][len bytes of UTF-8]``."""
    text = description.encode("utf-8")
    return bytes([67]) + u32(len(text)) + text


# -- replies -------------------------------------------------------------------------


def gt_block(ground_truth: Any) -> bytes:
    """``[u32 len]`` then the JSON and the trailer; ``len`` counts both (docs/protocol.md section 8)."""
    data = json.dumps(ground_truth, separators=(",", ":")).encode("utf-8") + TRAILER
    return u32(len(data)) + data


def decode_gt_payload(data: bytes) -> Any:
    """The ``len`` bytes of a ground-truth block: the JSON is all but the last 5 characters."""
    try:
        text = bytes(data).decode("utf-8")
    except UnicodeDecodeError as e:
        raise ValueError(f"a ground truth is UTF-8: {e}") from None
    if len(text) < 5:
        raise ValueError(f"a ground truth has at least the 5-character trailer, got {len(text)} characters")
    try:
        return json.loads(text[:-5])
    except RecursionError:
        raise ValueError("ground truth nested too deeply") from None
    except json.JSONDecodeError as e:
        raise ValueError(f"a ground truth is JSON: {e}") from None


def decode_state(data: bytes) -> State:
    """The reply to 12: one byte, 0-13."""
    if len(data) != 1:
        raise ValueError(f"a state reply has 1 byte, got {len(data)}")
    if data[0] not in State._value2member_map_:
        raise ValueError(f"unknown game state {data[0]} (0-13)")
    return State(data[0])


def decode_new_set(data: bytes) -> tuple[int, int, int, int, int, int, int]:
    """The 19-byte reply to 68: time limit, interaction limit, levels, attempts per level
    (u32 each), then mode, set or sequence, novelty info allowed (u8 each)."""
    if len(data) != 19:
        raise ValueError(f"a ready-for-new-set reply has 19 bytes, got {len(data)}")
    return struct.unpack(">IIIIBBB", data)
