"""``arena rl experiment``: the thesis' RL figures (2.1, 3.2, 3.3, 4.1, 4.2, 5.2, 5.3), one command each.

Each figure is a module here (``fig2_1`` ... ``fig5_3``) with its protocol per scale
(``paper``: the thesis' numbers; ``smoke``: about a minute on one core), its work function
``run_unit(protocol, unit)``, its panels and its claim check (the thesis' words, held or not
held, with the numbers). ``runner`` does the seeded units on a backend and keeps the
resumable record; ``stats`` the mean, 95 % CI and 90 % band; ``chart`` the figure (PNG, SVG or PDF).
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from arena.charts import format_of, save
from arena.experiments.chart import panels_figure
from arena.experiments.runner import backend as make_backend
from arena.experiments.runner import run_units
from arena.experiments.stats import series, write_csv

FIGURES = ("fig2.1", "fig3.2", "fig3.3", "fig4.1", "fig4.2", "fig5.2", "fig5.3")
SCALES = ("smoke", "paper")


@dataclass(frozen=True)
class Claim:
    """One of the thesis' statements about a figure, checked on the results."""

    text: str  # the thesis' words
    held: bool
    numbers: str  # what was measured

    def line(self) -> str:
        return f"[{'held' if self.held else 'not held'}] {self.text}: {self.numbers}"


def module_name(figure: str) -> str:
    if figure not in FIGURES:
        raise ValueError(f"unknown figure {figure!r}: choose one of {', '.join(FIGURES)} or 'all'")
    return "arena.experiments." + figure.replace(".", "_")


def figure_module(figure: str):
    return importlib.import_module(module_name(figure))


def protocol(figure: str, scale: str, runs: int | None = None) -> Any:
    """The figure's protocol at ``scale``, with ``runs`` runs if given."""
    if scale not in SCALES:
        raise ValueError(f"--scale must be one of {', '.join(SCALES)}, got {scale!r}")
    if runs is not None and runs < 1:
        raise ValueError(f"--runs must be a positive number of runs, got {runs}")
    p = figure_module(figure).PROTOCOLS[scale]
    return p if runs is None else replace(p, runs=runs)


@dataclass
class FigureRun:
    figure: str
    claims: list[Claim]
    files: list[Path]
    units: int
    done_now: int
    skipped: int
    seconds: float


def run_figure(
    figure: str,
    out_dir: str | Path,
    *,
    scale: str = "smoke",
    runs: int | None = None,
    workers: int = 1,
    backend: str = "local",
    address: str | None = None,
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
    chart: str = ".png",
) -> FigureRun:
    """Do (or resume) ``figure``'s units in ``out_dir``; write DIR/<fig>.csv, the chart DIR/<fig>.png
    (``chart``: its suffix, .png, .svg or .pdf) and DIR/<fig>.claims.txt."""
    format_of(f"{figure}{chart}")  # a wrong suffix is refused before the work, not after it
    module = figure_module(figure)
    proto = protocol(figure, scale, runs)
    run = make_backend(backend, workers, address)
    out_dir = Path(out_dir)
    settings = {k: v for k, v in asdict(proto).items() if k != "runs"}
    settings["scale"] = scale
    t0 = time.perf_counter()
    outcome = run_units(module.__name__, figure, proto, module.units(proto, seed), out_dir, run, progress, settings)
    curves = series(outcome.results)
    files = [out_dir / f"{figure}.csv", out_dir / f"{figure}{chart}", out_dir / f"{figure}.claims.txt"]
    write_csv(files[0], figure, curves)
    save(
        panels_figure(
            module.panels(curves, proto),
            f"{module.TITLE} ({scale} scale, {proto.runs} runs; lines: mean, bars: 95% CI, bands: 5-95%)",
        ),
        files[1],
    )
    claims = module.claims(curves, outcome.results, proto)
    files[2].write_text("".join(c.line() + "\n" for c in claims), encoding="utf-8")
    return FigureRun(
        figure, claims, files, len(outcome.results), outcome.done_now, outcome.skipped, time.perf_counter() - t0
    )
