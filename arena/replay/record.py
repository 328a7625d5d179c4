"""The one reader of game records, both games' (docs/tournaments-and-replays.md, sections 6-7).

A record is JSON lines: a header (server/records.py: ``"record": "arena"``, the game, the
format, the arena that wrote it, the levels with their sha256 and where to find them),
then one line per event. :func:`read_record` reads it whole and checks every event's
fields, so that what reads a record further (``arena.replay.verify``, ``.film``, the
tournament's scoring) meets no surprise. Anything else is refused with one
:class:`RecordError` naming ``FILE:LINE``: an empty file, a file that is not a record, a
record of another game than the one asked for, a record of an unknown format, a malformed
line or event.

A record that ends mid-game is read and marked :attr:`Record.truncated`: a cut last line
(a server killed mid-write; the line is dropped), or a Ms. Pac-Man game without its
``game`` event (a server killed while a client played). An Angry Birds record keeps every
shot whole in one event, so only a cut line truncates it.

Format 1, the records written before the header, start with a ``connect`` event that
names the level files (paths as the server had them, relative to the folder it ran in)
or the mazes; they are read all the same, their loads' sha256 standing in for the header's.

>>> import tempfile
>>> with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as f:
...     _ = f.write('[1, 2]\\n')
>>> try:
...     read_record(f.name)
... except RecordError as e:
...     print(str(e).split(": ", 1)[1])
not an arena record (its first line is a JSON list, not a record's header)
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field, replace
from pathlib import Path

from arena.errors import ArenaError
from arena.server.records import FORMAT, RECORD, arena_version
from arena.sim.birds import LEVELS
from arena.sim.pacman import MAZES


class RecordError(ArenaError):
    """A file that is not a record (or not a readable one); the message names ``FILE:LINE``."""


GAMES = {"birds": "Angry Birds", "pacman": "Ms. Pac-Man"}
BUNDLED = {"birds": (LEVELS, ".json"), "pacman": (MAZES, ".txt")}  # a bundled level's folder and suffix
NUMBER = (int, float)
HEADER_START = json.dumps({"record": RECORD})[:-1].encode()  # how server/records.py's header line begins
FORMAT_1_START = b'{"t": '  # and how a format-1 record's first line, its connect event, began
LOADS = ("load_level", "restart")
# every event of each game, with the fields that must be there and their types
EVENTS: dict[str, dict[str, dict[str, type | tuple[type, ...]]]] = {
    "birds": {
        "connect": {},
        "configure": {},
        "load_level": {"level": int, "seed": int},
        "restart": {"level": int, "seed": int},
        "shot": {"accepted": bool},
        "score": {"level": int, "score": int},
        "unknown_id": {},
        "novelty_likelihood": {},
        "novelty_description": {},
        "disconnect": {},
    },
    "pacman": {
        "connect": {},
        "configure": {},
        "new_game": {"seed": int, "start_maze": int},
        "ticks": {"ticks": list},
        "game": {"ticks": int, "score": int},
        "unknown_id": {},
        "disconnect": {},
    },
}
ACCEPTED_SHOT: dict[str, type | tuple[type, ...]] = {n: int for n in ("fx", "fy", "dx", "dy", "t1", "t2", "score")} | {
    "outcome": str,
    "sim_seconds": NUMBER,
}


@dataclass(frozen=True)
class RecordedLevel:
    """A level (an Angry Birds level file, a Ms. Pac-Man maze) as a record names it."""

    number: int  # 1-based, as the events name it
    sha256: str | None  # of the file's bytes (None: a format-1 record that never loaded it)
    bundled: str | None = None  # PACK/NAME under the installed levels folder
    path: str | None = None  # format 2: relative to the record's folder; format 1: as the server had it
    file: str | None = None  # the absolute path the server had (a hint)
    text: str | None = None  # a maze's text

    @property
    def name(self) -> str:
        return self.bundled or self.path or self.file or f"level {self.number}"


@dataclass(frozen=True)
class Truncation:
    """Where and how a record ends mid-game."""

    line: int
    why: str


@dataclass
class Record:
    """A record read whole: its game, format and levels, and its events with their line numbers."""

    path: Path
    game: str  # "birds" or "pacman"
    format: int
    arena: str | None  # the version of arena that wrote it (None: format 1)
    header: dict  # the header line (format 1: the connect event)
    levels: list[RecordedLevel]
    events: list[dict] = field(default_factory=list)
    lines: list[int] = field(default_factory=list)  # each event's line in the file
    truncated: Truncation | None = None

    @property
    def unhashed(self) -> list[int]:
        """The levels loaded whose sha256 the record lacks (a format-1 record from before loads kept it)."""
        loaded = {e["level"] for e in self.events if e["event"] in LOADS}
        return sorted(n for n in loaded if self.levels[n - 1].sha256 is None)

    def notes(self) -> list[str]:
        """What a replay of this record should say before it starts."""
        out = []
        if self.format == 1:
            out.append(
                f"note: {self.path} is a record of format 1 (before records had a header line): its level files "
                f"are the paths the server had, read from the current folder"
            )
        if self.unhashed:
            out.append(
                f"note: {self.path} keeps no sha256 of level(s) {', '.join(map(str, self.unhashed))} (a record from "
                f"before the server kept them): replayed without checking that their files are unchanged"
            )
        return out

    def level_file(self, number: int) -> Path:
        """The file of level ``number``: bundled, else its path from the record's folder (format 1:
        from the current folder), else the absolute path the server had."""
        level = self.levels[number - 1]
        root, suffix = BUNDLED[self.game]
        candidates = [root / f"{level.bundled}{suffix}"] if level.bundled else []
        if level.path:
            candidates.append(
                Path(os.path.normpath(self.path.parent / level.path)) if self.format > 1 else Path(level.path)
            )
        if level.file:
            candidates.append(Path(level.file))
        for candidate in candidates:
            if candidate.is_file():
                return candidate
        raise RecordError(
            f"{self.path}:1: the file of level {number} is not found: "
            f"{' nor '.join(map(str, candidates)) or 'the record names none'}"
        )


def read_record(path: str | Path, game: str | None = None) -> Record:
    """The record in ``path``, of ``game`` (``birds``, ``pacman``; None: either). A
    :class:`RecordError` naming the file and the line for anything that is not one."""
    path = Path(path)
    data = path.read_bytes()
    if not data:
        raise RecordError(f"{path}:1: an empty file, not a record")
    *whole, tail = data.split(b"\n")  # tail: after the last newline, empty unless the last line is cut
    rows: list[object] = list(whole)
    cut = None
    if tail:
        try:
            rows.append(_json(tail))  # a whole last line, only its newline missing
        except ValueError:
            if rows:
                cut = len(rows) + 1
            elif tail.startswith(HEADER_START) or tail.startswith(FORMAT_1_START) and b'"connect"' in tail[:48]:
                line = "header" if tail.startswith(HEADER_START) else "connect"
                raise RecordError(
                    f"{path}:1: the record ends in its {line} line (a cut line): nothing to replay"
                ) from None
            else:
                rows.append(tail)  # one line and no record: refused below, saying what it is
    first = _line(path, 1, rows[0], first=True)
    record = _header(path, first, game)
    events = [(k, _line(path, k, row)) for k, row in enumerate(rows[1:], 2)]
    if record.format == 1:
        events.insert(0, (1, first))
        _format_1_hashes(record, [e for _, e in events])
    _check_events(record, events)
    if cut is not None:
        record.truncated = Truncation(cut, "a cut line")
    return record


def _json(row: bytes) -> object:
    """A line's JSON value; ValueError (with what is wrong) if it is none."""
    try:
        text = row.decode("utf-8")
    except UnicodeDecodeError:
        raise ValueError("not UTF-8 text") from None
    try:
        return json.loads(text)
    except (ValueError, RecursionError):
        raise ValueError("not JSON") from None


