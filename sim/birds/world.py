"""One game of one level: the pymunk world, shots, damage, explosions and the score.

>>> from arena.sim.birds import load_bundled
>>> world = World(load_bundled("tutorial", "01-first-shot"), seed=0)
>>> world.state, world.waiting[0]
('PLAYING', 'red')

A shot (``World.shoot``) launches the next bird the way the AIBIRDS planner assumes
(``vision.planner_model``) and steps the world until it has settled: every dynamic body
slower than ``SETTLED_SPEED`` for ``SETTLED_CHECKS`` checks in a row (or asleep), or
``MAX_SHOT_SECONDS`` after release. A bird vanishes ``BIRD_LIFETIME`` seconds after its
first impact, as in the game; when the shot is over the birds leave the scene and
the outcome is decided: WON when no pig remains (each unused bird scores 10,000),
LOST when no bird remains.

Damage follows Science Birds: it is dealt once per collision, when two bodies start
touching faster than ``MIN_IMPACT_SPEED``, from the impulse the solver applied in that
first step of contact (read after the step from the contact's arbiter). Resting
contacts are never re-read, which keeps the per-step cost of damage near zero
(``benchmarks/sim_birds.py``).

What a shot costs besides pymunk's own steps is kept small without changing a result:
the contact callback reads each contact once, and the contact normal only when the two
bodies' relative speed could make an impact (``contacts.is_impact``); in the first steps
of a fresh space, which begin every resting contact anew, only the birds' contacts are
looked at while nothing else is fast enough for an impact (``_quiet_step``, one
``pymunk.batch`` read); the settle check asks the bodies that may be moving one at a
time (each by its kinetic energy first, ``_moving``), dropping those found still, and
names them again (on a large level, by one batch read) only when none is left; a shot is
played by one ``advance`` call; and the space a shot leaves is rebuilt (``_fresh_space``)
when it is next used, so a search's trial shot, whose world is dropped, never pays for it.
"""

from __future__ import annotations

import math
import pickle

import numpy as np
import pymunk

from arena.sim.birds import abilities
from arena.sim.birds.camera import Camera
from arena.sim.birds.contacts import MIN_IMPACT_SPEED, is_impact, rolling_resistance
from arena.sim.birds.entity import Entity, split_due
from arena.sim.birds.geometry import object_shapes, terrain_shapes
from arena.sim.birds.launch import Shot, ShotResult
from arena.sim.birds.level import Level
from arena.sim.birds.materials import (
    BIRD,
    BIRD_SCORE,
    BLOCK_SCORE,
    DAMAGE_MULTIPLIER,
    DAMAGE_PER_IMPULSE,
    MATERIALS,
    MIN_DAMAGE,
    PIG,
    PIG_HIT_POINTS,
    PIG_SCORE,
    TNT,
    TNT_TRIGGER,
    block_hit_points,
    damage_points,
)
from arena.sim.birds.motion import faster_than
from arena.sim.birds.objects import (
    GameObject,
    bird_object,
    block_object,
    egg_object,
    level_objects,
    pig_object,
    tnt_object,
)
from arena.sim.birds.physics import PHYSICS, Physics
from arena.vision import planner_model

DT = 1 / 60  # simulated seconds per step
SETTLED_SPEED = 0.05  # world units/s (about 2 px/s)
SETTLED_SPIN = 0.3  # rad/s
SETTLED_CHECKS = 6  # checks, every CHECK_EVERY steps
CHECK_EVERY = 6
BATCH_CALM = 32  # bodies from which one batch read names the movers faster than looking at each
MAX_SHOT_SECONDS = 15.0
MAX_SHOT_STEPS = round(MAX_SHOT_SECONDS / DT) + 1  # (the clock sums DT, which may leave it an ulp short)
BIRD_LIFETIME = 5.0  # s after its first impact a bird vanishes, as in the game
SLEEP_TIME = 0.4
QUIET_STEPS = 5  # first steps on a fresh space that look for contacts only around birds (``_quiet_step``)
DEBRIS_DAMPING = 0.8  # space damping once the bird has hit something (1 = none, in flight)
_STILL_MARGIN = 1 - 1e-9  # (``_moving``) an energy this far below a bound is below it whatever the rounding
_STILL_SPEED, _STILL_SPIN = SETTLED_SPEED**2 * _STILL_MARGIN, SETTLED_SPIN**2 * _STILL_MARGIN

