"""The AIBIRDS planner model written out from docs/vision.md (section 6), for tests to aim with.

Independent of the simulator's own code: tables and formulas are copied from
docs/vision.md.
"""

import math

from arena.sim.birds import from_dict

# docs/vision.md section 6: breakpoints L (rad), corrections C (rad), speeds V (normalised)
L = [0.130, 0.215, 0.296, 0.381, 0.476, 0.567, 0.657, 0.741, 0.832, 0.924, 1.014, 1.106, 1.197]
C = [0.052, 0.057, 0.063, 0.066, 0.056, 0.054, 0.050, 0.053, 0.042, 0.038, 0.034, 0.029, 0.025]
V = [2.900, 2.880, 2.866, 2.838, 2.810, 2.800, 2.790, 2.773, 2.763, 2.745, 2.740, 2.735, 2.730]


def flight_angle(theta_r):
    """Release -> flight: minus C[i-1] for the first i >= 1 with L[i-1] < theta_r < L[i], else C[12]."""
    for i in range(1, 13):
        if L[i - 1] < theta_r < L[i]:
            return theta_r - C[i - 1]
    return theta_r - C[12]


def release_angle(phi):
    """Flight -> release: plus C[i-1] by the same search on the flight angle."""
    for i in range(1, 13):
        if L[i - 1] < phi < L[i]:
            return phi + C[i - 1]
    return phi + C[12]


def speed(phi, factor=1.005):
    """By the flight angle: V[0] below L[0], else V[i-1] for the first i >= 1 with phi < L[i], else V[12]."""
    if phi < L[0]:
        return V[0] * factor
    for i in range(1, 13):
        if phi < L[i]:
            return V[i - 1] * factor
    return V[12] * factor


def sling(box):
    """Scale and reference point of a sling box (docs/vision.md, section 5)."""
    x, y, w, h = box
    return w + h, (int(x + 0.5 * w), int(y + 0.65 * w))  # java.awt.Point: truncated


def parabola(release_deg, stretch=1.0):
    """(a, b) of y_n = a x_n^2 + b x_n for a release angle (degrees) and drag / (0.4 s)."""
    return parabola_rad(math.radians(release_deg), stretch)


def parabola_rad(theta_r, stretch=1.0):
    """(a, b) of y_n = a x_n^2 + b x_n for a release angle (radians) and drag / (0.4 s)."""
    phi = flight_angle(theta_r)
    v = speed(phi) * min(1.0, stretch)
    ux, uy = v * math.cos(phi), v * math.sin(phi)
    return -0.5 / ux**2, uy / ux


def pullback_ms(release_deg, stretch=1.0):
    """The tap clock's lead (docs/vision.md section 6's tap formula): the bird starts 0.4 s back along
    its flight, 0.4 cos(phi) / ux = 0.4 / v time units of 815 ms before the reference point."""
    return 0.4 * 815 / (speed(flight_angle(math.radians(release_deg))) * min(1.0, stretch))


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
    return from_dict(
        {
            "format": "arena-birds-level",
            "version": 1,
            "name": "test",
            "world": {"width": width, "height": height, "ground": 1.0},
            "sling": {"x": 3.0, "y": 1.0},
            "birds": list(birds),
            "stars": [1000, 2000, 3000],
            "pigs": [dict(p) for p in pigs] or [{"size": "small", "x": width - 0.5, "y": 1.25}],
            "blocks": [dict(b) for b in blocks],
            "tnt": [dict(t) for t in tnt],
            "hills": [dict(h) for h in hills],
            "platforms": [dict(p) for p in platforms],
        }
    )
