"""Ms. Pac-Man throughput (issue 6): engine ticks/s (four thesis ghosts; target >= 20,000 on one
core), games/s with a random agent, and lock-step ticks/s through the socket server on 127.0.0.1.

    python benchmarks/pacman.py [--seconds 3] [--json]
"""

from __future__ import annotations

import argparse
import json
import random
import socket
import threading
import time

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    results = {
        "engine": engine_ticks(args.seconds),
        "random_agent": random_games(args.seconds),
        "socket_lock_step": socket_ticks(args.seconds),
    }
    results["engine"]["target_met"] = results["engine"]["ticks_per_second"] >= 20_000
    if args.json:
        print(json.dumps(results))
    else:
        for name, values in results.items():
            print(f"{name:>18}: " + ", ".join(f"{k} {v}" for k, v in values.items()))


if __name__ == "__main__":
    main()
