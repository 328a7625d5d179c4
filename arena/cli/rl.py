"""arena rl experiment FIGURE: the thesis' RL figures (Chs. 2-5), one command each.

  arena rl experiment fig4.1 --scale smoke -o out
  arena rl experiment all --scale smoke --workers 2 -o out
  arena rl experiment fig4.2 --scale paper --runs 100 --workers 8 -o out
  arena rl experiment fig2.1 --scale paper --backend ray -o out

writes, per figure, out/<fig>.runs.jsonl (a line per finished unit: re-running the same
command resumes), out/<fig>.settings.json, out/<fig>.csv (mean, 95 % CI, 5-95 %
percentiles per panel, method and x), out/<fig>.png and out/<fig>.claims.txt (the
thesis' claims, held or not held, with the numbers, also printed). --scale smoke: about
a minute a figure; --scale paper: the thesis' size (hours). Seeded results are the same
for any --workers and either backend (docs/rl.md)."""

from __future__ import annotations

import argparse
from pathlib import Path

from arena.cli.options import add_chart_format, add_command, add_seed, add_subcommands, add_workers, positive
from arena.experiments import FIGURES, SCALES, run_figure
from arena.experiments.runner import records_path
from arena.files import read_lines
from arena.progress import Tally


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    rl = add_command(subparsers, "rl", "the RL library's experiments (arena rl experiment --help)", __doc__)
    sub = add_subcommands(rl, "rl_command", "RL_COMMAND")
    e = add_command(sub, "experiment", "reproduce one of the thesis' RL figures (or all), resumable", __doc__)
    e.add_argument("figure", choices=(*FIGURES, "all"), metavar="FIGURE", help=f"{', '.join(FIGURES)} or all")
    e.add_argument(
        "--runs", type=positive, help="independent runs (default: the scale's; paper: the thesis' 30 or 100)"
    )
    add_workers(e, "units")
    e.add_argument(
        "--scale", choices=SCALES, default="smoke", help="smoke: about a minute a figure; paper: the thesis'"
    )
    add_seed(e, "the experiment's seed; every unit's is drawn from it")
    e.add_argument("-o", "--out", required=True, metavar="DIR", help="the figures' folder (made, or resumed)")
    add_chart_format(e)
    e.set_defaults(run=run, kept=kept)


def run(args: argparse.Namespace) -> int:
    figures = FIGURES if args.figure == "all" else (args.figure,)
    failed = 0
    for figure in figures:
        print(f"{figure} ({args.scale}):", flush=True)
        with Tally(figure, "unit") as tell:
            done = run_figure(
                figure,
                args.out,
                scale=args.scale,
                runs=args.runs,
                workers=args.workers,
                backend=args.backend,
                address=args.ray_address,
                seed=args.seed,
                progress=tell,
                chart=f".{args.chart}",
            )
        for claim in done.claims:
            print("  " + claim.line())
        print(
            f"  {done.units} units ({done.done_now} now, {done.skipped} found done) in {done.seconds:.1f} s; "
            f"wrote {', '.join(str(p) for p in done.files)}",
            flush=True,
        )
        failed += sum(not c.held for c in done.claims)
    if len(figures) > 1:
        print(f"{len(figures)} figures done; {failed} claim(s) not held")
    return 0


def kept(args: argparse.Namespace) -> str:
    figures = FIGURES if args.figure == "all" else (args.figure,)
    records = [records_path(Path(args.out), figure) for figure in figures]
    units = {path: len(read_lines(path)) for path in records if path.exists()}
    if not any(units.values()):
        return f"no unit had finished; start again with: {args.line}"
    where = ", ".join(f"{n} in {path}" for path, n in units.items() if n)
    return f"kept {sum(units.values())} finished unit(s), their points: {where}; resume with: {args.line}"
