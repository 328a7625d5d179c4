"""A game server of our own in this process, on a free loopback port, for commands that
play through the socket (training, benchmarks, tournaments).

>>> from arena.sim.birds import bundled_levels
>>> from arena.bots.client import BirdsClient
>>> with local_birds_server(bundled_levels("tutorial")[:1]) as (host, port):
...     with BirdsClient(host, port) as game:
...         game.configure(28888).levels
1
"""

from __future__ import annotations

import selectors
import socket
import socketserver
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from arena.server.birds import BirdsServer, ServerConfig
from arena.server.dialects import MODE_BYTE_WAIT


@contextmanager
def birds_server(
    levels: list[Path],
    seed: int = 0,
    record_dir: Path | None = None,
    port: int = 0,
    shot_noise: float = 0.0,
    play_seconds: float = 0.0,
    mode_byte_wait: float = MODE_BYTE_WAIT,
) -> Iterator[BirdsServer]:
    """An Angry Birds server over ``levels`` (simulated time) serving on 127.0.0.1 while the
    block runs (``port`` 0: a free one; ``server_address`` has it); shut down after it.
    ``play_seconds``: the round's time, counted in simulated seconds of shots (0: none);
    ``mode_byte_wait``: how long a first configure waits for a Science Birds mode byte (0 for
    our own client, which never sends one: docs/protocol.md, section 2)."""
    server = BirdsServer(
        ServerConfig(
            levels=list(levels),
            host="127.0.0.1",
            port=port,
            seed=seed,
            record_dir=record_dir,
            shot_noise=shot_noise,
            play_seconds=play_seconds,
            mode_byte_wait=mode_byte_wait,
        )
    )
    stop, stopper = socket.socketpair()
    serving = threading.Thread(target=serve_until, args=(server, stop), daemon=True)
    serving.start()
    try:
        yield server
    finally:
        stopper.send(b"\0")
        serving.join()
        server.server_close()
        stop.close()
        stopper.close()


def serve_until(server: socketserver.TCPServer, stop: socket.socket) -> None:
    """Accept ``server``'s connections until ``stop`` is readable: ``serve_forever``, but stopped at
    once (``serve_forever`` looks for its shutdown only every so often: a run's end waited for it)."""
    with selectors.DefaultSelector() as selector:
        selector.register(server, selectors.EVENT_READ)
        selector.register(stop, selectors.EVENT_READ)
        while not any(key.fileobj is stop for key, _ in selector.select()):
            server.handle_request()  # the connection waiting: accepted, served in a thread of its own


@contextmanager
def local_birds_server(
    levels: list[Path], seed: int = 0, record_dir: Path | None = None, port: int = 0, shot_noise: float = 0.0
) -> Iterator[tuple[str, int]]:
    """``(host, port)`` of :func:`birds_server` while the block runs."""
    with birds_server(levels, seed, record_dir, port, shot_noise) as server:
        yield server.server_address[:2]
