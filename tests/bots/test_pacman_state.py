"""RL-PacMan's features (Sec. 6.3.1) on hand-built positions, and the maze graph against the engine's."""

import numpy as np
import pytest

from arena.bots.pacman.graph import EAST, NORTH, SOUTH, WEST, maze_graph
from arena.bots.pacman.state import (
    TACTICS,
    Features,
    Ghost,
    View,
    features,
    safe_junctions,
    target,
    threat_directions,
    threatening,
)
from arena.sim.pacman import bundled_mazes
from tests.bots.pacman_positions import G, at, view


def test_the_ladder_has_exactly_two_junctions():
    assert [G.tiles[n] for n in G.junction_nodes] == [(8, 1), (8, 3)]


@pytest.mark.parametrize(
    "pac, walls",
    [
        ((4, 1), (1, 0, 1, 0)),  # a horizontal corridor: walls north and south
        ((1, 2), (0, 1, 0, 1)),  # a vertical one: walls west and east
        ((1, 1), (1, 1, 0, 0)),  # the north-west corner
        ((8, 1), (0, 0, 0, 0)),  # a junction: all four 0 although north is a wall (the thesis' definition)
    ],
)
def test_walls(pac, walls):
    assert features(view(pac, pills=[(15, 3)])).walls == walls


def test_threat_direction_and_distance():
    # a ghost 7 steps east moving west threatens from the east (s9); at 8 steps it does not
    assert features(view((2, 1), [((9, 1), WEST, 0)], pills=[(1, 3)])).threat == (0, 0, 0, 1)
    assert features(view((2, 1), [((10, 1), WEST, 0)], pills=[(1, 3)])).threat == (0, 0, 0, 0)
    # moving away (east) it cannot come nearer without reversing: no threat
    assert features(view((2, 1), [((9, 1), EAST, 0)], pills=[(1, 3)])).threat == (0, 0, 0, 0)
    # an edible ghost or one in the lair never threatens
    assert threatening(view((2, 1), [((9, 1), WEST, 30)])) == []
    lair = View(G, at(2, 1), WEST, (Ghost(-1, WEST, 0),), np.zeros(G.n, np.uint8))
    assert threatening(lair) == []


def test_an_edible_ghost_within_5_steps_is_the_target():
    pill_west = [(3, 1)]
    assert features(view((4, 1), [((9, 1), WEST, 20)], pills=pill_west)).target == EAST  # 5 steps: the ghost
    assert features(view((4, 1), [((10, 1), WEST, 20)], pills=pill_west)).target == WEST  # 6 steps: the pill


def test_the_nearest_pill_is_the_target_when_nothing_threatens():
    assert features(view((8, 1), pills=[(8, 3), (13, 1)])).target == SOUTH  # 2 steps south, 5 east
    assert target(view((8, 1), pills=[(8, 3), (13, 1)])) == at(8, 3)


@pytest.mark.parametrize(
    "pills, way",
    [
        # from (4, 1): (2, 1) and (6, 1) are both 2 steps away; the rest decides
        ([(2, 1), (6, 1), (7, 1), (9, 1)], WEST),  # west 1 pellet within 8 steps, east 3: the lone pill first
        ([(2, 1), (1, 1), (1, 2), (6, 1)], EAST),  # west 3 ((1, 2) is 4 steps), east 1
        ([(2, 1), (6, 1)], WEST),  # 1 and 1: north, west, south, east order
    ],
)
def test_among_equally_near_pills_the_stragglers_go_first(pills, way):
    assert features(view((4, 1), pills=pills)).target == way


def test_escape_to_a_safe_junction_when_threatened():
    """She is at (11, 1), a ghost 3 steps east comes west. (8, 1) is 3 steps for her, 6 for
    it, and from it she goes on to (8, 3) in 3 + 2 = 5 < 8 steps: safe. (8, 3) she also
    reaches first (5 < 8), but every way on from it leads to (8, 1), which she would reach
    at 5 + 2 = 7 (or 5 + 16 round a loop), the ghost at 6: not safe."""
    v = view((11, 1), [((14, 1), WEST, 0)], pills=[(15, 3)])
    f = features(v)
    assert f == Features((1, 0, 1, 0), WEST, (0, 0, 0, 1), 0)
    assert sorted(G.tiles[n] for n in safe_junctions(v)) == [(8, 1)]


