"""The experiment runner: seeded units of work, three backends, a resumable JSON-lines record.

A *unit* is one seeded piece of an experiment: one (panel, method, setting, run), e.g.
(pendulum, LSPI, k = 100 rollouts, run 7). Its result is a list of (x, y) points and a few
extra numbers (a dictionary size, a cluster count). Seeds come from numpy's SeedSequence:

- ``data_seed`` of (figure, panel, setting, run): the environment and the data, the same
  for every method of a run, so methods are compared on the same rollouts (the thesis:
  "all methods have the same data");
- ``agent_seed`` of (figure, panel, method, setting, run): the method's own randomness.

A result therefore depends on nothing but its unit: not on the worker count, the order the
units are done in, or the backend (this process, forked local processes, Ray tasks).

Every finished unit is appended to ``DIR/<fig>.runs.jsonl`` at once (one line, written and
synced before the next one is reported); the settings go to ``DIR/<fig>.settings.json``.
Re-running skips the finished units; a torn last line (a kill mid-write) is dropped.
"""

from __future__ import annotations

import importlib
import json
import time
import zlib
from collections.abc import Callable, Iterable, Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from arena.files import append_lines, keep_settings, resume_lines
from arena.jobs import check_pool, run_jobs


@dataclass(frozen=True)
class Unit:
    """One (panel, method, setting, run) of figure ``figure``; ``setting`` is "" when a run is one curve."""

    figure: str
    panel: str
    method: str
    setting: str
    run: int
    seed: int = 0  # the experiment's seed (--seed)

    @property
    def key(self) -> tuple[str, str, str, int]:
        return self.panel, self.method, self.setting, self.run

    @property
    def data_seed(self) -> int:
        """The environment's and the data's seed: the same for every method of a run."""
        return _seed(self.seed, self.figure, self.panel, self.setting, self.run)

    @property
    def agent_seed(self) -> int:
        """The method's own seed."""
        return _seed(self.seed, self.figure, self.panel, self.method, self.setting, self.run)


def _seed(seed: int, *words: str | int) -> int:
    entropy = [seed] + [w if isinstance(w, int) else zlib.crc32(w.encode()) for w in words]
    return int(np.random.SeedSequence(entropy).generate_state(1)[0])


@dataclass
class Result:
    """A unit's outcome: ``points`` [(x, y), ...] and ``extra`` numbers, and its wall time."""

    unit: Unit
    points: list[tuple[float, float]]
    extra: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0

    def line(self) -> dict:
        u = self.unit
        return {
            "panel": u.panel,
            "method": u.method,
            "setting": u.setting,
            "run": u.run,
            "points": [[float(x), float(y)] for x, y in self.points],
            "extra": self.extra,
            "seconds": round(self.seconds, 3),
        }

    @classmethod
    def from_line(cls, figure: str, seed: int, line: dict) -> Result:
        unit = Unit(figure, line["panel"], line["method"], line["setting"], int(line["run"]), seed)
        return cls(unit, [(x, y) for x, y in line["points"]], line.get("extra", {}), line.get("seconds", 0.0))


# A figure's work function: (protocol, unit) -> (points, extra)
Work = Callable[[Any, Unit], tuple[list[tuple[float, float]], dict]]


@dataclass(frozen=True)
class Task:
    """What a worker gets: the figure's module name (imported there), its protocol and the unit."""

    module: str
    protocol: Any
    unit: Unit


def do_task(task: Task) -> Result:
    """Run one unit (in this process, a forked one or a Ray task): import its figure, time it."""
    work: Work = importlib.import_module(task.module).run_unit
    t0 = time.perf_counter()
    points, extra = work(task.protocol, task.unit)
    return Result(task.unit, points, extra, time.perf_counter() - t0)


def backend(name: str, workers: int, address: str | None = None) -> Callable[[list[Task]], Iterator[Result]]:
    """The units' results as they complete, on a worker pool of :mod:`arena.jobs`: ``local``
    (this process or forked processes) or ``ray``."""
    check_pool(workers, name, address)
    return lambda todo: run_jobs(todo, do_task, workers, name, address)


def records_path(out_dir: Path, figure: str) -> Path:
    return out_dir / f"{figure}.runs.jsonl"


def open_records(out_dir: Path, figure: str, settings: dict) -> list[dict]:
    """Make or resume the figure's record in ``out_dir``: the lines of its finished units.

    ``settings`` (the protocol, without the run count) must equal those stored by an
    earlier invocation; a torn last line is dropped and the file rewritten without it."""
    path = records_path(out_dir, figure)
    settings = json.loads(json.dumps(settings))  # tuples as lists, as they come back from the file
    keep_settings(out_dir / f"{figure}.settings.json", settings, f"{figure} experiment", "its own --scale/--seed")
    if not path.exists():
        return []
    return resume_lines(path)


@dataclass
class Outcome:
    """Every result of a figure (resumed and new) and how many units were done now."""

    results: list[Result]
    done_now: int
    skipped: int


def run_units(
    module: str,
    figure: str,
    protocol: Any,
    units: Iterable[Unit],
    out_dir: Path,
    run: Callable[[list[Task]], Iterator[Result]],
    progress: Callable[[int, int], None] | None = None,
    settings: dict | None = None,
) -> Outcome:
    """Do every unit not yet in ``out_dir``'s record, appending each result as it completes."""
    units = list(units)
    seed = units[0].seed if units else 0
    settings = dict(settings if settings is not None else asdict(protocol), seed=seed)
    lines = open_records(out_dir, figure, settings)
    wanted = {u.key for u in units}
    old = {}
    for line in lines:
        r = Result.from_line(figure, seed, line)
        if r.unit.key in wanted:
            old[r.unit.key] = r
    todo = [Task(module, protocol, u) for u in units if u.key not in old]
    tell = progress or (lambda k, n: None)
    tell(len(old), len(units))
    new: list[Result] = []
    path = records_path(out_dir, figure)
    for result in run(todo):
        append_lines(path, [result.line()])
        new.append(result)
        tell(len(old) + len(new), len(units))
    order = {u.key: i for i, u in enumerate(units)}
    results = sorted([*old.values(), *new], key=lambda r: order[r.unit.key])
    return Outcome(results, len(new), len(old))
