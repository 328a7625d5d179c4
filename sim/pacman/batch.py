"""N games of Ms. Pac-Man stepped at once in numpy: the rules of :class:`~arena.sim.pacman.engine.Game`.

:class:`BatchGame` holds N games over one cycle of mazes as arrays (per game: her tile and
direction, score, lives, level, timers; per game and ghost: tile, direction, speed
accumulator, edible and lair ticks; per game and tile: the pellets) and plays one tick of
all of them with the single engine's steps in its order (sim/pacman/engine.py; docs/pacman.md,
sections 2-4): her turn and step, the pellet, the first collision, the lair countdown and
releases, the random reversal, the ghosts' speed accumulators and junction choices, the
second collision, edible countdown, extra life, level clear or time limit, game time limit.
Game ``g`` seeded with ``s`` plays as ``Game(..., seed=s)`` does with the same actions: the
same positions, pellets, scores and events tick by tick, its random numbers drawn from its
own stream in the single engine's order (:mod:`arena.sim.pacman.batch_ghosts`).

The mazes are stacked with their tiles padded to the largest maze; a tile ``v`` of maze ``m``
is row ``m * nodes + v`` of the tables. A maze with fewer than four ghosts leaves the other
ghost slots empty (never released, never touching).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from arena.sim.pacman.batch_ghosts import Draws, choose, policy_slots
from arena.sim.pacman.engine import (
    DEATH,
    EXTRA_LIFE,
    GAME_OVER,
    GAME_TIMEOUT,
    GHOST_EATEN,
    LEVEL_CLEAR,
    LEVEL_TIMEOUT,
    NOOP,
    PILL,
    POWER_PILL,
    WALL,
)
from arena.sim.pacman.graph import WEST, graph
from arena.sim.pacman.maze import Maze
from arena.sim.pacman.rules import Rules, rules_profile

GHOSTS = 4


class MazeStack:
    """A cycle of mazes as padded arrays, flattened so that one ``take`` reads a tile's entry."""

    def __init__(self, mazes: Sequence[Maze]):
        graphs = [graph(m) for m in mazes]
        self.n_mazes = m_count = len(mazes)
        self.nodes = v = max(len(g.tiles) for g in graphs)
        self.width, self.height = mazes[0].width, mazes[0].height
        k_max = max(len(o) for g in graphs for row in g.forward for o in row)
        nbr = np.full((m_count, v, 4), -1, np.int64)
        fwd = np.full((m_count, v, 4, k_max), -1, np.int64)
        fwd_n = np.zeros((m_count, v, 4), np.int64)
        col = np.zeros((m_count, v), np.int64)
        row = np.zeros((m_count, v), np.int64)
        dist = np.zeros((m_count, v, v), np.int64)
        self.pellet0 = np.zeros((m_count, v), np.uint8)
        n_power = max(len(m.power_pills) for m in mazes)
        self.power_nodes = np.full((m_count, max(n_power, 1)), -1, np.int64)
        self.start = np.zeros(m_count, np.int64)
        self.exits = np.zeros((m_count, GHOSTS), np.int64)
        self.homes = np.zeros((m_count, GHOSTS, 2), np.int64)
        self.n_ghosts = np.zeros(m_count, np.int64)
        self.pills = np.array([len(m.pills) for m in mazes], np.int64)
        self.power = np.array([len(m.power_pills) for m in mazes], np.int64)
        for i, (maze, g) in enumerate(zip(mazes, graphs)):
            n = len(g.tiles)
            nbr[i, :n] = g.nbr
            for node, per_dir in enumerate(g.forward):
                for d, opts in enumerate(per_dir):
                    fwd[i, node, d, : len(opts)] = opts
                    fwd_n[i, node, d] = len(opts)
            col[i, :n], row[i, :n] = np.array(g.tiles, np.int64).T
            dist[i, :n, :n] = g.dist
            for t in maze.pills:
                self.pellet0[i, g.index[t]] = 1
            for t in maze.power_pills:
                self.pellet0[i, g.index[t]] = 2
            power = [g.index[t] for t in sorted(maze.power_pills)]
            self.power_nodes[i, : len(power)] = power
            self.start[i] = g.index[maze.start]
            self.n_ghosts[i] = len(maze.ghost_homes)
            for k, (home, out) in enumerate(zip(maze.ghost_homes, maze.ghost_exits)):
                self.homes[i, k] = home
                self.exits[i, k] = g.index[out]
        self.nbr, self.fwd_n, self.col, self.row = nbr.ravel(), fwd_n.ravel(), col.ravel(), row.ravel()
        self.fwd = fwd.reshape(-1, k_max)
        self.dist = dist.ravel()
        self.active = np.arange(GHOSTS) < self.n_ghosts[:, None]  # (mazes, 4)


