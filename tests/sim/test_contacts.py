"""When a touch is an impact (docs/level-format.md): the approach speed along the contact
normal against ``MIN_IMPACT_SPEED``, and the shortcut that skips the normal when the bodies'
relative speed is below it."""

import pymunk
import pytest

from arena.sim.birds.contacts import MIN_IMPACT_SPEED, SLOW_APPROACH, is_impact
from arena.sim.birds.entity import Entity
from arena.sim.birds.objects import block_object


def _block(body: pymunk.Body, shape: pymunk.Shape) -> None:
    """Make ``shape`` a block's (``Entity`` sets ``shape.entity``)."""
    Entity(block_object(0, "SquareSmall", "wood", 0.0, 0.0, 0.0), body, [shape], 1.0)


def _first_touch(va, vb, terrain: bool = False) -> bool:
    """Two unit discs 0.01 into each other along x (or a disc 0.01 into a static box below
    it) with velocities va, vb: ``is_impact`` as they start touching, in the first step."""
    space = pymunk.Space()
    a = pymunk.Body(1, 1)
    a.position, a.velocity = (0.0, 0.0), va
    sa = pymunk.Circle(a, 1.0)
    _block(a, sa)
    if terrain:
        sb = pymunk.Poly(space.static_body, [(-5.0, -1.99), (5.0, -1.99), (5.0, -0.99), (-5.0, -0.99)])
        sb.entity = None  # the terrain
        space.add(a, sa, sb)
    else:
        b = pymunk.Body(1, 1)
        b.position, b.velocity = (1.99, 0.0), vb
        sb = pymunk.Circle(b, 1.0)
        _block(b, sb)
        space.add(a, sa, b, sb)
    seen = []

    def begin(arbiter, space, data):
        first, second = arbiter.shapes
        seen.append(is_impact(arbiter, first.entity, second.entity))

    space.on_collision(begin=begin)
    space.step(0.01)
    assert len(seen) == 1
    return seen[0]


@pytest.mark.parametrize(
    "va, vb, impact",
    [
        ((0.3, 0.0), (-0.3, 0.0), True),  # 0.6 along the normal
        ((0.6, 0.0), (0.3, 0.0), True),  # 0.3 closing: both move, the relative speed counts
        ((0.6, 0.0), (0.4, 0.0), False),  # 0.2 closing
        ((0.6, 2.0), (0.4, -2.0), False),  # fast, but 0.2 along the normal: a graze
    ],
)
def test_an_impact_is_the_approach_speed_along_the_normal(va, vb, impact):
    assert _first_touch(va, vb) is impact


@pytest.mark.parametrize("vy, impact", [(-0.3, True), (-0.2, False)])
def test_the_terrain_does_not_move(vy, impact):
    assert _first_touch((0.0, vy), None, terrain=True) is impact


def test_the_shortcut_is_below_the_limit_whatever_the_rounding():
    # |dv . n| <= |dv| |n| (1 + 3 eps): below SLOW_APPROACH it cannot reach the limit
    assert SLOW_APPROACH * (1 + 1e-12) < MIN_IMPACT_SPEED
