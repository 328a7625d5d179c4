"""Finding and writing the files the command line works on: levels, packs, PNGs."""

from __future__ import annotations

from pathlib import Path

from sim.birds import LEVELS, Level, bundled_packs, load_any

LEVEL_SUFFIXES = (".json", ".xml")


def level_path(ref: str) -> Path:
    """A level file from a path or a bundled ``PACK/NAME``."""
    path = Path(ref)
    if not path.exists() and not path.suffix and (LEVELS / f"{ref}.json").exists():
        return LEVELS / f"{ref}.json"
    return path


def level_paths(refs: list[str]) -> list[Path]:
    """Level files named by pack names, folders, files or ``PACK/NAME`` (in order, no duplicates)."""
    out: list[Path] = []
    for ref in refs:
        folder = Path(ref) if Path(ref).is_dir() else LEVELS / ref if (LEVELS / ref).is_dir() else None
        if folder is not None:
            found = sorted(p for p in folder.iterdir() if p.suffix.lower() in LEVEL_SUFFIXES and p.is_file())
            if not found:
                raise OSError(f"no level files in {ref!r}")
            out += found
        else:
            path = level_path(ref)
            if not path.exists():
                raise OSError(f"no such level, pack or folder: {ref!r} (bundled packs: {', '.join(bundled_packs())})")
            out.append(path)
    return list(dict.fromkeys(out))


def load_level(ref: str) -> Level:
    """A level from a file path (JSON or Science Birds XML) or a bundled ``PACK/NAME``."""
    return load_any(level_path(ref))


def write_png(path: str | Path, image) -> None:
    """Write an RGB image (numpy, H x W x 3) as PNG, creating the folder."""
    import cv2

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), cv2.cvtColor(image, cv2.COLOR_RGB2BGR)):
        raise OSError(f"cannot write {path}")
