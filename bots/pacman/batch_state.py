"""RL-PacMan's 10 features (thesis Table 6.1) for N games at once, in numpy.

:func:`batch_features` reads a :class:`BatchView`, the arrays of N games on one maze (her
tiles and directions, the ghosts' tiles, directions and edible timers, the pellets), and
gives for every game ``features(view, tactic).vector`` of :mod:`arena.bots.pacman.state`,
exactly: the same definitions (threatening ghosts, the tiles she reaches first, the safe
junctions with a way on, the pills she can leave, the escape's margin, the food target's
tie-break), the same ties broken the same way. That module's docstring defines them; here
every "for each candidate" of it is an array over the games' axis.

Two identities make it cheap (``D`` the all-pairs distances, ``J`` the junctions):

- A tile's shortest path to any junction leaves its corridor through one of the corridor's
  end junctions (``exits``: at most two; a junction is its own), so
  ``min_j D[p, j] - deadline[j] = min_x D[p, x] + min_j (D[x, j] - deadline[j])`` over those
  ends ``x``: the pills-she-can-leave test costs a junctions-by-junctions table per game,
  not a tiles-by-junctions one.
- The first step of a shortest path is the first neighbour (N, W, S, E) one step nearer
  (unit edges), tabulated once per maze (``first``).

    >>> from arena.bots.pacman.graph import maze_graph
    >>> from arena.bots.pacman.state import Ghost, View, features
    >>> g = maze_graph(("#######", "#_____#", "#_###_#", "#_____#", "#######"))
    >>> pellet = np.zeros(g.n, np.uint8); pellet[g.index[(5, 3)]] = 1
    >>> v = View(g, g.index[(1, 1)], 3, (Ghost(g.index[(3, 1)], 1, 0),), pellet)
    >>> views = [v, v._replace(ghosts=(Ghost(-1, 1, 0),))]  # a ghost two steps east of her; in the lair
    >>> batch_rows(stack_views(views)).tolist() == [features(w).row for w in views]
    True
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from arena.bots.pacman.graph import MazeGraph
from arena.bots.pacman.state import THESIS, THREAT_DISTANCE, Ghost, Tactic, View

FAR = 1 << 22  # beyond every distance: "no dangerous ghost" (more than UNREACHABLE plus a corridor)


class BatchView(NamedTuple):
    """N games' :class:`~arena.bots.pacman.state.View` as arrays, games first (one maze graph)."""

    graph: MazeGraph
    pac: np.ndarray  # (N,) her tile
    pac_dir: np.ndarray  # (N,)
    ghost_node: np.ndarray  # (N, ghosts) tile, -1 in the lair
    ghost_dir: np.ndarray  # (N, ghosts)
    edible: np.ndarray  # (N, ghosts) ticks left edible; 0 = dangerous
    pellet: np.ndarray  # (N, n) per tile: 0 none, 1 pill, 2 power pill

    def view(self, i: int) -> View:
        """Game ``i``'s single :class:`View`."""
        ghosts = tuple(
            Ghost(int(n), int(d), int(e)) for n, d, e in zip(self.ghost_node[i], self.ghost_dir[i], self.edible[i])
        )
        return View(self.graph, int(self.pac[i]), int(self.pac_dir[i]), ghosts, self.pellet[i, : self.graph.n])


def stack_views(views: Sequence[View]) -> BatchView:
    """The :class:`BatchView` of single views on one graph, each with the same number of ghosts."""
    graph = views[0].graph
    ghosts = np.array([[tuple(gh) for gh in v.ghosts] for v in views], np.int64).reshape(len(views), -1, 3)
    return BatchView(
        graph,
        np.array([v.pac for v in views], np.int64),
        np.array([v.pac_dir for v in views], np.int64),
        ghosts[..., 0],
        ghosts[..., 1],
        ghosts[..., 2],
        np.stack([v.pellet for v in views]),
    )


