"""The agent's forward model on hand-computed cases, and MCTS over it (bots/pacman/forward.py, mcts.py)."""

import math
import random

import numpy as np
import pytest

from arena.bots.pacman.forward import ModelRules, Sim
from arena.bots.pacman.graph import EAST, SOUTH, WEST
from arena.bots.pacman.mcts import MCTS, MCTSConfig, MCTSPacman, follow_corridor, ucb1
from arena.bots.pacman.state import TACTICS, features
from tests.bots.pacman_positions import G, at, seen, view

FULL_SPEED = ModelRules(ghost_speed=100)


def test_pills_and_a_power_pill_eaten_and_the_ghosts_turn():
    # a pill at (3, 1) and a power pill at (2, 1) west of her; a ghost at (12, 1) going west at 9/10 speed
    sim = Sim(view((4, 1), [((12, 1), WEST, 0)], pills=[(3, 1)], power=[(2, 1)]))
    sim.step(WEST)
    assert (G.tiles[sim.pac], sim.score, sim.left) == ((3, 1), 10, 1)
    assert sim.gnode == [at(12, 1)]  # 90 of 100: it has not stepped yet
    sim.step(WEST)
    # the power pill: 60 points in all, the ghost reversed (east) and edible 40 - 1 ticks; with 90 + 60 it steps east
    assert (G.tiles[sim.pac], sim.score, sim.left, sim.cleared) == ((2, 1), 60, 0, True)
    assert (sim.gnode, sim.gdir, sim.gedible) == ([at(13, 1)], [EAST], [39])


def test_a_ghost_at_a_junction_chases_80_percent_of_the_time():
    # the ghost came east into the junction (8, 1): its ways on are south and east (never back west);
    # she is at (3, 3): straight-line, (8, 2) is 5^2 + 1^2 = 26 from her, (9, 1) 6^2 + 2^2 = 40, so
    # chasing (0.8) goes south, random (0.2) half the time; an edible ghost goes at random
    def first_move(p_chase, edible=0, seed=0):
        sim = Sim(
            view((3, 3), [((8, 1), EAST, edible)], pills=[(15, 3)]),
            ModelRules(ghost_speed=100, edible_speed=100, p_chase=p_chase),
            random.Random(seed),
        )
        sim.step(WEST)
        return sim.gdir[0], G.tiles[sim.gnode[0]]

    assert first_move(1.0) == (SOUTH, (8, 2))
    south = sum(first_move(0.8, seed=s)[0] == SOUTH for s in range(2000)) / 2000
    assert south == pytest.approx(0.8 + 0.2 / 2, abs=0.03)
    edible_south = sum(first_move(1.0, edible=20, seed=s)[0] == SOUTH for s in range(2000)) / 2000
    assert edible_south == pytest.approx(0.5, abs=0.04)


def test_death_on_contact_and_passing_through():
    sim = Sim(view((4, 1), [((6, 1), WEST, 0)], pills=[(15, 3)], pac_dir=EAST), FULL_SPEED)
    sim.step(EAST)  # she to (5, 1), then the ghost onto her
    assert sim.dead and G.tiles[sim.pac] == (5, 1)
    sim.step(EAST)  # nothing moves after her death
    assert G.tiles[sim.pac] == (5, 1)
    passing = Sim(view((4, 1), [((5, 1), WEST, 0)], pills=[(15, 3)], pac_dir=EAST), FULL_SPEED)
    passing.step(EAST)  # she steps onto the ghost's tile before it moves
    assert passing.dead


def test_edible_ghosts_eaten_200_then_400():
    sim = Sim(
        view((4, 1), [((5, 1), WEST, 10), ((6, 1), WEST, 10)], pills=[(15, 3)], pac_dir=EAST),
        ModelRules(edible_speed=100),
    )
    sim.step(EAST)  # she eats the first on (5, 1); the second steps west onto her
    assert (sim.dead, sim.score, sim.gnode) == (False, 200 + 400, [-1, -1])


