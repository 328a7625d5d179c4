"""Maze format, CS188 import, validation errors, and the facts of docs/pacman.md, section 5 for both
bundled sets (the arcade's mazes and our own)."""

import pytest

from arena.sim.pacman import MazeError, bundled_mazes, load_maze, parse_cs188, parse_maze
from arena.sim.pacman.graph import graph

# docs/pacman.md section 5: (pills, power-pill tiles, tunnel rows)
FACTS = {
    "pink": (220, {(1, 2), (26, 2), (1, 27), (26, 27)}, [8, 17]),
    "light-blue": (240, {(1, 4), (26, 4), (1, 26), (26, 26)}, [1, 23]),
    "orange": (238, {(1, 3), (26, 3), (1, 23), (26, 23)}, [9]),
    "dark-blue": (234, {(1, 3), (26, 3), (1, 27), (26, 27)}, [13, 16]),
}


@pytest.fixture(scope="module", params=["arcade", "arena"])
def mazes(request):
    return bundled_mazes(request.param)


def test_four_mazes_in_arcade_order(mazes):
    assert [m.name for m in mazes] == ["pink", "light-blue", "orange", "dark-blue"]


@pytest.mark.parametrize("k", range(4))
def test_maze_facts(mazes, k):
    m = mazes[k]
    pills, power, tunnels = FACTS[m.name]
    assert (m.width, m.height) == (28, 31)
    assert len(m.pills) == pills
    assert set(m.power_pills) == power
    assert m.tunnel_rows == tunnels
    assert len(m.ghost_homes) == 4
    # a ghost house at the centre; Ms. Pac-Man starts below it, the exit is above it
    house_rows = {r for _, r in m.lair}
    assert min(house_rows) > 10 and max(house_rows) < 20
    assert m.start[1] > max(house_rows) and m.ghost_exit[1] < min(house_rows)
    assert all(abs(c - 13.5) < 3 for c, _ in m.ghost_homes)


def test_pink_maximum_score_is_14400(mazes):
    """Thesis 6.1: 220 * 10 + 4 * 50 + 4 * (200 + 400 + 800 + 1600) = 14400."""
    m = mazes[0]
    from arena.sim.pacman.rules import THESIS

    total = len(m.pills) * THESIS.pill_score + len(m.power_pills) * (
        THESIS.power_score + sum(THESIS.ghost_points(n) for n in range(4))
    )
    assert total == 14400


def test_text_round_trip(mazes):
    for m in mazes:
        again = parse_maze(m.to_text(), source="again")
        assert (again.pills, again.power_pills, again.walls, again.start, again.ghost_homes, again.tunnels) == (
            m.pills,
            m.power_pills,
            m.walls,
            m.start,
            m.ghost_homes,
            m.tunnels,
        )


def test_tunnel_distance_wraps(mazes):
    m = mazes[0]
    g = graph(m)
    assert g.dist[g.index[(0, 8)]][g.index[(27, 8)]] == 1


@pytest.mark.parametrize(
    "text, problem",
    [
        ("#####\n#P..#\n####", "row 2 has 4 tiles"),
        ("#####\n#PxP#\n#####", "unknown tile character 'x'"),
        ("#####\n#P.P#\n#####", "exactly one start"),
        ("#####\n#....\n#####", "exactly one start"),
        ("#####\n#P...\n#####", "the border is open here"),
        ("#######\n#P#.#.#\n#######", "pill not reachable"),
        ("#######\n#P..1.#\n#######", "no door"),
    ],
)
def test_validation_errors(text, problem):
    with pytest.raises(MazeError, match=problem):
        parse_maze(text, source="bad.txt")


def test_error_names_file_and_tile():
    with pytest.raises(MazeError) as e:
        parse_maze("#######\n#P#.#.#\n#######", source="bad.txt")
    assert str(e.value) == "bad.txt at (col 3, row 1): pill not reachable from the start tile"


def load_layout(folder, text: str):
    """``load_maze`` of a CS188 layout file (.lay) holding ``text``."""
    path = folder / "maze.lay"
    path.write_text(text)
    return load_maze(path)


def test_cs188_import(tmp_path):
    m = load_layout(tmp_path, "%%%%%%%%\n%P..o G%\n%.%%%%.%\n%....G.%\n%%%%%%%%\n")
    assert (m.width, m.height, m.start) == (8, 5, (1, 1))
    assert m.ghost_homes == ((6, 1), (5, 3))
    assert m.ghost_exits == m.ghost_homes  # no house: released where they start
    assert len(m.pills) == 9 and m.power_pills == {(4, 1)}


def test_cs188_trailing_spaces_are_stripped_as_cs188_does(tmp_path):
    # the shape of minimaxClassic: spaces after the closing wall on some lines
    m = load_layout(tmp_path, "%%%%%%  \n%P..G%   \n% %% % \n%o...%\n%%%%%%\t\n")
    assert (m.width, m.height) == (6, 5)
    assert m.start == (1, 1) and m.ghost_homes == ((4, 1),)
    assert m.floor >= {(1, 2), (4, 2)} and (2, 2) in m.walls
    assert len(m.pills) == 5 and m.power_pills == {(1, 3)}


def test_cs188_reads_each_row_to_the_first_rows_width(tmp_path):
    # the shape of capsuleClassic: the last row one character longer than the first
    m = load_layout(tmp_path, "%%%%%\n%P.o%\n%%%%%%\n")
    assert (m.width, m.height) == (5, 3)
    assert (5, 2) not in m.walls and len(m.walls) == 12
    # whatever lies beyond the first row's width is not read at all (CS188 ignores it)
    assert parse_cs188("%%%\n%P%.G\n%%%").width == 3


@pytest.mark.parametrize(
    "text, line, problem",
    [
        ("%%%%%\n%P.%\n%%%%%", 2, "row 1 has 4 tiles after stripping spaces, fewer than the 5 of row 0"),
        ("%%%%%\n%P.o%\n\n%%%%%", 3, "row 2 has 0 tiles"),  # CS188 makes a blank line an empty row
        ("   %%%%%\n%P.o%\n %%%% ", 3, "row 2 has 4 tiles"),  # leading spaces are stripped too
        ("\n%%%%%\n%P.o%\n%%%%%", 1, "the first row is empty"),
    ],
)
def test_cs188_rows_shorter_than_the_first_name_file_line_and_row(text, line, problem):
    with pytest.raises(MazeError) as e:
        parse_cs188(text, source="short.lay")
    assert str(e.value).startswith(f"short.lay line {line}: ") and problem in str(e.value)


def test_cs188_rejects_unknown_characters():
    with pytest.raises(MazeError, match="unknown CS188"):
        parse_cs188("%%%\n%P#\n%%%")


def test_missing_file_is_a_maze_error(tmp_path):
    with pytest.raises(MazeError, match="cannot read"):
        load_maze(tmp_path / "nope.txt")
