"""The dialects of the Angry Birds server as data: request id -> body, handler, reply.

A dialect is one table of :class:`Request` rows. A row names the request's body layout
(what follows the id byte, read exactly), the connection method that serves it
(``handler``, called with the id and the body's fields), and the reply layout (how the
handler's value is written, and the "no" form a refused request gets, of the same
size). The game logic is the same for every dialect; only the rows differ.

- :data:`AIBIRDS_2014`: the 2014 ABServer (docs/protocol.md, section 3), plus the
  Science Birds ids 2, 15, 61 and 65, which collide with no 2014 id.
- :data:`SCIENCE_BIRDS`: the Science Birds / Phy-Q dialect, every id of
  docs/protocol.md section 4 from 1 to 69 but 13 (removed in v0.1), with
  its exact layouts; where the sources are silent (33/43, polar units), our choices
  (docs/protocol.md, messages 32 and 33).
- :data:`SCIENCE_BIRDS_DRAG`: the Science Birds dialect with the early Python client's
  shots, the 2014 drag of six ints (docs/protocol.md, section 4, "Drag shots").

:class:`DialectChoice` is a connection's dialect as it learns it (docs/protocol.md,
section 2): pinned by ``--dialect``, or followed from the client's own bytes.

>>> SCIENCE_BIRDS[31].body.size, AIBIRDS_2014[31].body.size
(16, 24)
>>> SCIENCE_BIRDS_DRAG[31].body.size, SCIENCE_BIRDS_DRAG[51].body.size
(24, 4)
>>> SCIENCE_BIRDS[68].reply.refusal(3, ()).hex()
'00000000000000000000000000000000000000'
"""

from __future__ import annotations

import select
import socket
import struct
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Protocol

from arena.server import protocol as p
from arena.server import sb_protocol as sb
from arena.server.pacman_protocol import PacMsg

Read = Callable[[int], bytes]  # read exactly n bytes of the body (or raise)
MAX_NOVELTY_IDS = 1 << 16  # sanity bounds on the counts inside a novelty report
MAX_TEXT = 1 << 20
MODE_BYTE_WAIT = 0.02  # s: how long configure waits for a Science Birds mode byte (and a shot for its last ints)


class BadBody(ValueError):
    """A body whose counts make the rest of the stream unreadable (the connection ends)."""


# -- bodies --------------------------------------------------------------------------


@dataclass(frozen=True)
class Fixed:
    """A body of fixed layout: struct codes after the big-endian ``>`` ("" for none)."""

    fmt: str

    @property
    def size(self) -> int:
        return struct.calcsize(">" + self.fmt)

    def read(self, read: Read) -> tuple:
        return struct.unpack(">" + self.fmt, read(self.size)) if self.fmt else ()


@dataclass(frozen=True)
class ShotSequence:
    """``[u8 n]`` then n shots ``[u8 id][ints]``; fields: one list of (id, *ints)."""

    ints: int  # ints per shot: 6 in 2014, 4 in Science Birds

    def read(self, read: Read) -> tuple:
        n = read(1)[0]
        data = read(n * (1 + 4 * self.ints))
        step = 1 + 4 * self.ints
        return (
            [(data[k], *struct.unpack(f">{self.ints}i", data[k + 1 : k + step])) for k in range(0, len(data), step)],
        )


@dataclass(frozen=True)
class NoveltyReport:
    """66: ``[f32 novel][f32 not novel][i32 n][n x i32 ids][i32 level][i32 len][len bytes]``."""

    def read(self, read: Read) -> tuple:
        novel, not_novel, n = struct.unpack(">ffi", read(12))
        if not 0 <= n <= MAX_NOVELTY_IDS:
            raise BadBody(f"a novelty report of {n} object ids")
        ids = list(struct.unpack(f">{n}i", read(4 * n)))
        level, length = struct.unpack(">ii", read(8))
        if not 0 <= length <= MAX_TEXT:
            raise BadBody(f"a novelty description of {length} bytes")
        return novel, not_novel, ids, level, _text(read(length))


