"""The renderer's frames against the scene drawn the slow, obvious way: every shape with pygame
on a fresh surface each frame (docs/pacman.md, section 10), for the states of real games."""

import numpy as np
import pygame
import pytest

from arena.sim.pacman import bundled_mazes
from arena.sim.pacman.engine import DEATH, LEVEL_CLEAR, POWER_PILL, Game
from arena.sim.pacman.render import Renderer

BLACK, PILL, PACMAN, DOOR = (0, 0, 0), (255, 184, 174), (255, 255, 0), (255, 184, 222)
GHOSTS, BLUE, WHITE = ((255, 0, 0), (255, 184, 255), (0, 255, 255), (255, 184, 81)), (33, 33, 255), (222, 222, 255)


def reference_frame(game: Game, t: int) -> np.ndarray:
    """Walls, door, every pill present, ghosts in order, Ms. Pac-Man last; all with pygame.draw."""
    maze, tiles = game.maze, game.graph.tiles
    surf = pygame.Surface((maze.width * t, maze.height * t))
    surf.fill(BLACK)
    for c, r in maze.walls:
        pygame.draw.rect(surf, maze.colour, (c * t, r * t, t, t))
    for c, r in maze.door:
        pygame.draw.rect(surf, DOOR, (c * t, r * t + t // 3, t, max(1, t // 4)))
    for n, kind in enumerate(game.pellet):
        c, r = tiles[n]
        cx, cy = c * t + t // 2, r * t + t // 2
        if kind == 1:
            side = max(1, t // 4)
            pygame.draw.rect(surf, PILL, (cx - side // 2, cy - side // 2, side, side))
        elif kind == 2:
            pygame.draw.circle(surf, PILL, (cx, cy), max(2, t * 3 // 8))
    for k in range(game.n_ghosts):
        node = game.ghost_node[k]
        c, r = maze.ghost_homes[k] if node < 0 else tiles[node]
        edible = game.edible[k]
        colour = (WHITE if edible < 8 and edible % 2 else BLUE) if edible > 0 else GHOSTS[k]
        pygame.draw.circle(surf, colour, (c * t + t // 2, r * t + t // 2), max(1, t // 2 - 1))
        pygame.draw.rect(surf, colour, (c * t + 1, r * t + t // 2, t - 2, t // 2 - 1))
    c, r = tiles[game.pac]
    pygame.draw.circle(surf, PACMAN, (c * t + t // 2, r * t + t // 2), max(1, t // 2))
    return pygame.surfarray.array3d(surf).transpose(1, 0, 2)


def greedy(game: Game) -> int:
    """Towards the nearest power pill while one is left, else the nearest pill."""
    g = game.graph
    power = [n for n, kind in enumerate(game.pellet) if kind == 2]
    targets = power or [n for n, kind in enumerate(game.pellet) if kind]
    best = min(((min(g.dist[m][n] for n in targets), d) for d, m in enumerate(g.nbr[game.pac]) if m >= 0))
    return best[1]


def play(tile: int, seed: int, ticks: int):
    """Frames of one renderer and the reference's, tick by tick, and which kinds of state were seen."""
    game = Game(bundled_mazes(), seed=seed, lives=4)
    renderer = Renderer(tile)
    seen = {"start"}
    yield renderer.render(game), reference_frame(game, tile), "start"
    for _ in range(ticks):
        if game.game_over:
            game.reset(seed + 1)  # the pills come back under the same renderer
            seen.add("reset")
            yield renderer.render(game), reference_frame(game, tile), "reset"
            continue
        events = game.step(greedy(game))
        state = "pills eaten"
        if events & POWER_PILL:
            state = "power pill eaten"
        elif any(0 < e < 8 for e in game.edible):
            state = "edible ending"
        elif any(game.edible):
            state = "edible"
        if events & DEATH:
            state = "after a death"
        if events & LEVEL_CLEAR:
            state = "next maze"
        seen.add(state)
        yield renderer.render(game), reference_frame(game, tile), state
    assert seen >= {"start", "pills eaten", "power pill eaten", "edible", "edible ending", "after a death"}, seen


@pytest.mark.parametrize("tile", [8, 5, 4, 2])
def test_frames_are_pygames_drawing_of_the_scene(tile):
    """Tile 2 has power pills wider than their tile: the other path that keeps the pills."""
    states = {}
    for frame, reference, state in play(tile, seed=3, ticks=1500 if tile == 8 else 600):
        assert frame.shape == reference.shape == (31 * tile, 28 * tile, 3) and frame.dtype == np.uint8
        differ = np.argwhere((frame != reference).any(axis=2))
        assert not len(differ), f"{state}: {len(differ)} pixels differ, first at (y, x) {tuple(differ[0])}"
        states[state] = states.get(state, 0) + 1
    assert states["after a death"] >= 1 and states["edible ending"] >= 1


def test_a_frame_is_a_new_array():
    game = Game(bundled_mazes())
    renderer = Renderer()
    first = renderer.render(game)
    first[:] = 7
    assert np.array_equal(renderer.render(game), reference_frame(game, 8))


def test_one_renderer_for_two_games():
    """A renderer shared by games in different states (the default ``screenshot``'s) draws each one's."""
    mazes = bundled_mazes()
    a, b = Game(mazes, seed=1), Game(mazes, seed=2, start_maze=2)
    renderer = Renderer()
    for _ in range(40):
        a.step(greedy(a))
        b.step(greedy(b))
        for game in (a, b):
            assert np.array_equal(renderer.render(game), reference_frame(game, 8))
