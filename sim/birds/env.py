"""``arena/AngryBirds-v0`` (registered by ``arena.envs``): one level of the simulator as a Gymnasium environment.

One step is one shot, played on the same ``World`` the server runs, from the
reference point the level's sling gives (``Camera.of(level)``, as the server's shots
start there). The action is a ``Box`` of three numbers:

- ``release angle``, radians in [-pi/2, pi/2]: the angle of the drag vector,
  ``theta_r = atan2(dy, -dx)`` (docs/vision.md, section 6; positive launches upwards);
- ``drag``, in [0, 1]: the fraction of the full-speed drag, ``0.4 s`` pixels (``s`` the
  sling's scale); shorter drags launch proportionally slower;
- ``tap``, in [0, 1]: when the bird's ability fires, as a fraction of its flight time,
  the time the planned parabola takes to come back to the reference point's height
  (``2 v sin(phi)`` time units of 815 ms, at least one unit); 0 is no tap.

Observation: the 840 x 480 RGB screenshot (default), or with
``observation="symbolic"`` the ground truth as fixed-shape arrays::

    objects  (max_objects, 8) float32  kind, type, shape, x, y, angle, width, height
    count    Discrete(max_objects + 1) rows of ``objects`` in use (the rest are zeros)
    birds    (MAX_BIRDS,) int64        the birds still to shoot, sling first (0: none)

with codes 1.. into ``KINDS``, ``TYPES`` and ``SHAPES``, positions and sizes in
screenshot pixels, angles in radians. Reward: the score the shot gained, including the
10,000 per unused bird when it wins the level (as the server scores it). Terminated
when the level is WON or LOST. ``reset(seed=...)`` seeds the world (the blue bird's
split and, with ``shot_noise``, each launch's error).

>>> env = AngryBirdsEnv()
>>> obs, info = env.reset(seed=0)
>>> obs.shape, info["birds"]
((480, 840, 3), ['red', 'red', 'red'])
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from arena.sim.birds.camera import SCREEN_HEIGHT, SCREEN_WIDTH
from arena.sim.birds.launch import Shot
from arena.sim.birds.level import Level
from arena.sim.birds.level_files import bundled_levels, load_any
from arena.sim.birds.render import screenshot
from arena.sim.birds.shapes import BIRD_RADIUS, BLOCKS, PIG_RADIUS
from arena.sim.birds.world import World
from arena.vision import planner_model

KINDS = ("block", "pig", "tnt", "bird", "egg")
TYPES = ("wood", "ice", "stone", *PIG_RADIUS, *BIRD_RADIUS)
SHAPES = (*BLOCKS, "pig", "tnt", "bird", "egg")
MAX_BIRDS = 16
COORDINATE_LIMIT = 10_000.0  # px: positions are clipped to +-this (bodies leave 1 unit past the world)


class AngryBirdsEnv(gym.Env):
    """See the module docstring. The level: ``level`` (a ``Level`` or a level file), or
    ``pack`` and ``index`` (0-based) of a bundled pack; by default the first tutorial level."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(
        self,
        level: Level | str | Path | None = None,
        pack: str = "tutorial",
        index: int = 0,
        observation: str = "rgb",
        max_objects: int = 128,
        shot_noise: float = 0.0,
        render_mode: str | None = None,
    ):
        if level is None:
            files = bundled_levels(pack)
            if not 0 <= index < len(files):
                raise ValueError(f"pack {pack!r} has {len(files)} levels: no index {index}")
            level = files[index]
        self.level = level if isinstance(level, Level) else load_any(level)
        if observation not in ("rgb", "symbolic"):
            raise ValueError(f"observation is 'rgb' or 'symbolic', not {observation!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"unsupported render mode {render_mode!r}")
        if len(self.level.birds) > MAX_BIRDS:
            raise ValueError(f"level {self.level.name} has {len(self.level.birds)} birds, at most {MAX_BIRDS}")
        self.observation_mode, self.max_objects = observation, max_objects
        self.shot_noise, self.render_mode = shot_noise, render_mode
        self.action_space = spaces.Box(
            np.array([-math.pi / 2, 0, 0], np.float32), np.array([math.pi / 2, 1, 1], np.float32), dtype=np.float32
        )
        if observation == "rgb":
            self.observation_space = spaces.Box(0, 255, (SCREEN_HEIGHT, SCREEN_WIDTH, 3), np.uint8)
        else:
            self.observation_space = spaces.Dict(
                {
                    "objects": spaces.Box(-COORDINATE_LIMIT, COORDINATE_LIMIT, (max_objects, 8), np.float32),
                    "count": spaces.Discrete(max_objects + 1),
                    "birds": spaces.Box(0, len(BIRD_RADIUS), (MAX_BIRDS,), np.int64),
                }
            )
        self.world = World(self.level, 0, shot_noise)

    # -- actions --------------------------------------------------------------------

    def shot(self, action: Any) -> Shot:
        """The wire shot of an action: from the reference point, drag and tap in pixels and ms."""
        theta, drag, tap = (float(a) for a in action)
        cam = self.world.camera
        fx, fy = cam.reference_point
        pixels = drag * planner_model.STRETCH * cam.scale
        dx, dy = -pixels * math.cos(theta), pixels * math.sin(theta)
        t2 = 0
        if tap > 0 and pixels > 0:
            v = planner_model.launch_speed(theta, pixels, cam.scale)
            flight_ms = planner_model.TIME_UNIT_MS * max(1.0, 2 * v * math.sin(planner_model.flight_angle(theta)))
            t2 = max(1, round(planner_model.pullback_ms(v) + tap * flight_ms))
        return Shot(fx, fy, dx, dy, 0, t2)

    # -- observations ---------------------------------------------------------------

    def _observation(self) -> Any:
        if self.observation_mode == "rgb":
            return screenshot(self.world)
        objects = self.world.objects()
        if len(objects) > self.max_objects:
            raise ValueError(
                f"level {self.level.name}: {len(objects)} objects, more than max_objects="
                f"{self.max_objects}; make the environment with a larger max_objects"
            )
        table = np.zeros((self.max_objects, 8), np.float32)
        cam = self.world.camera
        for row, o in zip(table, objects):
            x0, y0, x1, y1 = o.bounds()
            px, py = cam.to_screen(o.x, o.y)
            row[:] = (
                KINDS.index(o.kind) + 1,
                TYPES.index(o.type) + 1 if o.type else 0,
                SHAPES.index(o.shape) + 1,
                px,
                py,
                math.remainder(o.angle, 2 * math.pi),
                (x1 - x0) * cam.ppu,
                (y1 - y0) * cam.ppu,
            )
        np.clip(table, -COORDINATE_LIMIT, COORDINATE_LIMIT, out=table)
        birds = np.zeros(MAX_BIRDS, np.int64)
        birds[: len(self.world.waiting)] = [list(BIRD_RADIUS).index(b) + 1 for b in self.world.waiting]
        return {"objects": table, "count": len(objects), "birds": birds}

    def _info(self) -> dict[str, Any]:
        w = self.world
        return {
            "score": w.score,
            "state": w.state,
            "birds": list(w.waiting),
            "pigs": w.pigs_left,
            "level": self.level.name,
        }

    # -- the Gymnasium interface ----------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.world = World(self.level, int(self.np_random.integers(2**31 - 1)), self.shot_noise)
        return self._observation(), self._info()

    def step(self, action):
        action = np.asarray(action, np.float32)
        if not self.action_space.contains(action):
            raise ValueError(f"action {action!r} is not in {self.action_space}")
        if self.world.state != "PLAYING":
            raise RuntimeError(f"the level is {self.world.state}: call reset() before the next shot")
        result = self.world.shoot(self.shot(action))
        info = self._info() | {"destroyed": len(result.destroyed), "sim_seconds": result.sim_seconds}
        return self._observation(), float(result.shot_score), result.outcome != "PLAYING", False, info

    def render(self):
        return screenshot(self.world)
