"""Import table of Science Birds level files: how many load here and how many stand at rest.

Takes a folder of level files (it fetches nothing). Each sub-folder is one source (a
repository, a generator's output); XML files directly in the folder form the source
``.``. For every file it records the shapes it is written in (the quirks of real
files the importer must read), whether it is a novelty level (``novel_object_N``, not
supported: such a file must be refused with a clear ``LevelError``), whether it has
no pig (a structure, not a level: refused too), whether it loads, and whether the
loaded (settled) level stands at rest: for ``--seconds`` (default 10) simulated
seconds no body destroyed, 0 points, and no point of any body moved by more than
``--tolerance`` (default 2) pixels. "settle moved" counts the loaded levels in which
some body moved more than that tolerance while settling (from the file's positions,
sunk bodies already lifted): where our physics does not hold what Science Birds
holds, or the file's bodies start apart. "settle fell" counts those in which some
body moved more than ``--fall`` (default 24) pixels, about a world unit: a collapse
rather than start overlaps pushed apart (those move a body a few pixels). Percentages of loaded levels are of files
that are neither novelty nor pigless. Imported levels play with the ``science-birds``
physics profile (``sim/birds/physics.py``). It prints one row per source, the shapes seen,
and the reasons for failures (numbers and indices folded, most frequent first).

    python benchmarks/sb_levels.py FOLDER [--seconds 10] [--tolerance 2] [--fall 24] [--show 8]
"""

from __future__ import annotations

import argparse
import math
import re
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path

from arena.sim.birds.camera import Camera
from arena.sim.birds.generator import rest_problem
from arena.sim.birds.level import LevelError
from arena.sim.birds.objects import level_objects
from arena.sim.birds.science_birds import parse_science_birds

#: The written shapes counted in the table: name -> pattern over the file's text.
SHAPES = {
    "utf-16 declared": re.compile(r'encoding="utf-16"', re.I),
    "unclosed Camera": re.compile(r"<Camera\b[^>]*[^/]>"),
    "Score highScore": re.compile(r"<Score\s+highScore"),
    "width =": re.compile(r'width\s+="'),
    'material=""': re.compile(r'<(Pig|Platform)\b[^>]*material=""'),
    "scaled Platform": re.compile(r'<Platform\b[^>]*scale[XY]="(?!1"|1\.0")'),
    "rotated Platform": re.compile(r'<Platform\b[^>]*rotation="(?!0"|0\.0")'),
    "scaled Block": re.compile(r"<Block\b[^>]*scale[XY]="),
    "novelty object": re.compile(r"novel_object"),
}


def fold(problem: str) -> str:
    """A failure reason with its numbers and indices folded, so alike failures group."""
    return re.sub(r"-?\d+(\.\d+)?", "N", problem)


def body_points(level) -> list[tuple]:
    """Points that follow each body: polygon vertices, a circle's centre and rim point."""

    def points(o):
        if o.vertices:
            return o.vertices
        return ((o.x, o.y), (o.x + o.radius * math.cos(o.angle), o.y + o.radius * math.sin(o.angle)))

    return [points(o) for o in level_objects(level)]


def settle_shift(written, settled) -> float:
    """The largest distance (pixels) any body point moved while the level settled."""
    ppu = Camera.of(settled).ppu
    return max(
        (math.dist(p, q) * ppu for a, b in zip(body_points(written), body_points(settled)) for p, q in zip(a, b)),
        default=0.0,
    )


