"""Resolving the start penetrations of imported levels, and letting them settle.

Real Science Birds files start with bodies overlapping: pigs, blocks and platforms
0.010-0.169 world units into each other, and bodies sunk 0.25-0.78 units into the
ground. Science Birds' own physics pushes them apart as the level loads. An imported
level does the same here, in two steps:

1. (:func:`lift_out_of_ground`) every block, pig or TNT whose lowest point lies more than ``OVERLAP_TOLERANCE``
   below the ground is lifted straight up until it rests on the ground top (the way
   a physics engine pushes a body out of a thick ground: along the shortest way out);
2. (:func:`settle`) the level settles: the physics runs with damage off (nothing is destroyed, nothing
   scores) until every body is calm - slower than ``world.SETTLED_SPEED`` for
   ``world.SETTLED_CHECKS`` checks in a row - or for at most ``SETTLE_SECONDS`` (5)
   simulated seconds; the other overlaps are pushed apart by the solver on the way.
   The bodies' positions and angles then become the level's, rounded to 1e-6.

A level that was already at rest comes back within the solver's slop of where it was.

An imported level is played with the ``science-birds`` physics profile
(:mod:`sim.birds.physics`): Science Birds' isosceles TriangleHole, flat-sided round
blocks and pigs (a BasicSmall 0.45 high: the common 0.025 start overlaps of our 0.5
disc are gone), its friction (wood and stone 4, ice 0.74, the rest 0.4, mixed as
sqrt(a b)), no bounce and a stiffer solver. What still moves while settling
(``benchmarks/sb_levels.py``, "settle moved" and "settle fell": 124 and 50 of 517
files, against 150 and 72 with our own physics) is mostly elsewhere: some files write
bodies deeper into each other than settling can resolve calmly (Phy-Q templates stand
RectBigs upright in gaps 0.16 shorter than they are), a third of the GAN-generated
structures fall whatever the bodies are like (they were never checked in a physics
engine), and Science Birds' TNT is 0.66 a side (ours 0.55 in both profiles: with 0.66
more files move while settling, 158 against 124, and fewer stand at rest, 489 against 493).

>>> from arena.sim.birds.level import Block, Pig
>>> from arena.sim.birds.science_birds import parse_science_birds
>>> sunk = b'''<Level><Camera x="0" y="-1" minWidth="20" maxWidth="20"/>
... <Birds><Bird type="BirdRed"/></Birds><Slingshot x="-6" y="-2.5"/><GameObjects>
... <Pig type="BasicSmall" x="4" y="-3.6"/></GameObjects></Level>'''
>>> level = parse_science_birds(sunk, "sunk.xml")  # its centre 0.1 below the ground top
>>> abs(level.pigs[0].y - level.world.ground - 0.45 / 2) < 0.005  # now it rests on the ground (0.45 high)
True
"""

from __future__ import annotations

import math
from dataclasses import replace

from arena.sim.birds.geometry import OVERLAP_TOLERANCE
from arena.sim.birds.level import Level
from arena.sim.birds.objects import level_objects
from arena.sim.birds.world import World

SETTLE_SECONDS = 5.0  # at most this long (simulated) to settle an imported level


def lift_out_of_ground(level: Level, ground: float) -> Level:
    """``level`` with every body sunk below the line ``y = ground`` lifted onto it (step 1)."""
    objects = level_objects(level)
    depth = [ground - o.bounds()[1] for o in objects]
    rise = [d if d > OVERLAP_TOLERANCE else 0.0 for d in depth]
    nb, np_ = len(level.blocks), len(level.pigs)
    return replace(
        level,
        blocks=tuple(replace(b, y=b.y + rise[i]) for i, b in enumerate(level.blocks)),
        pigs=tuple(replace(p, y=p.y + rise[nb + i]) for i, p in enumerate(level.pigs)),
        tnt=tuple(replace(t, y=t.y + rise[nb + np_ + i]) for i, t in enumerate(level.tnt)),
    )


def settle(level: Level, max_seconds: float = SETTLE_SECONDS) -> Level:
    """``level`` with its bodies where they come to rest, damage off (step 2)."""
    world = World(level)
    world.settle(max_seconds)
    bodies = sorted(world.entities.values(), key=lambda e: e.id)  # ids follow level_objects: blocks, pigs, TNT

    def at(item, entity):
        (x, y), angle = entity.body.position, entity.body.angle
        return replace(item, x=round(x, 6), y=round(y, 6), rotation=round(math.degrees(angle), 6))

    nb, np_ = len(level.blocks), len(level.pigs)
    return replace(
        level,
        blocks=tuple(at(b, bodies[i]) for i, b in enumerate(level.blocks)),
        pigs=tuple(at(p, bodies[nb + i]) for i, p in enumerate(level.pigs)),
        tnt=tuple(at(t, bodies[nb + np_ + i]) for i, t in enumerate(level.tnt)),
    )