PLAYING, WON, LOST = "PLAYING", "WON", "LOST"
_SHOT_BIRDS = 1  # shape-filter group: birds (and eggs) of a shot never collide with each other
_SHOT_KINDS = ("bird", "egg")  # what a shot puts in flight
_BIRD_SHAPES = 1  # collision type of birds and eggs, for the quiet steps' handler
_TERRAIN = 0b10  # shape-filter category of terrain
_MOVABLE = pymunk.ShapeFilter(mask=pymunk.ShapeFilter.ALL_MASKS() ^ _TERRAIN)  # queries for bodies only


class World:
    """The running game of one level (deterministic for a given level, seed and shots).

    ``shot_noise`` (degrees, default 0: exact) makes shots not quite repeatable, as the
    real game's are: each launch turns the flight angle by a Gaussian error with that
    standard deviation, drawn from the world's seeded generator."""

    def __init__(self, level: Level, seed: int = 0, shot_noise: float = 0.0):
        if not shot_noise >= 0:
            raise ValueError(f"shot_noise must be a standard deviation >= 0 degrees, not {shot_noise}")
        self.level = level
        self.camera = Camera.of(level)
        self.rng = np.random.default_rng(seed)
        self.shot_noise = shot_noise
        self._space = self._new_space()
        self._stale_space = False  # a shot has ended: rebuild the space before it is used again
        self.entities: dict[int, Entity] = {}
        self._by_body: dict[int, Entity] | None = None  # the entities by ``Body.id`` (``_entity_of``)
        for obj in level_objects(level):
            self._add(obj)
        self._next_id = len(self.entities)
        self.waiting: list[str] = list(level.birds)
        self.score = 0
        self.time = 0.0
        self.state = PLAYING
        self.trajectory: list[tuple[float, float]] = []  # world points of the last shot's bird
        self.destroyed: list[dict] = []  # everything destroyed, in order
        self._contacts: list[tuple[Entity | None, Entity | None, pymunk.Arbiter]] = []  # begun this step
        self._blasts: list[tuple[tuple[float, float], str]] = []
        self._tap_at: float | None = None
        self._flying: Entity | None = None
        self._fuses: list[tuple[float, Entity]] = []  # (sim time, black bird) of pending explosions
        self._expiring: list[tuple[float, Entity]] = []  # (sim time, bird) when a landed bird vanishes
        self._steps = 0
        self._release_time: float | None = None  # sim time of the release, while a shot is in progress
        self._calm_checks = 0
        self._movers: list[Entity] = []  # the bodies _calm may still find moving, the last looked at first
        self._quiet_steps = QUIET_STEPS
        self._shot_start = (0, 0)  # score and destroyed count before the shot
        self.last_result: ShotResult | None = None

    # -- building -------------------------------------------------------------------

    @property
    def physics(self) -> Physics:
        """The level's physics profile (``sim.birds.physics``)."""
        return PHYSICS[self.level.physics]

    def _new_space(self) -> pymunk.Space:
        """An empty pymunk space with the level's terrain and our solver settings."""
        physics = self.physics
        space = pymunk.Space()
        space.gravity = (0.0, -self.camera.gravity)
        space.iterations = physics.iterations
        space.collision_slop = 0.002
        space.sleep_time_threshold = SLEEP_TIME
        space.idle_speed_threshold = SETTLED_SPEED
        for s in terrain_shapes(self.level, space.static_body):
            s.friction, s.elasticity, s.entity = physics.friction["terrain"], physics.elasticity["terrain"], None
            s.filter = pymunk.ShapeFilter(categories=_TERRAIN)
            space.add(s)
        space.on_collision(begin=_on_begin, data=self)
        return space

    @property
    def space(self) -> pymunk.Space:
        """The pymunk space of the game: after a shot, a fresh one (``_fresh_space``) once it is used."""
        if self._stale_space:
            self._fresh_space()
        return self._space

    def _fresh_space(self) -> None:
        """Move every body into a new space, in id order, forgetting pymunk's contact cache.

        Done between shots (when the space is next used), so a snapshot (which pymunk
        rebuilds without its cache) and the world it was taken from continue exactly alike.
        """
        space, old = self._new_space(), self._space
        for e in sorted(self.entities.values(), key=lambda e: e.id):
            old.remove(e.body, *e.shapes, *e.constraints)
            space.add(e.body, *e.shapes)
            e.constraints = rolling_resistance(e, space)
            space.add(*e.constraints)
        self._space, self._stale_space, self._quiet_steps = space, False, QUIET_STEPS

    def _add(self, obj: GameObject, velocity: tuple[float, float] = (0.0, 0.0)) -> Entity:
        if obj.kind == "block":
            mat, hp, surface = MATERIALS[obj.type], block_hit_points(obj.shape, obj.type), obj.type
        elif obj.kind == "pig":
            mat, hp, surface = PIG, PIG_HIT_POINTS[obj.type], "pig"
        elif obj.kind == "tnt":
            mat, hp, surface = TNT, TNT_TRIGGER, "tnt"
        else:
            mat, hp, surface = BIRD, math.inf, "bird"
        body = pymunk.Body()
        body.position, body.angle, body.velocity = (obj.x, obj.y), obj.angle, velocity
        physics = self.physics
        shapes = object_shapes(obj, body, physics.name)
        friction, elasticity = physics.friction[surface], physics.elasticity[surface]
        for s in shapes:
            s.density, s.friction, s.elasticity = mat.density, friction, elasticity
            if obj.kind in ("bird", "egg"):
                s.filter, s.collision_type = pymunk.ShapeFilter(group=_SHOT_BIRDS), _BIRD_SHAPES
        self.space.add(body, *shapes)  # gives the body its mass and moment from the densities
        entity = Entity(obj, body, shapes, hp)
        entity.constraints = rolling_resistance(entity, self.space)
        self.space.add(*entity.constraints)
        self.entities[obj.id] = entity
        return entity

    def new_id(self) -> int:
        self._next_id += 1
        return self._next_id - 1

    def add_bird(self, bird: str, pos, velocity) -> Entity:
        return self._add(bird_object(self.new_id(), bird, *pos), velocity)

    def add_egg(self, pos, velocity) -> Entity:
        return self._add(egg_object(self.new_id(), *pos), velocity)

    # -- the ground truth -------------------------------------------------------------

    def objects(self) -> list[GameObject]:
        """Every movable object now, in world units (for the renderer, tests and symbolic mode)."""
        if self._stale_space:
            self._fresh_space()  # which re-centres each body on its mass (an ulp): as before, seen by all
        out = []
        for e in self.entities.values():
            (x, y), a = e.body.position, e.body.angle
            if e.kind == "block":
                out.append(block_object(e.id, e.shape, e.type, x, y, a, self.physics.name))
            elif e.kind == "pig":
                out.append(pig_object(e.id, e.type, x, y, a, self.physics.name))
            elif e.kind == "tnt":
                out.append(tnt_object(e.id, x, y, a))
            elif e.kind == "bird":
                out.append(bird_object(e.id, e.type, x, y, a))
            else:
                out.append(egg_object(e.id, x, y))
        return out

    @property
    def pigs_left(self) -> int:
        return sum(e.kind == "pig" for e in self.entities.values())

    def snapshot(self) -> World:
        """An independent copy to try shots from (restore by using the copy).

        Between shots the copy plays on exactly like this world; taken in the middle of
        a shot it may differ slightly (pymunk does not copy its contact cache)."""
        return World.from_bytes(self.to_bytes())

    def __getstate__(self) -> dict:
        if self._stale_space:
            self._fresh_space()  # a copy of the state the world plays on from
        return {**self.__dict__, "_by_body": None}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)  # (a copied body has a new ``Body.id``: ``_by_body`` is None)

    def to_bytes(self) -> bytes:
        """This world as bytes (a pickle), to keep many states cheaply; see ``from_bytes``."""
        return pickle.dumps(self, protocol=pickle.HIGHEST_PROTOCOL)

    @staticmethod
    def from_bytes(data: bytes) -> World:
        """A world from ``to_bytes``: taken between shots, it plays on exactly like the original."""
        world = pickle.loads(data)
        world._fresh_space()
        return world

    # -- shots ------------------------------------------------------------------------

    def shoot(self, shot: Shot) -> ShotResult:
        """Launch the next bird with ``shot`` and simulate until the world has settled."""
        self.begin_shot(shot)
        self.advance(MAX_SHOT_STEPS)
        assert self.last_result is not None and not self.shot_in_progress  # a shot ends within MAX_SHOT_STEPS
        return self.last_result

    def begin_shot(self, shot: Shot) -> Entity:
        """Start a shot: wait ``t1`` ms, launch the bird (returned). Then call ``advance`` until it is over."""
        if self.state != PLAYING or not self.waiting or self.shot_in_progress:
            raise RuntimeError(
                f"cannot shoot: the game is {self.state}"
                + (" and a shot is in progress" if self.shot_in_progress else "")
            )
        self._shot_start = (self.score, len(self.destroyed))
        for _ in range(round(shot.t1 / 1000 / DT)):
            self.step()
        bird = self.launch(shot)
        self._release_time, self._calm_checks = self.time, 0
        return bird

    @property
    def shot_in_progress(self) -> bool:
        return self._release_time is not None

    def advance(self, steps: int = 1) -> bool:
        """Up to ``steps`` steps of the shot in progress; True once it is over (and
        ``last_result`` is set), False if it goes on after them.

        Over means settled, ``SETTLED_CHECKS`` calm checks in a row, or ``MAX_SHOT_SECONDS``
        after the release (at most ``MAX_SHOT_STEPS`` steps)."""
        if self._release_time is None:
            return True
        for _ in range(steps):
            self.step()
            if self._steps % CHECK_EVERY == 0:
                self._calm_checks = self._calm_checks + 1 if self._calm() else 0
            if self._calm_checks >= SETTLED_CHECKS or self.time >= self._release_time + MAX_SHOT_SECONDS - 1e-9:
                break
        else:
            return False
        seconds, self._release_time = self.time - self._release_time, None
        trajectory = [self.camera.to_screen(x, y) for x, y in self.trajectory]
        self._end_shot()
        score0, destroyed0 = self._shot_start
        self.last_result = ShotResult(
            self.score,
            self.score - score0,
            self.state,
            self.pigs_left,
            len(self.waiting),
            self.destroyed[destroyed0:],
            trajectory,
            seconds,
        )
        return True

    def launch(self, shot: Shot) -> Entity:
        """Put the next bird in flight from the reference point (docs/vision.md, section 6).

        The planner's path is the exact parabola from the reference point. pymunk moves
        a body with its velocity before adding gravity's, so after n steps it lies
        ``g * t * dt / 2`` above the parabola (t = n dt); launching with ``g * dt / 2``
        less upward speed puts every step exactly on it. The tap ``t2`` counts from the
        release, which the 2014 tap formula puts ``pullback_ms`` before the bird passes the
        reference point (it starts 0.4 s back along its flight), so a 2014 agent's tap
        fires where its planner meant it to. With ``shot_noise`` the flight angle (not the
        speed) carries the launch's Gaussian error.
        """
        cam = self.camera
        theta_r = shot.release_angle
        phi = planner_model.flight_angle(theta_r)
        if self.shot_noise:
            phi += math.radians(self.rng.normal(0.0, self.shot_noise))
        v = planner_model.launch_speed(theta_r, shot.drag, cam.scale)
        speed = cam.world_speed(v)
        velocity = (speed * math.cos(phi), speed * math.sin(phi) - cam.gravity * DT / 2)
        bird = self.waiting.pop(0)
        pos = cam.to_world(*cam.reference_point)
        entity = self.add_bird(bird, pos, velocity)
        self.trajectory = [pos]
        self._flying = entity
        pullback = planner_model.pullback_ms(v) if v > 0 else 0.0
        self._tap_at = self.time + (shot.t2 - pullback) / 1000 if shot.t2 > 0 else None
        return entity

    def _calm(self) -> bool:
        """No explosion or tap pending and every awake body slower than ``SETTLED_SPEED`` (and
        turning slower than 0.3 rad/s). While the world moves one body answers: the bodies
        that may be moving are looked at one by one and those found still dropped, and only
        once none is left are they named again, all of them or, from ``BATCH_CALM`` bodies
        on, those a batch read of the velocities (``motion.faster_than``) finds fast enough;
        the world is calm when a fresh list leaves none moving."""
        if self._blasts or self._fuses or self._tap_at is not None:
            return False
        movers = self._movers
        for fresh in (False, True):
            if fresh:
                flying = self._flying
                if flying is not None and flying.alive and flying.body.velocity.length > SETTLED_SPEED:
                    return False
                if len(self.entities) < BATCH_CALM:
                    movers.extend(reversed(self.entities.values()))
                else:
                    movers.extend(self._entity_of(i) for i in faster_than(self._space, SETTLED_SPEED, SETTLED_SPIN))
            while movers:
                e = movers[-1]
                if e.alive and _moving(e):
                    return False
                movers.pop()
        return True

    def _entity_of(self, body_id: int) -> Entity:
        """The live entity whose body has ``Body.id`` ``body_id`` (a body in the space). The
        table is built when first needed and again when it names a new body or a dead entity
        (whose id a new body may have been given)."""
        entity = self._by_body.get(body_id) if self._by_body is not None else None
        if entity is None or not entity.alive:
            self._by_body = {e.body.id: e for e in self.entities.values()}
            entity = self._by_body[body_id]
        return entity

    def light_fuse(self, bird: Entity, at: float) -> None:
        """The black bird explodes by itself at sim time ``at`` (unless tapped before)."""
        self._fuses.append((at, bird))

    def _end_shot(self) -> None:
        for e in [e for e in self.entities.values() if e.kind in ("bird", "egg")]:
            self.remove_bird(e)
        self._tap_at, self._flying, self._expiring = None, None, []
        self._stale_space = True  # a world that is not played on (a search's trial shot) skips the rebuild
        if self.pigs_left == 0:
            self.score += BIRD_SCORE * len(self.waiting)
            self.state = WON
        elif not self.waiting:
            self.state = LOST

    # -- stepping ---------------------------------------------------------------------

    def settle(self, max_seconds: float) -> float:
        """Let the bodies come to rest with damage off, as a level does while it loads.

        Steps the physics alone (no damage, abilities, removals or score) until
        ``SETTLED_CHECKS`` calm checks in a row or ``max_seconds``; the game clock does
        not run. Bodies do not fall asleep meanwhile: a sleeping body would keep what is
        left of its start penetration. Returns the simulated seconds it took."""
        steps = calm = 0
        space = self.space
        if 0 < self._quiet_steps < QUIET_STEPS:  # settling between two quiet steps ends them
            self._end_quiet_steps()
        space.sleep_time_threshold = math.inf
        space.on_collision(begin=pymunk.empty_callback)  # no damage: contacts are not looked at
        while steps * DT < max_seconds - 1e-9 and calm < SETTLED_CHECKS:
            space.step(DT)
            steps += 1
            if steps % CHECK_EVERY == 0:
                calm = calm + 1 if self._calm() else 0
        space.on_collision(begin=_on_begin, data=self)
        space.sleep_time_threshold = SLEEP_TIME
        return steps * DT

    def step(self) -> None:
        """Advance one step of DT: physics, then damage, abilities, explosions, removals."""
        if self._stale_space:
            self._fresh_space()
        if self._quiet_steps:
            self._quiet_step()
        else:
            self._space.step(DT)
        self.time += DT
        self._steps += 1
        flying = self._flying
        if flying is not None and flying.alive and not flying.collided:
            self.trajectory.append(flying.body.position)
        if self._contacts:
            self._resolve_contacts()
        if self._tap_at is not None and self.time >= self._tap_at - 1e-9:
            self._tap_at = None
            if flying is not None and flying.alive:
                abilities.tap(self, flying)
        if self._fuses:
            due, self._fuses = split_due(self._fuses, self.time)
            for bird in due:
                abilities.tap(self, bird)
        while self._blasts:
            pos, kind = self._blasts.pop(0)
            abilities.explode(self, pos, kind)
        if self._steps % CHECK_EVERY == 0:
            if self._steps % (5 * CHECK_EVERY) == 0:
                self._remove_outside()
            if self._expiring:
                due, self._expiring = split_due(self._expiring, self.time)
                for bird in due:
                    self.remove_bird(bird)

    def _quiet_step(self) -> None:
        """A step of a fresh space (up to ``QUIET_STEPS``), which every resting contact begins
        anew: while no body but the flying bird is faster than ``MIN_IMPACT_SPEED / 2``, no
        two of them can meet as an impact, and only the contacts of birds and eggs are looked
        at. The same impacts, in the same order, at a fraction of the calls. The handlers are
        switched as the quiet steps begin and as they end, not around each step."""
        space, flying = self._space, self._flying
        bird = flying.body.id if flying is not None and flying.alive else None
        if any(i != bird for i in faster_than(space, MIN_IMPACT_SPEED / 2)):
            self._end_quiet_steps()
            space.step(DT)
            return
        if self._quiet_steps == QUIET_STEPS:
            self._quiet_handlers(True)
        self._quiet_steps -= 1
        space.step(DT)
        if not self._quiet_steps:
            self._quiet_handlers(False)

    def _end_quiet_steps(self) -> None:
        """No more quiet steps (their handlers are on once the first has been taken)."""
        if self._quiet_steps < QUIET_STEPS:
            self._quiet_handlers(False)
        self._quiet_steps = 0

    def _quiet_handlers(self, on: bool) -> None:
        """Look only at the contacts of birds and eggs (on), or at every contact (off)."""
        self._space.on_collision(begin=pymunk.empty_callback if on else _on_begin, data=self)
        self._space.on_collision(_BIRD_SHAPES, None, begin=_on_begin if on else pymunk.empty_callback, data=self)

    def _resolve_contacts(self) -> None:
        contacts, self._contacts = self._contacts, []
        for ea, eb, arbiter in contacts:
            if (ea is not None and not ea.alive) or (eb is not None and not eb.alive):
                continue
            # Chipmunk keeps the arbiter of a live contact after the step: this is the
            # impulse applied in the step the contact began
            amount = DAMAGE_PER_IMPULSE * arbiter.total_impulse.length
            if (ea is None or ea.kind not in _SHOT_KINDS) and (eb is None or eb.kind not in _SHOT_KINDS):
                if amount >= MIN_DAMAGE:  # (what ``damage`` deals at all)
                    for this in (ea, eb):
                        if this is not None:
                            self.damage(this, amount, cause="impact")
                continue
            for this, other in ((ea, eb), (eb, ea)):
                if this is None or this.kind in _SHOT_KINDS:
                    continue
                mult = (
                    DAMAGE_MULTIPLIER[other.type][this.material()]
                    if other is not None and other.kind == "bird"
                    else 1.0
                )
                self.damage(this, amount * mult, cause="impact")

    def damage(self, entity: Entity, amount: float, cause: str) -> None:
        """Deal ``amount`` hit points; destroy the body when none are left."""
        if amount < MIN_DAMAGE or not entity.alive:
            return
        entity.hit_points -= amount
        if entity.hit_points > 1e-9:
            self.score += damage_points(amount)
            return
        self.destroy(entity, cause)

    def destroy(self, entity: Entity, cause: str) -> None:
        self._remove(entity)
        points = PIG_SCORE if entity.kind == "pig" else BLOCK_SCORE if entity.kind == "block" else 0
        self.score += points
        x, y = entity.body.position
        self.destroyed.append(
            {
                "id": entity.id,
                "kind": entity.kind,
                "type": entity.type,
                "shape": entity.shape,
                "cause": cause,
                "points": points,
                "at": list(self.camera.to_screen(x, y)),
            }
        )
        if entity.kind == "tnt":
            self.blast((x, y), "tnt blast")

    def blast(self, centre: tuple[float, float], kind: str) -> None:
        """Queue an explosion (applied after the current step, see ``abilities.explode``)."""
        self._blasts.append((centre, kind))

    def remove_bird(self, entity: Entity) -> None:
        """A bird (or egg) leaves the scene: exploded, or the shot is over."""
        if entity.alive:
            self._remove(entity)

    def _remove(self, entity: Entity) -> None:
        entity.alive = False
        self.space.remove(entity.body, *entity.shapes, *entity.constraints)
        del self.entities[entity.id]

    def _remove_outside(self) -> None:
        """Bodies more than 1 unit past a world edge or below the ground leave the game."""
        w, g = self.level.world.width, self.level.world.ground
        far = 1e6
        candidates: set[Entity] = set()
        for bb in (
            pymunk.BB(-far, -far, -1.0, far),
            pymunk.BB(w + 1.0, -far, far, far),
            pymunk.BB(-far, -far, far, g - 1.0),
        ):
            candidates.update(s.entity for s in self.space.bb_query(bb, _MOVABLE))
        for e in sorted(candidates, key=lambda e: e.id):
            x, y = e.body.position
            if e.alive and (x < -1.0 or x > w + 1.0 or y < g - 1.0):
                if e.kind in ("bird", "egg"):
                    self.remove_bird(e)
                else:
                    self.destroy(e, "left the world")


