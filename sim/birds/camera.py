"""The fixed, fully-zoomed-out view: world units <-> screenshot pixels, and the sling box.

The camera fits the whole world into the 840 x 480 frame, bottom-left aligned:
``px = x * ppu``, ``py = 480 - y * ppu`` with ``ppu = min(840 / width, 480 / height)``
pixels per world unit. The sling is drawn as a ``SLING_WIDTH x SLING_HEIGHT`` world-unit
post (whole pixels, at least 11 x 12).

``sling_box`` is the box the original AIBIRDS vision (MBR) reports for that post, to
the pixel, and from it come the planner's scene scale and reference point: the sling's
geometry of :mod:`vision.sling_geometry`, which vision measures the same way. From those
come the physics constants that make the planner's model true (docs/vision.md, section 6): gravity
``s / 0.815^2`` px/s^2 and launch speed ``v * s / 0.815`` px/s, 0.815 s being the
planner's time unit (:data:`vision.planner_model.TIME_UNIT_MS`). Because an original
agent computes exactly this box, its planner's model is exact for our world.

>>> from arena.sim.birds.level import World, Sling
>>> cam = Camera.fit(World(21.0, 12.0, 1.0), Sling(3.0, 1.0))
>>> cam.ppu, cam.sling_drawn
(40.0, (114, 396, 12, 44))
>>> cam.sling_box, cam.scale, cam.reference_point
((113, 382, 12, 57), 69, (119, 389))
"""

from __future__ import annotations

from dataclasses import dataclass

from arena.sim.birds.level import Level, Sling, World
from arena.vision import sling_geometry
from arena.vision.planner_model import TIME_UNIT_MS
from arena.vision.sling_geometry import Box

SCREEN_WIDTH, SCREEN_HEIGHT = 840, 480
SLING_WIDTH, SLING_HEIGHT = 0.3, 1.1  # world units (ours)
_TIME_UNIT = TIME_UNIT_MS / 1000  # seconds per normalised planner time unit


@dataclass(frozen=True)
class Camera:
    ppu: float
    sling_drawn: Box  # the sling post as drawn
    sling_box: Box  # as the original vision reports it

    @classmethod
    def fit(cls, world: World, sling: Sling) -> Camera:
        ppu = min(SCREEN_WIDTH / world.width, SCREEN_HEIGHT / world.height)
        w0 = max(11, round(SLING_WIDTH * ppu))
        h0 = max(12, round(SLING_HEIGHT * ppu))
        left = round(sling.x * ppu - w0 / 2)
        top = round(SCREEN_HEIGHT - sling.y * ppu) - h0
        drawn = (left, top, w0, h0)
        return cls(ppu, drawn, sling_geometry.mbr_sling_box(drawn))

    @classmethod
    def of(cls, level: Level) -> Camera:
        return cls.fit(level.world, level.sling)

    @property
    def scale(self) -> int:
        """The planner's scene scale s of the sling box (pixels)."""
        return sling_geometry.scale(self.sling_box)

    @property
    def reference_point(self) -> tuple[int, int]:
        """Where the bird sits on the sling and leaves from (screen pixels)."""
        return sling_geometry.reference_point(self.sling_box)

    def to_screen(self, x: float, y: float) -> tuple[float, float]:
        return (x * self.ppu, SCREEN_HEIGHT - y * self.ppu)

    def to_world(self, px: float, py: float) -> tuple[float, float]:
        return (px / self.ppu, (SCREEN_HEIGHT - py) / self.ppu)

    @property
    def gravity(self) -> float:
        """Gravity in world units/s^2: s / 0.815^2 px/s^2 (docs/vision.md, section 6)."""
        return self.scale / _TIME_UNIT**2 / self.ppu

    def world_speed(self, v: float) -> float:
        """A normalised planner speed v in world units/s: v * s / 0.815 px/s."""
        return v * self.scale / _TIME_UNIT / self.ppu
