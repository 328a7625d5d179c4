"""Ghost policies (thesis 6.1: 0.8 towards Ms. Pac-Man, 0.2 random) and determinism."""

import random

import pytest

from arena.sim.pacman import bundled_mazes, parse_cs188
from arena.sim.pacman.engine import Game
from arena.sim.pacman.ghosts import (
    DirectionalGhost,
    EssexStarterGhost,
    RandomGhost,
    ShortestPathGhost,
    ThesisGhost,
    ghost_policies,
)
from arena.sim.pacman.graph import reverse

N = 20_000


@pytest.fixture(scope="module")
def setup():
    """Ghost 0 at a junction of the pink maze with three ways forward; Ms. Pac-Man far away."""
    game = Game(bundled_mazes()[0], seed=0)
    g = game.graph
    game.pac = g.index[(12, 29)]  # not within 4 tiles of a power pill
    for node, row in enumerate(g.nbr):
        options = g.forward[node][0]  # arriving northwards: west, north, east are forward
        dists = [g.dist[g.nbr[node][d]][game.pac] for d in options]
        if len(options) == 3 and dists.count(min(dists)) == 1:
            break
    assert reverse(0) not in options
    game.ghost_node[0] = node
    game.ghost_dir[0] = 0
    toward = options[dists.index(min(dists))]
    return game, node, options, toward


def frequency(policy, setup, edible=0, seed=7):
    game, node, options, toward = setup
    game.edible[0] = edible
    rng = random.Random(seed)
    picks = [policy.choose(game, 0, node, options, rng) for _ in range(N)]
    game.edible[0] = 0
    return {d: picks.count(d) / N for d in options}


TOL = 4 * (0.25 / N) ** 0.5  # four standard deviations at worst (p = 1/2)


def test_shortest_path_policy_chases_with_probability_0_8(setup):
    _, _, options, toward = setup
    freq = frequency(ShortestPathGhost(), setup)
    # 0.8 by the shortest path plus a third of the 0.2 random part
    assert freq[toward] == pytest.approx(0.8 + 0.2 / 3, abs=TOL)
    for d in options:
        if d != toward:
            assert freq[d] == pytest.approx(0.2 / 3, abs=TOL)


def test_shortest_path_policy_flees_when_edible(setup):
    freq = frequency(ShortestPathGhost(), setup, edible=10)
    assert freq[setup[3]] == pytest.approx(0.2 / 3, abs=TOL)


def straight_setup(pac, node, arriving, maze=None):
    """Ghost 0 on ``node`` arriving heading ``arriving``; Ms. Pac-Man on ``pac`` (tiles); the maze by
    default our own pink (``arena:pink``), whose tiles the tests' docstrings measure."""
    game = Game(maze or bundled_mazes("arena")[0], seed=0)
    g = game.graph
    game.pac, n = g.index[pac], g.index[node]
    game.ghost_node[0], game.ghost_dir[0] = n, arriving
    return game, n, g.forward[n][arriving]


def test_thesis_policy_goes_straight_towards_her_with_probability_0_8():
    """At the pink junction (6, 5), arriving eastwards, the ways on are north, south and
    east. She is at (12, 29): the next tiles north (6, 4), south (6, 6) and east (7, 5)
    are 6^2 + 25^2 = 661, 6^2 + 23^2 = 565 and 5^2 + 24^2 = 601 away: south."""
    game, node, options = straight_setup((12, 29), (6, 5), 3)
    assert sorted(options) == [0, 2, 3]
    freq = frequency(ThesisGhost(), (game, node, options, None))
    assert freq[2] == pytest.approx(0.8 + 0.2 / 3, abs=TOL)
    assert freq[0] == pytest.approx(0.2 / 3, abs=TOL) and freq[3] == pytest.approx(0.2 / 3, abs=TOL)


def test_thesis_policy_wanders_when_edible():
    game, node, options = straight_setup((12, 29), (6, 5), 3)
    freq = frequency(ThesisGhost(), (game, node, options, None), edible=10)
    assert all(f == pytest.approx(1 / 3, abs=TOL) for f in freq.values())


TUNNEL = parse_cs188("""%%%%%%%%%%
%........%
%.%%%%%%.%
..........
%.%%%%%%.%
%P...G...%
%%%%%%%%%%""")


def test_straight_line_looks_through_the_tunnel_only_when_she_is_near():
    """A 10-wide maze with a tunnel on row 3; the ghost at the junction (1, 3) arriving
    westwards may go north (1, 2), west (0, 3) or south (1, 4).

    She at (8, 3) is 8 columns east of (0, 3) in the plain grid but 2 through the tunnel
    (within MASON's 4): west is 2^2 = 4 away, north and south 3^2 + 1 = 10 (their 7
    columns also wrap to 3). She at (5, 1) is 5 columns from (0, 3) either way, so no
    wrapping: north (1, 2) is 4^2 + 1 = 17, west 5^2 + 2^2 = 29: north."""
    from arena.sim.pacman.ghosts import straight_line

    game, node, options = straight_setup((8, 3), (1, 3), 1, TUNNEL)
    assert options == (0, 1, 2)
    assert straight_line(game, node, options, game.pac) == 1
    game.pac = game.graph.index[(5, 1)]
    assert straight_line(game, node, options, game.pac) == 0


def test_random_policy_is_uniform(setup):
    freq = frequency(RandomGhost(), setup)
    assert all(f == pytest.approx(1 / 3, abs=TOL) for f in freq.values())


def test_cs188_directional_ghost(setup):
    """CS188: best by Manhattan distance 0.8 (shared among ties), all options share 0.2."""
    game, node, options, _ = setup
    pc, pr = game.graph.tiles[game.pac]
    c, r = game.graph.tiles[node]
    from arena.sim.pacman.graph import DELTA

    manhattan = {d: abs(c + DELTA[d][0] - pc) + abs(r + DELTA[d][1] - pr) for d in options}
    best = [d for d in options if manhattan[d] == min(manhattan.values())]
    freq = frequency(DirectionalGhost(), setup)
    for d in options:
        want = (0.8 / len(best) if d in best else 0) + 0.2 / 3
        assert freq[d] == pytest.approx(want, abs=TOL)


def test_essex_starter_chases_with_0_9(setup):
    _, _, _, toward = setup
    freq = frequency(EssexStarterGhost(), setup)
    assert freq[toward] == pytest.approx(0.9 + 0.1 / 3, abs=TOL)


def test_per_ghost_policies():
    game = Game(bundled_mazes()[0], ghosts=["thesis", "random", "essex", "cs188"])
    assert [p.name for p in game.policies] == ["thesis", "random", "essex", "cs188"]
    with pytest.raises(ValueError, match="unknown ghost policy"):
        ghost_policies("clever")


def run(seed, actions_seed=11, ticks=1500, ghosts="thesis", rules="thesis"):
    game = Game(bundled_mazes(), rules=rules, ghosts=ghosts, seed=seed)
    rng = random.Random(actions_seed)
    trace = []
    for _ in range(ticks):
        ev = game.step(rng.randrange(4))
        trace.append((ev, game.score, game.pac, tuple(game.ghost_node)))
        if game.game_over:
            break
    return trace, game.state()


@pytest.mark.parametrize("rules, ghosts", [("thesis", "thesis"), ("essex", ["essex", "cs188", "random", "thesis"])])
def test_deterministic_for_a_seed_and_actions(rules, ghosts):
    a = run(3, rules=rules, ghosts=ghosts)
    b = run(3, rules=rules, ghosts=ghosts)
    assert a == b
    c = run(4, rules=rules, ghosts=ghosts)
    assert c[0] != a[0]