@dataclass(frozen=True)
class Text:
    """67: ``[u32 len][len bytes of UTF-8]``."""

    def read(self, read: Read) -> tuple:
        (length,) = struct.unpack(">I", read(4))
        if length > MAX_TEXT:
            raise BadBody(f"a novelty description of {length} bytes")
        return (_text(read(length)),)


def _text(data: bytes) -> str:
    return data.decode("utf-8", errors="replace")


NONE = Fixed("")

# -- replies -------------------------------------------------------------------------


class Reply(Protocol):
    """A reply layout: the handler's value as bytes, and the refusal of the same size
    (``levels`` the server's level count, ``fields`` the refused request's body)."""

    def encode(self, value: Any) -> bytes: ...

    def refusal(self, levels: int, fields: tuple) -> bytes: ...


@dataclass(frozen=True)
class Pack:
    """A fixed reply: struct codes (e.g. "B" an acknowledgement, "I" a count); refused: zeros."""

    fmt: str

    def encode(self, value: Any) -> bytes:
        values = value if isinstance(value, tuple) else (value,)
        return struct.pack(">" + self.fmt, *values)

    def refusal(self, levels: int, fields: tuple) -> bytes:
        return bytes(struct.calcsize(">" + self.fmt))


@dataclass(frozen=True)
class Screenshot:
    """``[w][h]`` + RGB, the handler's encoded frame as it is; refused: a 0 x 0 frame."""

    def encode(self, value: bytes) -> bytes:
        return value

    def refusal(self, levels: int, fields: tuple) -> bytes:
        return p.i32(0, 0)


@dataclass(frozen=True)
class Scores:
    """One score per level; ``counted`` puts ``[n:u32]`` first (Science Birds). Refused: zeros."""

    counted: bool

    def encode(self, scores: list[int]) -> bytes:
        return (sb.u32(len(scores)) if self.counted else b"") + p.i32(*scores)

    def refusal(self, levels: int, fields: tuple) -> bytes:
        return self.encode([0] * levels)


@dataclass(frozen=True)
class Acks:
    """One ``u8`` per shot of a sequence; refused: zeros (one, if the sequence was too long)."""

    def encode(self, acks: list[int]) -> bytes:
        return bytes(acks)

    def refusal(self, levels: int, fields: tuple) -> bytes:
        n = len(fields[0])
        return bytes(n) if n <= p.MAX_SEQUENCE else b"\x00"


@dataclass(frozen=True)
class GroundTruth:
    """A ground-truth block, then the screenshot if ``screenshot``; the handler gives
    (ground truth, encoded frame). Refused: the empty FeatureCollection (and a 0 x 0 frame)."""

    screenshot: bool

    def encode(self, value: tuple[Any, bytes]) -> bytes:
        truth, frame = value
        return sb.gt_block(truth) + (frame if self.screenshot else b"")

    def refusal(self, levels: int, fields: tuple) -> bytes:
        return self.encode((sb.EMPTY_GROUND_TRUTH, p.i32(0, 0)))


@dataclass(frozen=True)
class GroundTruthBatch:
    """38: ``[u32 count]`` then count ground-truth blocks; refused: count 0."""

    def encode(self, truths: list[Any]) -> bytes:
        return sb.u32(len(truths)) + b"".join(sb.gt_block(t) for t in truths)

    def refusal(self, levels: int, fields: tuple) -> bytes:
        return sb.u32(0)


ACK = Pack("B")

# -- the tables ----------------------------------------------------------------------


Body = Fixed | ShotSequence | NoveltyReport | Text  # what follows a request's id


@dataclass(frozen=True)
class Request:
    """One row: the id, what the connection calls, the body after the id, the reply."""

    id: int
    handler: str
    body: Body
    reply: Reply  # a layout of this module, or a server's own (server/pacman.py)


def table(*rows: Request | tuple[Request, ...]) -> dict[int, Request]:
    """A dialect's requests by id (a tuple of rows from :func:`ids` counts row by row)."""
    flat = [r for row in rows for r in (row if isinstance(row, tuple) else (row,))]
    return {row.id: row for row in sorted(flat, key=lambda r: r.id)}


