"""A greedy shot search on the simulator: for each bird, try a grid of shots on
snapshots of the world and keep the best.

It plays with full knowledge of the simulator (no vision): it is a reference player
for the demo and a winnability check for bundled levels, not an agent.

Candidates: release angles from ``ANGLES`` at full stretch, and for birds with an
ability a few tap times; a candidate's value is (pigs killed, score), so a shot
that wins beats any that does not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim.birds import PLAYING, WON, Level, Shot, ShotResult, World

ANGLES = tuple(range(4, 79, 2))
TAPS_MS = {"red": (0,), "blue": (700, 1000, 1300, 1600), "yellow": (600, 900, 1200, 1500),
           "black": (0,), "white": (700, 1000, 1300, 1600)}


@dataclass(frozen=True)
class Play:
    """One level played: the shots taken and what each did."""

    level: str
    shots: tuple[Shot, ...]
    results: tuple[ShotResult, ...]

    @property
    def won(self) -> bool:
        return bool(self.results) and self.results[-1].outcome == WON

    @property
    def score(self) -> int:
        return self.results[-1].score if self.results else 0


def shot_at(world: World, release_deg: float, tap_ms: int = 0) -> Shot:
    """A full-stretch shot with this release angle, pressed at the reference point,
    in whole pixels as on the wire."""
    cam = world.camera
    drag = 10 * cam.sling_box[3]  # as the original agents drag: far past full stretch
    t = math.radians(release_deg)
    rx, ry = cam.reference_point
    return Shot(rx, ry, round(-drag * math.cos(t)), round(drag * math.sin(t)), 0, tap_ms)


def candidates(world: World) -> list[Shot]:
    bird = world.waiting[0]
    return [shot_at(world, a, tap) for a in ANGLES for tap in TAPS_MS[bird]]


def best_shot(world: World) -> tuple[Shot, ShotResult]:
    """The best candidate for the next bird (ties: the first in candidate order)."""
    pigs = world.pigs_left
    best = None
    for shot in candidates(world):
        result = world.snapshot().shoot(shot)
        value = (pigs - result.pigs_left, result.score)
        if best is None or value > best[0]:
            best = (value, shot, result)
    return best[1], best[2]


def play_greedy(level: Level, seed: int = 0) -> Play:
    """Play a level bird by bird, each time with the best candidate shot."""
    world = World(level, seed)
    shots, results = [], []
    while world.state == PLAYING:
        shot, _ = best_shot(world)
        shots.append(shot)
        results.append(world.shoot(shot))
    return Play(level.name, tuple(shots), tuple(results))
