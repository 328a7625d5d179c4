"""arena levels: list, show, validate, verify, generate and export Angry Birds levels.

    arena levels list [PACK...]                     the bundled packs and their levels
    arena levels show LEVEL [-o PNG]                a summary and the first screenshot
    arena levels validate PATH... [--strict] [--rest]  exit status 1 on a bad file
    arena levels verify PACK_OR_LEVEL... [--calibrate] [--replay]
    arena levels generate --seed N --difficulty 1..5 [--count K] -o DIR
    arena levels export LEVEL... --format science-birds -o OUT

LEVEL is a level file (our JSON or Science Birds XML) or a bundled ``PACK/NAME``;
PACK is a bundled pack name or a folder. ``verify`` searches a winning shot sequence
for every level with :func:`arena.birds.solver.solve`, records it in
``solutions/<level>.json`` next to the level (unless ``--no-record``; a recorded
solution that replays to a better win is kept) and with ``--calibrate`` rewrites the
stars of JSON levels from the best score (:func:`arena.birds.solver.calibrated_stars`);
``--replay`` only replays the recorded solutions. Levels run in parallel processes
(``--workers``, default: all cores): one level per process for packs, the candidate
shots of one level otherwise.

``validate`` also names every pig outside the full-speed envelope of the 2014 planner
(:mod:`sim.birds.reach`) with its numbers: an error for bundled and generated levels,
a warning for imported ones (Science Birds XML, JSON outside the bundled packs).
Science Birds XML is checked as it loads for play: sunk bodies lifted, the level
settled (:mod:`sim.birds.settle`); ``--strict`` takes it exactly as written and
fails on any start overlap, as our own JSON always does (our packs and the
generator's levels must pass it).
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

from arena.birds.levels import (
    generate_one,
    generated_path,
    reach_is_required,
    read_solution,
    replay_check,
    summary,
    verify,
    workers_default,
    write_solution,
)
from arena.birds.solver import Budget, Outcome, Solution, calibrated_stars, replay
from arena.cli.options import add_command, add_seed, add_subcommands
from arena.files import level_path, level_paths, write_png
from arena.jobs import run_jobs
from arena.progress import progress, say
from arena.sim.birds import WON, LevelError, World, bundled_packs, load_any, save
from arena.sim.birds.generator import rest_problem
from arena.sim.birds.reach import unreachable_pigs
from arena.sim.birds.render import screenshot
from arena.sim.birds.science_birds import round_trip_problems, to_science_birds


def cmd_list(args: argparse.Namespace) -> int:
    packs = args.packs or bundled_packs()
    print(f"{'level':<34} {'name':<22} {'birds':<28} {'pigs':>4} {'blocks':>6} {'tnt':>3} {'stars':<20} solution")
    for pack in packs:
        for path in level_paths([pack]):
            level = load_any(path)
            sol = read_solution(path)
            ref = f"{pack}/{path.stem}" if not Path(pack).is_dir() else str(path)
            solved = f"{sol.outcome} {sol.score} in {len(sol.shots)}" if sol else "-"
            print(
                f"{ref:<34} {level.name[:22]:<22} {' '.join(level.birds):<28} {len(level.pigs):>4} "
                f"{len(level.blocks):>6} {len(level.tnt):>3} {'/'.join(map(str, level.stars)):<20} {solved}"
            )
    return 0


def cmd_show(args: argparse.Namespace) -> int:
    path = level_path(args.level)
    level = load_any(path)
    s = summary(level)
    w = level.world
    print(f"{s['name']}  ({path})")
    print(
        f"  world {w.width} x {w.height}, ground at {w.ground}, sling at ({level.sling.x}, {level.sling.y}), "
        f"{s['physics']} physics"
    )
    print(f"  birds  {', '.join(s['birds'])}")
    print(f"  pigs   {len(level.pigs)}: " + ", ".join(f"{n} {k}" for k, n in s["pigs"].items()))
    print(
        f"  blocks {len(level.blocks)}: "
        + ", ".join(f"{n} {k}" for k, n in s["blocks"].items())
        + "  ("
        + ", ".join(f"{n} {k}" for k, n in sorted(s["shapes"].items()))
        + ")"
    )
    print(
        f"  tnt {s['tnt']}, hills {s['hills']}, platforms {s['platforms']}, stars {' / '.join(map(str, level.stars))}"
    )
    sol = read_solution(path)
    if sol:
        print(f"  solution: {sol.outcome} with {len(sol.shots)} shot(s), score {sol.score}")
    out = Path(args.output or f"{path.stem}.png")
    write_png(out, screenshot(World(level)))
    print(f"  wrote {out}")
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    bad = 0
    for path in level_paths(args.paths):
        try:
            level = load_any(path, strict=args.strict)
        except LevelError as e:
            bad += 1
            print(f"FAIL {e}", file=sys.stderr)
            continue
        required = reach_is_required(path, level)
        out_of_reach = unreachable_pigs(level)
        for reach in out_of_reach:
            print(f"{'FAIL' if required else 'warn'} {path} ({level.name}): {reach.describe()}", file=sys.stderr)
        problem = rest_problem(level) if args.rest else None
        if problem:
            print(f"FAIL {path}: at rest: {problem}", file=sys.stderr)
        if problem or (required and out_of_reach):
            bad += 1
        else:
            print(f"ok   {path}")
    return 1 if bad else 0


def cmd_verify(args: argparse.Namespace) -> int:
    paths = level_paths(args.levels)
    failed = []
    if args.replay:
        with progress(len(paths), "replay", "level") as bar:
            for path in paths:
                ok, text = replay_check(path)
                say(f"{'ok  ' if ok else 'FAIL'} {path.parent.name}/{path.stem}: {text}")
                failed += [] if ok else [path]
                bar.update()
        print(f"\n{len(paths) - len(failed)}/{len(paths)} recorded solutions replay to a win")
        return 1 if failed else 0
    budget = Budget(beams=tuple(args.beams), max_shots=args.budget)
    workers = workers_default(args.workers)
    start = time.perf_counter()
    print(f"{'level':<28} {'result':>6} {'score':>7} {'shots':>5} {'birds':>5} {'tried':>6} {'time':>7}  stars")
    with progress(len(paths), "verify", "level") as bar:
        for path, sol in verify(paths, args.seed, budget, workers):
            failed += _verified(args, path, sol)
            bar.update()
    print(
        f"\n{len(paths) - len(failed)}/{len(paths)} levels won, {time.perf_counter() - start:.1f} s wall "
        f"on {workers} process(es)"
    )
    for path in failed:
        print(f"cannot win {path}", file=sys.stderr)
    return 1 if failed else 0


def _verified(args: argparse.Namespace, path: Path, sol: Solution) -> list[Path]:
    """Keep the better of the new and the recorded solution, record it, calibrate the stars
    and print the level's line; the level in a list if it was not won."""
    level = load_any(path)
    stars = level.stars
    old = read_solution(path)
    if old is not None and old.score > sol.score and replay(level, old) == Outcome(old.score, 0, WON):
        sol = replace(old, evaluations=sol.evaluations, wall=sol.wall)  # keep the better recorded one
    if sol.won and args.calibrate:
        stars = calibrated_stars(len(level.pigs), sol.score)
        if path.suffix == ".json":
            save(replace(level, stars=stars), path)
    if sol.won and args.record:
        write_solution(path, sol)
    say(
        f"{path.parent.name + '/' + path.stem:<28} {'WON' if sol.won else 'LOST':>6} {sol.score:>7} "
        f"{len(sol.shots):>5} {len(level.birds):>5} {sol.evaluations:>6} {sol.wall:>6.1f}s  "
        f"{'/'.join(map(str, stars))}"
    )
    return [] if sol.won else [path]


