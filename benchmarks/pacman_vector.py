"""Ms. Pac-Man batched (issue 27): steps a second of arena/MsPacman-tile-v0's vector env
(``gym.make_vec(..., vectorization_mode="vector_entry_point")``, N games in one numpy engine;
target >= 1,000,000 on one core at N = 1024) beside, in the same run, ``SyncVectorEnv`` of the
single env at the same N and the ALE's ``ALE/MsPacman-v5`` (frameskip 1, no sticky actions)
when ``ale_py`` is installed. Random actions, resets included (the vector envs' autoreset).

    python benchmarks/pacman_vector.py [--num-envs 1024] [--seconds 3] [--repeats 3] [--json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import gymnasium as gym
import numpy as np
from pacman import ale_env, gym_steps  # benchmarks/pacman.py

import arena.envs

ENV = "arena/MsPacman-tile-v0"
TARGET, TARGET_ENVS = 1_000_000, 1024  # steps a second at N games


def vector_steps(envs: gym.vector.VectorEnv, seconds: float, seed: int) -> int:
    """Game steps a second (vector steps times N) with random actions."""
    n = envs.num_envs
    rng = np.random.default_rng(seed)
    actions = rng.integers(int(envs.single_action_space.n), size=(64, n))  # type: ignore[attr-defined]
    envs.reset(seed=seed)
    steps, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        envs.step(actions[steps % 64])
        steps += 1
    return round(steps * n / elapsed)


def summary(rounds: list[int]) -> dict:
    return {"best_steps_per_second": max(rounds), "median_steps_per_second": round(statistics.median(rounds))}


def measure(num_envs: int, seconds: float, repeats: int, ale: gym.Env | None) -> dict:
    """Rounds of the batched env, SyncVectorEnv and the ALE interleaved, so that a shared machine's
    load falls on all; the best and the median round of each and the batched env over each."""
    batched = gym.make_vec(ENV, num_envs=num_envs, vectorization_mode="vector_entry_point")
    sync = gym.make_vec(ENV, num_envs=num_envs, vectorization_mode="sync")
    rounds: dict[str, list[int]] = {"batched": [], "sync": [], "ale": []}
    for k in range(repeats):
        rounds["batched"].append(vector_steps(batched, seconds, seed=k))
        rounds["sync"].append(vector_steps(sync, seconds, seed=k))
        if ale is not None:
            rounds["ale"].append(gym_steps(ale, seconds, seed=k))
    results: dict = {name: summary(r) for name, r in rounds.items() if r}
    for name in ("sync", "ale"):
        if name not in results:
            continue
        for stat in ("best", "median"):
            key = f"{stat}_steps_per_second"
            results["batched"][f"{stat}_over_{name}"] = round(results["batched"][key] / results[name][key], 1)
    if num_envs == TARGET_ENVS:
        results["batched"]["target_met"] = results["batched"]["median_steps_per_second"] >= TARGET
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
