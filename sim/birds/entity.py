"""A movable body of the running game: block, pig, TNT, bird or egg.

The world (:mod:`sim.birds.world`) keeps one per body and the abilities
(:mod:`sim.birds.abilities`) act on them; both import it from here.
"""

from __future__ import annotations

import pymunk

from arena.sim.birds.objects import GameObject


class Entity:
    """A movable body of the game: block, pig, TNT, bird or egg, its ``body`` with its mass
    (in a space, or given) and ``shapes``."""

    def __init__(self, obj: GameObject, body: pymunk.Body, shapes: list[pymunk.Shape], hit_points: float):
        self.id, self.kind, self.type, self.shape = obj.id, obj.kind, obj.type, obj.shape
        self.body, self.shapes = body, shapes
        self.mass, self.moment = body.mass, body.moment  # bounds on its speed from its kinetic energy
        self.constraints: list[pymunk.Constraint] = []
        self.hit_points = hit_points
        self.alive = True
        self.collided = False  # birds: has it hit anything yet
        self.rolls = all(isinstance(s, pymunk.Circle) for s in shapes)  # a disc: gets rolling resistance
        for s in shapes:
            s.entity = self

    def material(self) -> str:
        """Row key of the damage table for what this body is made of."""
        return "pig" if self.kind == "pig" else (self.type if self.kind == "block" else "wood")


def split_due(pending: list[tuple[float, Entity]], now: float) -> tuple[list[Entity], list[tuple[float, Entity]]]:
    """(the live entities due by ``now``, the live rest still pending) of a list of (time, entity)."""
    due = [e for at, e in pending if at <= now + 1e-9 and e.alive]
    return due, [(at, e) for at, e in pending if at > now + 1e-9 and e.alive]
