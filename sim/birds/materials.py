"""Materials, the bird x material damage table, explosions and scoring constants.

Damage is measured in hit points. A collision deals ``DAMAGE_PER_IMPULSE * J * m`` to
each body it involves, where J is the normal impulse (world units: mass x units/s) the
solver applied in the step the contact began, and m the bird x material multiplier
when one of the two bodies is a bird (1 otherwise). Contacts that begin slower than
``contacts.MIN_IMPACT_SPEED`` and hits below ``MIN_DAMAGE`` are ignored, so bodies resting
on each other never wear down.

Materials (densities relative to wood; hit points for a block of RectSmall's area,
scaled by sqrt(area / area(RectSmall)) so big blocks last longer):

| material | density | friction | elasticity | hit points |
|----------|---------|----------|------------|------------|
| ice      | 0.8     | 0.30     | 0.10       | 18         |
| wood     | 1.0     | 0.70     | 0.15       | 36         |
| stone    | 2.6     | 0.80     | 0.05       | 90         |
| pig      | 0.9     | 0.80     | 0.20       | small 10, medium 18, big 28 |
| TNT      | 0.6     | 0.70     | 0.10       | explodes on a hit of 6 or more |
| bird     | 4.0     | 0.60     | 0.30       | never damaged |

At ``DAMAGE_PER_IMPULSE = 20`` a red bird at full speed deals about 50 to what it hits
first; a small pig dies from a fall of about 1.5 units.

Bird x material damage multipliers (rows: the bird that hits; explosions of the black
bird use the "black blast" row, the white bird's egg the "egg blast" row):

| bird        | wood | ice | stone | pig |
|-------------|------|-----|-------|-----|
| red         | 1.0  | 1.0 | 1.0   | 1.0 |
| blue        | 0.4  | 4.0 | 0.2   | 1.0 |
| yellow      | 3.0  | 0.6 | 0.4   | 1.0 |
| black       | 1.0  | 1.0 | 1.2   | 1.0 |
| white       | 1.0  | 1.0 | 1.0   | 1.0 |
| black blast | 1.0  | 1.0 | 4.0   | 1.0 |
| egg blast   | 1.0  | 1.0 | 1.5   | 1.0 |
| tnt blast   | 1.0  | 1.0 | 1.0   | 1.0 |

Blasts: impulse and damage fall off linearly to zero at the radius (world units):
black bird radius 2.0, impulse 3.0, damage 120; egg 1.2, 1.2, 60; TNT 2.4, 3.5, 110.

Scores (docs/level-format.md section 5, Science Birds conventions): a pig 5000; a destroyed block
500 whatever its size (TNT scores nothing itself); a damaging hit that does not destroy
``10 * round(damage)`` points; each unused bird 10,000 when the level is won.
"""

from __future__ import annotations

from dataclasses import dataclass

from arena.sim.birds.shapes import BLOCKS


@dataclass(frozen=True)
class Material:
    density: float
    friction: float
    elasticity: float
    hit_points: float


MATERIALS: dict[str, Material] = {
    "ice": Material(0.8, 0.30, 0.10, 18.0),
    "wood": Material(1.0, 0.70, 0.15, 36.0),
    "stone": Material(2.6, 0.80, 0.05, 90.0),
}
PIG = Material(0.9, 0.8, 0.2, 0.0)  # hit points by size in PIG_HIT_POINTS
PIG_HIT_POINTS = {"small": 10.0, "medium": 18.0, "big": 28.0}
TNT = Material(0.6, 0.7, 0.1, 1.0)  # explodes on any hit dealing TNT_TRIGGER or more
TNT_TRIGGER = 6.0
BIRD = Material(4.0, 0.6, 0.3, 0.0)  # birds are never destroyed by hits
TERRAIN = Material(0.0, 0.9, 0.1, 0.0)

REFERENCE_AREA = BLOCKS["RectSmall"].area
DAMAGE_PER_IMPULSE = 20.0
MIN_DAMAGE = 1.0

_TARGETS = ("wood", "ice", "stone", "pig")
DAMAGE_MULTIPLIER: dict[str, dict[str, float]] = {
    row: dict(zip(_TARGETS, values))
    for row, values in {
        "red": (1.0, 1.0, 1.0, 1.0),
        "blue": (0.4, 4.0, 0.2, 1.0),
        "yellow": (3.0, 0.6, 0.4, 1.0),
        "black": (1.0, 1.0, 1.2, 1.0),
        "white": (1.0, 1.0, 1.0, 1.0),
        "black blast": (1.0, 1.0, 4.0, 1.0),
        "egg blast": (1.0, 1.0, 1.5, 1.0),
        "tnt blast": (1.0, 1.0, 1.0, 1.0),
    }.items()
}


@dataclass(frozen=True)
class Blast:
    """A radial explosion: impulse and damage fall off linearly to zero at ``radius``."""

    radius: float  # world units
    impulse: float  # at the centre, world units
    damage: float  # hit points at the centre, before the material multiplier


BLASTS = {
    "black blast": Blast(radius=2.0, impulse=3.0, damage=120.0),
    "egg blast": Blast(radius=1.2, impulse=1.2, damage=60.0),
    "tnt blast": Blast(radius=2.4, impulse=3.5, damage=110.0),
}

PIG_SCORE = 5000
BLOCK_SCORE = 500
BIRD_SCORE = 10_000


def block_hit_points(shape: str, material: str) -> float:
    """Hit points of a block: the material's, scaled by sqrt(area / area(RectSmall))."""
    return MATERIALS[material].hit_points * (BLOCKS[shape].area / REFERENCE_AREA) ** 0.5


def damage_points(damage: float) -> int:
    """Points for a damaging hit that does not destroy: 10 * round(damage)."""
    return 10 * round(damage)
