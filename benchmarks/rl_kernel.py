"""RL library speed: kernel TD per step against dictionary size, TD methods in steps per second.

1. GPTD and RVMTD: the time of one online update (a transition between points already
   represented by the dictionary, so |D| stays fixed) for |D| = 50 ... 800, and the
   ratio to the previous size: doubling |D| should cost about 4x once the O(|D|^2)
   matrix work dominates the Python overhead (Sec. 2.2.1's bound). RVMTD's RVM re-fit
   (warm-started, at most ``RVMConfig.max_iterations`` add/re-estimate/delete steps,
   Sec. 2.2.2) is timed apart.
2. Kernel SARSA on mountain car with the thesis' settings (Sec. 2.3): milliseconds per
   environment step with everything included, RVMTD re-fitting its RVM every 5 transitions.
3. Tabular and linear TD methods (TD(lambda), SARSA(lambda), Q-learning, Watkins' Q(lambda),
   online LSPI): environment steps per second including the domain's own step.

    python benchmarks/rl_kernel.py [--steps 300] [--sizes 50,100,200,400,800] [--kernel-episodes 30]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from arena.rl.core import run_episode, uniform_policy
from arena.rl.domains import THESIS, BoyanChain, MountainCar
from arena.rl.features import OneHot, StateAction, TileCoding
from arena.rl.gptd import GPTD, GPTDConfig
from arena.rl.kernel_agents import KernelSarsa
from arena.rl.kernels import GaussianKernel, StateActionKernel, action_kernel
from arena.rl.lstd import OnlineLSPI, OnlineLSPIConfig
from arena.rl.rvmtd import RVMTD, RVMTDConfig
from arena.rl.td import QLearning, SarsaLambda, TDConfig, TDLambda, WatkinsQLambda


def grid_points(n: int, spacing: float) -> np.ndarray:
    side = int(np.ceil(np.sqrt(n)))
    return np.array([(i * spacing, j * spacing) for i in range(side) for j in range(side)][:n])


def time_engine(make, size: int, steps: int, rng: np.random.Generator) -> tuple[float, object]:
    """Seconds per update at dictionary size ``size`` (median of the per-step times)."""
    engine = make()
    points = grid_points(size, spacing=3.0)  # far apart: every one joins the dictionary
    engine.start(points[0])
    for x in points[1:]:
        engine.transition(-1.0, x)
    assert engine.dictionary.size == size, engine.dictionary.size
    times = []
    for _ in range(steps):
        x = points[rng.integers(size)] + rng.normal(0, 1e-3, 2)  # represented: |D| fixed
        t0 = time.perf_counter()
        engine.transition(-1.0, x)
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), engine


def kernel_table(sizes: list[int], steps: int) -> None:
    kernel = GaussianKernel([1.0, 1.0])
    engines = {
        "GPTD": lambda: GPTD(kernel, GPTDConfig(nu=0.1, sigma2=1.0, gamma=0.99)),
        "RVMTD": lambda: RVMTD(kernel, RVMTDConfig(nu=0.1, gamma=0.99, fit_every=10**9)),
    }
    print("Kernel TD, one online update (median), |D| fixed during the timed steps")
    print(
        f"{'|D|':>6} {'GPTD us':>10} {'x prev':>7} {'RVMTD us':>10} {'x prev':>7} "
        f"{'RVM fit ms':>10} {'iter':>5} {'RVs':>5}"
    )
    prev: dict[str, float] = {}
    rng = np.random.default_rng(0)
    for size in sizes:
        row = [f"{size:6d}"]
        for name, make in engines.items():
            t, engine = time_engine(make, size, steps, rng)
            ratio = f"{t / prev[name]:7.2f}" if name in prev else f"{'':7}"
            row += [f"{t * 1e6:10.1f}", ratio]
            prev[name] = t
        engine.refit()  # the first fit starts cold; online, every later one is warm-started
        for _ in range(5):  # as online: a few transitions, then the warm-started re-fit
            engine.transition(-1.0, grid_points(size, 3.0)[rng.integers(size)])
        t0 = time.perf_counter()
        fit = engine.refit()
        row.append(f"{(time.perf_counter() - t0) * 1e3:10.1f} {fit.iterations:5d} {len(fit.active):5d}")
        print(" ".join(row))


def kernel_sarsa_table(episodes: int) -> None:
    """Sec. 2.3's mountain-car control as run: SARSA over (s, a), RVMTD re-fitting every 5 transitions."""
    car = MountainCar(THESIS)
    engines = {
        "GPTD": GPTD(
            StateActionKernel(GaussianKernel([0.04, 0.0004]), action_kernel(3)), GPTDConfig(nu=0.1, gamma=0.99)
        ),
        "RVMTD": RVMTD(
            StateActionKernel(GaussianKernel([0.08, 0.0008]), action_kernel(3)), RVMTDConfig(nu=0.1, gamma=0.99)
        ),
    }
    print(f"\nKernel SARSA on mountain car, {episodes} episodes (seed 0), learning and re-fits included")
    print(f"{'engine':8} {'ms/step':>8} {'steps':>7} {'|D|':>5}")
    for name, engine in engines.items():
        agent = KernelSarsa(engine, 3, epsilon=0.1, epsilon_decay=0.99, seed=0)
        car.reset(seed=0)
        steps, t0 = 0, time.perf_counter()
        for _ in range(episodes):
            steps += run_episode(car, agent).steps
        print(f"{name:8} {(time.perf_counter() - t0) / steps * 1e3:8.3f} {steps:7d} {engine.dictionary.size:5d}")


