"""Essex "Ms. Pac-Man vs Ghosts" node files read as they are, converted to our tile maze (docs/pacman.md, section 5).

A node file's first line is a header, ``name pacmanStartNode lairNode ghostStartNode
numberOfNodes numberOfPills numberOfPowerPills numberOfJunctions``; then one line per node,
``index x y up right down left pillIndex powerPillIndex`` (-1: none), fields separated by
whitespace. Nodes lie one unit apart, a tile is 4 units: the node at (x, y) is on tile
(x / 4, y / 4) rounded to the nearest tile centre (a tie to the upper or left tile; the
arcade's orange and dark blue mazes have a few corridors between tile centres). Every pill
and power pill lies on a tile centre. A tunnel joins the node at the left edge to the node at
the right edge of its row.

The conversion: the nodes' tiles are the corridors, and every pair of adjacent corridor
tiles must be joined by an edge (our format has no wall between two floor tiles). The ghost
house has no nodes but the lair node: it is built as the arcade has it, a two-tile door below
the ghosts' start node (which lies between two tiles), a lair of 6 x 3 tiles below the door
with the ghosts' four home tiles in its middle row. Ms. Pac-Man's start node lies between two
tiles too; her start tile is the left one. Any other tile is a wall. A malformed file raises
:class:`~arena.sim.pacman.maze.MazeError` naming the file, the line and the problem.

>>> is_node_file("a 978 1292 498 1293 220 4 38\\n0 4 4 -1 1 79 -1 0 -1"), is_node_file("#####\\n#P.o#\\n#####")
(True, False)
"""

from __future__ import annotations

from collections.abc import Callable

from arena.sim.pacman.maze import FLOOR, PILL, POWER, START, WALL, Maze, MazeError, Tile, parse_maze

UNIT = 4  # node units per tile
HEADER = (
    "name",
    "pacmanStartNode",
    "lairNode",
    "ghostStartNode",
    "numberOfNodes",
    "numberOfPills",
    "numberOfPowerPills",
    "numberOfJunctions",
)
NODE = ("index", "x", "y", "up", "right", "down", "left", "pillIndex", "powerPillIndex")
STEP = ((0, -1), (1, 0), (0, 1), (-1, 0))  # up, right, down, left: the node line's order
HOUSE = ("###--###", "#======#", "#=1234=#", "#======#", "########")  # from 3 tiles left of the door
# The Essex file names of the arcade's four mazes: our name and colour (docs/pacman.md, section 5).
ARCADE = {
    "a": ("pink", (255, 105, 180)),
    "b": ("light-blue", (120, 200, 255)),
    "c": ("orange", (255, 165, 60)),
    "d": ("dark-blue", (70, 90, 230)),
}


def _is_int(field: str) -> bool:
    return field.lstrip("-").isdigit()


def is_node_file(text: str) -> bool:
    """Whether ``text`` is a node file: its first line is a name and numbers, or its second line is
    all numbers (a line of our format never has whitespace between its tiles)."""
    lines = [line.split() for line in text.splitlines()[:2]]
    if not lines or not lines[0] or lines[0][0][0] in ";@":
        return False
    return any(len(f) >= 2 and all(_is_int(v) for v in f[1:]) for f in lines) or (
        len(lines) > 1 and len(lines[1]) >= 2 and all(_is_int(v) for v in lines[1])
    )


