"""Screenshots of a Ms. Pac-Man game: an RGB array, ``TILE`` pixels per tile (8: 224 x 248).

Drawn with pygame on an off-screen surface (headless: the dummy SDL drivers are
set before pygame is imported). Walls take the maze's colour (docs/pacman.md section 5: pink,
light blue, orange, dark blue); ghosts their arcade colours (thesis 6.1: Blinky red,
Pinky pink, Inky cyan, Sue orange), blue while edible.
"""

from __future__ import annotations

import os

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


class Renderer:
    """``Renderer(tile=8).render(game)`` -> (height * tile, width * tile, 3) uint8."""

    def __init__(self, tile: int = TILE):
        if tile < 2:
            raise ValueError("a tile needs at least 2 pixels")
        self.tile = tile
        self._backgrounds: dict[int, pygame.Surface] = {}

    def background(self, maze: Maze) -> pygame.Surface:
        key = id(maze)
        if key not in self._backgrounds:
            t = self.tile
            surf = pygame.Surface((maze.width * t, maze.height * t))
            surf.fill(BACKGROUND)
            for c, r in maze.walls:
                pygame.draw.rect(surf, maze.colour, (c * t, r * t, t, t))
            for c, r in maze.door:
                pygame.draw.rect(surf, DOOR_COLOUR, (c * t, r * t + t // 3, t, max(1, t // 4)))
            self._backgrounds[key] = surf
        return self._backgrounds[key]

    def render(self, game: Game) -> np.ndarray:
        t = self.tile
        surf = self.background(game.maze).copy()
        tiles = game.graph.tiles
        pill = max(1, t // 4)
        for n, kind in enumerate(game.pellet):
            if kind:
                c, r = tiles[n]
                cx, cy = c * t + t // 2, r * t + t // 2
                if kind == 1:
                    pygame.draw.rect(surf, PILL_COLOUR, (cx - pill // 2, cy - pill // 2, pill, pill))
                else:
                    pygame.draw.circle(surf, PILL_COLOUR, (cx, cy), max(2, t * 3 // 8))
        for k in range(game.n_ghosts):
            node = game.ghost_node[k]
            c, r = game.maze.ghost_homes[k] if node < 0 else tiles[node]
            colour = GHOST_COLOURS[k % 4]
            if game.edible[k] > 0:
                colour = EDIBLE_ENDING if game.edible[k] < 8 and game.edible[k] % 2 else EDIBLE_COLOUR
            x, y = c * t, r * t
            pygame.draw.circle(surf, colour, (x + t // 2, y + t // 2), max(1, t // 2 - 1))
            pygame.draw.rect(surf, colour, (x + 1, y + t // 2, t - 2, t // 2 - 1))
        c, r = tiles[game.pac]
        pygame.draw.circle(surf, PACMAN_COLOUR, (c * t + t // 2, r * t + t // 2), max(1, t // 2))
        return np.ascontiguousarray(pygame.surfarray.array3d(surf).transpose(1, 0, 2))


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
