"""The Ms. Pac-Man rules engine: one tick is one tile step of Ms. Pac-Man (docs/pacman.md, section 2).

A tick, in order (thesis 6.1 first, the Essex engine where the thesis is silent):

1. Ms. Pac-Man turns to the requested direction if that tile is free (else the tick
   reports ``WALL``, the thesis' "hit the wall" event, and she keeps her direction),
   then steps one tile if she can. Tunnels wrap.
2. She eats the pill (10) or power pill (50) there. A power pill makes every ghost
   outside the lair edible for ``edible_time(level)`` ticks, reverses it, and restarts
   the ghost-score sequence 200, 400, 800, 1600.
3. Collision with any ghost on her tile.
4. The lair releases ghosts whose time is up (to the tile above the door); with the
   Essex profile all ghosts may reverse at random. Each ghost outside the lair earns
   its speed (percent of hers) and steps when it has 100: in a corridor it follows
   the corridor, at a junction its policy picks a way that does not reverse.
5. Collision again. Checking after her step and after the ghosts' steps catches the
   two passing through each other (she steps onto the ghost's tile first).
   A touched edible ghost is eaten (back to its lair for ``eaten_lair_time``);
   any other touch costs a life and resets everyone's position, not the pills.
6. Extra life, level clear (all pills and power pills: the next maze of the cycle),
   level time limit (the next level, not a death), game time limit.

``step`` returns the tick's events as a bit mask (``PILL | GHOST_EATEN ...``).
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from arena.sim.pacman.ghosts import GhostPolicy, ghost_policies
from arena.sim.pacman.graph import DIRECTIONS, WEST, graph, reverse
from arena.sim.pacman.maze import Maze
from arena.sim.pacman.rules import Rules, rules_profile

PILL, POWER_PILL, GHOST_EATEN, DEATH, LEVEL_CLEAR, GAME_OVER, EXTRA_LIFE, LEVEL_TIMEOUT, WALL, GAME_TIMEOUT = (
    1 << k for k in range(10)
)
EVENT_NAMES = (
    "pill",
    "power_pill",
    "ghost_eaten",
    "death",
    "level_clear",
    "game_over",
    "extra_life",
    "level_timeout",
    "wall",
    "game_timeout",
)
GHOST_NAMES = ("Blinky", "Pinky", "Inky", "Sue")
NOOP = 4  # an action that keeps her direction


def event_names(events: int) -> list[str]:
    """``event_names(PILL | DEATH) == ['pill', 'death']``."""
    return [name for k, name in enumerate(EVENT_NAMES) if events >> k & 1]


class Game:
    """A full game of Ms. Pac-Man over a cycle of mazes.

    ``Game(mazes, rules="thesis", ghosts="thesis", seed=0)``; keyword overrides of
    the rules profile, e.g. ``extra_life_every=None``, go to ``rules_overrides``.
    Public state is plain ints and lists (read them, do not write them): ``pac``,
    ``pac_dir``, ``ghost_node`` (-1 in the lair), ``ghost_dir``, ``edible``, ``lair``,
    ``pellet`` (per tile: 0 none, 1 pill, 2 power pill), ``score``, ``lives``.
    """

    def __init__(
        self,
        mazes: Maze | Sequence[Maze],
        rules: str | Rules = "thesis",
        ghosts: str | GhostPolicy | Sequence[str | GhostPolicy] = "thesis",
        seed: int = 0,
        start_maze: int = 0,
        **rules_overrides: Any,
    ):
        self.mazes = [mazes] if isinstance(mazes, Maze) else list(mazes)
        if not self.mazes:
            raise ValueError("a game needs at least one maze")
        self.rules = replace(rules_profile(rules), **rules_overrides) if rules_overrides else rules_profile(rules)
        self._ghost_spec = ghosts
        self.seed = seed
        self.start_maze = start_maze % len(self.mazes)
        self.reset(seed)

    # -- set-up ------------------------------------------------------------------

    def reset(self, seed: int | None = None) -> None:
        """A new game from the start maze (same seed unless given)."""
        if seed is not None:
            self.seed = seed
        self.rng = random.Random(self.seed)
        self.tick = 0
        self.level = 0
        self.score = 0
        self.lives = self.rules.lives
        self.extra_lives = 0
        self.game_over = False
        self.events = 0
        self._load_maze(self.start_maze)

    def _load_maze(self, index: int) -> None:
        self.maze_index = index
        self.maze = self.mazes[index]
        self.graph = g = graph(self.maze)
        self.n_ghosts = len(self.maze.ghost_homes)
        self.policies = ghost_policies(self._ghost_spec, self.n_ghosts)
        self.pellet = bytearray(len(g.tiles))
        for t in self.maze.pills:
            self.pellet[g.index[t]] = 1
        for t in self.maze.power_pills:
            self.pellet[g.index[t]] = 2
        self.power_nodes = [g.index[t] for t in sorted(self.maze.power_pills)]
        self.pills_left = len(self.maze.pills)
        self.power_left = len(self.maze.power_pills)
        self.level_tick = 0
        self._layout = self.maze.floor_rows
        self.start_node = g.index[self.maze.start]
        self.exit_nodes = [g.index[t] for t in self.maze.ghost_exits]
        self._reset_positions()

    def _reset_positions(self) -> None:
        """Start of a level or after a death: everyone home, nobody edible (thesis 6.1)."""
        self.pac = self.start_node
        self.pac_dir = WEST
        n, rules = self.n_ghosts, self.rules
        self.ghost_node = [-1] * n
        self.ghost_dir = [WEST] * n
        self.ghost_acc = [0] * n
        self.edible = [0] * n
        self.lair = [rules.lair_time(k, self.level) for k in range(n)]
        self.ghosts_eaten = 0  # since the last power pill
        for k in range(n):
            if self.lair[k] <= 0:
                self._release(k)

    def _release(self, k: int) -> None:
        self.lair[k] = 0
        self.ghost_node[k] = self.exit_nodes[k]
        self.ghost_dir[k] = WEST
        self.ghost_acc[k] = 0

    # -- the tick ----------------------------------------------------------------

    def step(self, action: int | None = None) -> int:
        """Advance one tick with ``action`` (0 north, 1 west, 2 south, 3 east; None or 4 keeps going)."""
        if self.game_over:
            return 0
        ev = 0
        rules = self.rules
        nbr = self.graph.nbr
        self.tick += 1
        self.level_tick += 1
        pac = self.pac
        if action is not None and action != NOOP:
            if nbr[pac][action] >= 0:
                self.pac_dir = action
            else:
                ev |= WALL
        nxt = nbr[pac][self.pac_dir]
        if nxt >= 0:
            pac = self.pac = nxt
        kind = self.pellet[pac]
        if kind:
            self.pellet[pac] = 0
            if kind == 1:
                self.score += rules.pill_score
                self.pills_left -= 1
                ev |= PILL
            else:
                self.score += rules.power_score
                self.power_left -= 1
                ev |= POWER_PILL
                self._frighten()
        ev |= self._collide(1)
        if not ev & DEATH:
            self._move_ghosts()
            ev |= self._collide(0)
        ev |= self._end_of_tick(ev)
        self.events = ev
        return ev

    def _frighten(self) -> None:
        """A power pill: ghosts outside the lair turn edible and reverse (docs/pacman.md, section 3)."""
        time = self.rules.edible_time(self.level)
        self.ghosts_eaten = 0
        for k in range(self.n_ghosts):
            if self.ghost_node[k] >= 0:
                self.edible[k] = time
                self.ghost_dir[k] = reverse(self.ghost_dir[k])

    def _move_ghosts(self) -> None:
        rules, g, rng = self.rules, self.graph, self.rng
        nbr, forward, node, direction, acc, edible = (
            g.nbr,
            g.forward,
            self.ghost_node,
            self.ghost_dir,
            self.ghost_acc,
            self.edible,
        )
        lair = self.lair
        for k in range(self.n_ghosts):
            if node[k] < 0:
                lair[k] -= 1
                if lair[k] <= 0:
                    self._release(k)
        if rules.random_reversal and rng.random() < rules.random_reversal:
            for k in range(self.n_ghosts):
                if node[k] >= 0:
                    direction[k] = reverse(direction[k])
        for k in range(self.n_ghosts):
            here = node[k]
            if here < 0:
                continue
            acc[k] += rules.edible_speed if edible[k] > 0 else rules.ghost_speed
            if acc[k] < 100:
                continue
            acc[k] -= 100
            options = forward[here][direction[k]]
            d = options[0] if len(options) == 1 else self.policies[k].choose(self, k, here, options, rng)
            direction[k] = d
            node[k] = nbr[here][d]

    def _collide(self, countdown_left: int) -> int:
        """Touches on her tile; ``countdown_left`` = 1 when the lair countdown still runs this tick."""
        ev = 0
        pac, node = self.pac, self.ghost_node
        for k in range(self.n_ghosts):
            if node[k] != pac:
                continue
            if self.edible[k] > 0:
                self.score += self.rules.ghost_points(self.ghosts_eaten)
                self.ghosts_eaten += 1
                node[k] = -1
                self.edible[k] = 0
                self.lair[k] = max(1, self.rules.eaten_lair_time(self.level)) + countdown_left
                ev |= GHOST_EATEN
            else:
                self.lives -= 1
                ev |= DEATH
                if self.lives <= 0:
                    self.game_over = True
                    ev |= GAME_OVER
                else:
                    self._reset_positions()
                return ev
        return ev

    def _end_of_tick(self, ev: int) -> int:
        rules = self.rules
        out = 0
        edible = self.edible
        for k in range(self.n_ghosts):
            if edible[k] > 0:
                edible[k] -= 1
        every = rules.extra_life_every
        below_max = rules.extra_lives_max is None or self.extra_lives < rules.extra_lives_max
        if every and not self.game_over and below_max and self.score // every > self.extra_lives:
            self.extra_lives += 1
            self.lives += 1
            out |= EXTRA_LIFE
        if self.game_over:
            return out
        if self.pills_left + self.power_left == 0:
            out |= LEVEL_CLEAR
            self._next_level()
        elif rules.level_time_limit and self.level_tick >= rules.level_time_limit:
            out |= LEVEL_TIMEOUT
            self._next_level()
        if rules.game_time_limit and self.tick >= rules.game_time_limit:
            self.score += rules.life_bonus * self.lives
            self.game_over = True
            out |= GAME_TIMEOUT | GAME_OVER
        return out

    def _next_level(self) -> None:
        self.level += 1
        self._load_maze((self.maze_index + 1) % len(self.mazes))

    # -- observation -------------------------------------------------------------

    def state(self) -> dict[str, Any]:
        """The symbolic state (JSON-ready): positions as [col, row], directions by name; ``layout``
        is the maze's walkable tiles (:attr:`Maze.floor_rows`)."""
        tiles = self.graph.tiles
        ghosts = []
        for k in range(self.n_ghosts):
            inside = self.ghost_node[k] < 0
            ghosts.append(
                {
                    "name": GHOST_NAMES[k],
                    "pos": list(self.maze.ghost_homes[k] if inside else tiles[self.ghost_node[k]]),
                    "dir": DIRECTIONS[self.ghost_dir[k]],
                    "in_lair": inside,
                    "lair_time": self.lair[k],
                    "edible_time": self.edible[k],
                    "policy": self.policies[k].name,
                }
            )
        pills = [list(tiles[n]) for n, v in enumerate(self.pellet) if v == 1]
        power = [list(tiles[n]) for n, v in enumerate(self.pellet) if v == 2]
        return {
            "tick": self.tick,
            "level_tick": self.level_tick,
            "level": self.level,
            "maze": self.maze.name,
            "maze_index": self.maze_index,
            "layout": self._layout,
            "score": self.score,
            "lives": self.lives,
            "game_over": self.game_over,
            "rules": self.rules.name,
            "pacman": {"pos": list(tiles[self.pac]), "dir": DIRECTIONS[self.pac_dir]},
            "ghosts": ghosts,
            "pills": pills,
            "power_pills": power,
            "pills_left": self.pills_left,
            "power_pills_left": self.power_left,
            "events": event_names(self.events),
        }
