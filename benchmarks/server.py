"""The Angry Birds server on loopback: screenshot latency, fast-shot latency, 64 clients.

Starts ``arena serve birds`` in a child process (so its memory is its own), then:

1. screenshot round trip (request to the last byte of the 1.2 MB reply), median and
   p95 over ``--shots`` requests, and the throughput in frames per second, for frames
   the server must render and for repeated frames it has cached;
2. a fast shot on a 60-body level: the time to its reply, and the time until the
   server answers the next request (the shot simulated to its end);
3. 64 clients at once, each configuring, loading a level, taking screenshots and
   shooting until its level is won or lost: errors, wall time, and the server's
   resident memory (VmRSS) while the 64 games are live.

    python benchmarks/server.py [--shots 200]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from sim_birds import tower_level  # benchmarks/sim_birds.py

from arena.bots.client import BirdsClient
from arena.server.protocol import GameState


def start_server(levels: Path, port: int) -> subprocess.Popen:
    proc = subprocess.Popen(
        [sys.executable, "-m", "arena", "serve", "birds", "--port", str(port), "--levels", str(levels)],
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        try:
            with BirdsClient(port=port, timeout=2) as c:
                c.level_count()
            return proc
        except OSError:
            time.sleep(0.1)
    proc.kill()
    raise RuntimeError("the server did not start")


def reference_point(client: BirdsClient) -> tuple[int, int]:
    """The sling's reference point from the ground truth's Slingshot box (x + 0.5 w, y + 0.65 w)."""
    truth, _ = client.ground_truth()
    (sling,) = [f for f in truth[0]["features"] if f["properties"]["label"] == "Slingshot"]
    (x, y), _, (x2, _) = sling["geometry"]["coordinates"][0][:3]
    return int(x + 0.5 * (x2 - x)), int(y + 0.65 * (x2 - x))


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def screenshot_latency(port: int, n: int) -> None:
    """Round trips of a freshly rendered frame (the level reloaded, untimed, before each)
    and of a repeated one (the server sends its cached frame)."""
    with BirdsClient(port=port) as c:
        c.configure(1)
        for label, reload in (("rendered", True), ("repeated", False)):
            c.load_level(2)
            c.screenshot()
            times = []
            for _ in range(n):
                if reload:
                    c.load_level(2)
                t0 = time.perf_counter()
                c.screenshot()
                times.append(time.perf_counter() - t0)
            times.sort()
            print(
                f"screenshot round trip, {label}: median {statistics.median(times) * 1000:.2f} ms, "
                f"p95 {times[int(0.95 * len(times))] * 1000:.2f} ms, {len(times) / sum(times):.0f} frames/s"
            )


def fast_shot_latency(port: int, level: int, n: int = 5) -> None:
    replies, settled = [], []
    with BirdsClient(port=port) as c:
        c.configure(2)
        for k in range(n):
            c.load_level(level)
            ref = reference_point(c)
            t0 = time.perf_counter()
            c.shoot(ref[0], ref[1], -400 + 20 * k, 300, 0, 0, fast=True)
            replies.append(time.perf_counter() - t0)
            c.state()  # answered once the shot has been simulated to its end
            settled.append(time.perf_counter() - t0)
    print(
        f"fast shot on the 60-body level: reply after median {statistics.median(replies) * 1000:.2f} ms; "
        f"next request answered after median {statistics.median(settled) * 1000:.0f} ms "
        f"(the whole shot simulated), max {max(settled) * 1000:.0f} ms"
    )


def many_clients(port: int, pid: int, levels: int, clients: int = 64) -> None:
    errors, barrier, peak = [], threading.Barrier(clients + 1), [0.0]

    def play(k: int) -> None:
        try:
            with BirdsClient(port=port, timeout=120) as c:
                c.configure(100 + k)
                c.load_level(1 + k % levels)
                c.screenshot()
                barrier.wait()  # every game is live now
                barrier.wait()  # memory measured
                ref = reference_point(c)
                shots = 0
                while c.state() == GameState.PLAYING:
                    c.shoot(ref[0], ref[1], -350 - 7 * (k + shots), 250 + 11 * shots, 0, 0)
                    c.screenshot()
                    shots += 1
        except Exception as e:  # noqa: BLE001 - counted and reported
            errors.append(f"client {k}: {e!r}")

    threads = [threading.Thread(target=play, args=(k,)) for k in range(clients)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    barrier.wait()
    peak[0] = rss_mb(pid)
    barrier.wait()
    for t in threads:
        t.join()
    wall = time.perf_counter() - t0
    print(
        f"{clients} clients, each playing one level to its end: {len(errors)} errors, {wall:.1f} s wall, "
        f"server resident memory with {clients} live games {peak[0]:.0f} MB (after: {rss_mb(pid):.0f} MB)"
    )
    for e in errors[:5]:
        print("  ", e)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--shots", type=int, default=200, help="screenshots to time")
    parser.add_argument("--port", type=int, default=2204)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        levels = Path(folder)
        for towers, floors in ((2, 3), (4, 5), (3, 4)):  # 20, 64 and 39 bodies
            doc = tower_level(towers, floors)
            (levels / f"{doc['name']}.json").write_text(json.dumps(doc))
        proc = start_server(levels, args.port)
        try:
            screenshot_latency(args.port, args.shots)
            fast_shot_latency(args.port, level=3)  # sorted by name: towers-4x5 (64 bodies) is third
            many_clients(args.port, proc.pid, levels=3)
        finally:
            proc.terminate()
            proc.wait(10)


if __name__ == "__main__":
    main()
