"""The contact mechanics pymunk leaves to us: when a touch is an impact, and rolling resistance.

An impact is two bodies that start touching faster than ``MIN_IMPACT_SPEED`` along the
contact normal (:func:`approach_speed`); slower contacts (resting, settling) deal no damage
(docs/level-format.md). A round body rolls to a stop at the rate ``ROLLING_DAMPING``
(:func:`rolling_resistance`).
"""

from __future__ import annotations

import pymunk

from arena.sim.birds.entity import Entity

MIN_IMPACT_SPEED = 0.25  # world units/s: slower contacts (resting, settling) deal no damage
ROLLING_DAMPING = 2.5  # 1/s: how fast a rolling round body slows down


def approach_speed(arbiter: pymunk.Arbiter, a: pymunk.Body, b: pymunk.Body) -> float:
    """How fast the two bodies' centres close in along the contact normal as they start touching."""
    va, vb, n = a.velocity, b.velocity, arbiter.normal
    return (va.x - vb.x) * n.x + (va.y - vb.y) * n.y


def rolling_resistance(entity: Entity, space: pymunk.Space) -> list[pymunk.Constraint]:
    """pymunk has no rolling resistance: a round body gets a rotary damper to the static
    body, torque ``-c * w`` with ``c = ROLLING_DAMPING * (I + m r^2)``, so a body rolling
    without slipping slows down at the rate ROLLING_DAMPING. It only acts on spin, so a
    bird launched without spin flies its parabola untouched."""
    if not entity.rolls:
        return []
    body = entity.body
    r = entity.shapes[0].radius
    c = ROLLING_DAMPING * (body.moment + body.mass * r * r)
    return [pymunk.DampedRotarySpring(space.static_body, body, 0.0, 0.0, c)]
