"""Versioned ``.npz`` files for the agents' learned state (AngryBER's basis and ensemble,
RL-PacMan's Q-table).

Every file carries a ``format`` name and an integer ``version``; :func:`read` checks both
and turns every way a file can be wrong (missing, not a zip, truncated, another kind of
file, a missing or misshapen entry) into a :class:`ModelFileError` that names the file
and what is wrong with it.
"""

from __future__ import annotations

import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np


class ModelFileError(ValueError):
    """A model file that cannot be read: says which file and what is wrong."""


def write(path: str | Path, fmt: str, version: int, arrays: dict[str, Any]) -> None:
    """Write ``arrays`` with the format name and version to ``path`` (compressed npz).

    The file is written exactly at ``path`` (numpy's habit of appending ``.npz`` is
    avoided by writing through an open file)."""
    with open(path, "wb") as f:
        np.savez_compressed(f, format=np.str_(fmt), version=np.int64(version), **arrays)


_READ: dict[tuple[Path, int, int, str, int], dict[str, np.ndarray]] = {}


def read(path: str | Path, fmt: str, version: int) -> dict[str, np.ndarray]:
    """Every entry of the ``fmt`` file ``path``, checked for format and version; each a copy of
    its own (the agent may learn on it) of what the file held when it was first read in this
    process with its size and modification time (a tournament makes an agent afresh each run)."""
    try:
        stat = Path(path).stat()
    except OSError:
        return _read(path, fmt, version)  # as a file that cannot be read
    key = (Path(path).resolve(), stat.st_mtime_ns, stat.st_size, fmt, version)
    entries = _READ.get(key)
    if entries is None:
        entries = _READ[key] = _read(path, fmt, version)
    return {name: value.copy() for name, value in entries.items()}


def _read(path: str | Path, fmt: str, version: int) -> dict[str, np.ndarray]:
    """:func:`read`, from the file."""
    try:
        data = np.load(path, allow_pickle=False)
    except FileNotFoundError:
        raise ModelFileError(f"{path}: no such file") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise ModelFileError(f"{path}: not a readable .npz file ({exc})") from None
    if not isinstance(data, np.lib.npyio.NpzFile):
        raise ModelFileError(f"{path}: a single .npy array, not an .npz model file")
    try:
        with data:
            entries = {key: data[key] for key in data.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, zlib.error, KeyError) as exc:
        raise ModelFileError(f"{path}: corrupt .npz file ({exc})") from None
    if "format" not in entries:
        raise ModelFileError(f"{path}: not an arena model file (no 'format' entry)")
    found = str(entries["format"])
    if found != fmt:
        raise ModelFileError(f"{path}: a {found!r} file, expected {fmt!r}")
    got = entries.get("version")
    if got is None or got.shape != () or int(got) != version:
        raise ModelFileError(f"{path}: unsupported {fmt} version {got!r} (this reader knows {version})")
    return entries


def entry(
    entries: dict[str, np.ndarray], name: str, shape: tuple[int, ...], path: str | Path, kind: str = "f"
) -> np.ndarray:
    """The entry ``name`` with exactly ``shape`` (-1 = any length), of dtype kind ``kind``
    ('f' float, 'i' integer, 'U' text) and, for numbers, finite."""
    if name not in entries:
        raise ModelFileError(f"{path}: missing entry {name!r}")
    value = entries[name]
    if value.ndim != len(shape) or any(s not in (-1, v) for s, v in zip(shape, value.shape)):
        raise ModelFileError(f"{path}: entry {name!r} has shape {value.shape}, expected {shape}")
    if value.dtype.kind != kind and not (kind == "f" and value.dtype.kind == "i"):
        raise ModelFileError(f"{path}: entry {name!r} has dtype {value.dtype}, expected kind {kind!r}")
    if kind in "fi" and not np.all(np.isfinite(value)):
        raise ModelFileError(f"{path}: entry {name!r} has non-finite values")
    return value
