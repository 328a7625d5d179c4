"""``arena demo``: play a bundled level pack in the simulator and report the scores.

Each level is played with the greedy pass of the solver in ``arena.solver`` (beam
width 1: for each bird the best of its candidate shots; it knows the simulator, so
it is a reference player, not an agent). Levels run in parallel processes (all
cores unless ``workers`` says otherwise); with ``--out`` the first and the last
screenshot of each level are written as PNG files.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from arena.solver import Budget, solve
from sim.birds import WON, Level, Shot, ShotResult, World, bundled_levels, bundled_packs, load


@dataclass(frozen=True)
class Play:
    """One level played: the shots taken and what each did."""

    level: str
    shots: tuple[Shot, ...]
    results: tuple[ShotResult, ...]
    world: World = field(compare=False, repr=False)  # as the last shot left it

    @property
    def won(self) -> bool:
        return bool(self.results) and self.results[-1].outcome == WON

    @property
    def score(self) -> int:
        return self.results[-1].score if self.results else 0


def play_greedy(level: Level, seed: int = 0, budget: Budget = Budget(beams=(1,))) -> Play:
    """Play a level with the solver's greedy pass (beam width 1) and replay its shots."""
    solution = solve(level, seed, budget)
    world = World(level, seed)
    results = tuple(world.shoot(s) for s in solution.shots)
    return Play(level.name, solution.shots, results, world)


def stars(level, score: int, won: bool) -> int:
    return sum(score >= t for t in level.stars) if won else 0


def play_level(path: Path, seed: int, out: str | None) -> dict:
    level = load(path)
    start = time.perf_counter()
    play = play_greedy(level, seed)
    wall = time.perf_counter() - start
    if out:
        from arena.files import write_png
        from sim.birds.render import screenshot

        write_png(Path(out) / f"{path.stem}-start.png", screenshot(World(level, seed)))
        write_png(Path(out) / f"{path.stem}-end.png", screenshot(play.world))
    return {"level": path.stem, "name": level.name, "birds": len(level.birds), "shots": len(play.shots),
            "won": play.won, "score": play.score, "stars": stars(level, play.score, play.won), "wall": wall}


def run_demo(pack: str, out: str | None, seed: int, workers: int | None = None) -> int:
    """Play every level of ``pack`` (a bundled pack name or a folder of level files)."""
    paths = sorted(Path(pack).glob("*.json")) if Path(pack).is_dir() else bundled_levels(pack)
    if not paths:
        print(f"arena demo: no levels in {pack!r} (bundled packs: {', '.join(bundled_packs())})")
        return 1
    print(f"arena demo: playing the {len(paths)} levels of the '{pack}' pack (greedy search on the simulator)\n")
    print(f"{'level':<22} {'name':<18} {'birds':>5} {'shots':>5} {'result':>6} {'score':>7} {'stars':>5} {'time':>6}")
    start = time.perf_counter()
    workers = min(len(paths), workers or os.cpu_count() or 1)
    with ProcessPoolExecutor(workers) as pool:
        rows = list(pool.map(play_level, paths, [seed] * len(paths), [out] * len(paths)))
    for r in rows:
        print(f"{r['level']:<22} {r['name'][:18]:<18} {r['birds']:>5} {r['shots']:>5} {'WON' if r['won'] else 'LOST':>6} "
              f"{r['score']:>7} {'*' * r['stars']:>5} {r['wall']:>5.1f}s")
    won = sum(r["won"] for r in rows)
    print(f"\n{won}/{len(rows)} levels won, total score {sum(r['score'] for r in rows)}, "
          f"{time.perf_counter() - start:.1f} s wall on {workers} process(es)")
    if out:
        print(f"screenshots in {out}/")
    return 0
