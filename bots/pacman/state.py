"""RL-PacMan's 10-feature state (thesis Sec. 6.3.1, Table 6.1), a pure function of a :class:`View`.

    s1-s4   a wall to the north, west, south, east (1/0); all four 0 at a junction
            (three or more ways out), as the thesis defines;
    s5      the direction (0 N, 1 W, 2 S, 3 E) of the first step of a shortest path to the target:
            - threatened (a threatening ghost exists), not trapped (a safe junction exists),
              while a pill she can *leave* (below) is left: the nearest such pill, as the
              food target below;
            - threatened otherwise: an escape, among the safe junctions and
              the safe power pills, the one with the largest margin (the nearest dangerous
              ghost's steps to it minus hers; the nearer on a tie); trapped (nothing safe)
              on a junction: the junction one corridor on (``MazeGraph.links``) she reaches
              first, its way not towards a threat, with the largest margin; trapped
              elsewhere, or with none of those: the junction with the largest margin among
              those her shortest path to does not start towards a threatening ghost (among
              all junctions if every way does);
            - else the nearest edible ghost at most ``EDIBLE_DISTANCE`` = 5 steps away;
            - else the nearest pill or power pill among those she can leave, else among those
              she reaches first, else of all; when several are
              equally near in different directions, the one whose way leads towards the
              fewest pellets within ``THREAT_DISTANCE`` steps (:func:`_food_target`);
    s6-s9   1 for each direction (N, W, S, E) of a first step of her shortest path to a
            threatening ghost (a ghost reachable both ways at equal length marks both);
    s10     trapped: 1 when no junction is safe.

Definitions (distances are shortest-path tile steps on the maze graph, tunnels included):

- A ghost is *dangerous* when it is outside the lair and not edible.
- A dangerous ghost is *threatening* ("moving towards her", thesis: "at least one ghost
  with distance less than eight (8) steps is moving threateningly") when it is fewer than
  ``THREAT_DISTANCE`` = 8 steps away and one of its ways on (ghosts never reverse, so every
  way but back the way it came) brings it one step nearer to her.
- A tile J other than her own is *reached first* when she reaches it strictly before every
  dangerous ghost could: dist(her, J) < dist(ghost, J) for each dangerous ghost (the
  ghost's best case: full speed, free to reverse). Then no dangerous ghost can reach any
  tile of her shortest path to J before she does (triangle inequality), so that path is free.
- A *safe junction* (the thesis' "safe exit") is a junction J she reaches first and from
  which she can go on: for some junction K one corridor away from J (``MazeGraph.links``),
  dist(her, J) + corridor length < dist(ghost, K) for each dangerous ghost. Without the way
  on, the junction next to her would always count as safe, and a cornered Ms. Pac-Man
  steps onto it, finds nothing safe beyond and steps back, until she is caught. In the
  same spirit a Ms. Pac-Man trapped on a junction heads for a junction one corridor on
  that she reaches first: from the tile before, her junction counted as safe because of
  such a way on, and standing on it she no longer counts her own tile (measured with the
  table retrained, Table 6.3 on pink / light blue / orange: completion 94 / 84 / 79 % ->
  95 / 84 / 81 %, wins 80 / 45 / 46 % -> 82 / 48 / 50 %).
- A pill P she *can leave* is one she reaches first and from which she still reaches some
  junction J in time to go on from it, as a safe junction: dist(her, P) + dist(P, J) <
  dist(ghost, J), and + the corridor length < dist(ghost, K) for a K one corridor on.
  This reads every dangerous ghost at any distance, not only the threatening ones: in a long
  corridor two ghosts close both ends while each is still 8 or more steps away, and a pill
  she reaches first there is a trap. (Looking two or more corridors on, with the ghosts'
  best case at each, is too cautious: measured, it wins less on every maze.)

Where this departs from the thesis' words, on purpose (measured on our engine): the escape
goes to the safe exit with the largest margin rather than the closest one, safe power
pills count as exits, a trapped Ms. Pac-Man does not run into a threat while another way
is open, the food target prefers pills she can leave and then pills she reaches first, a
threatened Ms. Pac-Man goes on eating while such a pill is left (she escapes when none is),
and among equally near pills she clears the stragglers before the crowd. The features
themselves are the thesis' ten. On the arcade's mazes, following s5 alone over 300 lives a
maze (Table 6.3's episodes, seeds 0-2) won 60 / 23 / 35 % of pink / light blue / orange
before the pills she can leave, and 79 / 54 / 54 % with them (docs/pacman.md, section 6).

Tactics (Sec. 6.3.3: "which is the smallest distance between a ghost and the agent such
as the ghost is not considered as threatening"): a :class:`Tactic` sets the two distances
above and whether the food target prefers safe pills; ``THESIS`` (8, 5, safe food) is the
default, and the tactic ensemble (bots/pacman/ensemble.py) trains one table for each of
``TACTICS``:

- ``survival``: every dangerous ghost moving towards her threatens, at any distance, and a
  threat sends her to an escape, pills or not;
- ``greedy``: food first: only a ghost within 2 steps threatens (one that can touch her
  this tick or the next), and the food target is the nearest pill, safe or not;
- ``hunter``: the nearest edible ghost is the target at any distance.

The state index packs the features compactly into 0..2047 (4 x 2^9, Table 6.1):
``s5 * 512 + (s1 s2 s3 s4 s6 s7 s8 s9 s10 read as a 9-bit binary number)``.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np

from arena.bots.pacman.graph import UNREACHABLE, MazeGraph, maze_graph

THREAT_DISTANCE = 8  # a ghost fewer than 8 steps away may threaten (Sec. 6.3.1)
EDIBLE_DISTANCE = 5  # an edible ghost at most 5 steps away is the target (Sec. 6.3.1)
N_STATES = 4 * 2**9
DIRECTION_NAMES = ("north", "west", "south", "east")


class Tactic(NamedTuple):
    """How the features read danger and prey (see the module docstring)."""

    name: str
    threat_distance: int = THREAT_DISTANCE  # a dangerous ghost fewer than this many steps away may threaten
    edible_distance: int = EDIBLE_DISTANCE  # an edible ghost at most this many steps away is the target
    safe_food: bool = True  # the food target prefers pills she reaches first
    food_exit: bool = True  # ...and among those the ones she can leave, eating on while threatened


THESIS = Tactic("thesis")
TACTICS = {
    t.name: t
    for t in (
        THESIS,
        Tactic("survival", threat_distance=UNREACHABLE, food_exit=False),
        Tactic("greedy", threat_distance=3, safe_food=False),
        Tactic("hunter", edible_distance=UNREACHABLE),
    )
}


def tactic_named(name: str) -> Tactic:
    """A tactic of :data:`TACTICS` by name; ValueError naming the known ones otherwise."""
    try:
        return TACTICS[name]
    except KeyError:
        raise ValueError(f"unknown tactic {name!r} (one of {', '.join(TACTICS)})") from None


class Ghost(NamedTuple):
    node: int  # -1 in the lair
    direction: int
    edible: int  # ticks left edible; 0 = dangerous


class View(NamedTuple):
    """What the features read: the maze graph, her tile and direction, the ghosts, the pellets."""

    graph: MazeGraph
    pac: int
    pac_dir: int
    ghosts: tuple[Ghost, ...]
    pellet: np.ndarray  # per node: 0 none, 1 pill, 2 power pill


class Features(NamedTuple):
    walls: tuple[int, ...]  # s1-s4, one per direction
    target: int  # s5
    threat: tuple[int, ...]  # s6-s9, one per direction
    trapped: int  # s10

    @property
    def vector(self) -> tuple[int, ...]:
        """(s1, ..., s10)."""
        return (*self.walls, self.target, *self.threat, self.trapped)

    @property
    def row(self) -> int:
        """The table row, 0..2047: s5 * 512 + the nine binary features as bits (s1 highest)."""
        bits = 0
        for b in (*self.walls, *self.threat, self.trapped):
            bits = bits << 1 | b
        return self.target * 512 + bits


def dangerous(view: View) -> list[Ghost]:
    """The ghosts outside the lair that are not edible."""
    return _dangerous(view.ghosts)


def _dangerous(ghosts: tuple[Ghost, ...]) -> list[Ghost]:
    return [g for g in ghosts if g.node >= 0 and g.edible <= 0]


def threatening(view: View, threat_distance: int = THREAT_DISTANCE) -> list[Ghost]:
    """Dangerous ghosts fewer than ``threat_distance`` (8) steps away with a way on that brings them nearer."""
    g, pac = view.graph, view.pac
    out = []
    for ghost in dangerous(view):
        d = g.dist[ghost.node, pac]
        if d >= threat_distance:
            continue
        nbr = g.nbr[ghost.node]
        if d == 0 or any(g.dist[nbr[w], pac] < d for w in g.forward[ghost.node][ghost.direction]):
            out.append(ghost)
    return out


def ghost_steps(view: View) -> np.ndarray | None:
    """Per tile, the fewest steps any dangerous ghost needs to reach it; None without one
    (read-only: one array per position of the ghosts, shared by every feature of a move)."""
    return _ghost_steps(view.graph, view.ghosts)


@lru_cache(maxsize=4)
def _ghost_steps(graph: MazeGraph, ghosts: tuple[Ghost, ...]) -> np.ndarray | None:
    danger = _dangerous(ghosts)
    if not danger:
        return None
    steps = np.min([graph.dist[gh.node] for gh in danger], axis=0)
    steps.setflags(write=False)
    return steps


def reached_first(view: View, nodes: np.ndarray) -> np.ndarray:
    """Those of ``nodes`` she reaches strictly before every dangerous ghost (her own tile excluded)."""
    ok = nodes != view.pac
    theirs = ghost_steps(view)
    if theirs is not None:
        ok &= view.graph.dist[view.pac, nodes] < theirs[nodes]
    return nodes[ok]


def exit_deadlines(view: View) -> np.ndarray | None:
    """Per junction (``junction_nodes`` order), the step count she must arrive within to go on
    from it: arriving after ``t`` steps, she needs ``t < dist(ghost, J)`` and, for some junction
    K one corridor on, ``t + length < dist(ghost, K)`` for every dangerous ghost. None without one
    (read-only, shared as :func:`ghost_steps`' is)."""
    return _exit_deadlines(view.graph, view.ghosts)


@lru_cache(maxsize=4)
def _exit_deadlines(graph: MazeGraph, ghosts: tuple[Ghost, ...]) -> np.ndarray | None:
    theirs = _ghost_steps(graph, ghosts)
    if theirs is None:
        return None
    frm, to, length = graph.link_arrays
    on = np.full(len(graph.junction_nodes), -UNREACHABLE, np.int64)
    np.maximum.at(on, frm, theirs[to] - length)
    deadline = np.minimum(theirs[graph.junction_nodes], on)
    deadline.setflags(write=False)
    return deadline


def safe_junctions(view: View) -> np.ndarray:
    """The junctions (node indices) she reaches first and can go on from (module docstring)."""
    g, pac = view.graph, view.pac
    nodes = g.junction_nodes
    deadline = exit_deadlines(view)
    if deadline is None:
        return nodes[nodes != pac]
    return nodes[(nodes != pac) & (g.dist[pac, nodes] < deadline)]


def with_exit(view: View, nodes: np.ndarray) -> np.ndarray:
    """Those of ``nodes`` she can leave: gone there first, from there she still reaches a
    junction in time to go on from it (:func:`exit_deadlines`)."""
    deadline = exit_deadlines(view)
    if deadline is None:
        return nodes
    g = view.graph
    mine = g.dist[view.pac, nodes][:, None] + g.dist[np.ix_(nodes, g.junction_nodes)]
    return nodes[(mine < deadline[None, :]).any(axis=1)]


def threat_directions(view: View, threats: list[Ghost]) -> tuple[int, ...]:
    """s6-s9: 1 for each first step of her shortest path to a threatening ghost."""
    g, pac = view.graph, view.pac
    nbr = g.nbr[pac]
    out = [0, 0, 0, 0]
    for ghost in threats:
        d = g.dist[pac, ghost.node]
        for k, m in enumerate(nbr):
            if m >= 0 and g.dist[m, ghost.node] < d:
                out[k] = 1
    return tuple(out)


def _escape(view: View, safe: np.ndarray, threat: tuple[int, ...]) -> int:
    """The escape target among ``safe``: the largest margin; trapped (``safe`` empty) on a
    junction, the junction one corridor on she reaches first, its way not towards a threat, with
    the largest margin (the shorter corridor on a tie); else the largest margin among the junctions whose way does
    not start towards a threat (all if none)."""
    g, pac = view.graph, view.pac
    theirs = ghost_steps(view)
    if not len(safe) and g.junction[pac] and theirs is not None:
        links = g.links[int(np.searchsorted(g.junction_nodes, pac))]
        on = [(theirs[k] - n, -n, k) for k, n in links if n < theirs[k] and not threat[g.first_step(pac, k)]]
        if on:
            return max(on)[2]
    nodes = safe
    if not len(nodes):
        nodes = g.junction_nodes[g.junction_nodes != pac]
        if not len(nodes):
            return pac
        away = np.array([not threat[g.first_step(pac, int(j))] for j in nodes], bool)
        if away.any():
            nodes = nodes[away]
    mine = g.dist[pac, nodes]
    margin = np.zeros(len(nodes)) if theirs is None else theirs[nodes] - mine  # equal without a dangerous ghost
    order = np.lexsort((mine, -margin))  # the largest margin first, then the nearest
    return int(nodes[order[0]])


def target(
    view: View, threats: list[Ghost] | None = None, safe: np.ndarray | None = None, tactic: Tactic = THESIS
) -> int:
    """The node s5 points to under ``tactic`` (see the module docstring); her own tile when there is none."""
    g, pac = view.graph, view.pac
    threats = threatening(view, tactic.threat_distance) if threats is None else threats
    food = np.flatnonzero(view.pellet)
    first = reached_first(view, food) if tactic.safe_food else food[:0]
    leave = with_exit(view, first) if tactic.food_exit else first[:0]
    if threats:
        safe = safe_junctions(view) if safe is None else safe
        if len(leave) and len(safe):
            return _food_target(view, leave)
        power = reached_first(view, np.flatnonzero(view.pellet == 2))
        if len(power):
            safe = np.concatenate([safe, power])
        return _escape(view, safe, threat_directions(view, threats))
    edible = [
        gh.node
        for gh in view.ghosts
        if gh.node >= 0 and gh.edible > 0 and g.dist[pac, gh.node] <= tactic.edible_distance
    ]
    if edible:
        return min(edible, key=lambda n: (g.dist[pac, n], n))
    food = next((nodes for nodes in (leave, first) if len(nodes)), food)
    if len(food):
        return _food_target(view, food)
    return pac


def _food_target(view: View, food: np.ndarray) -> int:
    """The nearest of ``food``; on a tie between directions, the one whose first step brings her
    nearer to the fewest pellets within ``THREAT_DISTANCE`` steps, then N, W, S, E order.

    Without ghosts the policy is this walk. Taking the lowest tile index on a tie leaves single
    pills behind that cost a long way back later: 349 steps to clear pink, against 301 with
    this rule (the best tour of pink's pellets we found, by annealing, is 293)."""
    g, pac = view.graph, view.pac
    d = g.dist[pac, food]
    nearest = food[d == d.min()]
    if len(nearest) == 1:
        return int(nearest[0])
    pellets = np.flatnonzero(view.pellet)
    close = pellets[g.dist[pac, pellets] <= THREAT_DISTANCE]

    def crowd(node: int) -> tuple[int, int]:
        way = g.first_step(pac, node)
        return int(np.count_nonzero(g.dist[g.nbr[pac][way], close] < g.dist[pac, close])), way

    return int(min(nearest, key=lambda n: crowd(int(n))))


def features(view: View, tactic: Tactic = THESIS) -> Features:
    """The thesis' state (s1, ..., s10) of ``view``, read with ``tactic``."""
    g, pac = view.graph, view.pac
    nbr = g.nbr[pac]
    walls = (0, 0, 0, 0) if g.junction[pac] else tuple(int(m < 0) for m in nbr)
    threats = threatening(view, tactic.threat_distance)
    safe = safe_junctions(view)
    goal = target(view, threats, safe, tactic)
    default = view.pac_dir if nbr[view.pac_dir] >= 0 else next(k for k, m in enumerate(nbr) if m >= 0)
    return Features(walls, g.first_step(pac, goal, default), threat_directions(view, threats), int(len(safe) == 0))


def view_from_symbolic(state: dict[str, Any]) -> View:
    """A :class:`View` of the server's symbolic state (``getPacmanState``, id 73).

    Raises ValueError naming what is missing or off the maze."""
    try:
        g = maze_graph(tuple(state["layout"]))
        tile = lambda pos: g.index[(int(pos[0]), int(pos[1]))]  # noqa: E731
        pac = tile(state["pacman"]["pos"])
        pac_dir = DIRECTION_NAMES.index(state["pacman"]["dir"])
        ghosts = tuple(
            Ghost(-1 if gh["in_lair"] else tile(gh["pos"]), DIRECTION_NAMES.index(gh["dir"]), int(gh["edible_time"]))
            for gh in state["ghosts"]
        )
        pellet = np.zeros(g.n, np.uint8)
        for kind, key in ((1, "pills"), (2, "power_pills")):
            for pos in state[key]:
                pellet[tile(pos)] = kind
    except KeyError as e:
        raise ValueError(f"symbolic state: missing {e} or a position off the maze") from None
    return View(g, pac, pac_dir, ghosts, pellet)


__all__ = [
    "EDIBLE_DISTANCE",
    "THREAT_DISTANCE",
    "N_STATES",
    "TACTICS",
    "THESIS",
    "Features",
    "Ghost",
    "Tactic",
    "View",
    "dangerous",
    "features",
    "safe_junctions",
    "tactic_named",
    "target",
    "threat_directions",
    "threatening",
    "view_from_symbolic",
]