def test_a_pill_she_cannot_leave_is_not_the_target():
    """She is at (3, 1); a ghost at (15, 2), 11 steps away, threatens nobody. The pill at (2, 1),
    1 step west, she reaches first (the ghost needs 14), but it leads into the left loop: from
    it (8, 1) is 1 + 6 = 7 steps against the ghost's 8, and the way on to (8, 3) 9 against 8;
    (8, 3) round the loop 11 against 8. The pill at (6, 1), 3 steps east, leaves her (8, 1) at 5
    and (8, 3) at 7, both before the ghost's 8: that one is the target."""
    v = view((3, 1), [((15, 2), NORTH, 0)], pills=[(2, 1), (6, 1)])
    assert threatening(v) == [] and features(v).trapped == 0
    assert target(v) == at(6, 1) and features(v).target == EAST
    assert target(v, tactic=TACTICS["thesis"]._replace(food_exit=False)) == at(2, 1)  # the nearest reached first


@pytest.mark.parametrize(
    "pill, way",
    [
        ((12, 1), EAST),  # 1 step, the ghost's 2; then (8, 1) at 5 (ghost 6), (8, 3) at 7 (ghost 8): she eats on
        ((13, 1), WEST),  # 2 steps, the ghost's 1: not hers, so the escape to (8, 1)
    ],
)
def test_threatened_she_eats_on_while_a_pill_leaves_her_time(pill, way):
    """The escape position above (she at (11, 1), a ghost at (14, 1) coming west)."""
    v = view((11, 1), [((14, 1), WEST, 0)], pills=[pill])
    assert threatening(v) and features(v).target == way


def test_the_links_join_junctions_one_corridor_apart():
    """(8, 1) and (8, 3) are joined by the middle rung (2 steps) and by each loop
    (7 + 2 + 7 = 16 steps)."""
    assert sorted((G.tiles[k], n) for k, n in G.links[0]) == [((8, 3), 2), ((8, 3), 16), ((8, 3), 16)]


def test_a_junction_without_a_way_on_is_not_safe():
    """A ghost at (10, 3) moving west: she (11, 1) reaches (8, 1) in 3 steps, the ghost in 4,
    but the ghost is 2 steps from (8, 3), where every way on from (8, 1) leads: trapped."""
    v = view((11, 1), [((10, 3), WEST, 0)], pills=[(15, 3)])
    assert len(safe_junctions(v)) == 0
    f = features(v)
    assert f.trapped == 1 and f.threat == (0, 1, 0, 0)


def test_safe_means_strictly_before_every_dangerous_ghost():
    # (8, 1) is 3 steps from her; a ghost 3 steps from it (at (5, 1)) makes it unsafe, 4 steps (at (4, 1)) not
    assert at(8, 1) not in safe_junctions(view((11, 1), [((5, 1), EAST, 0)]))
    assert at(8, 1) in safe_junctions(view((11, 1), [((4, 1), EAST, 0)]))
    # edible ghosts do not count
    assert at(8, 1) in safe_junctions(view((11, 1), [((9, 1), EAST, 10)]))


def test_trapped_between_two_ghosts():
    v = view((11, 1), [((14, 1), WEST, 0), ((9, 1), EAST, 0)], pills=[(15, 3)])
    f = features(v)
    assert f.threat == (0, 1, 0, 1) and f.trapped == 1
    assert len(safe_junctions(v)) == 0


def trapped_positions(maze: int, seed: int, tries: int, near: int, pellet: int, on_junction: bool = False):
    """Random positions of three dangerous ghosts fewer than ``near`` steps from her (on a
    junction, or anywhere) in which she is trapped and threatened: (view, features, s6-s9)."""
    g = maze_graph(tuple(bundled_mazes()[maze].floor_rows))
    rng = np.random.default_rng(seed)
    pellets = np.full(g.n, pellet, np.uint8)
    for _ in range(tries):
        pac = int(rng.choice(g.junction_nodes)) if on_junction else int(rng.integers(g.n))
        nodes = rng.choice(np.flatnonzero(g.dist[pac] < near), 3)
        v = View(g, pac, WEST, tuple(Ghost(n, int(rng.integers(4)), 0) for n in nodes), pellets)
        f = features(v)
        threat = threat_directions(v, threatening(v))
        if f.trapped and any(threat):
            yield v, f, threat


