"""RL-PacMan's speed (issue 12): training episodes per second (both phases, one core; target:
1000 + 800 episodes within 5 minutes) and the decision time per move, median and p99, on the
engine (features + table lookup) and through the socket in lock-step; MCTS's decision time
with a fixed iteration count (the evaluation's 50) and with the 40 ms time budget.

    python benchmarks/rl_pacman.py [--episodes-phase1 1000] [--episodes-phase2 800] [--json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import threading
import time

from arena.bots.pacman.agent import RLPacman, shipped_model
from arena.bots.pacman.mcts import MCTSConfig, MCTSPacman
from arena.bots.pacman.play import play_games
from arena.pacman.episodes import GameObserver, single_life_game, train
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.pacman import bundled_maze_paths, bundled_mazes


def percentiles(ms: list[float]) -> dict:
    ms = sorted(ms)
    return {
        "moves": len(ms),
        "median_ms": round(statistics.median(ms), 4),
        "p99_ms": round(ms[min(len(ms) - 1, int(0.99 * len(ms)))], 4),
    }


def training(n1: int, n2: int) -> dict:
    agent = RLPacman(seed=0, learning=True)
    t0 = time.perf_counter()
    p1, p2 = train(agent, bundled_mazes("arcade")[0], n1, n2, seed=0)
    wall = time.perf_counter() - t0
    steps = sum(e.steps for e in p1 + p2)
    return {
        "episodes": n1 + n2,
        "seconds": round(wall, 2),
        "episodes_per_s": round((n1 + n2) / wall, 1),
        "steps_per_s": round(steps / wall),
    }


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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--episodes-phase1", type=int, default=1000)
    ap.add_argument("--episodes-phase2", type=int, default=800)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--mcts-episodes", type=int, default=3, help="single-life episodes timed per MCTS setting")
    args = ap.parse_args()
    report = {
        "training": training(args.episodes_phase1, args.episodes_phase2),
        "decision_engine": engine_decisions(),
        "decision_socket_lockstep": socket_decisions(),
    }
    for name, config in (("mcts_50_iterations", MCTSConfig(iterations=50)), ("mcts_40ms", MCTSConfig(budget_ms=40))):
        report[f"decision_engine_{name}"] = engine_decisions(args.mcts_episodes, MCTSPacman(config))
    print(json.dumps(report) if args.json else json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
