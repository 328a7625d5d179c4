"""The contact mechanics pymunk leaves to us: when a touch is an impact, and rolling resistance.

An impact is two bodies that start touching faster than ``MIN_IMPACT_SPEED`` along the
contact normal (:func:`is_impact`); slower contacts (resting, settling) deal no damage
(docs/level-format.md). A round body rolls to a stop at the rate ``ROLLING_DAMPING``
(:func:`rolling_resistance`).
"""

from __future__ import annotations

import pymunk

from arena.sim.birds.entity import Entity

MIN_IMPACT_SPEED = 0.25  # world units/s: slower contacts (resting, settling) deal no damage
SLOW_APPROACH = MIN_IMPACT_SPEED * (1 - 1e-4)  # a relative speed below it is no impact, whatever the rounding
ROLLING_DAMPING = 2.5  # 1/s: how fast a rolling round body slows down


def is_impact(arbiter: pymunk.Arbiter, a: Entity | None, b: Entity | None) -> bool:
    """Whether the two bodies' centres close in along the contact normal at ``MIN_IMPACT_SPEED``
    or faster as they start touching (negative: moving apart); ``None`` is the terrain, which
    never moves. The normal is read only when the bodies' relative speed ``|dv|`` could make
    it: below ``SLOW_APPROACH`` the approach speed ``dv . n`` cannot reach the limit."""
    if a is None or b is None:
        e = a if b is None else b
        assert e is not None  # the terrain never touches itself
        v = e.body.velocity
        dx, dy = (v.x, v.y) if b is None else (-v.x, -v.y)
    else:
        va, vb = a.body.velocity, b.body.velocity
        dx, dy = va.x - vb.x, va.y - vb.y
    if dx * dx + dy * dy < SLOW_APPROACH * SLOW_APPROACH:
        return False
    n = arbiter.normal
    return dx * n.x + dy * n.y >= MIN_IMPACT_SPEED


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
