"""The AIBIRDS planner model written out from the spec (section 3), for tests to aim with.

Independent of the simulator's own code: tables and formulas are copied from
shared/spec/aibirds.md.
"""

import math

from sim.birds import from_dict

RELEASE = list(range(10, 71, 5))
CORRECTION = [0.052, 0.057, 0.063, 0.066, 0.056, 0.054, 0.050, 0.053, 0.042, 0.038, 0.034, 0.029, 0.025]
SPEED = [2.900, 2.880, 2.866, 2.838, 2.810, 2.800, 2.790, 2.773, 2.763, 2.745, 2.740, 2.735, 2.730]


def interp(deg, table):
    """Linear between the tabulated release angles, held constant beyond 10 and 70 degrees."""
    deg = min(max(deg, RELEASE[0]), RELEASE[-1])
    i = min(max(0, int((deg - 10) // 5)), len(table) - 2)
    f = (deg - RELEASE[i]) / 5
    return table[i] + f * (table[i + 1] - table[i])


def sling(box):
    """Scale and reference point of a sling box (spec section 2)."""
    x, y, w, h = box
    return w + h, (int(x + 0.5 * w), int(y + 0.65 * w))  # java.awt.Point: truncated


def parabola(release_deg, stretch=1.0):
    """(a, b) of y_n = a x_n^2 + b x_n for a release angle and drag / (0.4 s)."""
    phi = math.radians(release_deg) - interp(release_deg, CORRECTION)
    v = interp(release_deg, SPEED) * 1.005 * min(1.0, stretch)
    ux, uy = v * math.cos(phi), v * math.sin(phi)
    return -0.5 / ux**2, uy / ux


def drag(release_deg, scale, stretch=1.0):
    """(dx, dy) of a shot with this release angle and drag length stretch * 0.4 s."""
    d = 0.4 * scale * stretch
    t = math.radians(release_deg)
    return -d * math.cos(t), d * math.sin(t)


def descending_x(release_deg, box, py):
    """Screen x where the path comes down through screen height py (pixels)."""
    s, (rx, ry) = sling(box)
    a, b = parabola(release_deg)
    yn = -(py - ry) / s
    xn = (-b - math.sqrt(b * b + 4 * a * yn)) / (2 * a)  # the larger root of a x^2 + b x - yn = 0
    return rx + xn * s


def level(pigs=(), blocks=(), tnt=(), birds=("red",), width=21.0, height=12.0, hills=(), platforms=()):
    return from_dict({"format": "arena-birds-level", "version": 1, "name": "test",
                      "world": {"width": width, "height": height, "ground": 1.0},
                      "sling": {"x": 3.0, "y": 1.0}, "birds": list(birds), "stars": [1000, 2000, 3000],
                      "pigs": [dict(p) for p in pigs] or [{"size": "small", "x": width - 0.5, "y": 1.25}],
                      "blocks": [dict(b) for b in blocks], "tnt": [dict(t) for t in tnt],
                      "hills": [dict(h) for h in hills], "platforms": [dict(p) for p in platforms]})
