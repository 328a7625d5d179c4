"""The bundled and generated levels' checks: a winning shot sequence for every level,
recorded next to it (``solutions/<level>.json``), star thresholds calibrated from the best
score, and procedural levels kept only when valid, at rest and won by the solver
(docs/level-format.md)."""

from __future__ import annotations

import json
import os
from collections import Counter
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path

from arena.birds.solver import Budget, Solution, calibrated_stars, replay, solve
from arena.jobs import run_jobs
from arena.sim.birds import LEVELS, Level, LevelError, load_any, save
from arena.sim.birds.generator import generate, is_generated, rest_problem


def solution_path(level: Path) -> Path:
    return level.parent / "solutions" / f"{level.stem}.json"


def read_solution(level: Path) -> Solution | None:
    path = solution_path(level)
    return Solution.from_record(json.loads(path.read_text(encoding="utf-8"))) if path.exists() else None


def write_solution(level: Path, solution: Solution) -> None:
    path = solution_path(level)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(solution.record(), indent=1) + "\n", encoding="utf-8")


def workers_default(n: int | None) -> int:
    return max(1, n if n else os.cpu_count() or 1)


def summary(level: Level) -> dict:
    """Counts that describe a level (for ``list`` and ``show``)."""
    return {
        "name": level.name,
        "birds": list(level.birds),
        "pigs": dict(Counter(p.size for p in level.pigs)),
        "blocks": dict(Counter(b.material for b in level.blocks)),
        "shapes": dict(Counter(b.shape for b in level.blocks)),
        "tnt": len(level.tnt),
        "hills": len(level.hills),
        "platforms": len(level.platforms),
        "stars": list(level.stars),
        "physics": level.physics,
    }


def reach_is_required(path: Path, level: Level) -> bool:
    """Whether a pig out of the planner's reach is an error (bundled pack levels and
    generated levels) or only a warning (imported levels: Science Birds XML, other JSON)."""
    bundled = path.suffix.lower() == ".json" and path.resolve().is_relative_to(LEVELS.resolve())
    return bundled or is_generated(level)


def _solve_file(path: Path, seed: int, budget: Budget, workers: int) -> tuple[Path, Solution]:
    level = load_any(path)
    return path, solve(level, seed, budget, workers, name=path.stem)


def verify(
    paths: list[Path], seed: int = 0, budget: Budget = Budget(), workers: int = 1
) -> Iterator[tuple[Path, Solution]]:
    """Solve every level: one process per level when there are enough levels, else the
    candidates of each level in parallel. Yields (path, solution) in order."""
    if workers > 1 and len(paths) > 1:
        yield from run_jobs([(path, seed, budget) for path in paths], _solve_job, workers, ordered=True)
    else:
        for path in paths:
            yield _solve_file(path, seed, budget, workers)


def _solve_job(job: tuple[Path, int, Budget]) -> tuple[Path, Solution]:
    path, seed, budget = job
    return _solve_file(path, seed, budget, 1)


def replay_check(path: Path) -> tuple[bool, str]:
    level = load_any(path)
    sol = read_solution(path)
    if sol is None:
        return False, "no recorded solution"
    got = replay(level, sol)
    ok = got.state == sol.outcome == "WON" and got.score == sol.score and level.stars[0] <= got.score
    return ok, f"{got.state} {got.score} (recorded {sol.outcome} {sol.score}) in {len(sol.shots)} shot(s)"


def generate_verified(
    seed: int, difficulty: int, budget: Budget = Budget(), attempts: int = 20, workers: int = 1
) -> tuple[Level, Solution, int]:
    """The first of ``generate(seed, difficulty, attempt)`` for attempt 0, 1, ... that is
    valid, at rest for 10 s and won by the solver; its stars calibrated. Also returns
    how many attempts it took. Deterministic: the same seed gives the same level."""
    for attempt in range(attempts):
        try:
            level = generate(seed, difficulty, attempt)
        except LevelError:
            continue
        if rest_problem(level) is not None:
            continue
        solution = solve(level, 0, budget, workers)
        if solution.won:
            level = replace(level, stars=calibrated_stars(len(level.pigs), solution.score))
            return level, solution, attempt + 1
    raise ValueError(f"no valid, winnable level for seed {seed} at difficulty {difficulty} in {attempts} attempts")


def generated_path(out: Path, difficulty: int, seed: int) -> Path:
    """Where :func:`generate_one` writes the level of ``seed`` and ``difficulty`` in ``out``."""
    return out / f"gen-d{difficulty}-s{seed}.json"


def generate_one(job: tuple[int, int, Budget, Path]) -> tuple[Path, Level, Solution, int]:
    """Generate, verify and write the level of ``(seed, difficulty, budget, folder)``, with its solution."""
    seed, difficulty, budget, out = job
    level, solution, attempts = generate_verified(seed, difficulty, budget)
    path = generated_path(out, difficulty, seed)
    save(level, path)
    solution.level = path.stem
    write_solution(path, solution)
    return path, level, solution, attempts
