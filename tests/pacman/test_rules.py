"""Each rule in isolation on tiny hand-made mazes (thesis 6.1, docs/pacman.md sections 2-3)."""

import random

from arena.sim.pacman import bundled_mazes, parse_cs188, parse_maze
from arena.sim.pacman.engine import (
    DEATH,
    EXTRA_LIFE,
    GAME_OVER,
    GHOST_EATEN,
    LEVEL_CLEAR,
    LEVEL_TIMEOUT,
    PILL,
    POWER_PILL,
    WALL,
    Game,
)
from arena.sim.pacman.graph import EAST, NORTH, SOUTH, WEST, reverse

OUT = dict(lair_base=(0, 0, 0, 0))  # ghosts start outside, at their CS188 start tiles


def place(game, k, tile, direction, edible=0):
    """Put ghost k on a tile (a test set-up; the engine itself never does this)."""
    game.ghost_node[k] = game.graph.index[tile]
    game.ghost_dir[k] = direction
    game.ghost_acc[k] = 0
    game.edible[k] = edible
    game.lair[k] = 0


def pos(game, k):
    return game.graph.tiles[game.ghost_node[k]]


CORRIDOR = parse_cs188("%%%%%%%%%%%%%%%%%%%%%%%%\n%Po.....G..............%\n%%%%%%%%%%%%%%%%%%%%%%%%")


def test_power_pill_makes_ghosts_edible_and_reverses_them():
    game = Game(CORRIDOR, ghost_speed=100, **OUT)
    assert game.ghost_dir[0] == WEST
    ev = game.step(EAST)
    assert ev & POWER_PILL and game.score == 50
    assert game.ghost_dir[0] == EAST and pos(game, 0) == (8, 1)  # reversed, not yet moved (0.6 speed)
    assert game.edible[0] == 39  # 40 (thesis) counting this tick


def test_edible_ghosts_are_slower():
    """Thesis profile: 6/10 of her speed edible, 9/10 otherwise."""
    game = Game(CORRIDOR, **OUT)
    game.step(EAST)  # the power pill
    for _ in range(9):
        game.step(WEST)  # she walks back west, away
    assert pos(game, 0) == (8 + 6, 1)
    plain = Game(CORRIDOR, **OUT)
    for _ in range(10):
        plain.step(WEST)
    assert pos(plain, 0) == (8 - 9, 1) or plain.lives < 3  # 9 tiles west in 10 ticks (she may be caught)


def test_ghost_scores_double_and_reset_on_the_next_power_pill():
    maze = parse_cs188("%" * 22 + "\n%GGGGP.o" + "." * 13 + "%\n" + "%" * 22)
    game = Game(maze, ghost_speed=0, edible_speed=0, eaten_lair_base=500, **OUT)
    for k, c in enumerate((7, 9, 11, 13)):
        place(game, k, (c, 1), WEST)
    game.step(EAST)  # (6, 1): a pill
    game.step(EAST)  # (7, 1): the power pill, and the first ghost at once
    gains = [game.score - 10 - 50]
    for _ in range(6):
        before = game.score
        ev = game.step(EAST)
        if ev & GHOST_EATEN:
            gains.append(game.score - before - 10)
    assert gains == [200, 400, 800, 1600]
    assert game.ghosts_eaten == 4
    # a new power pill restarts the sequence at 200
    game.pellet[game.graph.index[(15, 1)]] = 2  # a second power pill ahead
    game.pills_left, game.power_left = game.pills_left - 1, game.power_left + 1
    place(game, 0, (16, 1), WEST)
    game.step(EAST)  # (14, 1) pill
    game.step(EAST)  # (15, 1) power pill
    before = game.score
    ev = game.step(EAST)  # (16, 1) the ghost
    assert ev & GHOST_EATEN and game.score - before == 10 + 200


def test_lair_release_times_at_level_start():
    """MASON: Blinky out at once, the others after 90 of its steps = 10 of her tile steps (9 a tile);
    Essex: 40/60/80/100 node ticks / 4 = 10/15/20/25 tile steps (level 0), * 0.9 at level 1."""
    pink = bundled_mazes()[0]
    for rules, lair, times in (
        ("thesis", [0, 10, 10, 10], {0: 0, 1: 10, 2: 10, 3: 10}),
        ("essex", [10, 15, 20, 25], {0: 10, 1: 15, 2: 20, 3: 25}),
    ):
        game = Game(pink, rules=rules, ghosts="random", seed=3)
        assert game.lair == lair
        released = {k: 0 for k in range(4) if game.ghost_node[k] >= 0}
        assert all(game.graph.tiles[game.ghost_node[k]] == pink.ghost_exit for k in released)
        for _ in range(30):
            ev = game.step(None)
            assert not ev & DEATH
            for k in range(4):
                if game.ghost_node[k] >= 0 and k not in released:
                    released[k] = game.tick
                    if rules == "thesis":  # at 9/10 of her speed a ghost's first step comes a tick later
                        assert game.graph.tiles[game.ghost_node[k]] == pink.ghost_exit
        assert released == times, rules
    essex = Game(pink, rules="essex")
    essex.level = 1
    essex._reset_positions()
    assert essex.lair == [9, 14, 18, 23]


def test_eaten_ghost_returns_to_lair_for_the_lair_time():
    maze = parse_maze("##########\n#.Po.....#\n####-#####\n####1#####\n##########")
    game = Game(maze, ghost_speed=0, edible_speed=0, lair_base=(500, 0, 0, 0))
    place(game, 0, (4, 1), WEST)
    game.step(EAST)  # power pill
    ev = game.step(EAST)  # the edible ghost
    assert ev & GHOST_EATEN and game.ghost_node[0] == -1
    eaten_at = game.tick
    while game.ghost_node[0] == -1:
        game.step(None)
    assert game.tick - eaten_at == 40  # thesis (MASON): about 40 tile steps
    assert pos(game, 0) == (4, 1)  # released above the door


