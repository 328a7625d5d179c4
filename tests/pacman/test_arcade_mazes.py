"""The bundled arcade mazes against the arcade's own facts (docs/pacman.md, section 5): pills, power
pills, and the junctions of the Essex node graphs (a node with more than 2 neighbours), 38 / 36 /
44 / 40, each on its tile of our grid. The tile lists were taken from the Essex files once."""

import pytest

from arena.sim.pacman import MazeError, bundled_maze_paths, bundled_mazes, resolve_maze, resolve_mazes
from arena.sim.pacman.graph import graph

COUNTS = {"pink": (220, 4, 38), "light-blue": (240, 4, 36), "orange": (238, 4, 44), "dark-blue": (234, 4, 40)}

JUNCTIONS = {  # (col, row) in reading order
    "pink": [
        (3, 4), (6, 4), (9, 4), (12, 4), (15, 4), (18, 4), (21, 4), (24, 4),
        (3, 8), (9, 8), (18, 8), (24, 8),
        (3, 11), (9, 11), (18, 11), (24, 11),
        (9, 14), (18, 14),
        (3, 17), (12, 17), (15, 17), (24, 17),
        (3, 20), (9, 20), (18, 20), (24, 20),
        (3, 23), (6, 23), (9, 23), (12, 23), (15, 23), (18, 23), (21, 23), (24, 23),
        (6, 29), (9, 29), (18, 29), (21, 29),
    ],
    "light-blue": [
        (6, 4), (9, 4), (18, 4), (21, 4),
        (9, 7), (18, 7),
        (4, 10), (23, 10),
        (9, 11), (18, 11),
        (6, 13), (21, 13),
        (6, 15), (9, 15), (18, 15), (21, 15),
        (11, 17), (16, 17),
        (3, 20), (6, 20), (11, 20), (16, 20), (21, 20), (24, 20),
        (3, 23), (11, 23), (16, 23), (24, 23),
        (6, 26), (9, 26), (18, 26), (21, 26),
        (6, 29), (12, 29), (15, 29), (21, 29),
    ],
    "orange": [
        (7, 4), (9, 4), (12, 4), (15, 4), (18, 4), (20, 4),
        (4, 6), (23, 6),
        (9, 8), (12, 8), (15, 8), (18, 8),
        (1, 9), (4, 9), (23, 9), (26, 9),
        (6, 11), (9, 11), (18, 11), (21, 11),
        (1, 14), (4, 14), (23, 14), (26, 14),
        (6, 17), (9, 17), (12, 17), (15, 17), (18, 17), (21, 17),
        (3, 20), (6, 20), (21, 20), (24, 20),
        (6, 23), (9, 23), (12, 23), (15, 23), (18, 23), (21, 23),
        (1, 26), (6, 26), (21, 26), (26, 26),
    ],
    "dark-blue": [
        (4, 1), (9, 1), (18, 1), (23, 1),
        (6, 5), (9, 5), (18, 5), (21, 5),
        (3, 8), (12, 8), (15, 8), (24, 8),
        (3, 11), (12, 11), (15, 11), (24, 11),
        (6, 14), (9, 14), (18, 14), (21, 14),
        (12, 17), (15, 17),
        (3, 18), (6, 18), (21, 18), (24, 18),
        (9, 20), (12, 20), (15, 20), (18, 20),
        (3, 23), (6, 23), (9, 23), (18, 23), (21, 23), (24, 23),
        (12, 26), (15, 26),
        (4, 29), (23, 29),
    ],
}  # fmt: skip


@pytest.fixture(scope="module")
def arcade():
    return {m.name: m for m in bundled_mazes("arcade")}


@pytest.mark.parametrize("name", COUNTS)
def test_pill_power_pill_and_junction_counts_are_the_arcades(arcade, name):
    m, (pills, power, junctions) = arcade[name], COUNTS[name]
    assert (len(m.pills), len(m.power_pills), graph(m).junctions) == (pills, power, junctions)
    assert len(JUNCTIONS[name]) == junctions


@pytest.mark.parametrize("name", COUNTS)
def test_junction_tiles_are_the_arcades(arcade, name):
    g = graph(arcade[name])
    ours = sorted((t for t, j in zip(g.tiles, g.junction) if j), key=lambda t: (t[1], t[0]))
    assert ours == JUNCTIONS[name]


@pytest.mark.parametrize("name", COUNTS)
def test_the_arcade_mazes_are_symmetric_and_have_no_dead_end(arcade, name):
    """The arcade's mazes are mirror images about the middle column and have no dead end."""
    m, g = arcade[name], graph(arcade[name])
    assert {(m.width - 1 - c, r) for c, r in m.floor} == m.floor
    assert all(sum(n >= 0 for n in row) >= 2 for row in g.nbr)


def test_the_default_set_is_the_arcades_and_the_arena_set_is_ours():
    default, arena = bundled_mazes(), bundled_mazes("arena")
    assert [m.floor for m in default] == [m.floor for m in bundled_mazes("arcade")]
    assert [graph(m).junctions for m in arena] == [48, 64, 62, 58]  # docs/pacman.md, section 5


def test_a_set_is_selected_by_name():
    arena = bundled_maze_paths("arena")
    assert resolve_maze("arena:pink") == resolve_maze("arena:1") == arena[0] != resolve_maze("pink")
    assert resolve_maze("pink") == resolve_maze("arcade:pink") == bundled_maze_paths()[0]
    assert resolve_mazes(["arena"]) == arena and resolve_mazes(None) == bundled_maze_paths("arcade")
    assert resolve_mazes(["orange", "arena:2"]) == [bundled_maze_paths()[2], arena[1]]
    with pytest.raises(MazeError, match="^ours:pink: no such maze set"):
        resolve_maze("ours:pink")
