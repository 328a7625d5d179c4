"""The batched features (bots/pacman/batch_state.py) game by game against ``features(view, tactic)``:
played games of the arcade mazes on the batched engine, random positions, the hand-built ladder."""

from collections import Counter

import numpy as np
import pytest

from arena.bots.pacman.batch_state import BatchView, batch_features, batch_rows, stack_views
from arena.bots.pacman.graph import maze_graph
from arena.bots.pacman.state import TACTICS, features
from arena.sim.pacman import bundled_mazes
from arena.sim.pacman.batch import BatchGame
from tests.bots.pacman_positions import G as LADDER

ARCADE = bundled_mazes("arcade")


def agree(view: BatchView, seen: Counter) -> None:
    """Every game's features under every tactic are the single function's; ``seen`` counts what they held."""
    for tactic in TACTICS.values():
        vectors = batch_features(view, tactic)
        rows = batch_rows(view, tactic)
        for i in range(len(view.pac)):
            single = features(view.view(i), tactic)
            assert tuple(vectors[i]) == single.vector, (tactic.name, i, view.view(i))
            assert rows[i] == single.row
        seen["threatened"] += int(vectors[:, 5:9].any(1).sum())
        seen["trapped"] += int(vectors[:, 9].sum())
        seen["junction"] += int((vectors[:, :4] == 0).all(1).sum())
    ed = view.edible > 0
    seen["edible near"] += int((ed & (view.graph.dist[view.pac[:, None], np.maximum(view.ghost_node, 0)] <= 5)).sum())
    seen["no pellet"] += int((view.pellet == 0).all(1).sum())


@pytest.mark.parametrize("maze", ARCADE, ids=lambda m: m.name)
def test_played_games_of_the_arcade_mazes_game_by_game(maze):
    """16 single-life games on the batched engine, every tick of every game compared: she follows
    s5 four moves in five (else a random move), a lost or cleared game starts again from a new seed."""
    g = maze_graph(tuple(maze.floor_rows))
    n = 16
    game = BatchGame([maze], n, rules="thesis", ghosts="thesis", lives=1, extra_life_every=None)
    rng = np.random.default_rng(7)
    game.reset(np.arange(n), rng.integers(2**31, size=n).tolist())
    seen: Counter = Counter()
    for _ in range(160):
        view = BatchView(g, game.pac, game.pac_dir, game.ghost_node, game.ghost_dir, game.edible, game.pellet)
        agree(view, seen)
        follow = rng.random(n) < 0.8
        game.step(np.where(follow, batch_features(view)[:, 4], rng.integers(4, size=n)))
        over = np.flatnonzero(game.game_over | (game.level > 0))
        game.reset(over, rng.integers(2**31, size=len(over)).tolist())
    assert seen["threatened"] > 100 and seen["trapped"] > 0 and seen["junction"] > 100, seen


def random_view(g, n: int, rng: np.random.Generator) -> BatchView:
    """``n`` random positions: ghosts in the lair, anywhere, or within 9 steps of her (on her tile
    too), edible or not, in any direction; pellets dense, sparse, power pills only, or none."""
    pac = rng.integers(g.n, size=n)
    node = rng.integers(-1, g.n, size=(n, 4))
    for i, k in zip(*np.nonzero(rng.random((n, 4)) < 0.4)):
        node[i, k] = rng.choice(np.flatnonzero(g.dist[pac[i]] <= rng.integers(0, 10)))
    edible = np.where(rng.random((n, 4)) < 0.3, rng.integers(1, 60, size=(n, 4)), 0)
    density = rng.choice([0.0, 0.02, 0.2, 0.9], size=(n, 1))
    pellet = np.where(rng.random((n, g.n)) < density, rng.choice([1, 1, 1, 2], size=(n, g.n)), 0).astype(np.uint8)
    power_only = rng.random(n) < 0.1
    pellet[power_only] = np.where(pellet[power_only] > 0, 2, 0)
    return BatchView(g, pac, rng.integers(4, size=n), node, rng.integers(4, size=(n, 4)), edible, pellet)


@pytest.mark.parametrize("maze", ARCADE, ids=lambda m: m.name)
def test_random_positions_of_the_arcade_mazes(maze):
    g = maze_graph(tuple(maze.floor_rows))
    seen: Counter = Counter()
    agree(random_view(g, 300, np.random.default_rng(len(maze.name))), seen)
    assert seen["trapped"] > 50 and seen["edible near"] > 20 and seen["no pellet"] > 10, seen


def test_random_positions_of_the_ladder():
    """The feature tests' hand-built ladder, two junctions on a tiny maze:
    most positions threatened or trapped."""
    seen: Counter = Counter()
    agree(random_view(LADDER, 400, np.random.default_rng(3)), seen)
    assert seen["trapped"] > 100 and seen["threatened"] > 200, seen


SMALL = {
    "ring without a junction": ("#######", "#_____#", "#_###_#", "#_____#", "#######"),
    "dead ends and a tunnel": (
        "#########",
        "#___#___#",
        "____#____",
        "#_#___#_#",
        "#_#####_#",
        "#_______#",
        "#########",
    ),
    "one corridor": ("######", "#____#", "######"),
}


@pytest.mark.parametrize("layout", SMALL.values(), ids=SMALL)
def test_random_positions_of_small_mazes(layout):
    """Where the corridor shortcut has the least to go on: no junction at all, dead ends, a tunnel."""
    seen: Counter = Counter()
    agree(random_view(maze_graph(layout), 200, np.random.default_rng(5)), seen)
    assert seen["trapped"] > 0


def test_single_views_stack_and_come_back():
    g = maze_graph(tuple(ARCADE[0].floor_rows))
    view = random_view(g, 5, np.random.default_rng(0))
    again = stack_views([view.view(i) for i in range(5)])
    for a, b in zip(view[1:], again[1:]):
        assert np.array_equal(a, b)