class _Tables(NamedTuple):
    dist: np.ndarray  # (n, n) int32
    far_dist: np.ndarray  # (n + 1, n): ``dist`` and a row of FAR (no ghost)
    nbr: np.ndarray  # (n, 4), -1 a wall
    first: np.ndarray  # (n, n) the first step's direction, -1 when src == dst or unreachable
    forward: np.ndarray  # (n, 4, k) a ghost's next tiles by its direction, -1 padding
    junction: np.ndarray  # (n,) bool
    junctions: np.ndarray  # (J,) node indices
    link_to: np.ndarray  # (J, links) the junction one corridor on (a node), 0 padding
    link_len: np.ndarray  # (J, links) the corridor's length, FAR padding
    jj: np.ndarray  # (J, J) distances between junctions, transposed: jj[j, x] = D[x, j]
    exits: np.ndarray  # (n, 2) a tile's corridor ends (junction positions), J (a padding column) when none
    exit_dist: np.ndarray  # (n, 2) the distance to each


@lru_cache(maxsize=8)
def _tables(g: MazeGraph) -> _Tables:
    n, dist = g.n, g.dist.astype(np.int32)
    nbr = np.array(g.nbr, np.int64)
    first = np.full((n, n), -1, np.int8)
    for d in range(3, -1, -1):  # the first direction in N, W, S, E order wins: written last
        m = nbr[:, d]
        nearer = (m[:, None] >= 0) & (dist[np.maximum(m, 0)] < dist)
        first[nearer] = d
    k = max(len(ways) for row in g.forward for ways in row)
    forward = np.full((n, 4, k), -1, np.int64)
    for v, row in enumerate(g.forward):
        for d, ways in enumerate(row):
            forward[v, d, : len(ways)] = [g.nbr[v][w] for w in ways]
    js = g.junction_nodes
    width = max((len(links) for links in g.links), default=0)
    link_to = np.zeros((len(js), max(width, 1)), np.int64)
    link_len = np.full((len(js), max(width, 1)), FAR, np.int32)
    for c, links in enumerate(g.links):
        for s, (to, length) in enumerate(links):
            link_to[c, s], link_len[c, s] = to, length
    position = {int(j): c for c, j in enumerate(js)}
    exits = np.full((n, 2), len(js), np.int64)
    exit_dist = np.zeros((n, 2), np.int32)
    for v in range(n):
        ends = sorted(_corridor_ends(g, v))
        for k in range(2):  # one end: twice; none (a maze without junctions): the padding column
            if ends:
                e = ends[min(k, len(ends) - 1)]
                exits[v, k], exit_dist[v, k] = position[e], dist[v, e]
    far = np.vstack([dist, np.full((1, n), FAR, np.int32)])
    return _Tables(
        dist,
        far,
        nbr,
        first,
        forward,
        np.array(g.junction),
        js,
        link_to,
        link_len,
        np.ascontiguousarray(dist[np.ix_(js, js)].T),
        exits,
        exit_dist,
    )


def _corridor_ends(g: MazeGraph, v: int) -> set[int]:
    """The junctions reached from ``v`` without passing another junction (``v`` itself if one)."""
    if g.junction[v]:
        return {v}
    ends = set()
    for first in g.nbr[v]:
        prev, here, seen = v, first, 0
        while here >= 0 and not g.junction[here] and seen <= g.n:
            ways = [m for m in g.nbr[here] if m >= 0 and m != prev]
            prev, here, seen = here, (ways[0] if ways else -1), seen + 1
        if here >= 0 and g.junction[here]:
            ends.add(here)
    return ends


def batch_rows(view: BatchView, tactic: Tactic = THESIS) -> np.ndarray:
    """Each game's table row, 0..2047 (``Features.row``): s5 * 512 + s1..s4, s6..s10 as bits."""
    f = batch_features(view, tactic)
    bits = np.zeros(len(f), np.int64)
    for k in (0, 1, 2, 3, 5, 6, 7, 8, 9):
        bits = bits << 1 | f[:, k]
    return f[:, 4] * 512 + bits