def ids(numbers: tuple[int, ...], handler: str, body: Body, reply: Reply) -> tuple[Request, ...]:
    """The same request under several ids (a shot in its two zoom modes and safe or fast mode)."""
    return tuple(Request(n, handler, body, reply) for n in numbers)


# the requests both dialects take byte for byte alike (docs/protocol.md)
SHARED = (
    Request(11, "screenshot", NONE, Screenshot()),
    Request(12, "state", NONE, Pack("B")),
    *ids((34, 35, 36), "zoom_or_click", NONE, ACK),
    Request(52, "restart_level", NONE, ACK),
    Request(61, "ground_truth", NONE, GroundTruth(screenshot=True)),
)

AIBIRDS_2014 = table(
    *SHARED,
    Request(1, "configure", Fixed("i"), Pack("BBB")),
    Request(2, "set_speed", Fixed("i"), ACK),
    Request(13, "best_scores", NONE, Scores(counted=False)),
    Request(14, "current_level", NONE, Pack("B")),
    Request(15, "level_count", NONE, Pack("i")),
    Request(23, "my_scores", NONE, Scores(counted=False)),
    ids((31, 32, 41, 42), "drag_shot", Fixed("6i"), ACK),
    ids((33, 43), "drag_sequence", ShotSequence(6), Acks()),
    Request(51, "load_level", Fixed("B"), ACK),
    Request(65, "level_score", NONE, Pack("i")),
)

SCIENCE_BIRDS = table(
    *SHARED,
    Request(1, "configure", Fixed("IB"), Pack("BBB")),
    Request(2, "set_speed", Fixed("I"), ACK),
    Request(14, "current_level", NONE, Pack("I")),
    Request(15, "level_count", NONE, Pack("I")),
    Request(23, "my_scores", NONE, Scores(counted=True)),
    ids((31, 32, 41, 42), "release_shot", Fixed("4i"), ACK),
    ids((33, 43), "release_sequence", ShotSequence(4), Acks()),
    Request(38, "record_shot", Fixed("5i"), GroundTruthBatch()),
    Request(51, "load_level", Fixed("I"), ACK),
    Request(53, "load_next_level", NONE, Pack("I")),
    Request(63, "ground_truth", NONE, GroundTruth(screenshot=True)),
    ids((62, 64), "ground_truth", NONE, GroundTruth(screenshot=False)),
    Request(65, "level_score", NONE, Pack("I")),
    Request(66, "novelty_likelihood", NoveltyReport(), ACK),
    Request(67, "novelty_description", Text(), ACK),
    Request(68, "ready_for_new_set", NONE, Pack("IIIIBBB")),
    Request(69, "novelty_info", NONE, Pack("i")),
)

#: Science Birds as its early Python client speaks it: 31/32/41/42 the 2014 drag (fx, fy, dx, dy,
#: t1, t2), 33/43 sequences of those, 38 the drag and ``every``, 66 the two likelihoods alone
#: (docs/protocol.md, section 4, "Drag shots").
SCIENCE_BIRDS_DRAG = table(
    *SCIENCE_BIRDS.values(),  # a later row of the same id replaces an earlier one
    *(AIBIRDS_2014[n] for n in (31, 32, 33, 41, 42, 43)),
    Request(38, "record_drag_shot", Fixed("7i"), GroundTruthBatch()),
    Request(66, "novelty_likelihood_pair", Fixed("ff"), ACK),
)


def mode_byte_follows(sock: socket.socket, wait: float = MODE_BYTE_WAIT) -> bool:
    """Whether a Science Birds mode byte (0 or 1) follows a connection's first configure within
    ``wait`` s, which fixes the dialect (docs/protocol.md, section 2). A 2014 client sends nothing
    more before the reply, so a byte there belongs to configure."""
    if not select.select([sock], [], [], wait)[0]:
        return False
    peek = sock.recv(1, socket.MSG_PEEK)
    return bool(peek) and peek[0] in (0, 1)


DRAG_EXTRA = 8  # bytes: the two ints a drag shot has beyond a release-point shot's body


