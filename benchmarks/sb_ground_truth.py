"""The Science Birds ground truth on a 60-body level: its size, and the time per request.

A 60-body level (six two-post towers of three floors, a pig in each: 54 blocks, 6 pigs,
3 birds waiting) is served on loopback by a server in this process, to one Science
Birds connection. Reported: the bytes of a ground-truth block, the round trip of 62
(exact, ``--dev``), 64 (noisy), 61 (with the 1.2 MB screenshot) as median and p95 over
``--requests`` requests, the time to build one ground truth without the socket, and
the reply of a shot-and-record (38) with a ground truth every frame.

    python benchmarks/sb_ground_truth.py [--requests 200]
"""

from __future__ import annotations

import argparse
import json
import socket
import statistics
import struct
import tempfile
import threading
import time
from pathlib import Path

from sim_birds import tower_level  # benchmarks/sim_birds.py

from arena.server import sb_protocol as sb
from arena.server.birds import BirdsServer, ServerConfig
from arena.server.game import BirdsGame


def read(sock: socket.socket, n: int) -> bytes:
    buf = bytearray()
    while len(buf) < n:
        chunk = sock.recv(min(n - len(buf), 1 << 20))
        if not chunk:
            raise ConnectionError("closed")
        buf += chunk
    return bytes(buf)


def gt_reply(sock: socket.socket, screenshot: bool) -> int:
    """Read one ground-truth block (and the screenshot after it); the block's bytes."""
    n = struct.unpack(">I", read(sock, 4))[0]
    sb.decode_gt_payload(read(sock, n))
    if screenshot:
        w, h = struct.unpack(">II", read(sock, 8))
        read(sock, w * h * 3)
    return 4 + n


def timed(sock: socket.socket, msg: int, n: int) -> tuple[list[float], int]:
    times, size = [], 0
    for _ in range(n):
        t0 = time.perf_counter()
        sock.sendall(bytes([msg]))
        size = gt_reply(sock, msg in (61, 63))
        times.append(time.perf_counter() - t0)
    return sorted(times), size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--requests", type=int, default=200)
    args = parser.parse_args()
    doc = tower_level(6, 3)
    print(f"level {doc['name']}: {len(doc['blocks'])} blocks, {len(doc['pigs'])} pigs, {len(doc['birds'])} birds")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "towers.json"
        path.write_text(json.dumps(doc))
        server = BirdsServer(ServerConfig(levels=[path], port=0, dev=True))
        threading.Thread(target=server.serve_forever, daemon=True).start()
        try:
            with socket.create_connection(server.server_address[:2]) as sock:
                sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                sock.sendall(sb.configure(1, 1))
                read(sock, 3)
                sock.sendall(bytes([51]) + struct.pack(">I", 1))
                assert read(sock, 1) == b"\x01"
                for msg, what in (
                    (62, "exact, no screenshot"),
                    (64, "noisy, no screenshot"),
                    (61, "exact, with screenshot"),
                ):
                    times, size = timed(sock, msg, args.requests)
                    print(
                        f"{msg} ({what}): ground truth {size} bytes; round trip median "
                        f"{statistics.median(times) * 1000:.2f} ms, p95 {times[int(0.95 * len(times))] * 1000:.2f} ms"
                    )
                sock.sendall(sb.record_shot(-200, 600, 0, 0, 1))
                t0 = time.perf_counter()
                count = struct.unpack(">I", read(sock, 4))[0]
                total = sum(gt_reply(sock, False) for _ in range(count))
                print(
                    f"38 every frame: {count} ground truths, {total / 1e6:.2f} MB, "
                    f"{(time.perf_counter() - t0) * 1000:.0f} ms to the last byte"
                )
        finally:
            server.shutdown()
            server.server_close()
        game = BirdsGame([path])
        game.load(1)
        times = []
        for _ in range(args.requests):
            t0 = time.perf_counter()
            game.ground_truth(dev=True)
            times.append(time.perf_counter() - t0)
        print(f"one ground truth built in process: median {statistics.median(times) * 1000:.2f} ms")


if __name__ == "__main__":
    main()
