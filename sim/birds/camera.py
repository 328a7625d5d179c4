"""The fixed, fully-zoomed-out view: world units <-> screenshot pixels, and the sling box.

The camera fits the whole world into the 840 x 480 frame, bottom-left aligned:
``px = x * ppu``, ``py = 480 - y * ppu`` with ``ppu = min(840 / width, 480 / height)``
pixels per world unit. The sling is drawn as a ``SLING_WIDTH x SLING_HEIGHT`` world-unit
post (whole pixels, at least 11 x 12).

``sling_box`` is the box the original AIBIRDS vision (MBR) reports for that post, to
the pixel: its flood fill grows a ``java.awt.Rectangle`` by points, so the box of a
W0 x H0 post is ``w = W0 - 1`` by ``h = H0 - 1``; it then adds the rectangle
``(x - w/10, y - h/3, w/10*12, h/3*4)`` in integer arithmetic (the vision
contract's "x - w/10, y - h/3, 1.2 w, 4 h/3"). From the box come the planner's scene
scale ``s = width + height`` and its reference point ``(int)(x + 0.5 w), (int)(y + 0.65 w)``
(docs/vision.md, section 5; the planner returns a ``java.awt.Point``), and from those the physics
constants that make the planner's model true (docs/vision.md, section 6): gravity
``s / 0.815^2`` px/s^2 and launch speed ``v * s / 0.815`` px/s. Because an original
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

SCREEN_WIDTH, SCREEN_HEIGHT = 840, 480
SLING_WIDTH, SLING_HEIGHT = 0.3, 1.1  # world units (ours)
TIME_UNIT = 0.815  # seconds per normalised planner time unit (docs/vision.md, section 6)

Box = tuple[int, int, int, int]  # x, y, width, height in pixels, origin top-left


@dataclass(frozen=True)
class Camera:
    ppu: float
    sling_drawn: Box  # the sling post as drawn
    sling_box: Box  # as the original vision reports it

    @classmethod
    def fit(cls, world: World, sling: Sling) -> "Camera":
        ppu = min(SCREEN_WIDTH / world.width, SCREEN_HEIGHT / world.height)
        w0 = max(11, round(SLING_WIDTH * ppu))
        h0 = max(12, round(SLING_HEIGHT * ppu))
        left = round(sling.x * ppu - w0 / 2)
        top = round(SCREEN_HEIGHT - sling.y * ppu) - h0
        return cls(ppu, (left, top, w0, h0), mbr_sling_box((left, top, w0, h0)))

    @classmethod
    def of(cls, level: Level) -> "Camera":
        return cls.fit(level.world, level.sling)

    @property
    def scale(self) -> int:
        """The planner's scene scale s = sling box width + height (pixels)."""
        return self.sling_box[2] + self.sling_box[3]

    @property
    def reference_point(self) -> tuple[int, int]:
        """Where the bird sits on the sling and leaves from (screen pixels)."""
        x, y, w, _ = self.sling_box
        return (int(x + 0.5 * w), int(y + 0.65 * w))

    def to_screen(self, x: float, y: float) -> tuple[float, float]:
        return (x * self.ppu, SCREEN_HEIGHT - y * self.ppu)

    def to_world(self, px: float, py: float) -> tuple[float, float]:
        return (px / self.ppu, (SCREEN_HEIGHT - py) / self.ppu)

    @property
    def gravity(self) -> float:
        """Gravity in world units/s^2: s / 0.815^2 px/s^2 (docs/vision.md, section 6)."""
        return self.scale / TIME_UNIT**2 / self.ppu

    def world_speed(self, v: float) -> float:
        """A normalised planner speed v in world units/s: v * s / 0.815 px/s."""
        return v * self.scale / TIME_UNIT / self.ppu


def mbr_sling_box(drawn: Box) -> Box:
    """The sling box the original MBR vision reports for a drawn post (see the module doc)."""
    x, y, w0, h0 = drawn
    w, h = w0 - 1, h0 - 1  # a Rectangle grown point by point spans max - min
    ex, ey, ew, eh = x - w // 10, y - h // 3, w // 10 * 12, h // 3 * 4
    x1, y1 = min(x, ex), min(y, ey)
    x2, y2 = max(x + w, ex + ew), max(y + h, ey + eh)
    return (x1, y1, x2 - x1, y2 - y1)