def test_follow_corridor_turns_corners_and_stops_at_the_junction():
    sim = Sim(view((3, 1), pills=[(15, 3)]))
    used = follow_corridor(sim, WEST, 100)  # (3,1) -> (1,1) -> down the corner -> (1,3) -> east to (8,3)
    assert (used, G.tiles[sim.pac]) == (2 + 2 + 7, (8, 3))
    assert follow_corridor(Sim(view((3, 1), pills=[(15, 3)])), WEST, 3) == 3


def test_ucb1_arithmetic():
    assert ucb1(0.5, 10, 2, 1.0) == pytest.approx(0.5 + math.sqrt(math.log(10) / 2))
    assert ucb1(0.25, 100, 25, 0.7) == pytest.approx(0.25 + 0.7 * math.sqrt(math.log(100) / 25))
    assert ucb1(0.0, 5, 0, 0.7) == math.inf


def test_mcts_turns_away_from_the_ghost_the_greedy_target_walks_into():
    # the nearest pill is one step east; a ghost three steps east comes west: the greedy tactic's
    # target is east (a ghost 3 steps away does not count for it), which is death: she reaches the
    # junction (8, 1) in two ticks, and the ghost (90 + 90 of 100) steps onto it in the second
    v = view((6, 1), [((9, 1), WEST, 0)], pills=[(7, 1), (1, 3), (15, 3)], pac_dir=EAST)
    assert features(v, TACTICS["greedy"]).target == EAST
    east = Sim(v)
    east.step(EAST)
    east.step(EAST)
    assert east.dead and G.tiles[east.pac] == (8, 1)
    agent = MCTSPacman(MCTSConfig(iterations=200), seed=0)
    assert agent.act(seen(v)).direction == WEST


def test_fixed_iterations_are_deterministic_for_a_seed():
    v = view((6, 1), [((10, 1), WEST, 0), ((8, 3), EAST, 0)], pills=[(7, 1), (1, 3), (15, 3), (12, 3)])

    def stats(seed):
        root = MCTS(MCTSConfig(iterations=60), seed).search(v)
        return {d: (c.visits, c.total) for d, c in root.children.items()}

    first = stats(3)
    assert first == stats(3)
    assert sorted(first) == [WEST, EAST] and sum(n for n, _ in first.values()) == 60
    assert first != stats(4)  # the playouts are random: another seed, other statistics


def test_time_budget_mode_tries_every_way():
    search = MCTS(MCTSConfig(budget_ms=5), seed=0)
    root = search.search(view((8, 1), [((1, 3), EAST, 0)], pills=[(1, 1), (15, 3)]))
    assert sorted(root.children) == [WEST, SOUTH, EAST] and search.last_iterations >= 3


def test_table_mode_replaces_s5_with_the_search_direction():
    v = view((6, 1), [((9, 1), WEST, 0)], pills=[(7, 1), (1, 3), (15, 3)], pac_dir=EAST)
    table = np.zeros((2048, 4))
    f = features(v)
    table[f._replace(target=WEST).row] = [0, 0, 0, 1]  # the row MCTS's target selects says east
    assert MCTSPacman(MCTSConfig(iterations=200, act="table"), seed=0, table=table).act(seen(v)).direction == EAST
    with pytest.raises(ValueError, match="needs RL-PacMan's Q-table"):
        MCTSPacman(MCTSConfig(act="table"))
    with pytest.raises(ValueError, match="act"):
        MCTSConfig(act="sideways")


def test_calm_positions_follow_s5_without_a_search():
    # the only ghost is 13 steps away (>= calm_distance 10): s5's own target, no iteration spent
    v = view((2, 1), [((15, 1), WEST, 0)], pills=[(1, 3), (6, 1)])
    agent = MCTSPacman(MCTSConfig(iterations=30), seed=0)
    assert agent.calm(v) and agent.act(seen(v)).direction == features(v).target and agent.search.last_iterations == 0
    close = view((2, 1), [((11, 1), WEST, 0)], pills=[(1, 3), (6, 1)])  # 9 steps: the search decides
    assert not agent.calm(close)
    agent.act(seen(close))
    assert agent.search.last_iterations == 30
    assert not MCTSPacman(MCTSConfig(iterations=30, calm_distance=0)).calm(v)