def test_extra_life_every_10000_points():
    maze = parse_cs188("%%%%%%%\n%P....%\n%%%%%%%")
    game = Game(maze)
    game.score = 9990
    ev = game.step(EAST)
    assert ev & EXTRA_LIFE and game.lives == 4
    game.score = 19990
    assert game.step(EAST) & EXTRA_LIFE and game.lives == 5
    essex = Game(maze, rules="essex")  # Essex: one extra life only
    essex.score = 9990
    assert essex.step(EAST) & EXTRA_LIFE
    essex.score = 19990
    assert not essex.step(EAST) & EXTRA_LIFE and essex.lives == 4
    off = Game(maze, extra_life_every=None)
    off.score = 9990
    assert not off.step(EAST) & EXTRA_LIFE


def test_tunnel_wraps():
    maze = parse_maze("#######\n__P.___\n#######")
    game = Game(maze)
    path = []
    for _ in range(4):
        game.step(WEST)
        path.append(game.graph.tiles[game.pac])
    assert path == [(1, 1), (0, 1), (6, 1), (5, 1)]


def test_collision_when_passing_through_each_other():
    maze = parse_cs188("%%%%%%%%\n%.P.G..%\n%%%%%%%%")
    game = Game(maze, ghost_speed=100, **OUT)
    place(game, 0, (3, 1), WEST)  # she at (2, 1) going east, the ghost at (3, 1) going west: they swap
    ev = game.step(EAST)
    assert ev & DEATH and game.lives == 2


def test_death_resets_positions_not_pills_and_three_lives_end_the_game():
    game2 = Game(parse_cs188("%%%%%%%%%\n%P....G.%\n%%%%%%%%%"), ghost_speed=100, **OUT)
    game2.step(EAST)
    game2.step(EAST)  # (3, 1); the ghost comes west to (4, 1)
    ev = game2.step(EAST)
    assert ev & DEATH and game2.lives == 2
    assert game2.graph.tiles[game2.pac] == (1, 1) and pos(game2, 0) == (6, 1)
    assert game2.pills_left == 5 - 3  # eaten pills stay eaten (she eats before the touch counts)
    for _ in range(2):
        while not game2.step(EAST) & DEATH:
            pass
    assert game2.lives == 0 and game2.game_over and game2.events & GAME_OVER
    assert game2.step(EAST) == 0


def test_ghosts_never_reverse_in_corridors_and_choose_only_at_junctions():
    pink = bundled_mazes()[0]
    game = Game(pink, seed=5)
    calls = []
    policy = game.policies[0]

    class Spy:
        name = "spy"

        def choose(self, g, k, node, options, rng):
            calls.append(node)
            assert g.graph.junction[node] and len(options) >= 2 and reverse(g.ghost_dir[k]) not in options
            return policy.choose(g, k, node, options, rng)

    game.policies = [Spy()] * 4
    rng = random.Random(1)
    reversals = 0
    for _ in range(3000):
        before = list(game.ghost_dir), list(game.ghost_node)
        ev = game.step(rng.randrange(4))
        if game.game_over:
            break
        game.policies = [Spy()] * 4
        if ev & (POWER_PILL | DEATH | LEVEL_CLEAR | LEVEL_TIMEOUT):
            continue
        for k in range(4):
            if before[1][k] >= 0 and game.ghost_node[k] != before[1][k] and game.ghost_node[k] >= 0:
                reversals += game.ghost_dir[k] == reverse(before[0][k])
    assert calls and reversals == 0


def test_level_clear_moves_to_the_next_maze():
    one = parse_cs188("%%%%%\n%P.%%\n%%%%%")
    two = parse_cs188("%%%%%%\n%P...%\n%%%%%%")
    game = Game([one, two])
    ev = game.step(EAST)
    assert ev & PILL and ev & LEVEL_CLEAR
    assert (game.maze_index, game.level, game.pills_left, game.score) == (1, 1, 3, 10)
    assert game.graph.tiles[game.pac] == (1, 1)
    game.step(EAST), game.step(EAST), game.step(EAST)
    assert game.maze_index == 0 and game.level == 2  # the cycle goes round


def test_level_time_limit_moves_on_without_a_death():
    maze = parse_cs188("%%%%%%%%\n%P.....%\n%%%%%%%%")
    game = Game([maze, maze], level_time_limit=3)
    evs = [game.step(EAST) for _ in range(3)]
    assert evs[2] & LEVEL_TIMEOUT and not evs[2] & DEATH
    assert game.level == 1 and game.lives == 3 and game.pills_left == 5


def test_essex_game_time_cap_pays_800_per_life():
    maze = parse_cs188("%%%%%%%%\n%P.....%\n%%%%%%%%")
    game = Game(maze, rules="essex", game_time_limit=2)
    game.step(EAST)
    ev = game.step(EAST)
    assert ev & GAME_OVER and game.score == 20 + 3 * 800


def test_wall_event_keeps_direction():
    maze = parse_cs188("%%%%%%\n%P...%\n%%%%%%")
    game = Game(maze)
    game.step(EAST)
    ev = game.step(NORTH)
    assert ev & WALL and game.graph.tiles[game.pac] == (3, 1)
    ev = game.step(SOUTH)
    assert ev & WALL and ev & PILL and ev & LEVEL_CLEAR  # blocked south, she went on east to the last pill
