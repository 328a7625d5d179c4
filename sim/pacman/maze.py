"""Ms. Pac-Man mazes: our plain-text format, the Berkeley CS188 ``.lay`` importer, validation.

Reading a file of any format (Essex node files too) is :mod:`arena.sim.pacman.mazefiles`.

Our format (``levels/pacman/*.txt``) is one character per tile, row 0 at the top;
``;`` starts a comment line, ``@key value`` lines carry metadata (``@name``,
``@colour R G B``). Legend:

====  =========================================================
``#``  wall
``.``  pill (10 points, docs/pacman.md section 2)
``o``  power pill (50 points)
``_``  floor without a pill (tunnels, the area around the ghost house)
``P``  Ms. Pac-Man's start tile (floor, exactly one)
``-``  ghost-house door (ghosts leave through it, nobody walks on it)
``=``  ghost-house floor (the lair)
``1``  ``2`` ``3`` ``4``: the lair tiles of Blinky, Pinky, Inky and Sue
====  =========================================================

A tunnel is a pair of open border tiles facing each other (column 0 and the last
column of one row, or row 0 and the last row of one column): walking out of one
comes in at the other. Loading validates: rectangular, known characters, one
start, the border closed except tunnels, a door next to the lair, every pill and
power pill reachable from the start. A bad maze raises :class:`MazeError` naming the
file, the tile and the problem.

>>> m = parse_maze("#####\\n#P.o#\\n#####", name="tiny")
>>> (m.width, m.height, len(m.pills), len(m.power_pills), m.start)
(5, 3, 1, 1, (1, 1))
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

Tile = tuple[int, int]  # (col, row), row 0 = top

WALL, PILL, POWER, FLOOR, START, DOOR, LAIR = "#", ".", "o", "_", "P", "-", "="
GHOST_TILES = "1234"
KNOWN = set(WALL + PILL + POWER + FLOOR + START + DOOR + LAIR + GHOST_TILES)
DEFAULT_COLOUR = (33, 33, 222)


class MazeError(ValueError):
    """A maze file that cannot be played; the message names the file, the tile and the problem."""


@dataclass(frozen=True)
class Maze:
    """An immutable, validated maze. ``floor`` holds every tile Ms. Pac-Man and ghosts may walk on."""

    name: str
    width: int
    height: int
    walls: frozenset[Tile]
    floor: frozenset[Tile]
    pills: frozenset[Tile]
    power_pills: frozenset[Tile]
    start: Tile
    ghost_homes: tuple[Tile, ...]  # the lair tile of each ghost (Blinky, Pinky, Inky, Sue)
    ghost_exit: Tile  # where a released ghost enters the maze
    door: frozenset[Tile] = frozenset()
    lair: frozenset[Tile] = frozenset()
    colour: tuple[int, int, int] = DEFAULT_COLOUR
    source: str = "<string>"
    tunnels: tuple[tuple[Tile, Tile], ...] = field(default=())

    @property
    def ghost_exits(self) -> tuple[Tile, ...]:
        """Where each ghost is released: above the door, or (CS188, no house) its own start tile."""
        return tuple(self.ghost_exit if t in self.lair else t for t in self.ghost_homes)

    @property
    def tunnel_rows(self) -> list[int]:
        """Rows with a horizontal tunnel (docs/pacman.md section 5, the tunnel rows)."""
        return sorted({a[1] for a, b in self.tunnels if a[1] == b[1]})

    @property
    def floor_rows(self) -> list[str]:
        """The walkable layout, one string per row: ``_`` floor (tunnels included), ``#`` anything
        else (walls, door, lair). The symbolic state carries it so that an agent on the socket
        knows the maze without the maze file."""
        return ["".join("_" if (c, r) in self.floor else "#" for c in range(self.width)) for r in range(self.height)]

    def to_text(self) -> str:
        """The maze in our format (the inverse of :func:`parse_maze`)."""
        homes = {t: str(k + 1) for k, t in enumerate(self.ghost_homes) if t in self.lair}
        rows = []
        for r in range(self.height):
            row = []
            for c in range(self.width):
                t = (c, r)
                row.append(
                    WALL
                    if t in self.walls
                    else homes.get(t)
                    or (
                        LAIR
                        if t in self.lair
                        else DOOR
                        if t in self.door
                        else START
                        if t == self.start
                        else POWER
                        if t in self.power_pills
                        else PILL
                        if t in self.pills
                        else FLOOR
                    )
                )
            rows.append("".join(row))
        head = f"@name {self.name}\n@colour {' '.join(map(str, self.colour))}\n"
        return head + "\n".join(rows) + "\n"


def _fail(source: str, problem: str, tile: Tile | None = None) -> MazeError:
    where = f" at (col {tile[0]}, row {tile[1]})" if tile is not None else ""
    return MazeError(f"{source}{where}: {problem}")


def parse_maze(text: str, name: str | None = None, source: str = "<string>") -> Maze:
    """Parse and validate a maze in our format."""
    meta: dict[str, str] = {}
    rows: list[str] = []
    for line in text.splitlines():
        line = line.rstrip("\r\n")
        if line.startswith(";") or (not line.strip() and not rows):
            continue
        if line.startswith("@"):
            key, _, value = line[1:].partition(" ")
            meta[key.strip().lower()] = value.strip()
            continue
        if not line.strip():
            continue
        rows.append(line)
    colour = DEFAULT_COLOUR
    if "colour" in meta or "color" in meta:
        try:
            colour = tuple(int(v) for v in (meta.get("colour") or meta["color"]).split())  # type: ignore[assignment]
            if len(colour) != 3 or not all(0 <= v <= 255 for v in colour):
                raise ValueError
        except ValueError:
            raise _fail(source, f"@colour must be three numbers 0-255, got {meta.get('colour')!r}") from None
    return _build(rows, name or meta.get("name") or Path(source).stem, source, colour, dict(zip(GHOST_TILES, range(4))))


def _build(
    rows: list[str],
    name: str,
    source: str,
    colour: tuple[int, int, int],
    ghost_chars: dict[str, int],
    ghosts_walk: bool = False,
) -> Maze:
    if not rows:
        raise _fail(source, "no maze rows")
    width, height = len(rows[0]), len(rows)
    for r, row in enumerate(rows):
        if len(row) != width:
            raise _fail(source, f"row {r} has {len(row)} tiles, row 0 has {width}")
    walls, floor, pills, power, door, lair = (set[Tile]() for _ in range(6))
    starts: list[Tile] = []
    homes: dict[int, Tile] = {}
    off_floor, pellets = {WALL: walls, DOOR: door, LAIR: lair}, {PILL: pills, POWER: power}
    for r, row in enumerate(rows):
        for c, ch in enumerate(row):
            t = (c, r)
            if ch in ghost_chars:
                k = len(homes) if ghosts_walk else ghost_chars[ch]  # CS188 ghosts count in reading order
                if k in homes:
                    raise _fail(source, f"a second lair tile for ghost {k + 1}", t)
                homes[k] = t
                (floor if ghosts_walk else lair).add(t)
            elif ch not in KNOWN:
                raise _fail(source, f"unknown tile character {ch!r}", t)
            elif ch in off_floor:
                off_floor[ch].add(t)
            else:
                floor.add(t)
                if ch in pellets:
                    pellets[ch].add(t)
                elif ch == START:
                    starts.append(t)
    if len(starts) != 1:
        raise _fail(
            source, f"exactly one start tile 'P' needed, found {len(starts)}", starts[1] if len(starts) > 1 else None
        )
    if len(homes) > 4:
        raise _fail(source, f"at most 4 ghosts, found {len(homes)}")
    tunnels = _tunnels(width, height, floor, source)
    ghost_homes = tuple(homes[k] for k in sorted(homes))
    if ghosts_walk:
        exit_tile = ghost_homes[0] if ghost_homes else starts[0]
    else:
        exit_tile = _exit(floor, door, lair, ghost_homes, source) if ghost_homes else starts[0]
    reach = _reachable(starts[0], floor, width, height)
    for t in sorted(pills | power, key=lambda t: (t[1], t[0])):
        if t not in reach:
            raise _fail(source, "pill not reachable from the start tile", t)
    if exit_tile not in reach:
        raise _fail(source, "the ghosts' exit is not reachable from the start tile", exit_tile)
    return Maze(
        name,
        width,
        height,
        frozenset(walls),
        frozenset(floor),
        frozenset(pills),
        frozenset(power),
        starts[0],
        ghost_homes,
        exit_tile,
        frozenset(door),
        frozenset(lair),
        colour,
        source,
        tunnels,
    )


def _tunnels(width: int, height: int, floor: set[Tile], source: str) -> tuple[tuple[Tile, Tile], ...]:
    pairs = []
    for r in range(height):
        for c in range(width):
            if (c, r) not in floor or 0 < c < width - 1 and 0 < r < height - 1:
                continue
            if c in (0, width - 1) and (width - 1 - c, r) in floor and 0 < r < height - 1:
                if c == 0:
                    pairs.append(((0, r), (width - 1, r)))
            elif r in (0, height - 1) and (c, height - 1 - r) in floor and 0 < c < width - 1:
                if r == 0:
                    pairs.append(((c, 0), (c, height - 1)))
            else:
                raise _fail(source, "the border is open here without a tunnel exit on the opposite side", (c, r))
    return tuple(pairs)


def _exit(floor: set[Tile], door: set[Tile], lair: set[Tile], homes: tuple[Tile, ...], source: str) -> Tile:
    if not door:
        raise _fail(source, "ghost lair tiles but no door '-'", homes[0])
    for d in sorted(door, key=lambda t: (t[1], t[0])):
        for dc, dr in ((0, -1), (0, 1), (-1, 0), (1, 0)):
            if (d[0] + dc, d[1] + dr) in lair | set(homes):
                out = (d[0] - dc, d[1] - dr)
                if out in floor:
                    return out
    raise _fail(source, "no door with the lair on one side and floor on the other", min(door))


def _reachable(start: Tile, floor: set[Tile] | frozenset[Tile], width: int, height: int) -> set[Tile]:
    seen, todo = {start}, [start]
    while todo:
        c, r = todo.pop()
        for n in (((c + 1) % width, r), ((c - 1) % width, r), (c, (r + 1) % height), (c, (r - 1) % height)):
            if n in floor and n not in seen:
                seen.add(n)
                todo.append(n)
    return seen


def parse_cs188(text: str, name: str = "cs188", source: str = "<cs188>") -> Maze:
    """A Berkeley CS188 layout (docs/pacman.md, section 5): ``%`` wall, ``.`` food, ``o`` capsule, ``P`` Pac-Man,
    ``G`` or ``1``-``4`` a ghost. CS188 has no ghost house: a ghost's lair is its start tile.

    Read as CS188 reads it: every line is stripped of surrounding whitespace, the first
    row's length is the width, and each row is read up to that width, so characters
    beyond it are ignored, and a shorter row (a blank line too) is an error, as it is
    for CS188.

    >>> m = parse_cs188("%%%%%\\n%P.G%  \\n%%%%%%")
    >>> (m.width, m.start, m.ghost_homes, len(m.pills))
    (5, (1, 1), ((3, 1),), 1)
    """
    table = {"%": WALL, ".": PILL, "o": POWER, "P": START, " ": FLOOR}
    lines = [line.strip() for line in text.splitlines()]
    if not lines or not lines[0]:
        raise MazeError(f"{source} line 1: the first row is empty (CS188 takes the width from it)")
    width = len(lines[0])
    rows = []
    for r, line in enumerate(lines):
        if len(line) < width:
            raise MazeError(
                f"{source} line {r + 1}: row {r} has {len(line)} tiles after stripping spaces, "
                f"fewer than the {width} of row 0 (CS188 reads every row to the first row's width)"
            )
        out = []
        for c, ch in enumerate(line[:width]):
            if ch in "G1234":
                out.append("G")
            elif ch in table:
                out.append(table[ch])
            else:
                raise _fail(source, f"unknown CS188 layout character {ch!r}", (c, r))
        rows.append("".join(out))
    return _build(rows, name, source, DEFAULT_COLOUR, {"G": 0}, ghosts_walk=True)