def _tile(x: int, y: int) -> Tile:
    return ((x + 1) // UNIT, (y + 1) // UNIT)


def parse_node_file(text: str, name: str | None = None, source: str = "<essex>") -> Maze:
    """The maze of an Essex node file (see the module docstring), validated as our mazes are."""

    def fail(line: int, problem: str) -> MazeError:
        return MazeError(f"{source} line {line}: {problem}")

    lines = text.splitlines()
    head = lines[0].split() if lines else []
    if len(head) != len(HEADER) or not all(_is_int(v) and int(v) >= 0 for v in head[1:]):
        raise fail(1, f"bad header: {len(HEADER)} fields expected ({' '.join(HEADER)}), numbers >= 0 after the name")
    pac, lair, ghost, count, n_pills, n_power, n_junctions = map(int, head[1:])
    nodes: list[list[int]] = []
    where: list[int] = []  # the line of each node
    for k, line in enumerate(lines[1:], start=2):
        fields = line.split()
        if not fields:
            continue
        if len(fields) != len(NODE):
            raise fail(k, f"a node line has {len(NODE)} fields ({' '.join(NODE)}), this one {len(fields)}")
        if not all(_is_int(v) for v in fields):
            raise fail(k, "a node line's fields are whole numbers")
        node = [int(v) for v in fields]
        if node[0] != len(nodes):
            raise fail(k, f"node index {node[0]}, expected {len(nodes)} (nodes are numbered in order from 0)")
        if node[1] < 0 or node[2] < 0:
            raise fail(k, f"non-grid coordinate ({node[1]}, {node[2]}): coordinates are >= 0")
        nodes.append(node)
        where.append(k)
    if len(nodes) != count:
        raise fail(len(lines), f"the header says {count} nodes, the file has {len(nodes)}")
    for label, ref in (("pacmanStartNode", pac), ("lairNode", lair), ("ghostStartNode", ghost)):
        if ref >= count:
            raise fail(1, f"{label} {ref} is out of range (0-{count - 1})")
    xs = [n[1] for n in nodes]
    left, right = min(xs), max(xs)
    for n, k in zip(nodes, where):
        for d, (dx, dy) in enumerate(STEP):
            m = n[3 + d]
            if m == -1:
                continue
            if not 0 <= m < count:
                raise fail(k, f"node {n[0]}: {NODE[3 + d]} neighbour {m} is out of range (-1 or 0-{count - 1})")
            o = nodes[m]
            tunnel = dy == 0 and o[2] == n[2] and {n[1], o[1]} == {left, right} and (o[1] == left) == (dx > 0)
            if (o[1] - n[1], o[2] - n[2]) != (dx, dy) and not tunnel:
                raise fail(
                    k, f"node {n[0]} at ({n[1]}, {n[2]}): its {NODE[3 + d]} neighbour {m} is at ({o[1]}, {o[2]})"
                )
            if o[3 + (d + 2) % 4] != n[0]:
                raise fail(
                    k, f"node {n[0]}: its {NODE[3 + d]} neighbour {m} does not have it as the opposite neighbour"
                )
    for field, label, wanted in ((7, "pills", n_pills), (8, "power pills", n_power)):
        found = [n for n in nodes if n[field] >= 0]
        if len(found) != wanted:
            raise fail(1, f"the header says {wanted} {label}, the nodes hold {len(found)}")
        for n in found:
            if n[1] % UNIT or n[2] % UNIT:
                raise fail(where[n[0]], f"non-grid coordinate ({n[1]}, {n[2]}): {label} lie on tile centres")
    junctions = sum(1 for n in nodes if sum(v >= 0 for v in n[3:7]) > 2)
    if junctions != n_junctions:
        raise fail(1, f"the header says {n_junctions} junctions, the nodes have {junctions} (nodes with 3 or 4 ways)")
    rows = _layout(nodes, where, nodes[pac], nodes[lair], nodes[ghost], fail)
    essex_name = head[0]
    our_name, colour = ARCADE.get(essex_name, (essex_name, None))
    meta = f"@name {name or our_name}\n" + (f"@colour {' '.join(map(str, colour))}\n" if colour else "")
    return parse_maze(meta + "\n".join(rows), source=source)


def _layout(
    nodes: list[list[int]],
    where: list[int],
    pac: list[int],
    lair: list[int],
    ghost: list[int],
    fail: Callable[[int, str], MazeError],
) -> list[str]:
    """Our rows for the nodes (the module docstring says how)."""
    corridor = {_tile(n[1], n[2]) for n in nodes if n is not lair}
    joined: set[tuple[Tile, Tile]] = set()
    for n in nodes:
        for m in n[3:7]:
            if m >= 0 and n is not lair:
                joined.add((_tile(n[1], n[2]), _tile(nodes[m][1], nodes[m][2])))
    at = {(n[1], n[2]): n for n in nodes if n is not lair}
    for n, k in zip(nodes, where):
        for d in (1, 2):  # right, down
            o = at.get((n[1] + STEP[d][0], n[2] + STEP[d][1]))
            if n is not lair and o is not None and n[3 + d] != o[0]:
                raise fail(k, f"nodes {n[0]} and {o[0]} are next to each other but not joined")
        a = _tile(n[1], n[2])
        for b in ((a[0] + 1, a[1]), (a[0], a[1] + 1)):
            if b in corridor and (a, b) not in joined:
                raise fail(
                    k, f"tiles {a} and {b} are next to each other but not joined (our format has no wall between them)"
                )
    if ghost[1] % UNIT != UNIT // 2:
        raise fail(
            where[ghost[0]],
            f"the ghosts' start node at ({ghost[1]}, {ghost[2]}) is not between two tiles above the door",
        )
    door_col, door_row = ghost[1] // UNIT, _tile(ghost[1], ghost[2])[1] + 1
    house = {
        (door_col - 3 + c, door_row + r): ch for r, line in enumerate(HOUSE) for c, ch in enumerate(line) if ch != WALL
    }
    walls = {(door_col - 3 + c, door_row + r) for r in range(len(HOUSE)) for c in range(len(HOUSE[0]))} - set(house)
    for t in sorted((set(house) | walls) & corridor):
        raise fail(1, f"the ghost house (door at column {door_col}, row {door_row}) overlaps the corridor at {t}")
    if _tile(lair[1], lair[2]) not in house:
        raise fail(where[lair[0]], f"the lair node at ({lair[1]}, {lair[2]}) is not inside the ghost house")
    start = (pac[1] // UNIT, _tile(pac[1], pac[2])[1])
    if start not in corridor:
        raise fail(where[pac[0]], f"Ms. Pac-Man's start tile {start} is not on a corridor")
    pills = {_tile(n[1], n[2]): PILL for n in nodes if n[7] >= 0} | {
        _tile(n[1], n[2]): POWER for n in nodes if n[8] >= 0
    }
    if start in pills:
        raise fail(where[pac[0]], f"Ms. Pac-Man's start tile {start} holds a pill")
    tiles = corridor | set(house) | walls
    width = max(c for c, _ in tiles) + (1 if any(c == 0 for c, _ in corridor) else 2)
    height = max(r for _, r in tiles) + (1 if any(r == 0 for _, r in corridor) else 2)
    rows = []
    for r in range(height):
        row = []
        for c in range(width):
            t = (c, r)
            row.append(START if t == start else house.get(t) or pills.get(t) or (FLOOR if t in corridor else WALL))
        rows.append("".join(row))
    return rows