def batch_features(view: BatchView, tactic: Tactic = THESIS) -> np.ndarray:
    """(N, 10): each game's (s1, ..., s10), ``features(view.view(i), tactic).vector``."""
    t = _tables(view.graph)
    n_games, n = len(view.pac), view.graph.n
    pac = np.asarray(view.pac, np.int64)
    games = np.arange(n_games)
    gn = np.asarray(view.ghost_node, np.int64)
    at = np.maximum(gn, 0)
    pellet = view.pellet[:, :n]
    nbr = t.nbr[pac]  # (N, 4)
    mine = t.dist[pac]  # (N, n) her distance to every tile
    out = np.zeros((n_games, 10), np.int64)
    out[:, :4] = np.where(t.junction[pac][:, None], 0, nbr < 0)

    # the dangerous ghosts' steps to every tile (FAR without one) and the junctions' deadlines
    danger = (gn >= 0) & (view.edible <= 0)
    hot = np.flatnonzero(danger.any(1))  # the games with a dangerous ghost
    theirs = np.full((n_games, n), FAR, np.int32)
    deadline = np.full((n_games, len(t.junctions)), FAR, np.int32)
    threats = np.zeros(danger.shape, bool)
    if len(hot):
        g_hot, p_hot = gn[hot], pac[hot, None]
        rows = np.where(danger[hot], g_hot, n)
        theirs[hot] = np.minimum.reduce([t.far_dist[rows[:, k]] for k in range(rows.shape[1])])
        # the best way on, a corridor further (a junction without one: below every distance)
        ahead = theirs[hot]
        on = np.maximum.reduce([ahead[:, t.link_to[:, s]] - t.link_len[:, s] for s in range(t.link_to.shape[1])])
        deadline[hot] = np.minimum(theirs[hot][:, t.junctions], on)
        # threatening: fewer than threat_distance steps away, with a way on that brings it nearer
        at_hot = np.maximum(g_hot, 0)
        to_her = t.dist[at_hot, p_hot]
        ways = t.forward[at_hot, view.ghost_dir[hot]]  # (R, ghosts, k)
        nearer = ((ways >= 0) & (t.dist[np.maximum(ways, 0), p_hot[..., None]] < to_her[..., None])).any(2)
        threats[hot] = danger[hot] & (to_her < tactic.threat_distance) & ((to_her == 0) | nearer)
    safe = (t.junctions[None] != pac[:, None]) & (mine[:, t.junctions] < deadline)  # (N, J)
    out[:, 9] = ~safe.any(1)
    threatened = threats.any(1)
    r = np.flatnonzero(threatened)
    if len(r):  # s6-s9: the first steps of her shortest paths to the threatening ghosts
        to_ghost = t.dist[pac[r, None], at[r]]  # (R, ghosts)
        for d in range(4):
            m = nbr[r, d]
            closer = t.dist[np.maximum(m, 0)[:, None], at[r]] < to_ghost
            out[r, 5 + d] = ((m >= 0)[:, None] & threats[r] & closer).any(1)

    # the food she reaches first, and of it the pills she can leave
    food = pellet > 0
    not_hers = np.arange(n)[None] != pac[:, None]
    first = food & not_hers & (mine < theirs) if tactic.safe_food else np.zeros_like(food)
    leave = first.copy() if tactic.food_exit else np.zeros_like(food)
    if tactic.food_exit and len(hot):  # min_j D[p, j] - deadline[j] through p's corridor ends x
        late = np.ascontiguousarray(deadline[hot].T)  # (J, R): the reduction runs over the first axis
        spare = (t.jj[:, None, :] - late[:, :, None]).min(0, initial=FAR)  # (R, J): min_j D[x, j] - deadline[j]
        spare = np.concatenate([spare, np.full((len(hot), 1), FAR, spare.dtype)], 1)
        ends, end_dist = t.exits, t.exit_dist
        via = np.minimum(end_dist[:, 0] + spare[:, ends[:, 0]], end_dist[:, 1] + spare[:, ends[:, 1]])  # (R, n)
        leave[hot] &= mine[hot] + via < 0

    # s5's target, branch by branch (state.target)
    goal = pac.copy()
    has_leave, has_safe = leave.any(1), safe.any(1)
    eat_on = threatened & has_leave & has_safe
    escape = threatened & ~eat_on
    edible = (gn >= 0) & (view.edible > 0) & (t.dist[pac[:, None], at] <= tactic.edible_distance)
    hunt = ~threatened & edible.any(1)
    feed = ~threatened & ~hunt
    if hunt.any():
        r = np.flatnonzero(hunt)
        key = np.where(edible[r], t.dist[pac[r, None], at[r]] * (n + 1) + at[r], np.iinfo(np.int64).max)
        goal[r] = at[r, key.argmin(1)]
    on_leave: np.ndarray = eat_on | (feed & has_leave)
    on_first: np.ndarray = feed & np.any(first, axis=1)
    menu = np.where(on_leave[:, None], leave, np.where(on_first[:, None], first, food))
    eating = (eat_on | feed) & menu.any(1)
    if eating.any():
        r = np.flatnonzero(eating)
        goal[r] = _food_target(t, pac[r], mine[r], menu[r], food[r])
    if escape.any():
        r = np.flatnonzero(escape)
        goal[r] = _escape(t, pac[r], mine[r], theirs[r], safe[r], pellet[r], out[r, 5:9])
    step = t.first[pac, goal]
    default = np.where(nbr[games, view.pac_dir] >= 0, view.pac_dir, (nbr >= 0).argmax(1))
    out[:, 4] = np.where(step >= 0, step, default)
    return out


