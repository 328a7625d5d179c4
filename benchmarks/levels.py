"""Level tooling speed: the solver on the bundled episodes, and the generator's throughput.

1. Solver wall time per level on episode-1 and episode-2, each level solved alone on
   one core (``solve(..., workers=1)``, the default budget): median and max per
   episode, shots needed and candidate shots simulated per second.
2. The same two packs verified the way ``arena levels verify`` does it, one level per
   process on ``--workers`` processes (default: all cores): total wall time.
3. Candidate parallelism on one level (the slowest of step 1), 1 vs ``--workers``.
4. Generator throughput on one core: valid, at-rest, solver-verified levels per
   minute (``arena.cli.levels.generate_verified``) for ``--gen-count`` seeds at each
   difficulty 1..5, with the attempts it took (rejections included in the time).

    python benchmarks/levels.py [--workers N] [--gen-count 4]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from arena.birds.levels import generate_verified, verify
from arena.birds.solver import solve
from arena.sim.birds import bundled_levels, load

EPISODES = ("episode-1", "episode-2")


def solver_per_level() -> dict[str, list[tuple[str, float, float, int, int]]]:
    """(level, wall s, CPU s, shots, evaluations) for every episode level, solved on one core
    (the CPU time does not count what other processes on a shared machine take)."""
    out = {}
    for pack in EPISODES:
        rows = []
        for path in bundled_levels(pack):
            level = load(path)
            t0, c0 = time.perf_counter(), time.process_time()
            sol = solve(level, workers=1)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            assert sol.won, path
            rows.append((f"{pack}/{path.stem}", wall, cpu, len(sol.shots), sol.evaluations))
        out[pack] = rows
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--gen-count", type=int, default=4, help="seeds per difficulty for the generator")
    args = parser.parse_args()

    print("1. solver, one level at a time on one core")
    print(
        f"{'pack':<10} {'levels':>6} {'median':>8} {'max':>8} {'cpu med':>8} {'cpu max':>8} {'slowest':<27} "
        f"{'shots':>5} {'cands/cpu s':>11}"
    )
    rows = solver_per_level()
    for pack, r in rows.items():
        walls, cpus = [x[1] for x in r], [x[2] for x in r]
        slowest = max(r, key=lambda x: x[1])
        rate = sum(x[4] for x in r) / sum(cpus)
        print(
            f"{pack:<10} {len(r):>6} {statistics.median(walls):>7.2f}s {max(walls):>7.2f}s "
            f"{statistics.median(cpus):>7.2f}s {max(cpus):>7.2f}s {slowest[0]:<27} "
            f"{statistics.mean(x[3] for x in r):>5.2f} {rate:>11.0f}"
        )

    paths = [p for pack in EPISODES for p in bundled_levels(pack)]
    serial = sum(x[1] for r in rows.values() for x in r)
    t0 = time.perf_counter()
    won = sum(sol.won for _, sol in verify(paths, workers=args.workers))
    print(
        f"\n2. verify both episodes, one level per process: {won}/{len(paths)} won in "
        f"{time.perf_counter() - t0:.1f} s wall on {args.workers} process(es) ({serial:.1f} s one by one in 1.)"
    )

    name = max((x for r in rows.values() for x in r), key=lambda x: x[2])[0]
    level = load(bundled_levels(name.split("/")[0])[int(name.split("/")[1][:2]) - 1])
    walls = {}
    for workers in sorted({1, args.workers}):
        t0 = time.perf_counter()
        solve(level, workers=workers)
        walls[workers] = time.perf_counter() - t0
    print(f"\n3. candidate parallelism on {name}: " + ", ".join(f"{w} process(es) {s:.2f} s" for w, s in walls.items()))

    print(f"\n4. generator on one core, {args.gen_count} seeds per difficulty")
    print(
        f"{'difficulty':>10} {'levels':>6} {'attempts':>8} {'shots':>5} {'wall':>7} {'cpu':>7} {'per minute':>10} "
        f"{'per cpu min':>11}"
    )
    total, total_wall, total_cpu = 0, 0.0, 0.0
    for difficulty in range(1, 6):
        t0, c0 = time.perf_counter(), time.process_time()
        attempts, shots = 0, 0
        for seed in range(args.gen_count):
            _, sol, n = generate_verified(seed, difficulty)
            attempts += n
            shots += len(sol.shots)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        total, total_wall, total_cpu = total + args.gen_count, total_wall + wall, total_cpu + cpu
        print(
            f"{difficulty:>10} {args.gen_count:>6} {attempts:>8} {shots / args.gen_count:>5.2f} {wall:>6.1f}s "
            f"{cpu:>6.1f}s {60 * args.gen_count / wall:>10.1f} {60 * args.gen_count / cpu:>11.1f}"
        )
    print(
        f"{'all':>10} {total:>6} {'':>8} {'':>5} {total_wall:>6.1f}s {total_cpu:>6.1f}s "
        f"{60 * total / total_wall:>10.1f} {60 * total / total_cpu:>11.1f}"
    )


if __name__ == "__main__":
    main()
