"""RL-PacMan's speed (issues 12, 27): training episodes per second (both phases, one core; target:
1000 + 800 episodes within 5 minutes), one game after another and ``--envs`` N games at once
(``arena train rl-pacman --envs N``), in the same run, with their ratio; the 10 features'
rows a second, batched over N games (bots/pacman/batch_state.py) and one game at a time
(``features(view).row``) on the same positions, with their ratio; the decision time per move,
median and p99, on the engine (features + table lookup) and through the socket in lock-step;
MCTS's decision time with a fixed iteration count (the evaluation's 50) and with the 40 ms
time budget. ``--parts`` picks some of these.

    python benchmarks/rl_pacman.py [--episodes-phase1 1000] [--episodes-phase2 800] [--envs 64]
                                   [--parts training features decisions socket mcts] [--json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import threading
import time

import numpy as np

from arena.bots.pacman.agent import RLPacman, shipped_model
from arena.bots.pacman.batch_state import BatchView, batch_rows
from arena.bots.pacman.graph import maze_graph
from arena.bots.pacman.mcts import MCTSConfig, MCTSPacman
from arena.bots.pacman.play import play_games
from arena.bots.pacman.state import features
from arena.pacman.batch_training import train_batched
from arena.pacman.episodes import GameObserver, single_life_game, train
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.pacman import bundled_maze_paths, bundled_mazes
from arena.sim.pacman.batch import BatchGame


def percentiles(ms: list[float]) -> dict:
    ms = sorted(ms)
    return {
        "moves": len(ms),
        "median_ms": round(statistics.median(ms), 4),
        "p99_ms": round(ms[min(len(ms) - 1, int(0.99 * len(ms)))], 4),
    }


def training(n1: int, n2: int, envs: int = 1) -> dict:
    """Both phases on the arcade's pink, seed 0: ``arena train rl-pacman [--envs N]``'s training."""
    agent = RLPacman(seed=0, learning=True)
    t0, c0 = time.perf_counter(), time.process_time()
    if envs == 1:
        p1, p2 = train(agent, bundled_mazes("arcade")[0], n1, n2, seed=0)
    else:
        p1, p2 = train_batched(agent, bundled_mazes("arcade")[0], n1, n2, envs, seed=0)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    steps = sum(e.steps for e in p1 + p2)
    return {
        "envs": envs,
        "episodes": n1 + n2,
        "seconds": round(wall, 2),
        "cpu_seconds": round(cpu, 2),
        "episodes_per_s": round((n1 + n2) / wall, 1),
        "steps_per_s": round(steps / wall),
    }


def trainings(n1: int, n2: int, envs: int) -> dict:
    """One game after another and ``envs`` at once, in this run; the ratios of their times."""
    one, many = training(n1, n2), training(n1, n2, envs)
    return {
        "envs_1": one,
        f"envs_{envs}": many,
        "wall_ratio": round(one["seconds"] / many["seconds"], 1),
        "cpu_ratio": round(one["cpu_seconds"] / many["cpu_seconds"], 1),
    }


def played_positions(n: int, ticks: int, seed: int = 0) -> list[BatchView]:
    """Positions of ``n`` single-life games on the arcade's pink with the thesis' ghosts, every tick of
    ``ticks``: she follows s5 four moves in five (else a random move), a lost or cleared game restarts."""
    maze = bundled_mazes("arcade")[0]
    g = maze_graph(tuple(maze.floor_rows))
    game = BatchGame([maze], n, rules="thesis", ghosts="thesis", lives=1, extra_life_every=None)
    rng = np.random.default_rng(seed)
    game.reset(np.arange(n), rng.integers(2**31, size=n).tolist())
    out = []
    for _ in range(ticks):
        arrays = (game.pac, game.pac_dir, game.ghost_node, game.ghost_dir, game.edible, game.pellet)
        view = BatchView(g, *(a.copy() for a in arrays))
        out.append(view)
        s5 = batch_rows(view) // 512
        game.step(np.where(rng.random(n) < 0.8, s5, rng.integers(4, size=n)))
        over = np.flatnonzero(game.game_over | (game.level > 0))
        game.reset(over, rng.integers(2**31, size=len(over)).tolist())
    return out


def feature_rows(envs: int, ticks: int = 300, single_views: int = 6000, repeats: int = 3) -> dict:
    """Feature rows a second on the same played positions: ``batch_rows`` over ``envs`` games a
    call, and ``features(view).row`` one view at a time (the first ``single_views`` of them);
    ``repeats`` interleaved rounds, the median of each (wall clock and CPU time) and their ratio."""
    positions = played_positions(envs, ticks)
    views = [v.view(i) for v in positions for i in range(envs)][:single_views]
    rounds: dict[str, list[tuple[float, float]]] = {"batched": [], "single": []}
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        for v in positions:
            batch_rows(v)
        rows = len(positions) * envs
        rounds["batched"].append((rows / (time.perf_counter() - t0), rows / (time.process_time() - c0)))
        t0, c0 = time.perf_counter(), time.process_time()
        for view in views:
            _ = features(view).row
        rounds["single"].append((len(views) / (time.perf_counter() - t0), len(views) / (time.process_time() - c0)))
    out: dict = {"envs": envs, "positions": len(positions) * envs}
    for name, r in rounds.items():
        out[f"{name}_rows_per_s"] = round(statistics.median(w for w, _ in r))
        out[f"{name}_rows_per_cpu_s"] = round(statistics.median(c for _, c in r))
    out["wall_ratio"] = round(out["batched_rows_per_s"] / out["single_rows_per_s"], 1)
    out["cpu_ratio"] = round(out["batched_rows_per_cpu_s"] / out["single_rows_per_cpu_s"], 1)
    return out


def engine_decisions(episodes: int = 30, agent=None) -> dict:
    agent, observer, ms = agent or RLPacman.load(shipped_model()), GameObserver(), []
    for k in range(episodes):
        game = single_life_game(bundled_mazes("arcade")[k % 3], k)
        while not game.game_over and game.level == 0:
            observation = observer(game)
            t0 = time.perf_counter()
            decision = agent.act(observation)
            ms.append(1000 * (time.perf_counter() - t0))
            game.step(decision.direction)
    return percentiles(ms)


def socket_decisions(games: int = 3) -> dict:
    server = PacmanServer(PacmanConfig(mazes=bundled_maze_paths("arcade"), port=0))
    threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
    try:
        host, port = server.server_address[:2]
        t0 = time.perf_counter()
        results = play_games(RLPacman.load(shipped_model()), host, port, games=games)
        wall = time.perf_counter() - t0
    finally:
        server.shutdown()
        server.server_close()
    out = percentiles([t for r in results for t in r.decision_ms])
    out["moves_per_s"] = round(sum(r.moves for r in results) / wall)
    return out


PARTS = ("training", "features", "decisions", "socket", "mcts")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--episodes-phase1", type=int, default=1000)
    ap.add_argument("--episodes-phase2", type=int, default=800)
    ap.add_argument("--envs", type=int, default=64, help="games at once for the batched training and features")
    ap.add_argument("--parts", nargs="+", choices=PARTS, default=list(PARTS))
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--mcts-episodes", type=int, default=3, help="single-life episodes timed per MCTS setting")
    args = ap.parse_args()
    report: dict = {}
    if "training" in args.parts:
        report["training"] = trainings(args.episodes_phase1, args.episodes_phase2, args.envs)
    if "features" in args.parts:
        report["feature_rows"] = feature_rows(args.envs)
    if "decisions" in args.parts:
        report["decision_engine"] = engine_decisions()
    if "socket" in args.parts:
        report["decision_socket_lockstep"] = socket_decisions()
    if "mcts" in args.parts:
        for name, config in (
            ("mcts_50_iterations", MCTSConfig(iterations=50)),
            ("mcts_40ms", MCTSConfig(budget_ms=40)),
        ):
            report[f"decision_engine_{name}"] = engine_decisions(args.mcts_episodes, MCTSPacman(config))
    print(json.dumps(report) if args.json else json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