def _line(path: Path, number: int, row: object, first: bool = False) -> dict:
    """A line of the record as a JSON object, or a RecordError naming it."""
    try:
        value = _json(row) if isinstance(row, bytes) else row
    except ValueError as e:
        if first:
            raise RecordError(f"{path}:1: not an arena record ({e})") from None
        raise RecordError(f"{path}:{number}: not a line of a record ({e})") from None
    if not isinstance(value, dict):
        kind = "list" if isinstance(value, list) else "string" if isinstance(value, str) else "value"
        if first:
            raise RecordError(f"{path}:1: not an arena record (its first line is a JSON {kind}, not a record's header)")
        raise RecordError(f"{path}:{number}: not an event (a JSON {kind})")
    return value


def _header(path: Path, first: dict, game: str | None) -> Record:
    """The record its first line announces: a header, or (format 1) a connect event."""
    if "record" in first:
        if first["record"] != RECORD or not isinstance(first.get("format"), int):
            raise RecordError(f"{path}:1: not an arena record (a header of another kind)")
        if first["format"] != FORMAT:
            raise RecordError(
                f"{path}:1: a record of format {first['format']}, which this arena ({arena_version()}) does not "
                f"read (it reads formats 1 and {FORMAT})"
            )
        record = Record(path, game_of(path, first.get("game"), game), FORMAT, str(first.get("arena")), first, [])
        record.levels = _levels(path, record.game, first)
        return record
    if first.get("event") != "connect":
        raise RecordError(f"{path}:1: not an arena record (its first line is neither a record's header nor an event)")
    kind = "pacman" if "mazes" in first else "birds" if "levels" in first else None
    if kind is None:
        raise RecordError(f"{path}:1: not an arena record (a connect event naming no levels or mazes, and no header)")
    record = Record(path, game_of(path, kind, game), 1, None, first, [])
    names = first["mazes" if kind == "pacman" else "levels"]
    if not _strings(names):
        raise RecordError(f"{path}:1: a malformed connect event (its level files are not a list of names)")
    texts = (first.get("maze_texts") if kind == "pacman" else None) or [None] * len(names)
    if not (isinstance(texts, list) and len(texts) == len(names)):
        raise RecordError(f"{path}:1: a malformed connect event (not a text for every maze)")
    if not all(t is None or isinstance(t, str) for t in texts):
        raise RecordError(f"{path}:1: a malformed connect event (a maze's text is not a string)")
    if kind == "pacman" and not (isinstance(first.get("rules"), str) and isinstance(first.get("ghosts"), str)):
        raise RecordError(f"{path}:1: a malformed connect event (no rules or ghosts)")
    record.levels = [RecordedLevel(k, None, path=n, text=t) for k, (n, t) in enumerate(zip(names, texts), 1)]
    return record