def drag_ints_follow(sock: socket.socket) -> bool:
    """Whether :data:`DRAG_EXTRA` more bytes wait after a Science Birds shot's four-int body (five
    for 38): the shot is then a drag (docs/protocol.md, section 2). Every known client sends a
    request in one write and waits for its reply, so nothing else can be there."""
    end = time.monotonic() + MODE_BYTE_WAIT
    while (left := end - time.monotonic()) > 0 and select.select([sock], [], [], left)[0]:
        waiting = sock.recv(DRAG_EXTRA, socket.MSG_PEEK)
        if len(waiting) >= DRAG_EXTRA:
            return True
        if not waiting:
            return False  # the client has closed
        time.sleep(0.001)
    return False


AUTO = "auto"
#: The dialects by the name ``arena serve birds --dialect`` takes, with the name the log gives.
DIALECTS: dict[str, tuple[dict[int, Request], str]] = {
    "2014": (AIBIRDS_2014, "the 2014 AIBIRDS dialect"),
    "science-birds": (SCIENCE_BIRDS, "the Science Birds dialect"),
    "science-birds-drag": (SCIENCE_BIRDS_DRAG, "the Science Birds dialect with drag shots"),
}
#: The ids whose body tells release-point shots from drags (docs/protocol.md, section 2).
SHOTS = (31, 32, 38, 41, 42)


class DialectChoice:
    """A connection's dialect (docs/protocol.md, section 2): ``pinned`` by name, or :data:`AUTO`:
    2014 until the first configure; Science Birds if a mode byte follows it, or later, at the
    first request only Science Birds knows; its shots drags if the first one has six ints."""

    def __init__(self, pinned: str = AUTO):
        if pinned != AUTO and pinned not in DIALECTS:
            raise ValueError(f"no dialect {pinned!r}: {AUTO} or one of {', '.join(DIALECTS)}")
        self.name = "2014" if pinned == AUTO else pinned
        self.following = pinned == AUTO  # still learning from the client
        self.configured = False  # the first configure has been read

    @property
    def table(self) -> dict[int, Request]:
        return DIALECTS[self.name][0]

    @property
    def title(self) -> str:
        return DIALECTS[self.name][1]

    def configure(self, mode: int | None) -> None:
        """The first configure: with a mode byte the client speaks Science Birds."""
        if self.following and not self.configured and mode is not None:
            self.name = "science-birds"
        self.configured = True

    def follow(self, msg: int) -> bool:
        """Whether the 2014 connection turns Science Birds for ``msg``, an id only Science Birds knows."""
        if self.following and self.name == "2014" and msg in SCIENCE_BIRDS.keys() - AIBIRDS_2014.keys():
            self.name = "science-birds"
            return True
        return False

    def shot_layout(self, msg: int, sock: socket.socket) -> bool:
        """At the connection's first Science Birds shot (its four-int body read): whether it is a
        drag, which makes the connection's shots drags from then on."""
        if not (self.following and self.name == "science-birds" and msg in SHOTS):
            return False
        self.following = False
        if drag_ints_follow(sock):
            self.name = "science-birds-drag"
            return True
        return False


# -- the other game ------------------------------------------------------------------


@dataclass(frozen=True)
class OtherGame:
    """The other game's requests that a server does not define: the game's ``name`` and its
    ``requests``, id -> name. A client that sends one is of the wrong game (server/connection.py)."""

    name: str
    requests: Mapping[int, str]


#: On the Ms. Pac-Man server: the Angry Birds requests of any dialect that it does not define.
ANGRY_BIRDS_ONLY = OtherGame(
    "Angry Birds", {n: row.handler for n, row in (SCIENCE_BIRDS | AIBIRDS_2014).items() if n not in set(PacMsg)}
)
#: On the Angry Birds server: the Ms. Pac-Man requests no dialect defines (71, 72, 73).
PACMAN_ONLY = OtherGame(
    "Ms. Pac-Man", {m.value: m.name.lower() for m in PacMsg if m not in AIBIRDS_2014.keys() | SCIENCE_BIRDS.keys()}
)
