"""Offline LSPI on the pendulum (thesis Figs. 4.1 / 5.3(a)): how many runs fail to balance.

The protocol of Secs. 4.3 / 5.3: ``k`` rollouts of at most 40 steps from the true start
distribution under the uniformly random policy; LSPI (LSTD-Q) with Lagoudakis & Parr's
30 features (per action a constant and a 3 x 3 grid of Gaussian RBFs, sigma^2 = 1),
gamma 0.95; the last LSPI iterate's greedy policy is played on the real pendulum for one
episode of at most 3000 steps, and the run fails when it falls before 3000. Run ``s``
draws its batch with seed ``s`` and is evaluated with seed ``10000 + 100 s``.

For every ``k`` the table gives the failure rate, how many runs hit the iteration cap
(LSPI oscillating between policies instead of settling, ``LSPIResult.converged`` False)
and how many of the failures are such runs, and the wall time.

    python benchmarks/lspi_pendulum.py [--k 200,500,1000] [--seeds 30] [--reg 0]
"""

from __future__ import annotations

import argparse
import time

from arena.rl.core import rollout_transitions, run_episode, uniform_policy
from arena.rl.domains import InvertedPendulum
from arena.rl.features import pendulum_features
from arena.rl.lstd import LSPIConfig, greedy_policy, lspi

HORIZON = 40


def offline_run(k: int, seed: int, config: LSPIConfig) -> tuple[int, bool]:
    """Balancing steps of one offline LSPI run and whether LSPI converged."""
    features = pendulum_features()
    data = rollout_transitions(InvertedPendulum(), uniform_policy(3, seed=seed), k, seed=seed, max_steps=HORIZON)
    result = lspi(data, features, config)
    steps = run_episode(InvertedPendulum(), greedy_policy(features, result.w), seed=10_000 + 100 * seed).steps
    return steps, result.converged


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--k", default="200,500,1000", help="numbers of training rollouts, comma-separated")
    parser.add_argument("--seeds", type=int, default=30, help="runs per k (seeds 0 .. seeds-1)")
    parser.add_argument("--reg", type=float, default=0.0, help="ridge added to LSTD-Q's A")
    args = parser.parse_args()
    config = LSPIConfig(gamma=0.95, reg=args.reg)
    print(f"{'k':>5} {'failed':>8} {'capped':>8} {'failed+capped':>14} {'seconds':>8}")
    for k in (int(x) for x in args.k.split(",")):
        t0 = time.perf_counter()
        runs = [offline_run(k, seed, config) for seed in range(args.seeds)]
        failed = [not (steps >= 3000) for steps, _ in runs]
        capped = [not converged for _, converged in runs]
        both = sum(f and c for f, c in zip(failed, capped))
        print(
            f"{k:>5} {sum(failed):>4}/{args.seeds:<3} {sum(capped):>4}/{args.seeds:<3} {both:>14} "
            f"{time.perf_counter() - t0:>8.1f}",
            flush=True,
        )


if __name__ == "__main__":
    main()