def game_of(path: Path, kind: object, asked: str | None) -> str:
    """``kind``, a game of arena records, if it is the game ``asked`` for (None: either); else a RecordError."""
    if not isinstance(kind, str) or kind not in GAMES:
        raise RecordError(f"{path}:1: a record of an unknown game {kind!r} (arena records {', '.join(GAMES)})")
    if asked is not None and kind != asked:
        raise RecordError(f"{path}:1: a record of {GAMES[kind]}, not of {GAMES[asked]}")
    return kind


def _strings(values: object) -> bool:
    return isinstance(values, list) and bool(values) and all(isinstance(v, str) for v in values)


def _levels(path: Path, game: str, header: dict) -> list[RecordedLevel]:
    """The levels of a format-2 header."""

    def bad(what: str) -> RecordError:
        return RecordError(f"{path}:1: a malformed record header ({what})")

    entries = header.get("levels")
    if not isinstance(entries, list) or not entries:
        raise bad("no list of levels")
    if game == "pacman" and not (isinstance(header.get("rules"), str) and isinstance(header.get("ghosts"), str)):
        raise bad("no rules or ghosts")
    out = []
    for k, entry in enumerate(entries, 1):
        if not isinstance(entry, dict) or entry.get("level") != k or not isinstance(entry.get("sha256"), str):
            raise bad(f"level {k} has no number or sha256")
        where = {n: entry.get(n) for n in ("bundled", "path", "file", "text")}
        if not all(v is None or isinstance(v, str) for v in where.values()) or not (where["bundled"] or where["path"]):
            raise bad(f"level {k} says neither where it is bundled nor its path")
        if game == "pacman" and where["text"] is None:
            raise bad(f"maze {k} has no text")
        out.append(RecordedLevel(k, entry["sha256"], **where))
    return out


def _format_1_hashes(record: Record, events: list[dict]) -> None:
    """A format-1 record's level sha256, from the first load of each level that kept one."""
    for e in events:
        n, sha = e.get("level"), e.get("sha256")
        if e.get("event") not in LOADS or not isinstance(n, int) or not isinstance(sha, str):
            continue
        if 1 <= n <= len(record.levels) and record.levels[n - 1].sha256 is None:
            record.levels[n - 1] = replace(record.levels[n - 1], sha256=sha)


def _check_events(record: Record, events: list[tuple[int, dict]]) -> None:
    """Every event named, timed and with its fields; levels by number; Ms. Pac-Man's games in order."""
    path, game, known = record.path, record.game, EVENTS[record.game]
    loaded, open_game, games = False, None, 0
    for number, e in events:
        kind = e.get("event")
        where = f"{path}:{number}"
        if not isinstance(kind, str) or not isinstance(e.get("t"), NUMBER):
            raise RecordError(f"{where}: not an event (no 'event' name or no time 't')")
        if kind not in known:
            raise RecordError(f"{where}: a {kind!r} event, which {GAMES[game]} records do not have")
        fields = known[kind] | (ACCEPTED_SHOT if kind == "shot" and e.get("accepted") is True else {})
        for name, types in fields.items():
            if not isinstance(e.get(name), types):
                raise RecordError(f"{where}: a malformed {kind} event ({name!r} missing or of another type)")
        level = e.get("level" if game == "birds" else "start_maze")
        if kind in (*LOADS, "new_game") and not (isinstance(level, int) and 1 <= level <= len(record.levels)):
            raise RecordError(f"{where}: a {kind} of level {level}; the record has 1..{len(record.levels)}")
        if kind in LOADS:
            if not isinstance(e.get("shot_noise", 0.0), NUMBER):
                raise RecordError(f"{where}: a malformed {kind} event ('shot_noise' of another type)")
            loaded = True
        elif kind == "shot" and e["accepted"] and not loaded:
            raise RecordError(f"{where}: a shot before any level was loaded")
        elif kind == "new_game":
            if open_game is not None:
                raise RecordError(f"{where}: a new_game before the end of game {games}")
            open_game, games = number, games + 1
        elif kind in ("ticks", "game"):
            if open_game is None:
                raise RecordError(f"{where}: a {kind} event outside any game (no new_game before it)")
            if kind == "game":
                open_game = None
            elif not all(isinstance(t, list) and len(t) == 5 and all(_int(x) for x in t) for t in e["ticks"]):
                raise RecordError(f"{where}: a malformed ticks event (a tick is [tick, move, score, lives, events])")
        record.events.append(e)
        record.lines.append(number)
    if open_game is not None:
        last = record.lines[-1] if record.lines else 1
        record.truncated = Truncation(last, f"game {games} has no end")


def _int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)
