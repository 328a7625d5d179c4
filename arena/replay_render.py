"""A replayed Angry Birds game as an animated GIF or PNG frames (``arena replay --render``).

Each accepted shot of the record is re-simulated and filmed with the simulator's
renderer (``sim.birds.render``): a frame before the launch, one every ``every`` physics
steps of the flight and the settled scene once the shot is over, held for ``HOLD_MS``.
A shot of ``n`` steps so gives ``ceil(n / every) + 1`` frames. Frames are scaled by
``scale`` (nearest neighbour, so every pixel keeps a colour of ``vision.palette``) and captioned
with the level, the shot number and the score, then kept as palette images: the GIF
needs no colour quantisation, and Pillow stores each frame as its change from the
last, which keeps a whole game small (OpenCV's GIF writer, which stores every frame
whole, made the same 21-level game 50 times larger).

At the defaults (every 15 steps, i.e. 4 frames per simulated second, at 10 frames per
second: 2.5 times the game's speed, half size) the 53 shots of a naive agent's game
over the 21 levels of episode-1 give about 1,500 frames.

>>> from arena.replay_render import frames_of_shot
>>> frames_of_shot(300, every=15), frames_of_shot(301, every=15)
(21, 22)
"""

from __future__ import annotations

import math
from pathlib import Path

import cv2
from PIL import Image

from arena.replay import Replayed, replay
from sim.birds import World
from sim.birds.render import screenshot
from vision import palette

EVERY = 15  # physics steps (of 1/60 s) between two frames of a flight
FPS = 10.0  # frames per second of the animation
SCALE = 0.5  # of the 840 x 480 screenshot
HOLD_MS = 800  # how long the settled scene of each shot stays on screen
CAPTION = palette.PIG_EYE  # dark grey on the sky


def _palette() -> Image.Image:
    """A palette image of every colour the renderer draws (``vision.palette``)."""
    colours = {v for v in vars(palette).values() if isinstance(v, tuple) and len(v) == 3}
    colours |= {c for v in vars(palette).values() if isinstance(v, dict) for c in v.values()
                if isinstance(c, tuple) and len(c) == 3}
    flat = [channel for colour in sorted(colours) for channel in colour]
    image = Image.new("P", (1, 1))
    image.putpalette(flat + flat[:3] * (256 - len(colours)))
    return image


def frames_of_shot(steps: int, every: int = EVERY) -> int:
    """Frames filmed of a shot whose flight lasts ``steps`` physics steps."""
    return math.ceil(steps / every) + 1


class Film:
    """Collects the frames of a replay: pass ``film.watch`` to ``arena.replay.replay``."""

    def __init__(self, every: int = EVERY, scale: float = SCALE):
        if every < 1:
            raise ValueError(f"every must be at least 1 physics step, not {every}")
        if not 0 < scale <= 1:
            raise ValueError(f"scale must be in (0, 1], not {scale}")
        self.every, self.scale = every, scale
        self.frames: list[Image.Image] = []  # palette images, scaled, captioned
        self.held: list[bool] = []  # the settled frame of a shot (shown for HOLD_MS)
        self._palette = _palette()

    def watch(self, world: World, level: int, number: int, step: int, over: bool) -> None:
        if step % self.every and not over:
            return
        image = screenshot(world)
        if self.scale != 1:
            size = (round(image.shape[1] * self.scale), round(image.shape[0] * self.scale))
            image = cv2.resize(image, size, interpolation=cv2.INTER_NEAREST)
        text = f"level {level}  shot {number}  score {world.score}"
        cv2.putText(image, text, (6, 6 + round(28 * self.scale)), cv2.FONT_HERSHEY_SIMPLEX, 1.2 * self.scale,
                    CAPTION, 1 if self.scale < 0.75 else 2, cv2.LINE_8)  # no antialiasing: palette colours only
        self.frames.append(Image.fromarray(image).quantize(palette=self._palette, dither=Image.Dither.NONE))
        self.held.append(over)

    def write(self, out: str | Path, fps: float = FPS) -> Path:
        """Write the frames: ``OUT.gif`` an animated GIF, anything else a folder of PNGs
        (``frame-00001.png`` ...). Returns the path written."""
        if not fps > 0:
            raise ValueError(f"fps must be > 0, not {fps}")
        if not self.frames:
            raise ValueError("no shot to render: the record has no accepted shot")
        out = Path(out)
        if out.suffix.lower() == ".gif":
            out.parent.mkdir(parents=True, exist_ok=True)
            durations = [max(HOLD_MS, round(1000 / fps)) if held else round(1000 / fps) for held in self.held]
            self.frames[0].save(out, save_all=True, append_images=self.frames[1:], duration=durations, loop=0)
            return out
        if out.suffix:
            raise ValueError(f"{out}: render to OUT.gif or to a folder (no suffix), not a {out.suffix} file")
        out.mkdir(parents=True, exist_ok=True)
        for k, frame in enumerate(self.frames, 1):
            frame.save(out / f"frame-{k:05d}.png")
        return out


def render_record(events: list[dict], out: str | Path, fps: float = FPS, every: int = EVERY,
                  scale: float = SCALE) -> Path:
    """Re-simulate an Angry Birds record's events and write them as ``OUT.gif`` or PNG
    frames in the folder ``out``; returns the path written."""
    return film_record(events, every, scale)[0].write(out, fps)


def film_record(events: list[dict], every: int = EVERY, scale: float = SCALE) -> tuple[Film, list[Replayed]]:
    """Re-simulate and film a record at once: the film and the replayed shots (to verify)."""
    film = Film(every, scale)
    return film, replay(events, film.watch)