def _food_target(t: _Tables, pac: np.ndarray, mine: np.ndarray, menu: np.ndarray, pellets: np.ndarray) -> np.ndarray:
    """``state._food_target`` for each game: the nearest of ``menu``; on a tie the direction whose
    first step brings her nearer to the fewest pellets within THREAT_DISTANCE, then N, W, S, E,
    then the lowest tile."""
    n = mine.shape[1]
    d = np.where(menu, mine, FAR)
    nearest = menu & (d == d.min(1, keepdims=True))
    pick = nearest.argmax(1)
    tied = np.flatnonzero(nearest.sum(1) > 1)
    if len(tied):
        close = pellets[tied] & (mine[tied] <= THREAT_DISTANCE)
        crowd = np.zeros((len(tied), 4), np.int64)
        for w in range(4):
            m = np.maximum(t.nbr[pac[tied], w], 0)
            crowd[:, w] = (close & (t.dist[m] < mine[tied])).sum(1)
        way = np.maximum(t.first[pac[tied]], 0).astype(np.int64)  # (T, n); a tied tile is never hers
        key = (np.take_along_axis(crowd, way, 1) * 4 + way) * n + np.arange(n)
        pick[tied] = np.where(nearest[tied], key, np.iinfo(np.int64).max).argmin(1)
    return pick


def _escape(
    t: _Tables,
    pac: np.ndarray,
    mine: np.ndarray,
    theirs: np.ndarray,
    safe: np.ndarray,
    pellet: np.ndarray,
    threat: np.ndarray,
) -> np.ndarray:
    """``state._escape`` for each game: among the safe junctions and the power pills she reaches
    first, the largest margin, then the nearest, then the junctions (by tile) before the power
    pills (by tile), the order of ``np.lexsort`` over their concatenation; trapped on a junction,
    the junction one corridor on she reaches first, its way not towards a threat, of the largest
    margin, then the shorter corridor, then the higher tile; trapped otherwise (or without such a
    way on), the same as untrapped among the junctions whose way does not start towards a threat
    (all of them if every way does)."""
    n_games, n = mine.shape
    tiles = np.arange(n)
    is_safe = np.zeros((n_games, n), bool)
    is_safe[:, t.junctions] = safe
    power = (pellet == 2) & (tiles[None] != pac[:, None]) & (mine < theirs)
    cand = is_safe | power
    rank = np.where(is_safe, tiles, n + tiles)
    trapped = ~cand.any(1)
    if trapped.any():
        r = np.flatnonzero(trapped)
        others = np.zeros((len(r), n), bool)
        others[:, t.junctions] = t.junctions[None] != pac[r, None]
        way = np.maximum(t.first[pac[r]], 0)
        away = others & ~threat[r][np.arange(len(r))[:, None], way].astype(bool)
        cand[r] = np.where(away.any(1)[:, None], away, others)  # junctions only: ``rank`` orders them by tile
    margin = np.where(cand, theirs - mine, -FAR)
    best = cand & (margin == margin.max(1, keepdims=True))
    near = np.where(best, mine, FAR)
    best &= near == near.min(1, keepdims=True)
    pick = np.where(best, rank, 3 * n).argmin(1)
    goal = np.where(cand.any(1), pick, pac)
    stuck = np.flatnonzero(trapped & t.junction[pac])  # trapped on a junction: a way on first
    if len(stuck):
        c = np.searchsorted(t.junctions, pac[stuck])
        to, length = t.link_to[c], t.link_len[c]  # (S, links), FAR-long padding
        their = theirs[stuck[:, None], to]
        way = np.maximum(t.first[pac[stuck, None], to], 0)
        ok = (length < their) & ~threat[stuck[:, None], way].astype(bool)
        key = np.where(ok, ((their - length).astype(np.int64) * 4096 - length) * 4096 + to, -1)
        has = ok.any(1)
        goal[stuck[has]] = to[has, key[has].argmax(1)]
    return goal
