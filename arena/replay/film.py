"""A replayed game as an animated GIF or PNG frames (``arena replay --render``).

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
over the 21 levels of episode-1 give about 1,500 frames. A Ms. Pac-Man record is
filmed the same way (``film_pacman``): a frame every two ticks, the end of each game held.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
from PIL import Image

from arena.replay.record import Record
from arena.replay.verify import Replayed, ReplayedGame, replay, replay_pacman
from arena.sim.birds import World
from arena.sim.birds.render import screenshot
from arena.sim.pacman.render import Renderer
from arena.vision import palette

EVERY = 15  # physics steps (of 1/60 s) between two frames of a flight
FPS = 10.0  # frames per second of the animation
SCALE = 0.5  # of the 840 x 480 screenshot
HOLD_MS = 800  # how long the settled scene of each shot stays on screen
CAPTION = palette.PIG_EYE  # dark grey on the sky


def _palette() -> Image.Image:
    """A palette image of every colour the renderer draws (``vision.palette``)."""
    colours = {v for v in vars(palette).values() if isinstance(v, tuple) and len(v) == 3}
    colours |= {
        c
        for v in vars(palette).values()
        if isinstance(v, dict)
        for c in v.values()
        if isinstance(c, tuple) and len(c) == 3
    }
    flat = [channel for colour in sorted(colours) for channel in colour]
    image = Image.new("P", (1, 1))
    image.putpalette(flat + flat[:3] * (256 - len(colours)))
    return image


class Film:
    """Collects the frames of a replay: pass ``film.watch`` to ``arena.replay.verify.replay``
    (``birds=False``: frames of another game, given to ``add``)."""

    def __init__(self, every: int = EVERY, scale: float = SCALE, birds: bool = True):
        if every < 1:
            raise ValueError(f"every must be at least 1 physics step, not {every}")
        if not 0 < scale <= 1:
            raise ValueError(f"scale must be in (0, 1], not {scale}")
        self.every, self.scale = every, scale
        self.frames: list[Image.Image] = []  # palette images, scaled, captioned
        self.held: list[bool] = []  # the settled frame of a shot (shown for HOLD_MS)
        self._palette = _palette() if birds else None  # else each frame's own (a Ms. Pac-Man frame has < 64 colours)

    def watch(self, world: World, level: int, number: int, step: int, over: bool) -> None:
        """``arena.replay.verify.Watch``: film a flight every ``every`` steps, and its end."""
        if step % self.every == 0 or over:
            self.add(screenshot(world), f"level {level}  shot {number}  score {world.score}", over)

    def add(self, image: np.ndarray, caption: str, held: bool = False, colour: tuple = CAPTION) -> None:
        """Scale an RGB frame, caption it (no antialiasing: its colours stay the frame's) and keep it."""
        if self.scale != 1:
            size = (round(image.shape[1] * self.scale), round(image.shape[0] * self.scale))
            image = cv2.resize(image, size, interpolation=cv2.INTER_NEAREST)
        size = image.shape[1] / 840  # the caption's size follows the frame's width
        cv2.putText(
            image,
            caption,
            (6, 6 + round(28 * size)),
            cv2.FONT_HERSHEY_SIMPLEX,
            1.2 * size,
            colour,
            1 if size < 0.75 else 2,
            cv2.LINE_8,
        )
        frame = Image.fromarray(image)
        self.frames.append(
            frame.quantize(palette=self._palette, dither=Image.Dither.NONE)
            if self._palette
            else frame.quantize(colors=64, dither=Image.Dither.NONE)
        )
        self.held.append(held)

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


def render_record(
    record: Record | str | Path, out: str | Path, fps: float = FPS, every: int = EVERY, scale: float = SCALE
) -> Path:
    """Re-simulate an Angry Birds record (read, or its path) and write it as ``OUT.gif`` or PNG
    frames in the folder ``out``; returns the path written."""
    return film_record(record, every, scale)[0].write(out, fps)


def film_record(record: Record | str | Path, every: int = EVERY, scale: float = SCALE) -> tuple[Film, list[Replayed]]:
    """Re-simulate and film a record at once: the film and the replayed shots (to verify)."""
    film = Film(every, scale)
    return film, replay(record, film.watch)


PACMAN_EVERY = 2  # ticks between two frames of a Ms. Pac-Man game


def film_pacman(record: Record | str | Path, every: int = PACMAN_EVERY) -> tuple[Film, list[ReplayedGame]]:
    """Re-simulate and film a Ms. Pac-Man record (``sim.pacman.render``, 8 px a tile): a
    frame every ``every`` ticks and the last of each game, held. Returns the film and the games."""
    film, renderer = Film(every, 1.0, birds=False), Renderer()

    def watch(g: ReplayedGame) -> None:
        game = g.game
        if game.tick % every == 0 or game.game_over:
            film.add(
                renderer.render(game),
                f"game {g.number}  tick {game.tick}  score {game.score}",
                game.game_over,
                colour=(255, 255, 255),
            )

    return film, replay_pacman(record, watch)
