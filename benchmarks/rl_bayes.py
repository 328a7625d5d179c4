"""Bayesian RL speed: CTBRL's inference and sampling against t, LBRL, GP-RL for comparison.

1. CTBRL inference (Alg. 5.1 lines 10-11: insert s_t, the sweep of Eq. 5.2.1, the node
   updates along the path): microseconds per step at t = 10^3, 10^4, 10^5 observations,
   with the mean path length. Theorem 5.1 says O(ln t): the column "us / ln t" should stay
   roughly flat while t grows a hundredfold.
2. Sampling a tree (Sec. 5.2.4: a Bernoulli per node, then (A, V) per chosen context):
   Lemma 5.3 says O(t); "us / t" should stay roughly flat.
3. LBRL (Alg. 4.1): one posterior update per transition and one MDP sample (constant in t).
4. GP-RL (Sec. 5.3): one sparse-GP update per step at the same t, with its ALD dictionary
   size |D| (the cost is O(|D|^2), independent of t once |D| stops growing), and the exact
   GP's cost of conditioning on t points (one Cholesky, O(t^3)) where it is affordable.
5. ADP: one plan (25 API iterations, 3000 uniform states) on each model.
6. Context lookup of 3000 states (the path search of Lemmas 5.2 and 5.4, what ADP and batched
   evaluation ask of a sampled tree): ``CoverTree.path`` per state against the batched walk
   ``CoverTree.deepest`` at t = 10^3, 10^4, 10^5 nodes; "us / ln t" should stay roughly flat.

The data: 2-D states uniform on [-1, 1]^2 (the cover tree's worst case, Sec. 5.2.5) and
s' = A s + b + noise, one action.

    python benchmarks/rl_bayes.py [--sizes 1000,10000,100000] [--timed 300]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from arena.rl.core import Transition
from arena.rl.cover_tree import CoverTree
from arena.rl.ctbrl import ContextTree, CTBRLConfig, SampledPiecewiseMDP
from arena.rl.gprl import SparseGP, cross_kernel
from arena.rl.lbrl import DynamicsPosterior, LBRLConfig, pendulum_outcome, pendulum_value_features, plan

A_TRUE = np.array([[0.9, 0.2], [-0.3, 0.8]])
B_TRUE = np.array([0.05, -0.02])


def stream(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    S = rng.uniform(-1, 1, (n, 2))
    return S, S @ A_TRUE.T + B_TRUE + 0.05 * rng.standard_normal((n, 2))


def per_step(fn, S: np.ndarray, S_next: np.ndarray) -> float:
    t0 = time.perf_counter()
    for s, s_next in zip(S, S_next):
        fn(s, s_next)
    return (time.perf_counter() - t0) / len(S)


def ctbrl_table(sizes: list[int], timed: int, rng: np.random.Generator) -> ContextTree:
    config = CTBRLConfig(gamma=0.95)
    tree = ContextTree(2, config.prior(2), config.zeta)
    gp = SparseGP([0.25, 0.25], [1e-2, 1e-2], nu=0.05)
    print("CTBRL context tree (one action) against t; sparse GP-RL on the same stream")
    print(
        f"{'t':>8} {'observe us':>11} {'us / ln t':>10} {'path':>5} {'sample ms':>10} {'us / t':>7} "
        f"{'GP update us':>13} {'|D|':>5}"
    )
    done = 0
    for t in sizes:
        S, S_next = stream(t - done - timed, rng)
        for s, s_next in zip(S, S_next):  # grow to t - timed, untimed
            tree.observe(s, s_next)
            gp.update(s, s_next - s)
        S, S_next = stream(timed, rng)
        observe = per_step(tree.observe, S, S_next)
        gp_update = per_step(lambda s, s_next: gp.update(s, s_next - s), S, S_next)
        done = t
        path = np.mean([len(tree.path(s)) for s in S[:100]])
        t0 = time.perf_counter()
        tree.sample(rng)
        sample = time.perf_counter() - t0
        print(
            f"{t:8d} {observe * 1e6:11.0f} {observe * 1e6 / math.log(t):10.1f} {path:5.1f} {sample * 1e3:10.1f} "
            f"{sample * 1e6 / t:7.2f} {gp_update * 1e6:13.0f} {gp.size:5d}"
        )
    return tree


def exact_gp_table(sizes: list[int], rng: np.random.Generator) -> None:
    """The non-sparse GP: conditioning on t points is one t x t Cholesky (the O(t^3) of Sec. 5.2.5)."""
    print("\nExact GP (no dictionary): one Cholesky of K + s^2 I on t points")
    print(f"{'t':>8} {'ms':>9}")
    for t in sizes:
        if t > 10_000:
            print(f"{t:8d} {'skipped (t x t matrix of ' + str(round(t * t * 8 / 1e9)) + ' GB)':>9}")
            continue
        S, _ = stream(t, rng)
        K = cross_kernel(np.array([4.0, 4.0]), S, S) + 1e-2 * np.eye(t)
        t0 = time.perf_counter()
        np.linalg.cholesky(K)
        print(f"{t:8d} {(time.perf_counter() - t0) * 1e3:9.1f}")


def lbrl_table(timed: int, rng: np.random.Generator) -> DynamicsPosterior:
    posterior = DynamicsPosterior(2, 1)
    S, S_next = stream(timed, rng)
    transitions = [Transition(s, 0, 0.0, s_next, False, False) for s, s_next in zip(S, S_next)]
    t0 = time.perf_counter()
    for tr in transitions:
        posterior.update([tr])
    update = (time.perf_counter() - t0) / timed
    t0 = time.perf_counter()
    for _ in range(100):
        posterior.sample(rng)
    sample = (time.perf_counter() - t0) / 100
    print("\nLBRL (one action): constant in t")
    print(f"  update per transition {update * 1e6:.0f} us, one MDP sample {sample * 1e6:.0f} us")
    return posterior


def plan_table(tree: ContextTree, posterior: DynamicsPosterior, rng: np.random.Generator) -> None:
    """One ADP (25 API iterations, 3000 uniform states, Sec. 5.3) on each sampled model, three actions."""
    config = LBRLConfig(gamma=0.95, api_iterations=25)
    low, high = np.array([-1.0, -1.0]), np.array([1.0, 1.0])
    models = {
        f"CTBRL (3 trees of {len(tree)} points)": lambda: SampledPiecewiseMDP([tree.sample(rng) for _ in range(3)]),
        "LBRL": lambda: _three(posterior).sample(rng),
    }
    print("\nADP: one plan, 25 API iterations on 3000 uniform states, 3 actions (sampling included)")
    for name, make in models.items():
        t0 = time.perf_counter()
        plan(make(), pendulum_outcome, pendulum_value_features(), low, high, config, rng)
        print(f"  {name:34} {time.perf_counter() - t0:6.2f} s")


def best_of(repeats: int, fn) -> float:
    """The least wall time of ``repeats`` calls of ``fn`` (seconds): the machine may be shared."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def lookup_table(sizes: list[int], rng: np.random.Generator, states: int = 3000) -> None:
    """The deepest node of the path of 3000 uniform states in a cover tree of t uniform 2-D points."""
    print(f"\nContext lookup of {states} states (cover tree of t uniform 2-D points, best of 3)")
    print(
        f"{'t':>8} {'path ms':>9} {'batched ms':>11} {'us / state':>11} {'us / ln t':>10} {'speed-up':>9} "
        f"{'first call ms':>14}"
    )
    tree, done = CoverTree(), 0
    for t in sizes:
        for s in rng.uniform(-1, 1, (t - done, 2)):
            tree.insert(s)
        done = t
        S = rng.uniform(-1, 1, (states, 2))
        first = best_of(1, lambda S=S: tree.deepest(S))  # includes the children table, O(t), built once per tree size
        per_row = best_of(3, lambda S=S: [tree.path(s)[-1].index for s in S])
        batched = best_of(3, lambda S=S: tree.deepest(S))
        print(
            f"{t:8d} {per_row * 1e3:9.0f} {batched * 1e3:11.1f} {batched * 1e6 / states:11.1f} "
            f"{batched * 1e6 / states / math.log(t):10.2f} {per_row / batched:9.1f} {first * 1e3:14.1f}"
        )


def _three(posterior: DynamicsPosterior) -> DynamicsPosterior:
    """The one-action posterior repeated for three actions."""
    out = DynamicsPosterior(2, 3)
    out.models = posterior.models * 3
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1000,10000,100000", help="the t at which to time")
    parser.add_argument("--timed", type=int, default=300, help="timed steps at each t")
    args = parser.parse_args()
    sizes = sorted(int(s) for s in args.sizes.split(","))
    rng = np.random.default_rng(0)
    tree = ctbrl_table(sizes, args.timed, rng)
    exact_gp_table(sizes, rng)
    posterior = lbrl_table(args.timed, rng)
    plan_table(tree, posterior, rng)
    lookup_table(sizes, rng)


if __name__ == "__main__":
    main()