def cmd_generate(args: argparse.Namespace) -> int:
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    seeds = [args.seed + k for k in range(args.count)]
    budget = Budget(max_shots=args.budget)
    workers = min(workers_default(args.workers), len(seeds))
    start = time.perf_counter()
    jobs = [(seed, args.difficulty, budget, out) for seed in seeds]
    with progress(len(seeds), "generate", "level") as bar:
        for path, level, sol, attempts in run_jobs(jobs, generate_one, workers, ordered=True):
            say(
                f"{path}  {level.name}: {len(level.pigs)} pigs, {len(level.blocks)} blocks, birds "
                f"{' '.join(level.birds)}; won in {len(sol.shots)} shot(s), {sol.score}; "
                f"{attempts} attempt(s)"
            )
            bar.update()
    print(f"{len(seeds)} level(s) in {out}/ in {time.perf_counter() - start:.1f} s")
    return 0


def kept_verify(args: argparse.Namespace) -> str:
    if args.replay or not args.record:
        return "nothing was kept"
    return f"the solutions of the levels printed are recorded in solutions/ beside them; verify again with: {args.line}"


def kept_generate(args: argparse.Namespace) -> str:
    paths = [generated_path(Path(args.output), args.difficulty, args.seed + k) for k in range(args.count)]
    return (
        f"kept {sum(p.exists() for p in paths)} of {args.count} level(s) in {args.output}/ with their solutions; "
        f"the same seeds make the same levels again: {args.line}"
    )


