"""Level files: any level file by its suffix (our JSON or Science Birds XML), the bundled
packs, and a file's fingerprint."""

from __future__ import annotations

import hashlib
from pathlib import Path

from arena.sim.birds.level import Level
from arena.sim.birds.level_json import load
from arena.sim.birds.science_birds import load_science_birds

# the ``levels`` package (level files as package data) is installed beside ``sim``; found by
# path, not by import, so a script named levels.py (benchmarks/levels.py) cannot shadow it
LEVELS = Path(__file__).resolve().parents[2] / "levels" / "birds"


def load_any(path: str | Path, strict: bool = False) -> Level:
    """Load a level file: our JSON, or Science Birds XML (by the ``.xml`` suffix).

    Our JSON is always checked strictly (no start overlaps); Science Birds XML is
    settled on import unless ``strict`` (see ``sim.birds.science_birds``)."""
    if Path(path).suffix.lower() == ".xml":
        return load_science_birds(path, strict)
    return load(path)


def level_sha256(path: str | Path) -> str:
    """The hex sha256 of a level file's bytes: what a game record keeps to tell, on replay,
    whether the file is still the one that was played."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def bundled_packs() -> list[str]:
    """Names of the level packs that ship with arena (``levels/birds/<pack>``)."""
    return sorted(p.name for p in LEVELS.iterdir() if p.is_dir())


def bundled_levels(pack: str) -> list[Path]:
    """The level files of a bundled pack, in play order."""
    return sorted((LEVELS / pack).glob("*.json"))


def load_bundled(pack: str, name: str) -> Level:
    """Load a bundled level by pack and file stem."""
    return load(LEVELS / pack / f"{name}.json")
