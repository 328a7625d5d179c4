"""A tournament's folder: ``tournament.json`` (its settings) and ``results.jsonl`` (a line per
level played), kept so that a tournament killed at any moment resumes without losing a
finished run or duplicating a line (arena/tournament/run.py has the rules)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import TYPE_CHECKING

from arena.files import append_lines, keep_settings, read_lines, resume_lines, rewrite_lines

if TYPE_CHECKING:
    from arena.tournament.config import TournamentConfig

SETTINGS, RESULTS = "tournament.json", "results.jsonl"


def open_results(config: TournamentConfig, out_dir: Path) -> list[dict]:
    """Make or resume ``out_dir``: the lines of its complete runs (a kill's partial lines dropped).
    A folder in which no run finished holds nothing its settings matter to: it takes the new
    ones (a pack's level fixed after a failure), its records of unfinished runs removed."""
    inside = [
        pack for pack in config.packs for p in config.levels(pack) if p.resolve().is_relative_to(out_dir.resolve())
    ]
    if inside:
        raise ValueError(f"-o {out_dir}: the pack {inside[0]!r} is inside it; write the tournament elsewhere")
    settings = config.settings()
    path, stored = out_dir / RESULTS, out_dir / SETTINGS
    if path.exists() and not stored.exists():
        raise ValueError(f"{path} exists but {stored} does not: not a tournament folder of this version")
    lines = resume_lines(path) if path.exists() else []
    keep = complete_runs(lines)
    if not keep and stored.exists() and json.loads(stored.read_text(encoding="utf-8")) != settings:
        stored.unlink()
        shutil.rmtree(out_dir / "records", ignore_errors=True)
    keep_settings(stored, settings, "tournament", "its own settings")
    if len(keep) != len(lines):  # a run cut short by a kill is played again from scratch
        rewrite_lines(path, keep)
    return keep


def complete_runs(lines: list[dict]) -> list[dict]:
    """The lines of the runs all of whose lines are there (a run's lines are appended together)."""
    count: dict[tuple, int] = {}
    for line in lines:
        key = (line["bot"], line["pack"], line["run"])
        count[key] = count.get(key, 0) + 1
    return [line for line in lines if count[(line["bot"], line["pack"], line["run"])] == line["run_lines"]]


def finished_lines(out_dir: Path) -> list[dict]:
    """The lines of the finished runs on disk in ``out_dir``, as a killed tournament left them."""
    path = out_dir / RESULTS
    return complete_runs(read_lines(path)) if path.exists() else []


def append_run(out_dir: Path, lines: list[dict]) -> None:
    """A run's lines in one append, on disk before the next run is reported."""
    append_lines(out_dir / RESULTS, lines)


def finished_runs(out_dir: Path, line: str) -> str:
    """What an interrupted tournament in ``out_dir`` has kept, and ``line``, the command that resumes it."""
    path = out_dir / RESULTS
    if not (out_dir / SETTINGS).exists():
        return "nothing was kept"
    runs = {(r["bot"], r["pack"], r["run"]) for r in finished_lines(out_dir)}
    if not runs:
        return f"no run had finished; start again with: {line}"
    return (
        f"kept {len(runs)} finished run(s) in {path} and their summary in {out_dir / 'summary.md'} and "
        f"summary.csv (a run cut short is played again); resume with: {line}"
    )
