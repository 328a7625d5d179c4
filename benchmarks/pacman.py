"""Ms. Pac-Man throughput (issue 6): engine ticks/s (four thesis ghosts; target >= 20,000 on one
core), games/s with a random agent, lock-step ticks/s through the socket server on 127.0.0.1, and
Gymnasium steps/s of arena/MsPacman-tile-v0 with symbolic and RGB observations (target: RGB >=
10,000 on one core) beside the ALE's ``ALE/MsPacman-v5`` (frameskip 1, no sticky actions) in
the same run, when ``ale_py`` is installed.

    python benchmarks/pacman.py [--seconds 3] [--repeats 3] [--json]
"""

from __future__ import annotations

import argparse
import json
import random
import socket
import statistics
import threading
import time

import gymnasium as gym
import numpy as np

import arena.envs
from arena.server import pacman_protocol as pp
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.pacman import bundled_maze_paths, bundled_mazes
from arena.sim.pacman.engine import Game


def engine_ticks(seconds: float) -> dict:
    """A long-lived agent (keeps going, random turns) so that ticks, not resets, are timed."""
    game = Game(bundled_mazes(), ghosts="thesis", seed=0, lives=10**9, extra_life_every=None)
    rng = random.Random(0)
    ticks, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        for _ in range(1000):
            game.step(rng.randrange(4))
        ticks += 1000
    return {"ticks": ticks, "ticks_per_second": round(ticks / elapsed)}


def random_games(seconds: float) -> dict:
    mazes = bundled_mazes()
    rng = random.Random(1)
    games = ticks = 0
    start = time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        game = Game(mazes, seed=games)
        while not game.game_over:
            game.step(rng.randrange(4))
        games += 1
        ticks += game.tick
    return {"games": games, "games_per_second": round(games / elapsed, 1), "mean_ticks": round(ticks / games, 1)}


def socket_ticks(seconds: float) -> dict:
    server = PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0))
    threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
    sock = socket.create_connection(server.server_address[:2])
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    rng = random.Random(2)
    ticks, start = 0, time.perf_counter()
    try:
        while (elapsed := time.perf_counter() - start) < seconds:
            sock.sendall(pp.move(rng.randrange(4)))
            buf = b""
            while len(buf) < pp.TICK_REPLY_BYTES:
                buf += sock.recv(pp.TICK_REPLY_BYTES - len(buf))
            ticks += 1
            if pp.decode_tick(buf).events & 32:  # game over: a new game
                sock.sendall(bytes([pp.PacMsg.RESTART_LEVEL]))
                sock.recv(1)
    finally:
        sock.close()
        server.shutdown()
        server.server_close()
    return {"moves": ticks, "moves_per_second": round(ticks / elapsed)}


def gym_steps(env: gym.Env, seconds: float, seed: int) -> int:
    """Steps a second with random actions, resets (on episode end) included."""
    rng = np.random.default_rng(seed)
    n_actions = int(env.action_space.n)
    env.reset(seed=seed)
    steps, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        for action in rng.integers(n_actions, size=100).tolist():
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
        steps += 100
    return round(steps / elapsed)


def ale_env() -> gym.Env | None:
    """The ALE's Ms. Pac-Man one frame a step, or None without ``ale_py`` (an optional extra)."""
    try:
        import ale_py
    except ImportError:
        return None
    gym.register_envs(ale_py)
    return gym.make("ALE/MsPacman-v5", frameskip=1, repeat_action_probability=0.0)


def env_steps(seconds: float, repeats: int) -> dict:
    """Rounds of ours (symbolic, RGB) and the ALE's, interleaved so that a shared machine's load
    falls on all; the best and the median round of each, and ours over the ALE's."""
    gym.register_envs(arena.envs)
    envs = {obs: gym.make("arena/MsPacman-tile-v0", observation=obs) for obs in ("dict", "rgb")}
    ale = ale_env()
    if ale is not None:
        envs["ale"] = ale
    rounds: dict[str, list[int]] = {name: [] for name in envs}
    for k in range(repeats):
        for name, env in envs.items():
            rounds[name].append(gym_steps(env, seconds, seed=k))
    results = {
        name: {"best_steps_per_second": max(r), "median_steps_per_second": round(statistics.median(r))}
        for name, r in rounds.items()
    }
    if ale is None:
        results["ale"] = "skipped: ale_py is not installed (pip install ale-py)"
    else:
        for name in ("dict", "rgb"):
            for stat in ("best", "median"):
                ours, theirs = results[name][f"{stat}_steps_per_second"], results["ale"][f"{stat}_steps_per_second"]
                results[name][f"{stat}_over_ale"] = round(ours / theirs, 2)
    results["rgb"]["target_met"] = results["rgb"]["median_steps_per_second"] >= 10_000
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--repeats", type=int, default=3, help="rounds of the Gymnasium measurements")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    results = {
        "engine": engine_ticks(args.seconds),
        "random_agent": random_games(args.seconds),
        "socket_lock_step": socket_ticks(args.seconds),
    }
    for name, values in env_steps(args.seconds, args.repeats).items():
        results[{"dict": "env_symbolic", "rgb": "env_rgb", "ale": "ale_mspacman_v5"}[name]] = values
    results["engine"]["target_met"] = results["engine"]["ticks_per_second"] >= 20_000
    if args.json:
        print(json.dumps(results))
    else:
        for name, values in results.items():
            text = values if isinstance(values, str) else ", ".join(f"{k} {v}" for k, v in values.items())
            print(f"{name:>18}: {text}")


if __name__ == "__main__":
    main()
