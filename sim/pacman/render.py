"""Screenshots of a Ms. Pac-Man game: an RGB array, ``TILE`` pixels per tile (8: 224 x 248).

Walls take the maze's colour (docs/pacman.md section 5: pink, light blue, orange, dark blue);
ghosts their arcade colours (thesis 6.1: Blinky red, Pinky pink, Inky cyan, Sue orange),
blue while edible.

Every shape is drawn once with pygame on an off-screen surface (headless: the dummy SDL
drivers are set before pygame is imported): the maze's walls and door, once per maze, and
the pill, power pill, ghost and Ms. Pac-Man sprites, once per tile size, each kept as a
boolean mask around its tile. A frame is then numpy only (docs/pacman.md, section 10): a
copy of the maze with the pills still present (kept per renderer; an eaten pill's tile is
restored from the bare maze), and the ghosts and Ms. Pac-Man stamped onto it in the order
pygame drew them, so the frame is the pixels pygame's drawing of the whole scene gives.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np  # noqa: E402
import pygame  # noqa: E402

from arena.sim.pacman.engine import Game  # noqa: E402
from arena.sim.pacman.maze import Maze  # noqa: E402

TILE = 8
BACKGROUND = (0, 0, 0)
PILL_COLOUR = (255, 184, 174)
PACMAN_COLOUR = (255, 255, 0)
DOOR_COLOUR = (255, 184, 222)
GHOST_COLOURS = ((255, 0, 0), (255, 184, 255), (0, 255, 255), (255, 184, 81))
EDIBLE_COLOUR = (33, 33, 255)
EDIBLE_ENDING = (222, 222, 255)  # the last ticks of edible time

Draw = Callable[[pygame.Surface, tuple[int, int, int], int, int, int], None]  # surface, colour, x, y, tile


def draw_pill(surf: pygame.Surface, colour: tuple[int, int, int], x: int, y: int, t: int) -> None:
    pill = max(1, t // 4)
    cx, cy = x + t // 2, y + t // 2
    pygame.draw.rect(surf, colour, (cx - pill // 2, cy - pill // 2, pill, pill))


def draw_power_pill(surf: pygame.Surface, colour: tuple[int, int, int], x: int, y: int, t: int) -> None:
    pygame.draw.circle(surf, colour, (x + t // 2, y + t // 2), max(2, t * 3 // 8))


def draw_ghost(surf: pygame.Surface, colour: tuple[int, int, int], x: int, y: int, t: int) -> None:
    pygame.draw.circle(surf, colour, (x + t // 2, y + t // 2), max(1, t // 2 - 1))
    pygame.draw.rect(surf, colour, (x + 1, y + t // 2, t - 2, t // 2 - 1))


def draw_pacman(surf: pygame.Surface, colour: tuple[int, int, int], x: int, y: int, t: int) -> None:
    pygame.draw.circle(surf, colour, (x + t // 2, y + t // 2), max(1, t // 2))


def ghost_colour(game: Game, k: int) -> tuple[int, int, int]:
    """Ghost ``k``'s colour: its own, blue while edible, flashing white in the last 8 ticks."""
    edible = game.edible[k]
    if edible > 0:
        return EDIBLE_ENDING if edible < 8 and edible % 2 else EDIBLE_COLOUR
    return GHOST_COLOURS[k % 4]


@dataclass(frozen=True)
class Sprite:
    """A shape's pixels relative to its tile's top-left corner: ``mask`` starts at (dy, dx)."""

    dy: int
    dx: int
    mask: np.ndarray  # (h, w) bool

    @classmethod
    def of(cls, draw: Draw, t: int) -> Sprite:
        """Draw the shape with pygame on a tile in the middle of a 3 x 3 tile surface."""
        surf = pygame.Surface((3 * t, 3 * t))
        surf.fill(BACKGROUND)
        draw(surf, (255, 255, 255), t, t, t)
        drawn = np.asarray(pygame.surfarray.array3d(surf).transpose(1, 0, 2).any(axis=2))
        ys, xs = np.nonzero(drawn)
        y0, x0 = int(ys.min()), int(xs.min())
        return cls(y0 - t, x0 - t, drawn[y0 : ys.max() + 1, x0 : xs.max() + 1].copy())

    def within_tile(self, t: int) -> bool:
        h, w = self.mask.shape
        return self.dy >= 0 and self.dx >= 0 and self.dy + h <= t and self.dx + w <= t

    def stamp(self, frame: np.ndarray, x: int, y: int, colour: tuple[int, int, int]) -> None:
        """Paint the sprite on ``frame`` at the tile whose corner is pixel (x, y), clipped to the frame."""
        h, w = self.mask.shape
        y0, x0 = y + self.dy, x + self.dx
        top, left = max(0, -y0), max(0, -x0)
        bottom, right = min(h, frame.shape[0] - y0), min(w, frame.shape[1] - x0)
        if top or left or bottom < h or right < w:
            frame[y0 + top : y0 + bottom, x0 + left : x0 + right][self.mask[top:bottom, left:right]] = colour
        else:
            frame[y0 : y0 + h, x0 : x0 + w][self.mask] = colour


