"""Policy evaluation on the pendulum: the scalar loop against lock-step batched episodes.

The offline figures (4.1, 5.3(a)) evaluate every learned policy over 1000 episodes of the real
pendulum, capped at 3000 steps. This times that evaluation for two balancing policies,

- ``LSPI``: offline LSPI's greedy policy (30 features, k = 1000 random rollouts of horizon 40),
- ``LBRL``: offline LBRL-LSTD's ModelPolicy (Eq. 5.2.8 with K_L = 10 next-state samples),

once with ``rl.core.evaluate_batch`` (all episodes in lock-step, the policy's batched
``actions``) and once with the scalar loop ``rl.core.run_episode`` (one step, one policy call at
a time). The scalar loop runs ``--scalar-episodes`` episodes (all 1000 take about half an hour
for LBRL); its time per step, times the batched run's total steps, is the scalar time of the
same evaluation. Both are measured in the same run, and the ratio printed.

    python benchmarks/rl_eval.py [--episodes 1000] [--steps 3000] [--scalar-episodes 20]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from arena.rl.core import evaluate_batch, rollout_transitions, run_episode, uniform_policy
from arena.rl.domains import InvertedPendulum, PendulumConfig
from arena.rl.features import pendulum_features
from arena.rl.lbrl import PENDULUM_BOX, LBRLAgent, LBRLConfig, pendulum_outcome, pendulum_value_features
from arena.rl.lstd import LSPIConfig, greedy_policy, lspi


def policies(seed: int):
    """The two balancing policies, learned from the same k = 1000 random rollouts."""
    data = rollout_transitions(InvertedPendulum(), uniform_policy(3, seed=seed), 1000, seed=seed, max_steps=40)
    features = pendulum_features()
    yield "LSPI", greedy_policy(features, lspi(data, features, LSPIConfig(gamma=0.95, reg=1e-2)).w)
    config = LBRLConfig(gamma=0.95, evaluation="lstd")
    yield (
        "LBRL",
        LBRLAgent.offline_policy(
            data, 3, pendulum_outcome, pendulum_value_features(), config, seed=seed, box=PENDULUM_BOX
        ),
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=1000, help="evaluation episodes (the thesis: 1000)")
    parser.add_argument("--steps", type=int, default=3000, help="the episode cap (the thesis: 3000)")
    parser.add_argument("--scalar-episodes", type=int, default=20, help="episodes timed with the scalar loop")
    parser.add_argument("--seed", type=int, default=0, help="seed of the training data and the evaluation")
    args = parser.parse_args()
    env = InvertedPendulum(PendulumConfig(max_steps=args.steps))
    print(f"{args.episodes} pendulum episodes capped at {args.steps} steps")
    print(
        f"{'policy':<7} {'mean steps':>10} {'batched s':>10} {'scalar us/step':>15} {'scalar s (est.)':>16} "
        f"{'ratio':>7}"
    )
    for name, policy in policies(args.seed):
        t0 = time.perf_counter()
        batch = evaluate_batch(env, policy.actions, args.episodes, seed=args.seed + 1)
        batched_s = time.perf_counter() - t0
        env.reset(seed=args.seed + 1)
        t0 = time.perf_counter()
        scalar_steps = sum(run_episode(env, policy).steps for _ in range(args.scalar_episodes))
        per_step = (time.perf_counter() - t0) / scalar_steps
        scalar_s = per_step * int(batch.steps.sum())
        print(
            f"{name:<7} {np.mean(batch.steps):>10.1f} {batched_s:>10.2f} {1e6 * per_step:>15.1f} "
            f"{scalar_s:>16.1f} {scalar_s / batched_s:>7.1f}",
            flush=True,
        )


if __name__ == "__main__":
    main()
