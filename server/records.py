"""The header line every game record starts with (docs/tournaments-and-replays.md, section 6).

A record is JSON lines: this header, then one line per event. The header tells a record
from any other file (``"record": "arena"``), names its game and format, the arena that
wrote it, and its levels (Angry Birds level files, Ms. Pac-Man mazes), each by number with
its sha256 and where to find it: ``bundled`` (a name under the installed levels folder,
found wherever arena is installed) or ``path`` (relative to the record's own folder, so
that a record and its levels can move together), with ``file``, the absolute path the
server had, as a last hint. Later events name a level by its number.

>>> from arena.sim.birds import LEVELS
>>> entry = level_entry(1, LEVELS / "tutorial" / "01-first-shot.json", Path("/tmp"), LEVELS, ".json")
>>> entry["bundled"], len(entry["sha256"])
('tutorial/01-first-shot', 64)
>>> beside = LEVELS / "episode-1"  # a record written there, of a level outside its bundled folder
>>> level_entry(1, LEVELS / "tutorial" / "01-first-shot.json", beside, beside, ".json")["path"]
'../tutorial/01-first-shot.json'
"""

from __future__ import annotations

import hashlib
import os
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

FORMAT = 2  # 1: the records before the header (their first line a connect event)
RECORD = "arena"  # the header's "record" field


def arena_version() -> str:
    """The installed arena's version (``unknown`` when run from a tree that is not installed)."""
    try:
        return version("arena")
    except PackageNotFoundError:
        return "unknown"


def level_entry(number: int, path: Path, folder: Path, bundled: Path, suffix: str) -> dict:
    """A level's entry in the header of a record written to ``folder``: a file under the
    ``bundled`` folder with the bundled ``suffix`` by its name there, any other by its path
    relative to ``folder``; both with the absolute path and the sha256 of the file's bytes."""
    absolute = path.resolve()
    entry: dict = {"level": number, "sha256": hashlib.sha256(absolute.read_bytes()).hexdigest()}
    root = bundled.resolve()
    if absolute.is_relative_to(root) and absolute.suffix == suffix:
        entry["bundled"] = absolute.relative_to(root).with_suffix("").as_posix()
    else:
        entry["path"] = Path(os.path.relpath(absolute, folder.resolve())).as_posix()
    entry["file"] = str(absolute)
    return entry


def record_header(game: str, folder: Path, files: list[Path], bundled: Path, suffix: str, **fields) -> dict:
    """The header of a ``game`` record in ``folder`` over the level ``files`` (1-based, in
    order), with the game's own ``fields`` (Ms. Pac-Man: rules, ghosts)."""
    levels = [level_entry(k, Path(f), folder, bundled, suffix) for k, f in enumerate(files, 1)]
    return {"record": RECORD, "game": game, "format": FORMAT, "arena": arena_version(), "levels": levels, **fields}
