"""The live page of a running game server (``arena serve birds --watch [PORT]``, ``serve pacman``).

A page on ``http://HOST:PORT/`` (the game server's host, 127.0.0.1 by default) shows every
connection: its team, level, shots and score as they happen, its last shot, and the latest
screenshot it was sent (docs/tournaments-and-replays.md, section 7.2). The browser keeps one
request open, ``/events``, a stream of server-sent events (the standard library's
``http.server``; the page is ``server/watch.html``).

The game server never waits for the page:

- Every event a connection records (server/connection.py, ``record``) updates that
  connection's facts under a lock held only to change a few fields, page or no page.
- A frame (:meth:`Watch.frame`: the screenshot reply the game already made for its client)
  is kept only while a page is open, in one slot per connection that the next frame
  replaces; if a page's thread holds the lock at that moment, the frame is dropped, never
  queued. Encoding it as PNG is done by the page's thread, at most ``FRAME_SECONDS`` apart.
"""

from __future__ import annotations

import base64
import json
import logging
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib.resources import files

import cv2
import numpy as np

from arena.server.protocol import decode_screenshot_header

log = logging.getLogger("arena.server")
PAGE = "watch.html"  # package data of arena.server
FRAME_SECONDS = 0.1  # the least time between two frames of a connection sent to a page
KEEPALIVE = 1.0  # s: a comment on an idle stream, so that a closed page is noticed (within two)


class Watch:
    """What the live page shows: per connection, its facts and (while a page is open) its latest frame."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._changed = threading.Condition(self._lock)
        self._facts: dict[int, dict] = {}  # connection number -> its facts, each with its "version"
        self._frames: dict[int, tuple[int, bytes]] = {}  # connection number -> (version, screenshot reply)
        self._kept_at: dict[int, float] = {}  # connection number -> when its last frame was kept (monotonic)
        self._version = 0
        self.pages = 0  # pages open now

    def event(self, connection: int, event: str, fields: dict) -> None:
        """A connection's recorded ``event`` (server/records.py's events) with its fields."""
        with self._lock:
            facts = self._facts.setdefault(connection, {"connection": connection, "shots": 0, "games": 0})
            _apply(facts, event, fields)
            self._version += 1
            facts["version"] = self._version
            self._changed.notify_all()

    def frame(self, connection: int, reply: bytes) -> None:
        """The screenshot reply a connection's client was sent: kept for an open page, else
        (or if the lock is taken) dropped. Never blocks."""
        if not self.pages or not self._lock.acquire(blocking=False):
            return
        try:
            self._version += 1
            self._frames[connection] = (self._version, reply)
            self._kept_at[connection] = time.monotonic()
            self._changed.notify_all()
        finally:
            self._lock.release()

    def wants_frame(self, connection: int) -> bool:
        """Whether a frame of ``connection`` would be shown now: a page is open and the last
        kept frame is older than ``FRAME_SECONDS`` (for a server that renders one only for the page)."""
        return bool(self.pages) and time.monotonic() - self._kept_at.get(connection, 0.0) >= FRAME_SECONDS

    def changes(self, seen: int, timeout: float) -> tuple[int, list[dict], dict[int, bytes]]:
        """The facts and frames newer than version ``seen`` (waiting up to ``timeout`` s for one),
        and the version they bring the caller to."""
        with self._lock:
            self._changed.wait_for(lambda: self._version > seen, timeout)
            facts = [dict(f) for f in self._facts.values() if f["version"] > seen]
            frames = {c: r for c, (v, r) in self._frames.items() if v > seen}
            return self._version, facts, frames

    def opened(self) -> None:
        with self._lock:
            self.pages += 1

    def closed(self) -> None:
        with self._lock:
            self.pages -= 1
            if not self.pages:
                self._frames.clear()  # nobody watches: no frame is kept


def _apply(facts: dict, event: str, fields: dict) -> None:
    """A connection's facts after one of its events (both games')."""
    if event == "connect":
        facts.update(peer=fields.get("peer"), connected=True)
    elif event == "configure" and fields.get("accepted"):
        facts["team"] = fields["team"]
    elif event in ("load_level", "restart"):
        facts.update(level=fields["level"], level_shots=0, score=0)
    elif event == "shot" and fields.get("accepted"):
        facts["shots"] += 1
        facts["level_shots"] = facts.get("level_shots", 0) + 1
        facts["score"] = fields["score"]
        keys = ("level", "dx", "dy", "t2", "score", "outcome")
        facts["last_shot"] = {k: fields[k] for k in keys if k in fields}
    elif event == "score":
        facts["best"] = fields["best"]
    elif event == "new_game":
        facts["games"] += 1
        facts.update(level=fields["start_maze"], score=0)
    elif event == "ticks" and fields["ticks"]:
        tick, move, score, lives, _ = fields["ticks"][-1]
        facts.update(tick=tick, move=move, score=score, lives=lives)
    elif event == "game":
        facts.update(score=fields["score"], best=fields.get("best"))
    elif event == "disconnect":
        facts["connected"] = False


def png_data_url(reply: bytes) -> str:
    """A screenshot reply (``[w][h]`` then RGB, docs/protocol.md) as a PNG data URL."""
    w, h = decode_screenshot_header(reply[:8])
    rgb = np.frombuffer(reply, np.uint8, w * h * 3, 8).reshape(h, w, 3)
    ok, png = cv2.imencode(".png", np.ascontiguousarray(rgb[:, :, ::-1]), [cv2.IMWRITE_PNG_COMPRESSION, 1])
    return "data:image/png;base64," + base64.b64encode(png.tobytes()).decode("ascii")


class WatchPage(ThreadingHTTPServer):
    """The page's HTTP server: ``/`` the page, ``/events`` the stream. ``server_address`` has the bound port."""

    daemon_threads = True
    allow_reuse_address = True

    def __init__(self, watch: Watch, game: str, host: str = "127.0.0.1", port: int = 0):
        self.watch, self.game = watch, game
        self.page = (files("arena.server") / PAGE).read_text(encoding="utf-8")
        super().__init__((host, port), _Handler)

    @property
    def url(self) -> str:
        host, port = self.server_address[:2]
        return f"http://{host!s}:{port}/"