class BatchGame:
    """N games: ``BatchGame(mazes, n, rules="thesis", ghosts="thesis", **rules_overrides)``.

    The arguments are :class:`~arena.sim.pacman.engine.Game`'s; a ghost policy must be one of
    the ghosts module's classes. :meth:`reset` starts games from seeds, :meth:`step` plays a tick
    of every game and returns each game's events as a bit mask (``Game.step``'s). The state is
    public arrays, ``Game``'s fields with a leading game axis (``pac``, ``ghost_node``, ``score``,
    ``pellet`` ...): read them, do not write them.
    """

    def __init__(
        self,
        mazes: Sequence[Maze],
        n: int,
        rules: str | Rules = "thesis",
        ghosts: Any = "thesis",
        start_maze: int = 0,
        **rules_overrides: Any,
    ):
        self.mazes = list(mazes)
        if not self.mazes:
            raise ValueError("a game needs at least one maze")
        self.rules = r = replace(rules_profile(rules), **rules_overrides) if rules_overrides else rules_profile(rules)
        self.stack = s = MazeStack(self.mazes)
        self.slots = policy_slots(ghosts, int(s.n_ghosts.max()))
        self.n = n
        self.start_maze = start_maze % s.n_mazes
        self.nodes, self.width = s.nodes, s.width
        self.nbr, self.col, self.row, self.dist, self.power_nodes = s.nbr, s.col, s.row, s.dist, s.power_nodes
        period = r.decay_period
        self.edible_table = np.array([r.edible_time(lv) for lv in range(period)], np.int64)
        self.eaten_table = np.array([max(1, r.eaten_lair_time(lv)) for lv in range(period)], np.int64)
        self.lair_table = np.array([[r.lair_time(k, lv) for k in range(GHOSTS)] for lv in range(period)], np.int64)
        self.draws = Draws(n)
        z = np.zeros(n, np.int64)
        self.tick, self.level_tick, self.level, self.score, self.lives = (z.copy() for _ in range(5))
        self.extra_lives, self.maze, self.base, self.pills_left, self.power_left = (z.copy() for _ in range(5))
        self.pac, self.pac_dir, self.ghosts_eaten, self.events = z.copy(), z.copy(), z.copy(), z.copy()
        self.game_over = np.zeros(n, bool)
        zg = np.zeros((n, GHOSTS), np.int64)
        self.ghost_node, self.ghost_dir, self.ghost_acc, self.edible, self.lair = (zg.copy() for _ in range(5))
        self.active = np.zeros((n, GHOSTS), bool)
        self.pellet = np.zeros((n, s.nodes), np.uint8)
        self.eaten = np.full(n, -1, np.int64)  # per game, the tile whose pellet the last tick ate, or -1
        self._ar = np.arange(n)

    # -- set-up ------------------------------------------------------------------

    def reset(self, games: np.ndarray, seeds: Sequence[int]) -> None:
        """New games for the indices ``games``, game ``games[i]`` as ``Game(..., seed=seeds[i])``."""
        games = np.asarray(games, np.int64)
        for g, seed in zip(games.tolist(), seeds):
            self.draws.seed(g, int(seed))
        for a in (self.tick, self.level, self.score, self.extra_lives, self.events):
            a[games] = 0
        self.lives[games] = self.rules.lives
        self.game_over[games] = False
        self._load_maze(games, np.full(len(games), self.start_maze, np.int64))

    def _load_maze(self, games: np.ndarray, maze: np.ndarray) -> None:
        s = self.stack
        self.maze[games] = maze
        self.base[games] = maze * s.nodes
        self.pellet[games] = s.pellet0[maze]
        self.pills_left[games] = s.pills[maze]
        self.power_left[games] = s.power[maze]
        self.level_tick[games] = 0
        self.active[games] = s.active[maze]
        self._reset_positions(games)

    def _reset_positions(self, games: np.ndarray) -> None:
        """Everyone home, nobody edible (Game._reset_positions)."""
        maze = self.maze[games]
        self.pac[games] = self.stack.start[maze]
        self.pac_dir[games] = WEST
        self.ghost_node[games] = -1
        self.ghost_dir[games] = WEST
        self.ghost_acc[games] = 0
        self.edible[games] = 0
        lair = self.lair_table[self.level[games] % self.rules.decay_period]
        active = self.active[games]
        self.lair[games] = np.where(active, lair, 0)
        self.ghosts_eaten[games] = 0
        out = active & (lair <= 0)
        if out.any():
            self._release(games[:, None], out)

    def _release(self, games: np.ndarray, mask: np.ndarray) -> None:
        """Release the ghosts ``mask`` of ``games`` (rows ``games`` broadcast against ``mask``)."""
        rows, ks = np.nonzero(mask)
        g = np.broadcast_to(games, mask.shape)[rows, ks]
        self.lair[g, ks] = 0
        self.ghost_node[g, ks] = self.stack.exits[self.maze[g], ks]
        self.ghost_dir[g, ks] = WEST
        self.ghost_acc[g, ks] = 0

    # -- the tick ----------------------------------------------------------------

    def step(self, actions: np.ndarray) -> np.ndarray:
        """One tick of every game with its action (0 north, 1 west, 2 south, 3 east, 4 keep going).

        A game that is over is stepped too, its state meaningless until it is reset (the vector
        env resets it before anyone reads it)."""
        actions = np.asarray(actions, np.int64)
        self.draws.refill()
        ev = np.zeros(self.n, np.int64)
        self.tick += 1
        self.level_tick += 1
        turn = actions != NOOP
        pk = (self.base + self.pac) * 4
        free = self.nbr[pk + np.where(turn, actions, 0)] >= 0
        self.pac_dir = np.where(turn & free, actions, self.pac_dir)
        ev |= np.where(turn & ~free, WALL, 0)
        nxt = self.nbr[pk + self.pac_dir]
        self.pac = pac = np.where(nxt >= 0, nxt, self.pac)
        kind = self.pellet[self._ar, pac]
        self.eaten = np.where(kind > 0, pac, -1)
        if kind.any():
            self._eat(kind, ev)
        dead = self._collide(ev, 1, None)
        alive = ~dead if dead is not None else None
        self._move_ghosts(alive)
        self._collide(ev, 0, alive)
        self._end_of_tick(ev)
        self.events = ev
        return ev

    def _eat(self, kind: np.ndarray, ev: np.ndarray) -> None:
        r = self.rules
        games = np.flatnonzero(kind)
        k = kind[games]
        self.pellet[games, self.pac[games]] = 0
        pill, power = k == 1, k == 2
        self.score[games] += np.where(pill, r.pill_score, r.power_score)
        self.pills_left[games] -= pill
        self.power_left[games] -= power
        ev[games] |= np.where(pill, PILL, POWER_PILL)
        if power.any():
            p = games[power]
            time = self.edible_table[self.level[p] % r.decay_period]
            self.ghosts_eaten[p] = 0
            out = self.ghost_node[p] >= 0
            self.edible[p] = np.where(out, time[:, None], self.edible[p])
            self.ghost_dir[p] = np.where(out, self.ghost_dir[p] ^ 2, self.ghost_dir[p])

    def _collide(self, ev: np.ndarray, countdown_left: int, where: np.ndarray | None) -> np.ndarray | None:
        """Touches on her tile (Game._collide); the games that died, or None when nobody did."""
        touch = self.ghost_node == self.pac[:, None]
        if where is not None:
            touch &= where[:, None]
        hit = touch.any(1)
        if not hit.any():
            return None
        r = self.rules
        games = np.flatnonzero(hit)
        t = touch[games]
        edible = self.edible[games] > 0
        killer = t & ~edible
        kills = killer.any(1)
        first_kill = np.where(kills, killer.argmax(1), GHOSTS)
        eat = t & edible & (np.arange(GHOSTS) < first_kill[:, None])
        if eat.any():
            before = self.ghosts_eaten[games][:, None] + np.cumsum(eat, 1) - eat
            self.score[games] += np.where(eat, r.ghost_score << np.minimum(before, 3), 0).sum(1)
            self.ghosts_eaten[games] += eat.sum(1)
            lair = self.eaten_table[self.level[games] % r.decay_period] + countdown_left
            self.ghost_node[games] = np.where(eat, -1, self.ghost_node[games])
            self.edible[games] = np.where(eat, 0, self.edible[games])
            self.lair[games] = np.where(eat, lair[:, None], self.lair[games])
            ev[games] |= np.where(eat.any(1), GHOST_EATEN, 0)
        dead = np.zeros(self.n, bool)
        if kills.any():
            d = games[kills]
            dead[d] = True
            self.lives[d] -= 1
            ev[d] |= DEATH
            over = self.lives[d] <= 0
            self.game_over[d[over]] = True
            ev[d[over]] |= GAME_OVER
            if (~over).any():
                self._reset_positions(d[~over])
        return dead

    def _move_ghosts(self, alive: np.ndarray | None) -> None:
        r = self.rules
        node = self.ghost_node
        inside = (node < 0) & self.active
        if alive is not None:
            inside &= alive[:, None]
        self.lair -= inside
        out = inside & (self.lair <= 0)
        if out.any():
            self._release(self._ar[:, None], out)
        if r.random_reversal:
            drawing = np.ones(self.n, bool) if alive is None else alive
            u = self.draws.draw(drawing)
            flip = (drawing & (u < r.random_reversal))[:, None] & (node >= 0)
            self.ghost_dir = np.where(flip, self.ghost_dir ^ 2, self.ghost_dir)
        outside = node >= 0
        if alive is not None:
            outside &= alive[:, None]
        speed = np.where(self.edible > 0, r.edible_speed, r.ghost_speed)
        acc = self.ghost_acc + np.where(outside, speed, 0)
        stepping = outside & (acc >= 100)
        self.ghost_acc = acc - 100 * stepping
        here = (self.base[:, None] + np.maximum(node, 0)) * 4
        key = here + self.ghost_dir
        nopt = self.stack.fwd_n[key]
        opts = self.stack.fwd[key]
        pick = stepping & (nopt > 1)
        d = opts[:, :, 0]
        if pick.any():
            d = np.where(pick, choose(self, self.slots, pick, opts, nopt), d)
        self.ghost_dir = np.where(stepping, d, self.ghost_dir)
        self.ghost_node = np.where(stepping, self.nbr[here + d], node)

    def _end_of_tick(self, ev: np.ndarray) -> None:
        r = self.rules
        self.edible -= self.edible > 0
        every = r.extra_life_every
        if every:
            gain = ~self.game_over & (self.score // every > self.extra_lives)
            if r.extra_lives_max is not None:
                gain &= self.extra_lives < r.extra_lives_max
            self.extra_lives += gain
            self.lives += gain
            ev |= np.where(gain, EXTRA_LIFE, 0)
        playing = ~self.game_over
        clear = playing & (self.pills_left + self.power_left == 0)
        timeout = playing & ~clear & (self.level_tick >= r.level_time_limit) if r.level_time_limit else None
        ev |= np.where(clear, LEVEL_CLEAR, 0)
        done = clear
        if timeout is not None:
            ev |= np.where(timeout, LEVEL_TIMEOUT, 0)
            done = clear | timeout
        if done.any():
            games = np.flatnonzero(done)
            self.level[games] += 1
            self._load_maze(games, (self.maze[games] + 1) % self.stack.n_mazes)
        if r.game_time_limit:
            capped = playing & (self.tick >= r.game_time_limit)
            if capped.any():
                self.score += np.where(capped, r.life_bonus * self.lives, 0)
                self.game_over |= capped
                ev |= np.where(capped, GAME_TIMEOUT | GAME_OVER, 0)
