"""Bird abilities (a tap ``t2`` ms after release) and explosions.

- red: no ability.
- blue: splits into three birds, the two new ones turned by +-(10..15) degrees
  (drawn from the world's seeded generator) at the same speed.
- yellow: speed x 2 along its heading.
- black: explodes on tap, or by itself 1.8..2.2 s (seeded) after its first impact; its
  blast is strong against stone (``materials.DAMAGE_MULTIPLIER["black blast"]``).
- white: drops an egg straight down, which explodes on its first contact; the bird
  itself shoots up and away.

A tap after the bird's first impact does nothing, except for the black bird.

Explosions (TNT, black bird, egg): every body whose nearest point lies within the
blast radius R at distance d gets an impulse ``J0 * (1 - d / R)`` directed away from
the centre (through its centre of mass) and ``D0 * (1 - d / R) * m`` damage, m being the
blast x material multiplier.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np
import pymunk

from arena.sim.birds.camera import Camera
from arena.sim.birds.entity import Entity
from arena.sim.birds.materials import BLASTS, DAMAGE_MULTIPLIER
from arena.sim.birds.shapes import BIRD_RADIUS, EGG_RADIUS

BLACK_FUSE = (1.8, 2.2)  # seconds after the first impact
BLUE_SPREAD_DEG = (10.0, 15.0)
WHITE_ESCAPE = (0.55, 0.85)  # the white bird's new velocity, in units of its launch speed scale
EGG_SPEED = 0.6  # the egg's downward speed, same units


class Game(Protocol):
    """What an ability needs of the running game (``sim.birds.world.World`` is one)."""

    rng: np.random.Generator
    time: float
    camera: Camera
    entities: dict[int, Entity]

    @property
    def space(self) -> pymunk.Space: ...

    def add_bird(self, bird: str, pos: tuple[float, float], velocity: tuple[float, float]) -> Entity: ...

    def add_egg(self, pos: tuple[float, float], velocity: tuple[float, float]) -> Entity: ...

    def remove_bird(self, entity: Entity) -> None: ...

    def blast(self, centre: tuple[float, float], kind: str) -> None: ...

    def light_fuse(self, bird: Entity, at: float) -> None: ...

    def damage(self, entity: Entity, amount: float, cause: str) -> None: ...


def _speed_scale(world: Game) -> float:
    """A typical full launch speed (world units/s), the unit for ability speeds."""
    return world.camera.world_speed(2.8)


def tap(world: Game, bird: Entity) -> None:
    """The bird's ability, activated now (by a tap or the black bird's fuse)."""
    kind = bird.type
    if bird.collided and kind != "black":
        return
    body = bird.body
    v = body.velocity
    if kind == "blue":
        spread = math.radians(world.rng.uniform(*BLUE_SPREAD_DEG))
        normal = v.perpendicular_normal() if v.length > 0 else pymunk.Vec2d(0, 1)
        for sign in (1, -1):
            offset = normal * (sign * 2.2 * BIRD_RADIUS["blue"])
            world.add_bird("blue", body.position + offset, v.rotated(sign * spread))
    elif kind == "yellow":
        body.velocity = v * 2
    elif kind == "black":
        world.blast(body.position, "black blast")
        world.remove_bird(bird)
    elif kind == "white":
        u = _speed_scale(world)
        below = body.position - (0, BIRD_RADIUS["white"] + EGG_RADIUS + 0.02)
        world.add_egg(below, (0.0, -EGG_SPEED * u))
        body.velocity = (WHITE_ESCAPE[0] * u, WHITE_ESCAPE[1] * u)


def first_impact(world: Game, entity: Entity) -> None:
    """Called once when a bird or an egg first touches anything."""
    if entity.kind == "egg":
        world.blast(entity.body.position, "egg blast")
        world.remove_bird(entity)
    elif entity.type == "black":
        world.light_fuse(entity, world.time + world.rng.uniform(*BLACK_FUSE))


def explode(world: Game, centre: tuple[float, float], kind: str) -> None:
    """Apply a blast's impulse and damage to every body within its radius."""
    blast = BLASTS[kind]
    hits = world.space.point_query(centre, blast.radius, pymunk.ShapeFilter())
    nearest: dict[int, float] = {}
    for hit in hits:
        e = getattr(hit.shape, "entity", None)
        if e is not None and e.alive:
            nearest[e.id] = min(nearest.get(e.id, math.inf), max(0.0, hit.distance))
    for eid in sorted(nearest):
        e = world.entities.get(eid)
        if e is None:
            continue
        falloff = 1.0 - nearest[eid] / blast.radius
        direction = e.body.position - centre
        direction = direction.normalized() if direction.length > 1e-9 else pymunk.Vec2d(0, 1)
        e.body.activate()
        e.body.apply_impulse_at_world_point(direction * (blast.impulse * falloff), e.body.position)
        if e.kind not in ("bird", "egg"):
            world.damage(e, blast.damage * falloff * DAMAGE_MULTIPLIER[kind][e.material()], cause=kind)
