"""One connection's game: the level pack, the current world, its state and its shots."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from arena.server import protocol as p
from arena.server.ground_truth import ground_truth
from arena.server.protocol import GameState
from arena.server.sb_protocol import MAX_GT_FRAMES
from arena.sim.birds import Level, Shot, ShotResult, World, load_any
from arena.sim.birds.render import menu_frame, screenshot
from arena.sim.birds.world import MAX_SHOT_STEPS

STATES = {"PLAYING": GameState.PLAYING, "WON": GameState.WON, "LOST": GameState.LOST}
REALTIME_TICK = 1 / 60  # s between catch-ups while a real-time shot is in progress


@dataclass
class LevelFile:
    """A level file as read, and the screenshot reply of its starting picture once drawn (a fresh
    world is a function of its level alone: the seed only turns launches)."""

    level: Level
    start: bytes | None = None


_FILES: dict[tuple[Path, int, int], LevelFile] = {}


def level_file(path: Path) -> LevelFile:
    """The level file at ``path``, read once per process while it is unchanged (the same size and
    modification time): a tournament starts a server per run over the same pack, each of whose
    connections restarts the same levels."""
    stat = path.stat()
    key = (path, stat.st_mtime_ns, stat.st_size)
    found = _FILES.get(key)
    if found is None:
        found = _FILES[key] = LevelFile(load_any(path))
    return found


class BirdsGame:
    """The game behind one connection. Shots run in simulated time unless ``realtime``."""

    def __init__(
        self, levels: list[Path], seed: int = 0, realtime: bool = False, shot_noise: float = 0.0, stream: int = 0
    ):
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
        self._end_told = True  # level_end has said how the level in play ended (none is loaded)
        self._levels: dict[int, LevelFile] = {}  # level number -> its file, read at its first load
        self._loads = 0
        self._frame: tuple[tuple, bytes] | None = None
        self._pending: Callable[[ShotResult], None] | None = None  # a fast shot still in flight
        self._shot_clock: tuple[float, float] | None = None  # (wall, sim) time at a real-time release
        self._level_birds: dict[int, int] = {}  # world id of a launched bird -> its index in the level's birds
        self._noise = np.random.default_rng([seed, stream])  # the noisy ground truths' generator

    # -- state ------------------------------------------------------------------

    @property
    def state(self) -> GameState:
        self._catch_up()
        return GameState.LEVEL_SELECTION if self.world is None else STATES[self.world.state]

    @property
    def reference_point(self) -> tuple[int, int]:
        """Where the bird leaves the sling, in screenshot pixels ((0, 0) before a level is loaded)."""
        return self.world.camera.reference_point if self.world else (0, 0)

    @property
    def _loaded(self) -> World:
        """The world of the loaded level (a shot needs one)."""
        if self.world is None:
            raise RuntimeError("no level is loaded")
        return self.world

    @property
    def shots(self) -> int:
        """The shots fired since the level was (re)loaded."""
        return len(self._level_birds)

    def level_end(self, left: bool = False) -> str | None:
        """How the level in play ended, once per load (docs/protocol.md, section 12): "level 2 won,
        score 31000, 2 shots" once its last shot has ended it WON or LOST, or "level 2 left, ..." if
        ``left`` (restarted, another level loaded, the client gone) before that; else None."""
        state = self.state
        ended = state in (GameState.WON, GameState.LOST)
        if self._end_told or not (ended or left):
            return None
        self._end_told = True
        outcome = state.name.lower() if ended else "left"
        return f"level {self.level_number} {outcome}, score {self.level_score()}, {self.shots} shots"

    def level_score(self) -> int:
        self._catch_up()
        return self.world.score if self.world else 0

    def load(self, level: int) -> None:
        """Start 1-based ``level`` afresh (loadLevel and restartLevel). A real-time shot in
        flight is first caught up to the wall clock, so a win it reached by now counts."""
        self._catch_up()
        if level not in self._levels:
            self._levels[level] = level_file(Path(self.paths[level - 1]))
        self._pending, self._shot_clock = None, None
        self.world_seed = self._world_seed()
        self.world = World(self._levels[level].level, self.world_seed, self.shot_noise)
        self.level_number, self.score_kept, self._end_told = level, False, False
        self._level_birds = {}
        self._loads += 1

    def _world_seed(self) -> int:
        """The server's seed itself for exact play, so every attempt at a level is the same
        game; with shot noise, a fresh seed per (connection, load) drawn from it, so
        attempts and connections are independent yet the record replays them."""
        if not self.shot_noise:
            return self.seed
        return int(np.random.SeedSequence([self.seed, self.stream, self._loads]).generate_state(1)[0])

    # -- shots ------------------------------------------------------------------

    def shot_problem(self, fx: int, fy: int, dx: int, dy: int) -> str | None:
        """Why a shot is not valid now (docs/protocol.md, section 7), or None."""
        state = self.state
        if state != GameState.PLAYING:
            return f"the state is {state.name}, not PLAYING"
        if self._loaded.shot_in_progress:
            return "a shot is still in flight"
        return p.shot_out_of_bounds(fx, fy, dx, dy)

    def shoot(
        self, fx: int, fy: int, dx: int, dy: int, t1: int, t2: int, safe: bool, done: Callable[[ShotResult], None]
    ) -> None:
        """Start a valid shot; a safe one is finished before returning, ``done`` gets its result."""
        world = self._loaded
        bird = world.begin_shot(Shot(fx, fy, dx, dy, t1, t2))
        self._level_birds[bird.id] = len(world.level.birds) - len(world.waiting) - 1
        self._pending = done
        if self.realtime:
            self._shot_clock = (time.monotonic(), world.time)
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
        self._loaded.advance(MAX_SHOT_STEPS)  # (a shot ends within them)
        self._shot_over()

    def _catch_up(self) -> None:
        """Real time: step the shot in flight up to the wall clock."""
        if self._pending is None or self._shot_clock is None:
            return
        wall0, sim0 = self._shot_clock
        target = sim0 + (time.monotonic() - wall0) * self.speed
        world = self._loaded
        while world.time < target:
            if world.advance():
                self._shot_over()
                return

    def _shot_over(self) -> None:
        done, self._pending, self._shot_clock = self._pending, None, None
        result = self._loaded.last_result
        assert done is not None and result is not None  # called as the pending shot ends
        done(result)

    # -- observations -----------------------------------------------------------

    def screenshot(self) -> bytes:
        """The doScreenShot reply, cached until the world changes; a level's starting picture
        (loaded, nothing shot yet) is drawn once per process (:class:`LevelFile`)."""
        self._catch_up()
        world = self.world
        key = (self._loads, world.time if world else None)
        if self._frame is None or self._frame[0] != key:
            fresh = world is not None and world.time == 0 and not self._level_birds
            file = self._levels[self.level_number] if fresh else None
            reply = file.start if file else None
            if reply is None:
                reply = p.screenshot_reply(menu_frame() if world is None else screenshot(world))
                if file:
                    file.start = reply
            self._frame = (key, reply)
        return self._frame[1]

    def ground_truth(self, dev: bool = False, noisy: bool = False) -> list[dict]:
        """The Science Birds ground truth now (server/ground_truth.py); ``noisy`` draws the
        noise from the connection's seeded generator."""
        self._catch_up()
        return ground_truth(self.world, self._level_birds, dev, self._noise if noisy else None)

    def record_shot(
        self,
        fx: int,
        fy: int,
        dx: int,
        dy: int,
        t1: int,
        t2: int,
        every: int,
        dev: bool,
        noisy: bool,
        done: Callable[[ShotResult], None],
    ) -> list[list[dict]]:
        """A valid shot played to its end at once, with a ground truth after every ``every``
        simulation steps from the release (at most MAX_GT_FRAMES)."""
        self.shoot(fx, fy, dx, dy, t1, t2, False, done)
        self._shot_clock = None  # played at once, real time or not
        frames: list[list[dict]] = []
        steps = 0
        world = self._loaded
        while self._pending is not None:
            over = world.advance()
            steps += 1
            if steps % every == 0 and len(frames) < MAX_GT_FRAMES:
                frames.append(ground_truth(self.world, self._level_birds, dev, self._noise if noisy else None))
            if over:
                self._shot_over()
        return frames
