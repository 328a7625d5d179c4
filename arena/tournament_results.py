"""A tournament's folder: ``tournament.json`` (its settings) and ``results.jsonl`` (a line per
level played), kept so that a tournament killed at any moment resumes without losing a
finished run or duplicating a line (arena/tournament.py has the rules)."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from arena.tournament import TournamentConfig

SETTINGS, RESULTS = "tournament.json", "results.jsonl"


def open_results(config: TournamentConfig, out_dir: Path) -> list[dict]:
    """Make or resume ``out_dir``: the lines of its complete runs (a kill's partial lines dropped)."""
    inside = [pack for pack in config.packs for p in config.levels(pack)
              if p.resolve().is_relative_to(out_dir.resolve())]
    if inside:
        raise ValueError(f"-o {out_dir}: the pack {inside[0]!r} is inside it; write the tournament elsewhere")
    settings = config.settings()
    path, stored = out_dir / RESULTS, out_dir / SETTINGS
    if stored.exists():
        old = json.loads(stored.read_text(encoding="utf-8"))
        if old != settings:
            differ = sorted(k for k in settings.keys() | old.keys() if settings.get(k) != old.get(k))
            raise ValueError(f"{out_dir} holds a tournament with other settings ({', '.join(differ)} differ): "
                             "re-run it with its own settings or choose another -o DIR")
    elif path.exists():
        raise ValueError(f"{path} exists but {stored} does not: not a tournament folder of this version")
    else:
        out_dir.mkdir(parents=True, exist_ok=True)
        stored.write_text(json.dumps(settings, indent=1) + "\n", encoding="utf-8")
    if not path.exists():
        return []
    text = path.read_text(encoding="utf-8")
    lines = []
    for row in text.split("\n"):
        try:
            lines.append(json.loads(row))
        except json.JSONDecodeError:
            continue  # a torn last line
    count: dict[tuple, int] = {}
    for line in lines:
        key = (line["bot"], line["pack"], line["run"])
        count[key] = count.get(key, 0) + 1
    keep = [line for line in lines if count[(line["bot"], line["pack"], line["run"])] == line["run_lines"]]
    if len(keep) != len(lines) or (text and not text.endswith("\n")):
        tmp = path.with_suffix(".tmp")
        tmp.write_text("".join(json.dumps(line) + "\n" for line in keep), encoding="utf-8")
        os.replace(tmp, path)
    return keep


def append_run(out_dir: Path, lines: list[dict]) -> None:
    """A run's lines in one append, on disk before the next run is reported."""
    fd = os.open(out_dir / RESULTS, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, "".join(json.dumps(line) + "\n" for line in lines).encode())
        os.fsync(fd)
    finally:
        os.close(fd)