def _moving(e: Entity) -> bool:
    """Awake and faster than ``SETTLED_SPEED`` or turning faster than ``SETTLED_SPIN``. A body
    whose kinetic energy ``m |v|^2 + I w^2`` is below both ``m SETTLED_SPEED^2`` and
    ``I SETTLED_SPIN^2`` is neither, which one call to pymunk tells (the velocity takes three)."""
    b = e.body
    energy = b.kinetic_energy
    if energy < e.mass * _STILL_SPEED and energy < e.moment * _STILL_SPIN:
        return False
    return not b.is_sleeping and (b.velocity.length > SETTLED_SPEED or abs(b.angular_velocity) > SETTLED_SPIN)


def _on_begin(arbiter: pymunk.Arbiter, space: pymunk.Space, world: World) -> None:
    """Chipmunk calls this as two shapes start touching, before the step solves them: an
    impact is kept for ``_resolve_contacts``; a bird's first touch starts its lifetime."""
    a, b = arbiter.shapes
    ea, eb = a.entity, b.entity
    if is_impact(arbiter, ea, eb):
        world._contacts.append((ea, eb, arbiter))
    if ea is not None and ea.kind in _SHOT_KINDS and not ea.collided:
        _first_touch(world, space, ea)
    if eb is not None and eb.kind in _SHOT_KINDS and not eb.collided:
        _first_touch(world, space, eb)


def _first_touch(world: World, space: pymunk.Space, e: Entity) -> None:
    """A bird's (or egg's) first contact: it vanishes ``BIRD_LIFETIME`` later, the debris is damped."""
    e.collided = True
    space.damping = DEBRIS_DAMPING
    world._expiring.append((world.time + BIRD_LIFETIME, e))
    abilities.first_impact(world, e)