def test_trapped_she_never_heads_into_a_threat_while_another_way_is_open():
    """Brute force on the pink maze: in every trapped position with a threat, when some
    junction's shortest path does not start towards a threat, s5 does not point at one."""
    checked = 0
    for v, f, threat in trapped_positions(0, seed=5, tries=3000, near=8, pellet=1):
        g, pac = v.graph, v.pac
        open_ways = {g.first_step(pac, int(j)) for j in g.junction_nodes if j != pac} - {
            k for k in range(4) if threat[k]
        }
        if open_ways:
            checked += 1
            assert not threat[g.first_step(pac, target(v))], (g.tiles[pac], [g.tiles[x.node] for x in v.ghosts])
    assert checked > 200


def test_state_index_packs_into_2048():
    assert Features((0, 0, 0, 0), 0, (0, 0, 0, 0), 0).row == 0
    assert Features((1, 1, 1, 1), 3, (1, 1, 1, 1), 1).row == 2047
    assert Features((1, 0, 1, 0), WEST, (0, 0, 0, 1), 0).row == 512 + 0b101000010
    assert Features((0, 0, 0, 0), NORTH, (0, 0, 0, 0), 1).row == 1


def test_graph_matches_the_engine_on_every_bundled_maze():
    """Our BFS all-pairs table equals the engine's (scipy's Dijkstra), tunnels included."""
    from arena.sim.pacman.graph import graph

    for maze in bundled_mazes():
        ours, engine = maze_graph(tuple(maze.floor_rows)), graph(maze)
        assert ours.tiles == engine.tiles and ours.nbr == engine.nbr and ours.junction == engine.junction
        assert np.array_equal(ours.dist, np.array(engine.dist)), maze.name


def test_first_step_follows_a_shortest_path_through_the_tunnel():
    g = maze_graph(("#####", "_____", "#####"))  # a tunnel row: (0, 1) and (4, 1) are neighbours
    assert g.dist[g.index[(0, 1)], g.index[(4, 1)]] == 1
    assert g.first_step(g.index[(0, 1)], g.index[(4, 1)]) == WEST


def test_bad_layouts_are_named():
    with pytest.raises(ValueError, match="row 1 has 3 tiles"):
        maze_graph(("####", "#_#"))
    with pytest.raises(ValueError, match="characters other than"):
        maze_graph(("#.#",))


def test_trapped_on_a_junction_she_takes_a_corridor_on_that_she_reaches_first():
    # junctions (3, 1), (5, 1), (3, 3), (5, 3); she on (3, 1), a ghost next to her west, another
    # at (7, 2) going south. The ghosts reach (5, 1) and (3, 3) in 3 steps, she in 2, but from
    # neither can she go on (every junction beyond is theirs first): trapped. One corridor on
    # from her junction, (5, 1) east and (3, 3) south are hers first by 1 step, with corridors
    # of 2: a tie, the higher tile, (3, 3), south. (Before, the trapped escape took the first
    # junction of the largest margin, (5, 1).)
    g = maze_graph(("#########", "#_______#", "#_#_#_#_#", "#_______#", "#########"))
    i = g.index
    v = View(g, i[(3, 1)], WEST, (Ghost(i[(2, 1)], EAST, 0), Ghost(i[(7, 2)], SOUTH, 0)), np.zeros(g.n, np.uint8))
    f = features(v)
    assert f.trapped == 1 and f.threat == (0, 1, 0, 0) and f.target == SOUTH


def test_trapped_on_a_junction_she_follows_the_best_corridor_on():
    """Brute force on the orange maze: trapped on a junction with a threat, when a junction one
    corridor on is hers first (its corridor shorter than every dangerous ghost's way to it) and
    its way is not towards a threat, s5 starts along one of largest margin."""
    checked = 0
    for v, f, threat in trapped_positions(2, seed=3, tries=6000, near=10, pellet=0, on_junction=True):
        g, pac = v.graph, v.pac
        theirs = g.dist[[x.node for x in v.ghosts]].min(0)
        links = g.links[int(np.searchsorted(g.junction_nodes, pac))]
        on = [(theirs[k] - n, g.first_step(pac, k)) for k, n in links if n < theirs[k]]
        on = [(m, way) for m, way in on if not threat[way]]
        if on:
            checked += 1
            best = max(m for m, _ in on)
            assert f.target in {way for m, way in on if m == best}
    assert checked > 50