class Renderer:
    """``Renderer(tile=8).render(game)`` -> (height * tile, width * tile, 3) uint8, a new array each call."""

    def __init__(self, tile: int = TILE):
        if tile < 2:
            raise ValueError("a tile needs at least 2 pixels")
        self.tile = tile
        self._backgrounds: dict[int, tuple[Maze, np.ndarray]] = {}
        self.pill, self.power_pill = Sprite.of(draw_pill, tile), Sprite.of(draw_power_pill, tile)
        self.ghost, self.pacman = Sprite.of(draw_ghost, tile), Sprite.of(draw_pacman, tile)
        # eating a pill restores its tile alone when no pill's pixels leave its tile (tile >= 4)
        self._erase_tile = self.pill.within_tile(tile) and self.power_pill.within_tile(tile)
        self._maze: Maze | None = None  # the maze and pills that ``_layer`` shows
        self._pellet = b""
        self._layer = np.zeros((0, 0, 3), np.uint8)

    def background(self, maze: Maze) -> np.ndarray:
        """The maze without pills: walls in its colour and the door (read-only, cached per maze)."""
        entry = self._backgrounds.get(id(maze))
        if entry is None or entry[0] is not maze:
            t = self.tile
            surf = pygame.Surface((maze.width * t, maze.height * t))
            surf.fill(BACKGROUND)
            for c, r in maze.walls:
                pygame.draw.rect(surf, maze.colour, (c * t, r * t, t, t))
            for c, r in maze.door:
                pygame.draw.rect(surf, DOOR_COLOUR, (c * t, r * t + t // 3, t, max(1, t // 4)))
            image = np.ascontiguousarray(pygame.surfarray.array3d(surf).transpose(1, 0, 2))
            image.flags.writeable = False
            entry = self._backgrounds[id(maze)] = (maze, image)
        return entry[1]

    def _pills(self, game: Game) -> np.ndarray:
        """The maze with the game's pills, brought up to date from the last frame's."""
        pellet = game.pellet
        if game.maze is self._maze and pellet == self._pellet:
            return self._layer
        t, tiles = self.tile, game.graph.tiles
        background = self.background(game.maze)
        if game.maze is self._maze and len(pellet) == len(self._pellet):
            new, old = np.frombuffer(pellet, np.uint8), np.frombuffer(self._pellet, np.uint8)
            changed = np.flatnonzero(new != old)
            if self._erase_tile and not new[changed].any():  # pills eaten, none added
                for n in changed.tolist():
                    c, r = tiles[n]
                    self._layer[r * t : r * t + t, c * t : c * t + t] = background[r * t : r * t + t, c * t : c * t + t]
                self._pellet = bytes(pellet)
                return self._layer
        layer = background.copy()
        for n, kind in enumerate(pellet):
            if kind:
                c, r = tiles[n]
                (self.pill if kind == 1 else self.power_pill).stamp(layer, c * t, r * t, PILL_COLOUR)
        self._maze, self._pellet, self._layer = game.maze, bytes(pellet), layer
        return layer

    def render(self, game: Game) -> np.ndarray:
        t = self.tile
        frame = self._pills(game).copy()
        tiles = game.graph.tiles
        for k in range(game.n_ghosts):
            node = game.ghost_node[k]
            c, r = game.maze.ghost_homes[k] if node < 0 else tiles[node]
            self.ghost.stamp(frame, c * t, r * t, ghost_colour(game, k))
        c, r = tiles[game.pac]
        self.pacman.stamp(frame, c * t, r * t, PACMAN_COLOUR)
        return frame


_DEFAULT: Renderer | None = None


def screenshot(game: Game, tile: int = TILE) -> np.ndarray:
    """The game's current frame (a shared renderer per tile size is cached for the default)."""
    global _DEFAULT
    if tile != TILE:
        return Renderer(tile).render(game)
    if _DEFAULT is None:
        _DEFAULT = Renderer()
    return _DEFAULT.render(game)


def write_png(path, image: np.ndarray) -> None:
    """Save an RGB array as PNG with pygame (no OpenCV needed in ``sim``)."""
    surf = pygame.surfarray.make_surface(np.ascontiguousarray(image.transpose(1, 0, 2)))
    pygame.image.save(surf, str(path))
