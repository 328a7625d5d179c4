"""A tournament's folder: ``tournament.json`` (its settings) and ``results.jsonl`` (a line per
level played), kept so that a tournament killed at any moment resumes without losing a
finished run or duplicating a line (arena/tournament/run.py has the rules)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from arena.files import append_lines, keep_settings, resume_lines, rewrite_lines

if TYPE_CHECKING:
    from arena.tournament.config import TournamentConfig

SETTINGS, RESULTS = "tournament.json", "results.jsonl"


def open_results(config: TournamentConfig, out_dir: Path) -> list[dict]:
    """Make or resume ``out_dir``: the lines of its complete runs (a kill's partial lines dropped)."""
    inside = [
        pack for pack in config.packs for p in config.levels(pack) if p.resolve().is_relative_to(out_dir.resolve())
    ]
    if inside:
        raise ValueError(f"-o {out_dir}: the pack {inside[0]!r} is inside it; write the tournament elsewhere")
    settings = config.settings()
    path, stored = out_dir / RESULTS, out_dir / SETTINGS
    if path.exists() and not stored.exists():
        raise ValueError(f"{path} exists but {stored} does not: not a tournament folder of this version")
    keep_settings(stored, settings, "tournament", "its own settings")
    if not path.exists():
        return []
    lines = resume_lines(path)
    count: dict[tuple, int] = {}
    for line in lines:
        key = (line["bot"], line["pack"], line["run"])
        count[key] = count.get(key, 0) + 1
    keep = [line for line in lines if count[(line["bot"], line["pack"], line["run"])] == line["run_lines"]]
    if len(keep) != len(lines):  # a run cut short by a kill is played again from scratch
        rewrite_lines(path, keep)
    return keep


def append_run(out_dir: Path, lines: list[dict]) -> None:
    """A run's lines in one append, on disk before the next run is reported."""
    append_lines(out_dir / RESULTS, lines)
