"""Essex node files read as they are (docs/pacman.md, section 5): a small hand-written file, its
conversion tile by tile, and an exact error for each way a node file can be malformed."""

import re

import pytest

from arena.cli import main
from arena.sim.pacman import MazeError, load_maze
from arena.sim.pacman.env import MsPacmanTileEnv
from arena.sim.pacman.essex import is_node_file, parse_node_file

# One corridor of 9 nodes from x = 12 to 20 on y = 4 (tiles 3 to 5 of row 1): Ms. Pac-Man starts
# at node 2 (x = 14, between tiles 3 and 4: tile 3), a pill on tile 4, a power pill on tile 5, the
# ghosts start at node 6 (x = 18, between tiles 4 and 5, above the door), the lair node 9 (18, 16).
TINY = """tiny 2 9 6 10 1 1 0
0 12 4 -1 1 -1 -1 -1 -1
1 13 4 -1 2 -1 0 -1 -1
2 14 4 -1 3 -1 1 -1 -1
3 15 4 -1 4 -1 2 -1 -1
4 16 4 -1 5 -1 3 0 -1
5 17 4 -1 6 -1 4 -1 -1
6 18 4 -1 7 -1 5 -1 -1
7 19 4 -1 8 -1 6 -1 -1
8 20 4 -1 -1 -1 7 -1 0
9 18 16 -1 -1 -1 -1 -1 -1
"""

# The door's two tiles below the ghosts' start, the house 3 tiles either side of it, walls around.
TINY_ROWS = [
    "##########",
    "###P.o####",
    "####--####",
    "##======##",
    "##=1234=##",
    "##======##",
    "##########",
    "##########",
]


def test_a_node_file_is_recognised_by_its_content():
    assert is_node_file(TINY)
    assert not is_node_file("\n".join(TINY_ROWS))
    assert not is_node_file("@colour 255 105 180\n#####\n#P.o#\n#####")


def test_the_small_node_file_becomes_our_maze_tile_for_tile():
    m = parse_node_file(TINY, source="tiny.txt")
    assert m.to_text().splitlines()[2:] == TINY_ROWS
    assert (m.name, m.width, m.height, m.start, m.ghost_exit) == ("tiny", 10, 8, (3, 1), (4, 1))
    assert (m.pills, m.power_pills, m.door) == ({(4, 1)}, {(5, 1)}, {(4, 2), (5, 2)})
    assert m.ghost_homes == ((3, 4), (4, 4), (5, 4), (6, 4))


def test_load_maze_the_cli_and_the_env_read_a_node_file_as_it_is(tmp_path, capsys):
    path = tmp_path / "tiny.txt"
    path.write_text(TINY)
    assert load_maze(path).to_text().splitlines()[2:] == TINY_ROWS
    assert main(["pacman", "validate", str(path)]) == 0
    assert "ok: tiny 10 x 8, 1 pills + 1 power pills at [(5, 1)]" in capsys.readouterr().out
    env = MsPacmanTileEnv(mazes=[path])
    obs, _ = env.reset(seed=0)
    assert obs["maze"].shape == (8, 10) and tuple(obs["pacman"][:2]) == (3, 1)


def _variant(line: int, text: str) -> str:
    """TINY with its line ``line`` (1-based) replaced."""
    lines = TINY.splitlines()
    lines[line - 1] = text
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    "text, error",
    [
        (
            _variant(1, "tiny 2 9 6 10 1 1"),
            "line 1: bad header: 8 fields expected (name pacmanStartNode lairNode ghostStartNode numberOfNodes "
            "numberOfPills numberOfPowerPills numberOfJunctions), numbers >= 0 after the name",
        ),
        (
            _variant(5, "3 15 4 -1 4 -1 2 -1"),
            "line 5: a node line has 9 fields (index x y up right down left pillIndex powerPillIndex), this one 8",
        ),
        (_variant(5, "3 15 4 -1 4 -1 x -1 -1"), "line 5: a node line's fields are whole numbers"),
        (
            _variant(5, "4 15 4 -1 4 -1 2 -1 -1"),
            "line 5: node index 4, expected 3 (nodes are numbered in order from 0)",
        ),
        (_variant(2, "0 12 4 -1 10 -1 -1 -1 -1"), "line 2: node 0: right neighbour 10 is out of range (-1 or 0-9)"),
        (_variant(2, "0 12 4 -1 2 -1 -1 -1 -1"), "line 2: node 0 at (12, 4): its right neighbour 2 is at (14, 4)"),
        (
            _variant(3, "1 13 4 -1 2 -1 -1 -1 -1"),
            "line 2: node 0: its right neighbour 1 does not have it as the opposite neighbour",
        ),
        (
            _variant(5, "3 15 4 -1 -1 -1 2 -1 -1").replace("4 16 4 -1 5 -1 3 0 -1", "4 16 4 -1 5 -1 -1 0 -1"),
            "line 5: nodes 3 and 4 are next to each other but not joined",
        ),
        (_variant(1, "tiny 2 9 6 11 1 1 0"), "line 11: the header says 11 nodes, the file has 10"),
        (_variant(1, "tiny 2 12 6 10 1 1 0"), "line 1: lairNode 12 is out of range (0-9)"),
        (_variant(1, "tiny 2 9 6 10 2 1 0"), "line 1: the header says 2 pills, the nodes hold 1"),
        (_variant(1, "tiny 2 9 6 10 1 0 0"), "line 1: the header says 0 power pills, the nodes hold 1"),
        (
            _variant(1, "tiny 2 9 6 10 1 1 1"),
            "line 1: the header says 1 junctions, the nodes have 0 (nodes with 3 or 4 ways)",
        ),
        (
            _variant(6, "4 16 4 -1 5 -1 3 -1 -1").replace("5 17 4 -1 6 -1 4 -1 -1", "5 17 4 -1 6 -1 4 0 -1"),
            "line 7: non-grid coordinate (17, 4): pills lie on tile centres",
        ),
        (_variant(11, "9 -18 16 -1 -1 -1 -1 -1 -1"), "line 11: non-grid coordinate (-18, 16): coordinates are >= 0"),
        (
            _variant(1, "tiny 2 9 5 10 1 1 0"),
            "line 7: the ghosts' start node at (17, 4) is not between two tiles above the door",
        ),
        (_variant(11, "9 40 16 -1 -1 -1 -1 -1 -1"), "line 11: the lair node at (40, 16) is not inside the ghost house"),
        (_variant(1, "tiny 4 9 6 10 1 1 0"), "line 6: Ms. Pac-Man's start tile (4, 1) holds a pill"),
    ],
)
def test_a_malformed_node_file_names_the_file_the_line_and_the_problem(text, error):
    with pytest.raises(MazeError, match=f"^{re.escape('tiny.txt ' + error)}$"):
        parse_node_file(text, source="tiny.txt")