class _Handler(BaseHTTPRequestHandler):
    server: WatchPage

    def log_message(self, format: str, *args) -> None:  # the game server's log, at DEBUG
        log.debug("watch page: %s", format % args)

    def do_GET(self) -> None:
        if self.path == "/":
            body = self.server.page.replace("/*GAME*/null", json.dumps(self.server.game)).encode()
            self.send_response(200)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)
        elif self.path == "/events":
            self._stream()
        else:
            self.send_error(404)

    def _stream(self) -> None:
        """Server-sent events until the page goes: each changed connection's facts, with its
        frame when one came (at most one a ``FRAME_SECONDS`` per connection; the others dropped)."""
        watch = self.server.watch
        self.send_response(200)
        self.send_header("Content-Type", "text/event-stream")
        self.send_header("Cache-Control", "no-cache")
        self.end_headers()
        watch.opened()
        seen = 0
        sent_at: dict[int, float] = {}  # when each connection's last frame went to this page
        due: dict[int, bytes] = {}  # the latest frame of a connection not sent yet
        try:
            while True:
                version, facts, frames = watch.changes(seen, FRAME_SECONDS if due else KEEPALIVE)
                if version == seen and not due:
                    self.wfile.write(b": still here\n\n")
                for f in facts:
                    self._send("connection", f)
                due.update(frames)
                now = time.monotonic()
                for connection in [c for c in due if now - sent_at.get(c, 0.0) >= FRAME_SECONDS]:
                    sent_at[connection] = now
                    self._send("frame", {"connection": connection, "frame": png_data_url(due.pop(connection))})
                self.wfile.flush()
                seen = version
        except OSError:  # the page was closed
            pass
        finally:
            watch.closed()

    def _send(self, kind: str, data: dict) -> None:
        self.wfile.write(f"event: {kind}\ndata: {json.dumps(data)}\n\n".encode())


def start_page(watch: Watch, game: str, host: str = "127.0.0.1", port: int = 0) -> WatchPage:
    """The live page served from a thread of its own (stop it with ``shutdown()``)."""
    page = WatchPage(watch, game, host, port)
    threading.Thread(target=page.serve_forever, kwargs={"poll_interval": 0.2}, daemon=True).start()
    return page
