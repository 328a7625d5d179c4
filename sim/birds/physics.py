"""Physics profiles: the body shapes and contact constants a level is played with.

A level names its profile (``Level.physics``). Our own levels - the packs, the
generator's, and our exports read back, which carry the ``Arena`` extension - are
played with ``"arena"``, the physics they were designed and solved on. A level
imported from a plain Science Birds file is played with ``"science-birds"``: the
constants below in which Science Birds' own prefabs and physics materials
(github.com/lucasnfe/science-birds: ``Prefabs/GameWorld``, ``Resources/Materials``)
differ from ours, so that what stands there stands here.

| constant            | arena                              | science-birds                            |
|---------------------|------------------------------------|------------------------------------------|
| TriangleHole        | right triangle 0.82 x 0.82         | isosceles, apex over the middle, 0.84 x 0.84 |
| Circle              | disc, 0.80 across                  | flat-sided, 0.76 x 0.75, a 0.34 flat bottom |
| CircleSmall         | disc, 0.45 across                  | flat-sided, 0.41 x 0.41, a 0.17 flat bottom |
| pig small           | disc, 0.50 across                  | flat-sided, 0.47 x 0.45, a 0.38 flat bottom |
| pig medium          | disc, 0.70 across                  | flat-sided, 0.78 x 0.76, a 0.40 flat bottom |
| pig big             | disc, 0.96 across                  | flat-sided, 0.99 x 0.97, a 0.49 flat bottom |
| friction            | 0.3 (ice) - 0.9 (terrain), ``materials`` | wood 4, stone 4, ice 0.74, the rest 0.4 |
| friction of a pair  | a * b (pymunk's rule)              | sqrt(a * b) (Box2D's, which Unity uses)  |
| elasticity          | 0.05-0.3 (``materials``), a * b    | 0 everywhere                             |
| solver iterations   | 12                                 | 30 (ours, see below)                     |

Science Birds' sizes are the bounding boxes of its colliders and the widths of their
flat bottoms (what a body stands on); the flat-sided outlines between are ours, an
octagon of that box with that bottom. Its wood, stone and ice physics materials have
the frictions above and bounciness 0; pigs, TNT, birds, platforms and the ground
have no material, Unity's default (friction 0.4, bounciness 0). pymunk multiplies
the two shapes' frictions, so a shape gets the square root of its coefficient and a
pair gets sqrt(a) sqrt(b) = sqrt(a b). Round bodies of the ``science-birds`` profile
are drawn (and seen by vision) as discs of half their height, as Science Birds draws
round sprites; the ground truth reports their flat-sided colliders.

Science Birds solves contacts far stiffer than we do (Box2D with 100 velocity and 100
position iterations, ``ProjectSettings/Physics2DSettings``); pymunk's one iteration
count is not the same quantity. Measured on 517 real files (``benchmarks/sb_levels.py``),
30 iterations keep 493 at rest after the import's settle against 478 with our 12 and
497 with 100, at about twice the cost of a step with 12 (100: five times).
Science Birds' TNT is 0.66 a side; ours (0.55) stays in both profiles: with 0.66, 158 of those
files move while settling against 124, and 489 stand at rest against 493.

Hit points stay those of ``materials`` by block type in both profiles (an area ratio
of our shapes); mass follows the collider's area.

>>> PHYSICS["science-birds"].friction["ice"] ** 2, PHYSICS["arena"].friction["ice"]
(0.74, 0.3)
>>> PHYSICS["science-birds"].blocks["TriangleHole"].outline()[2]  # the apex, over the middle
(0.0, 0.42)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from arena.sim.birds.materials import BIRD, MATERIALS, PIG, TERRAIN, TNT
from arena.sim.birds.shapes import BLOCKS, PIG_RADIUS, BlockShape

ARENA = "arena"
SCIENCE_BIRDS = "science-birds"

#: What a body is made of, as the friction and elasticity tables key it.
SURFACES = ("wood", "ice", "stone", "pig", "tnt", "bird", "terrain")


@dataclass(frozen=True)
class Physics:
    """The constants of one profile: every block type's and pig size's body, and the
    friction and elasticity each pymunk shape of a surface gets (pymunk multiplies a
    pair's), and the solver's iterations per step."""

    name: str
    blocks: dict[str, BlockShape]
    pigs: dict[str, BlockShape]
    friction: dict[str, float]
    elasticity: dict[str, float]
    iterations: int


def _arena() -> Physics:
    own = {
        **{m: MATERIALS[m] for m in ("wood", "ice", "stone")},
        "pig": PIG,
        "tnt": TNT,
        "bird": BIRD,
        "terrain": TERRAIN,
    }
    pigs = {size: BlockShape(size, 2 * r, 2 * r, "circle") for size, r in PIG_RADIUS.items()}
    return Physics(
        ARENA,
        dict(BLOCKS),
        pigs,
        {k: own[k].friction for k in SURFACES},
        {k: own[k].elasticity for k in SURFACES},
        iterations=12,
    )


def _flat_sided(name: str, width: float, height: float, bottom: float) -> BlockShape:
    """A round body as a width x height octagon whose flat bottom is ``bottom`` wide."""
    return BlockShape(name, width, height, "circle", chamfer=(width - bottom) / 2)


def _science_birds() -> Physics:
    friction = {"wood": 4.0, "stone": 4.0, "ice": 0.74}  # its physics materials; the rest Unity's default 0.4
    blocks = {
        **BLOCKS,
        "TriangleHole": BlockShape("TriangleHole", 0.84, 0.84, "triangle", hole=BLOCKS["TriangleHole"].hole, apex=0.0),
        "Circle": _flat_sided("Circle", 0.76, 0.75, 0.34),
        "CircleSmall": _flat_sided("CircleSmall", 0.41, 0.41, 0.17),
    }
    pigs = {
        "small": _flat_sided("small", 0.47, 0.45, 0.38),
        "medium": _flat_sided("medium", 0.78, 0.76, 0.40),
        "big": _flat_sided("big", 0.99, 0.97, 0.49),
    }
    return Physics(
        SCIENCE_BIRDS,
        blocks,
        pigs,
        {k: math.sqrt(friction.get(k, 0.4)) for k in SURFACES},
        {k: 0.0 for k in SURFACES},
        iterations=30,
    )


#: The profiles by name.
PHYSICS: dict[str, Physics] = {p.name: p for p in (_arena(), _science_birds())}