def cmd_export(args: argparse.Namespace) -> int:
    paths = level_paths(args.levels)
    out = Path(args.output)
    suffix = ".xml" if args.format == "science-birds" else ".json"
    single = len(paths) == 1 and out.suffix.lower() == suffix
    if not single:
        out.mkdir(parents=True, exist_ok=True)
    for path in paths:
        level = load_any(path)
        target = out if single else out / f"{path.stem}{suffix}"
        if args.format == "science-birds":
            for problem in round_trip_problems(level):
                print(f"warning: {path}: {problem}", file=sys.stderr)
            target.write_text(to_science_birds(level), encoding="utf-8")
        else:
            save(level, target)
        print(f"wrote {target}")
    return 0


def _beams(text: str) -> list[int]:
    return [int(v) for v in text.split(",")]


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    levels = add_command(subparsers, "levels", "list, show, validate, verify, generate and export levels", __doc__)
    sub = add_subcommands(levels, "levels_command", "LEVELS_COMMAND")

    p = add_command(sub, "list", "the bundled packs (or these packs / folders) and their levels")
    p.add_argument(
        "packs", nargs="*", metavar="PACK", help="bundled pack names or level folders (default: every bundled pack)"
    )
    p.set_defaults(run=cmd_list)

    p = add_command(sub, "show", "a level's summary and its first screenshot as PNG")
    p.add_argument("level", help="level file or PACK/NAME")
    p.add_argument("-o", "--output", help="PNG file to write (default: <level>.png)")
    p.set_defaults(run=cmd_show)

    p = add_command(sub, "validate", "check level files and every pig's reach; exit status 1 if any is bad")
    p.add_argument("paths", nargs="+", metavar="PATH", help="level files, folders or bundled packs")
    p.add_argument(
        "--strict",
        action="store_true",
        help="take Science Birds XML exactly as written: any start overlap fails (no settling)",
    )
    p.add_argument("--rest", action="store_true", help="also check every level stays at rest for 10 s")
    p.set_defaults(run=cmd_validate)

    p = add_command(sub, "verify", "find (or replay) a winning shot sequence for every level")
    p.add_argument("levels", nargs="+", metavar="PACK_OR_LEVEL", help="bundled packs, folders or level files")
    p.add_argument("--workers", type=int, help="processes (default: all cores)")
    p.add_argument("--budget", type=int, default=Budget().max_shots, help="candidate shots per level")
    p.add_argument("--beams", type=_beams, default=list(Budget().beams), help="beam width of each pass, e.g. 1,3,6")
    add_seed(p, "the solver's seed")
    p.add_argument("--no-record", dest="record", action="store_false", help="do not write solutions/<level>.json")
    p.add_argument("--calibrate", action="store_true", help="rewrite the stars from the solver's best score")
    p.add_argument("--replay", action="store_true", help="only replay the recorded solutions")
    p.set_defaults(run=cmd_verify, kept=kept_verify)

    p = add_command(sub, "generate", "procedural levels, each checked valid, at rest and winnable")
    p.add_argument("--seed", type=int, required=True, help="the first level's seed (the same seed, the same level)")
    p.add_argument(
        "--difficulty",
        type=int,
        required=True,
        choices=range(1, 6),
        metavar="1..5",
        help="how hard the level is, 1 (easiest) to 5",
    )
    p.add_argument("--count", type=int, default=1, help="levels for seeds N, N+1, ... (default 1)")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="the folder for the levels and their solutions")
    p.add_argument("--workers", type=int, help="processes (default: all cores)")
    p.add_argument("--budget", type=int, default=Budget().max_shots, help="candidate shots per level")
    p.set_defaults(run=cmd_generate, kept=kept_generate)

    p = add_command(sub, "export", "write levels as Science Birds XML (or our JSON)")
    p.add_argument("levels", nargs="+", metavar="LEVEL", help="level files, folders or packs")
    p.add_argument("--format", choices=("science-birds", "json"), default="science-birds", help="the file format")
    p.add_argument("-o", "--output", required=True, help="a folder, or a file for a single level")
    p.set_defaults(run=cmd_export)
