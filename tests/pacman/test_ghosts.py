"""Ghost policies (thesis 6.1: 0.8 towards Ms. Pac-Man, 0.2 random) and determinism."""

import random

import pytest

from sim.pacman import bundled_mazes
from sim.pacman.engine import Game
from sim.pacman.ghosts import DirectionalGhost, EssexStarterGhost, RandomGhost, ThesisGhost, ghost_policies
from sim.pacman.graph import reverse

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


def test_thesis_policy_chases_with_probability_0_8(setup):
    _, _, options, toward = setup
    freq = frequency(ThesisGhost(), setup)
    # 0.8 by the shortest path plus a third of the 0.2 random part
    assert freq[toward] == pytest.approx(0.8 + 0.2 / 3, abs=TOL)
    for d in options:
        if d != toward:
            assert freq[d] == pytest.approx(0.2 / 3, abs=TOL)


def test_thesis_policy_flees_when_edible(setup):
    game, node, options, toward = setup
    freq = frequency(ThesisGhost(), setup, edible=10)
    assert freq[toward] == pytest.approx(0.2 / 3, abs=TOL)


def test_random_policy_is_uniform(setup):
    freq = frequency(RandomGhost(), setup)
    assert all(f == pytest.approx(1 / 3, abs=TOL) for f in freq.values())


def test_cs188_directional_ghost(setup):
    """CS188: best by Manhattan distance 0.8 (shared among ties), all options share 0.2."""
    game, node, options, _ = setup
    pc, pr = game.graph.tiles[game.pac]
    c, r = game.graph.tiles[node]
    from sim.pacman.graph import DELTA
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