def steps_per_second(agent, make_domain, episodes: int, seed: int = 0) -> tuple[float, int]:
    domain = make_domain()
    domain.reset(seed=seed)
    steps, t0 = 0, time.perf_counter()
    for _ in range(episodes):
        steps += run_episode(domain, agent).steps
    return steps / (time.perf_counter() - t0), steps


def td_table(episodes_car: int) -> None:
    tiles = TileCoding([-1.2, -0.07], [0.5, 0.07], [9, 9], n_tilings=8)
    sa = StateAction(tiles, 3)
    small = StateAction(TileCoding([-1.2, -0.07], [0.5, 0.07], [6, 6], n_tilings=4), 3)
    cfg = TDConfig(alpha=0.1 / 8, lam=0.9, gamma=0.99, epsilon=0.05, trace="replacing")
    rows = [
        (
            "TD(0) tabular, Boyan 98",
            TDLambda(OneHot(98), TDConfig(alpha=0.1, gamma=1.0), seed=0),
            lambda: BoyanChain(98),
            200,
        ),
        (
            "TD(0.9) tabular, Boyan 98",
            TDLambda(OneHot(98), TDConfig(alpha=0.1, lam=0.9, gamma=1.0), seed=0),
            lambda: BoyanChain(98),
            200,
        ),
        (
            f"TD(0.9) tile coding ({tiles.dim} f.), car",
            TDLambda(tiles, TDConfig(alpha=0.01, lam=0.9), policy=uniform_policy(3, 0), seed=0),
            lambda: MountainCar(THESIS),
            5,
        ),
        (
            f"SARSA(0.9) tiles ({sa.dim} f.), car",
            SarsaLambda(sa, cfg, seed=0),
            lambda: MountainCar(THESIS),
            episodes_car,
        ),
        ("Q-learning tiles, car", QLearning(sa, cfg, seed=0), lambda: MountainCar(THESIS), episodes_car),
        ("Watkins Q(0.9) tiles, car", WatkinsQLambda(sa, cfg, seed=0), lambda: MountainCar(THESIS), episodes_car),
        (
            f"online LSPI tiles ({small.dim} f.), car",
            OnlineLSPI(small, OnlineLSPIConfig(gamma=0.99, improve_every=100), seed=0),
            lambda: MountainCar(THESIS),
            3,
        ),
    ]
    domain_only, _ = steps_per_second(uniform_policy(3, 0), lambda: MountainCar(THESIS), 5)
    print("\nTD methods, environment steps per second (learning included)")
    print(f"{'method':36} {'steps/s':>10} {'steps':>8}")
    print(f"{'(mountain car alone, random policy)':36} {domain_only:10.0f}")
    for name, agent, make, episodes in rows:
        rate, steps = steps_per_second(agent, make, episodes)
        print(f"{name:36} {rate:10.0f} {steps:8d}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300, help="timed updates per dictionary size")
    parser.add_argument("--sizes", default="50,100,200,400,800")
    parser.add_argument("--car-episodes", type=int, default=20)
    parser.add_argument("--kernel-episodes", type=int, default=30, help="kernel SARSA episodes on mountain car")
    args = parser.parse_args()
    kernel_table([int(s) for s in args.sizes.split(",")], args.steps)
    kernel_sarsa_table(args.kernel_episodes)
    td_table(args.car_episodes)


if __name__ == "__main__":
    main()
