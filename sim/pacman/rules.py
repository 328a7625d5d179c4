"""Rules profiles: speeds, timers and scores (docs/pacman.md, sections 2-3).

The thesis' rules come first (pill 10, power pill 50, ghosts 200 * 2^(n-1), 3 lives,
an extra life every 10,000 points in its full-game test). Speeds and timers come
from a profile:

* ``thesis`` (the default): MASON's Pac-Man, on which the thesis ran (section 6.4):
  ghosts at 9/10 of Ms. Pac-Man's speed, frightened ghosts at 6/10, about 40 tile
  steps frightened, about 40 in the lair after being eaten, and at a level start
  Blinky out at once and the others after 10 tile steps (MASON's 0 and 90 steps, at
  its 9 steps to her tile). Where MASON's values are not given (the level time limit,
  the decay per level), the Essex constants below fill in.
* ``essex``: the Essex "Ms. Pac-Man vs Ghosts" engine's constants in node ticks,
  divided by 4 to get tile steps: ghosts as fast as her, edible ones every second
  tick; edible 200 / 4 = 50; lair 40/60/80/100 / 4 at a level start, 40 / 4 after
  being eaten; all * 0.9^(level mod 6); level limit 4000 / 4, game 24,000 / 4; a
  random global reversal with probability 0.0015 per node tick (~0.006 per tile
  step); 800 per remaining life at the time cap; one extra life at 10,000.

>>> THESIS.edible_time(0), ESSEX.edible_time(0), ESSEX.edible_time(1), ESSEX.edible_time(6)
(40, 50, 45, 50)
>>> [THESIS.lair_time(k, 0) for k in range(4)], [ESSEX.lair_time(k, 0) for k in range(4)]
([0, 10, 10, 10], [10, 15, 20, 25])
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Rules:
    """One profile. Speeds are percent of Ms. Pac-Man's (one tile per tick); times are tile steps."""

    name: str
    ghost_speed: int = 90
    edible_speed: int = 60
    edible_base: int = 40
    lair_base: tuple[int, int, int, int] = (0, 10, 10, 10)  # MASON's 0 and 90 of its steps, 9 to her tile
    eaten_lair_base: int = 40
    level_decay: float = 0.9  # timers * decay^(level mod decay_period)
    decay_period: int = 6
    level_time_limit: int | None = 1000
    game_time_limit: int | None = None
    lives: int = 3
    extra_life_every: int | None = 10_000
    extra_lives_max: int | None = None  # None: every ``extra_life_every`` points
    pill_score: int = 10
    power_score: int = 50
    ghost_score: int = 200  # doubled for each further ghost eaten on one power pill
    random_reversal: float = 0.0  # per tick, all ghosts outside the lair
    life_bonus: int = 0  # per remaining life when the game's time cap ends it

    def _decayed(self, base: int, level: int) -> int:
        return int(base * self.level_decay ** (level % self.decay_period) + 0.5)

    def edible_time(self, level: int) -> int:
        """Ticks the ghosts stay edible after a power pill on ``level`` (0-based)."""
        return self._decayed(self.edible_base, level)

    def lair_time(self, ghost: int, level: int) -> int:
        """Ticks ghost ``ghost`` (0 Blinky .. 3 Sue) waits in the lair at a level start or after a death."""
        return self._decayed(self.lair_base[ghost], level)

    def eaten_lair_time(self, level: int) -> int:
        """Ticks an eaten ghost waits in the lair before it is released again."""
        return self._decayed(self.eaten_lair_base, level)

    def ghost_points(self, eaten_before: int) -> int:
        """200, 400, 800, 1600 for the 1st..4th ghost on one power pill (thesis 6.1, Eq. of 14400)."""
        return self.ghost_score << min(eaten_before, 3)


THESIS = Rules("thesis")
ESSEX = Rules(
    "essex",
    ghost_speed=100,
    edible_speed=50,
    edible_base=50,
    lair_base=(10, 15, 20, 25),
    eaten_lair_base=10,
    level_time_limit=1000,
    game_time_limit=6000,
    extra_lives_max=1,
    random_reversal=0.006,
    life_bonus=800,
)
PROFILES = {"thesis": THESIS, "essex": ESSEX}


def rules_profile(name: str | Rules) -> Rules:
    """A profile by name (``thesis`` or ``essex``); a :class:`Rules` passes through."""
    if isinstance(name, Rules):
        return name
    try:
        return PROFILES[name]
    except KeyError:
        raise ValueError(f"unknown rules profile {name!r} (one of {', '.join(PROFILES)})") from None