def measure(path: Path, seconds: float, tolerance: float) -> tuple[str, str | None, float | None]:
    """('novelty' | 'no pig' | 'refused' | 'moves' | 'rest', the reason, pixels moved while settling)."""
    data = path.read_bytes()
    try:
        level = parse_science_birds(data, str(path))
    except LevelError as e:
        reason = fold(f"{re.sub(r'[0-9]+', 'N', e.element)}: {e.problem}")
        kind = "novelty" if "novelty" in e.problem else "no pig" if "no pig" in e.problem else "refused"
        return kind, reason, None
    shift = settle_shift(parse_science_birds(data, str(path), settle_seconds=0), level)
    problem = rest_problem(level, seconds, tolerance)
    return ("moves", fold(problem), shift) if problem else ("rest", None, shift)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folder", type=Path)
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated seconds of the rest check")
    parser.add_argument("--tolerance", type=float, default=2.0, help="pixels a body may move at rest")
    parser.add_argument(
        "--fall", type=float, default=24.0, help="pixels a body moves while settling to count as fallen"
    )
    parser.add_argument("--show", type=int, default=8, help="failure reasons listed per kind")
    args = parser.parse_args(argv)
    files = sorted(args.folder.rglob("*.xml"), key=str)
    if not files:
        print(f"no .xml files under {args.folder}", file=sys.stderr)
        return 1
    rows: dict[str, Counter] = defaultdict(Counter)
    shapes: dict[str, Counter] = defaultdict(Counter)
    reasons: dict[str, Counter] = defaultdict(Counter)
    start = time.perf_counter()
    for path in files:
        rel = path.relative_to(args.folder)
        source = rel.parts[0] if len(rel.parts) > 1 else "."
        text = path.read_bytes().decode("utf-8", "replace").replace("\x00", "")
        for name, pattern in SHAPES.items():
            shapes[source][name] += bool(pattern.search(text))
        outcome, reason, shift = measure(path, args.seconds, args.tolerance)
        rows[source][outcome] += 1
        if shift is not None and shift > args.tolerance:
            rows[source]["shifted"] += 1
        if shift is not None and shift > args.fall:
            rows[source]["fell"] += 1
        if reason:
            reasons[outcome][reason] += 1
    elapsed = time.perf_counter() - start

    def pct(a: int, b: int) -> str:
        return f"{100 * a / b:5.1f} %" if b else "    -  "

    print(
        f"{'source':<26} {'files':>5} {'novelty':>7} {'no pig':>6} {'loaded':>16} {'at rest':>16} "
        f"{'settle moved':>16} {'settle fell':>16}"
    )
    total: Counter = Counter()
    for source in sorted(rows) + ["all"]:
        c = rows[source] if source != "all" else total
        n = c["novelty"] + c["no pig"] + c["refused"] + c["moves"] + c["rest"]
        levels = n - c["novelty"] - c["no pig"]
        loaded, rest = c["moves"] + c["rest"], c["rest"]
        if source != "all":
            total.update(c)
        print(
            f"{source:<26} {n:>5} {c['novelty']:>7} {c['no pig']:>6} {loaded:>5}/{levels:<4}{pct(loaded, levels)} "
            f"{rest:>5}/{loaded:<4}{pct(rest, loaded)} {c['shifted']:>5}/{loaded:<4}{pct(c['shifted'], loaded)} "
            f"{c['fell']:>5}/{loaded:<4}{pct(c['fell'], loaded)}"
        )
    print(
        f"\n{len(files)} files in {elapsed:.1f} s (rest check {args.seconds:g} s simulated, {args.tolerance:g} px; "
        f"fell: more than {args.fall:g} px)"
    )
    print("\nshapes (files of each source written so):")
    print(f"{'source':<26} " + " ".join(f"{name:>{max(7, len(name))}}" for name in SHAPES))
    for source in sorted(shapes):
        print(f"{source:<26} " + " ".join(f"{shapes[source][name]:>{max(7, len(name))}}" for name in SHAPES))
    kinds = (
        ("refused", "not loaded"),
        ("moves", "not at rest"),
        ("novelty", "novelty, refused"),
        ("no pig", "no pig (structures, not levels), refused"),
    )
    for outcome, title in kinds:
        if reasons[outcome]:
            print(f"\n{title} ({sum(reasons[outcome].values())}):")
            for reason, n in reasons[outcome].most_common(args.show):
                print(f"  {n:>4}  {reason}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
