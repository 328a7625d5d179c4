"""Ms. Pac-Man batched (issue 27): steps a second of arena/MsPacman-tile-v0's vector env
(``gym.make_vec(..., vectorization_mode="vector_entry_point")``, N games in one numpy engine;
target >= 1,000,000 on one core at N = 1024) beside, in the same run, ``SyncVectorEnv`` of the
single env at the same N and the ALE's ``ALE/MsPacman-v5`` (frameskip 1, no sticky actions)
when ``ale_py`` is installed. Random actions, resets included (the vector envs' autoreset).
Each is measured by the wall clock and per second of the process's CPU time, which is one
core's work on a shared machine (numpy runs these operations on one thread); the target is
judged on the median round per CPU second.

    python benchmarks/pacman_vector.py [--num-envs 1024] [--seconds 3] [--repeats 3] [--json]
"""

from __future__ import annotations

import argparse
import itertools
import json
import statistics
import time
from collections.abc import Callable

import gymnasium as gym
import numpy as np
from pacman import ale_env  # benchmarks/pacman.py

import arena.envs

ENV = "arena/MsPacman-tile-v0"
TARGET, TARGET_ENVS = 1_000_000, 1024  # steps a second at N games


def timed(step: Callable[[], int], seconds: float) -> tuple[int, int]:
    """Steps a second of ``step()`` (which returns the steps it took): by the wall clock and per
    second of this process's CPU time (one core's work whatever else the machine runs)."""
    steps, wall, cpu = 0, time.perf_counter(), time.process_time()
    while (elapsed := time.perf_counter() - wall) < seconds:
        steps += step()
    return round(steps / elapsed), round(steps / (time.process_time() - cpu))


def vector_steps(envs: gym.vector.VectorEnv, seconds: float, seed: int) -> tuple[int, int]:
    """Game steps a second (vector steps times N) with random actions."""
    n = envs.num_envs
    actions = np.random.default_rng(seed).integers(int(envs.single_action_space.n), size=(64, n))  # type: ignore[attr-defined]
    envs.reset(seed=seed)
    calls = itertools.count()

    def step() -> int:
        envs.step(actions[next(calls) % 64])
        return n

    return timed(step, seconds)


def single_steps(env: gym.Env, seconds: float, seed: int) -> tuple[int, int]:
    """Steps a second of one env with random actions, resets (on episode end) included."""
    actions = np.random.default_rng(seed).integers(int(env.action_space.n), size=100).tolist()  # type: ignore[attr-defined]
    env.reset(seed=seed)

    def step() -> int:
        for action in actions:
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
        return len(actions)

    return timed(step, seconds)


def summary(rounds: list[tuple[int, int]]) -> dict:
    wall, cpu = [r[0] for r in rounds], [r[1] for r in rounds]
    return {
        "best_steps_per_second": max(wall),
        "median_steps_per_second": round(statistics.median(wall)),
        "best_per_cpu_second": max(cpu),
        "median_per_cpu_second": round(statistics.median(cpu)),
    }


def measure(num_envs: int, seconds: float, repeats: int, ale: gym.Env | None) -> dict:
    """Rounds of the batched env, SyncVectorEnv and the ALE interleaved, so that a shared machine's
    load falls on all; the best and the median round of each and the batched env over each."""
    batched = gym.make_vec(ENV, num_envs=num_envs, vectorization_mode="vector_entry_point")
    sync = gym.make_vec(ENV, num_envs=num_envs, vectorization_mode="sync")
    rounds: dict[str, list[tuple[int, int]]] = {"batched": [], "sync": [], "ale": []}
    for k in range(repeats):
        rounds["batched"].append(vector_steps(batched, seconds, seed=k))
        rounds["sync"].append(vector_steps(sync, seconds, seed=k))
        if ale is not None:
            rounds["ale"].append(single_steps(ale, seconds, seed=k))
    results: dict = {name: summary(r) for name, r in rounds.items() if r}
    ours = results["batched"]
    for name in ("sync", "ale"):
        if name in results:  # the medians' ratios, by the wall clock and per CPU second
            ours[f"wall_over_{name}"] = round(
                ours["median_steps_per_second"] / results[name]["median_steps_per_second"], 1
            )
            ours[f"cpu_over_{name}"] = round(ours["median_per_cpu_second"] / results[name]["median_per_cpu_second"], 1)
    if num_envs == TARGET_ENVS:
        ours["target_met"] = ours["median_per_cpu_second"] >= TARGET
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--num-envs", type=int, nargs="+", default=[1024], help="games a batch (several: one table each)"
    )
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--repeats", type=int, default=3, help="interleaved rounds of each measurement")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    gym.register_envs(arena.envs)
    ale = ale_env()
    results = {n: measure(n, args.seconds, args.repeats, ale) for n in args.num_envs}
    if args.json:
        print(json.dumps({"ale": "skipped" if ale is None else "measured", **{str(n): r for n, r in results.items()}}))
        return
    for n, values in results.items():
        print(f"N = {n}")
        for name, label in (("batched", "vector_entry_point"), ("sync", "SyncVectorEnv"), ("ale", "ALE/MsPacman-v5")):
            if name in values:
                print(f"{label:>20}: " + ", ".join(f"{k} {v}" for k, v in values[name].items()))
    if ale is None:
        print(f"{'ALE/MsPacman-v5':>20}: skipped: ale_py is not installed (pip install ale-py)")


if __name__ == "__main__":
    main()
