"""The Ms. Pac-Man wire protocol: AIBIRDS framing (docs/protocol.md, section 11) plus new ids.

A request is a 1-byte id and a fixed body; every int is a big-endian i32; every
reply has a fixed size (``[len:i32][json]`` for the symbolic state). The AIBIRDS ids
keep their meaning; levels are mazes.

====  =======================  ====================  ==================================================
id    request                  body                  reply
====  =======================  ====================  ==================================================
1     configure                ``[team:i32]``        ``[round:u8][time_limit:u8][mazes:u8]``
11    doScreenShot             -                     ``[w:i32][h:i32]`` then w*h*3 RGB bytes
12    getState                 -                     ``[state:u8]`` 5 playing, 6 won (time cap), 7 lost
13    getBestScores            -                     ``[score:i32]`` per maze (games started there)
23    getMyScore               -                     ``[score:i32]`` per maze, this team
51    loadLevel                ``[maze:u8]``         ``[1]`` a new game from maze (0: the same), or ``[0]``
52    restartLevel             -                     ``[1]`` a new game from the same maze
61    getSymbolic (SB alias)   -                     as 73
71    move                     ``[dir:u8]``          tick reply: the tick's events
72    advance                  ``[n:i32]``           tick reply: the n ticks' events (OR)
73    getPacmanState           -                     ``[len:i32][json]`` the symbolic state
====  =======================  ====================  ==================================================

``dir``: 0 north, 1 west, 2 south, 3 east, 4 keep going. The tick reply is 16 bytes
``[tick:i32][score:i32][lives:i32][events:i32]``; ``events`` is the engine's bit mask
(``PILL`` ... ``GAME_TIMEOUT`` below: 1 pill, 2 power pill, 4 ghost eaten, 8 death, 16 level clear, 32 game
over, 64 extra life, 128 level timeout, 256 wall, 512 game timeout). Lock-step (default):
a move plays one tick, an advance plays n (``1 <= n <= MAX_ADVANCE``) keeping the direction.
Real time: the game ticks every ``TICK_MS`` = 160 ms (a tile step of Ms. Pac-Man at the
Essex pace) with the latest move; a move only sets it, an advance waits n ticks; both
reply with the events since the last tick reply.
A rejected request gets zeros of its reply's size; an unknown id (any other, the
Angry Birds shots included) gets ``[0]`` and the connection is closed.

The AIBIRDS requests keep their ids and meaning, so :class:`PacMsg` takes them from
``protocol.Msg`` (:data:`AIBIRDS_KEPT`) and adds the three of its own.

>>> move(3).hex(), advance(10).hex()
('4703', '480000000a')
>>> tick_reply(TickResult(1, 10, 3, 1)).hex()
'000000010000000a0000000300000001'
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

from arena.server.protocol import Msg, i32, read_i32s


class PacMsg(IntEnum):
    """Every request of the protocol: the kept AIBIRDS ids (:data:`AIBIRDS_KEPT`), then move (71),
    advance (72) and getPacmanState (73)."""

    CONFIGURE = Msg.CONFIGURE.value
    SCREENSHOT = Msg.SCREENSHOT.value
    GET_STATE = Msg.GET_STATE.value
    GET_BEST_SCORES = Msg.GET_BEST_SCORES.value
    GET_MY_SCORE = Msg.GET_MY_SCORE.value
    LOAD_LEVEL = Msg.LOAD_LEVEL.value
    RESTART_LEVEL = Msg.RESTART_LEVEL.value
    GET_SYMBOLIC = Msg.GET_SYMBOLIC.value
    MOVE = 71
    ADVANCE = 72
    GET_PACMAN_STATE = 73


#: The AIBIRDS requests the Ms. Pac-Man server keeps (levels are mazes; 61 is 73's alias).
AIBIRDS_KEPT = tuple(Msg[m.name] for m in PacMsg if m.name in Msg.__members__)

#: The tick reply's event bits: the engine's mask (sim/pacman/engine.py), for the agents' side.
PILL, POWER_PILL, GHOST_EATEN, DEATH, LEVEL_CLEAR, GAME_OVER, EXTRA_LIFE, LEVEL_TIMEOUT, WALL, GAME_TIMEOUT = (
    1 << k for k in range(10)
)
TICK_REPLY_BYTES = 16
MAX_ADVANCE = 100_000
NOOP = 4

#: Real time at the Essex pace (docs/pacman.md, section 3, "Real time"): the Essex engine
#: advances every 40 ms and Ms. Pac-Man crosses a tile in 4 of its ticks, so one tick of ours
#: (her tile step) lasts 160 ms, 6.25 tiles a second; it is also an agent's time for a move.
ESSEX_TICK_MS = 40
ESSEX_TICKS_PER_TILE = 4
TICK_MS = ESSEX_TICK_MS * ESSEX_TICKS_PER_TILE
TICK_SECONDS = TICK_MS / 1000


@dataclass(frozen=True)
class TickResult:
    tick: int
    score: int
    lives: int
    events: int


def move(direction: int) -> bytes:
    """``[71][dir:u8]``: 0 north, 1 west, 2 south, 3 east, 4 keep going."""
    if not 0 <= direction <= NOOP:
        raise ValueError(f"a direction is 0-4, got {direction}")
    return bytes([PacMsg.MOVE, direction])


def advance(n: int) -> bytes:
    """``[72][n:i32]``: play n ticks in lock-step (wait n ticks in real time)."""
    return bytes([PacMsg.ADVANCE]) + i32(n)


def tick_reply(result: TickResult) -> bytes:
    return i32(result.tick, result.score, result.lives, result.events)


def decode_tick(data: bytes) -> TickResult:
    if len(data) != TICK_REPLY_BYTES:
        raise ValueError(f"a tick reply has {TICK_REPLY_BYTES} bytes, got {len(data)}")
    return TickResult(*read_i32s(data))
