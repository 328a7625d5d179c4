"""One connection's game: the level pack, the current world, its state and its shots."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from server import protocol as p
from server.protocol import GameState
from sim.birds import Level, Shot, ShotResult, World, level_sha256, load_any
from sim.birds.objects import GameObject, terrain_objects
from sim.birds.render import menu_frame, screenshot

STATES = {"PLAYING": GameState.PLAYING, "WON": GameState.WON, "LOST": GameState.LOST}
REALTIME_TICK = 1 / 60  # s between catch-ups while a real-time shot is in progress


class BirdsGame:
    """The game behind one connection. Shots run in simulated time unless ``realtime``."""

    def __init__(self, levels: list[Path], seed: int = 0, realtime: bool = False, shot_noise: float = 0.0,
                 stream: int = 0):
        self.paths = levels
        self.seed = seed
        self.realtime = realtime
        self.shot_noise = shot_noise
        self.stream = stream  # with shot noise, each connection's loads draw their own seeds
        self.world_seed = seed
        self.speed = 1  # simulation speed (Science Birds message 2), real-time mode only
        self.level_number = 1
        self.world: World | None = None
        self.score_kept = False  # the won level's score is on the scoreboard
        self._levels: dict[int, tuple[Level, str]] = {}  # level number -> (level, sha256 of its file)
        self._loads = 0
        self._frame: tuple[tuple, bytes] | None = None
        self._pending: Callable[[ShotResult], None] | None = None  # a fast shot still in flight
        self._shot_clock: tuple[float, float] | None = None  # (wall, sim) time at a real-time release

    # -- state ------------------------------------------------------------------

    @property
    def state(self) -> GameState:
        self._catch_up()
        return GameState.LEVEL_SELECTION if self.world is None else STATES[self.world.state]

    def level_score(self) -> int:
        self._catch_up()
        return self.world.score if self.world else 0

    def load(self, level: int) -> None:
        """Start 1-based ``level`` afresh (loadLevel and restartLevel). A real-time shot in
        flight is first caught up to the wall clock, so a win it reached by now counts."""
        self._catch_up()
        if level not in self._levels:
            path = self.paths[level - 1]
            self._levels[level] = (load_any(path), level_sha256(path))
        self._pending, self._shot_clock = None, None
        self.world_seed = self._world_seed()
        self.world = World(self._levels[level][0], self.world_seed, self.shot_noise)
        self.level_number, self.score_kept = level, False
        self._loads += 1

    @property
    def level_sha256(self) -> str:
        """The sha256 of the current level's file, as it was when the level was first loaded."""
        return self._levels[self.level_number][1]

    def _world_seed(self) -> int:
        """The server's seed itself for exact play, so every attempt at a level is the same
        game; with shot noise, a fresh seed per (connection, load) drawn from it, so
        attempts and connections are independent yet the record replays them."""
        if not self.shot_noise:
            return self.seed
        return int(np.random.SeedSequence([self.seed, self.stream, self._loads]).generate_state(1)[0])

    # -- shots ------------------------------------------------------------------

    def shot_problem(self, fx: int, fy: int, dx: int, dy: int) -> str | None:
        """Why a shot is not valid now (spec section 1), or None."""
        state = self.state
        if state != GameState.PLAYING:
            return f"the state is {state.name}, not PLAYING"
        if self.world.shot_in_progress:
            return "a shot is still in flight"
        if fx > 600 or fx + dx > 600:
            return f"fx = {fx}, fx + dx = {fx + dx}: both must be <= 600"
        if fy < 100 or fy + dy < 100:
            return f"fy = {fy}, fy + dy = {fy + dy}: both must be >= 100"
        return None

    def shoot(self, fx: int, fy: int, dx: int, dy: int, t1: int, t2: int, safe: bool,
              done: Callable[[ShotResult], None]) -> None:
        """Start a valid shot; a safe one is finished before returning, ``done`` gets its result."""
        self.world.begin_shot(Shot(fx, fy, dx, dy, t1, t2))
        self._pending = done
        if self.realtime:
            self._shot_clock = (time.monotonic(), self.world.time)
        if safe:
            self.finish_pending()

    def after_reply(self) -> None:
        """In simulated time a fast shot plays out right after its reply."""
        if not self.realtime:
            self.finish_pending()

    def finish_pending(self) -> None:
        """Play the shot in flight to its end (paced by the wall clock in real-time mode)."""
        if not self.realtime:
            self.settle()
        while self._pending is not None:
            self._catch_up()
            if self._pending is not None:
                time.sleep(REALTIME_TICK)

    def settle(self) -> None:
        """Play the shot in flight to its end at once, real time or not (the client is gone)."""
        if self._pending is None:
            return
        while not self.world.advance():
            pass
        self._shot_over()

    def _catch_up(self) -> None:
        """Real time: step the shot in flight up to the wall clock."""
        if self._pending is None or self._shot_clock is None:
            return
        wall0, sim0 = self._shot_clock
        target = sim0 + (time.monotonic() - wall0) * self.speed
        while self.world.time < target:
            if self.world.advance():
                self._shot_over()
                return

    def _shot_over(self) -> None:
        done, self._pending, self._shot_clock = self._pending, None, None
        done(self.world.last_result)

    # -- observations -----------------------------------------------------------

    def screenshot(self) -> bytes:
        """The doScreenShot reply, cached until the world changes."""
        self._catch_up()
        key = (self._loads, self.world.time if self.world else None)
        if self._frame is None or self._frame[0] != key:
            image = menu_frame() if self.world is None else screenshot(self.world)
            self._frame = (key, p.screenshot_reply(image))
        return self._frame[1]

    def symbolic(self) -> dict:
        """Ground truth in screenshot pixels (Science Birds message 61)."""
        self._catch_up()
        if self.world is None:
            return {"state": self.state.name, "level": self.level_number, "objects": []}
        w = self.world
        cam = w.camera
        x, y, bw, bh = cam.sling_box
        return {
            "state": self.state.name, "level": self.level_number, "score": w.score,
            "sling": {"x": x, "y": y, "w": bw, "h": bh}, "scale": cam.scale,
            "reference_point": list(cam.reference_point), "birds": list(w.waiting),
            "objects": [_pixels(o, cam) for o in w.objects()],
            "terrain": [_pixels(o, cam) for o in terrain_objects(w.level)],
            "ground": cam.to_screen(0, w.level.world.ground)[1],
        }


def _pixels(obj: GameObject, cam) -> dict:
    px, py = cam.to_screen(obj.x, obj.y)
    return {"id": obj.id, "kind": obj.kind, "type": obj.type, "shape": obj.shape,
            "x": round(px, 2), "y": round(py, 2), "angle": round(obj.angle, 4),
            "radius": round(obj.radius * cam.ppu, 2),
            "vertices": [[round(c, 2) for c in cam.to_screen(*v)] for v in obj.vertices]}
