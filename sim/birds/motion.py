"""Which bodies move, read for all of them at once (``pymunk.batch``).

A fresh space's first steps begin every resting contact anew; the world looks at none of
them while no two bodies can meet fast enough for an impact (``World._quiet_step``); and
the settle check, once the body it last found moving has stopped, looks only at the bodies
that may still move (``World._calm``). One batch read of the velocities tells either for a
160-body level in about 8 us, where reading each body in Python takes about 70 us
(``benchmarks/sim_birds.py``).

:func:`faster_than` returns a superset: bodies up to ``MARGIN`` below the limits are in it
too, so that a caller that needs a strict bound has one whatever NumPy's rounding.

>>> import pymunk
>>> space = pymunk.Space()
>>> bodies = [pymunk.Body(1, 1) for _ in range(3)]
>>> bodies[1].velocity, bodies[2].velocity = (0.0, 2.0), (0.6, -0.8)
>>> space.add(*bodies)
>>> index = {b.id: i for i, b in enumerate(bodies)}
>>> sorted(index[i] for i in faster_than(space, 1.5)), sorted(index[i] for i in faster_than(space, 0.9995))
([1], [1, 2])
>>> bodies[0].angular_velocity = -1.5
>>> faster_than(space, 2.5, spin=1.6), [index[i] for i in faster_than(space, 2.5, spin=1.0)]
([], [0])
"""

from __future__ import annotations

import math

import numpy as np
import pymunk
import pymunk.batch

MARGIN = 1e-3  # relative: bodies this much slower than the limit are returned too

_FIELDS = pymunk.batch.BodyFields.BODY_ID | pymunk.batch.BodyFields.VELOCITY | pymunk.batch.BodyFields.ANGULAR_VELOCITY
_LAYOUT = pymunk.batch.get_body_layout(_FIELDS)
_STRIDE = _LAYOUT.float_stride
_VX = _LAYOUT[pymunk.batch.BodyFields.VELOCITY][0]
_W = _LAYOUT[pymunk.batch.BodyFields.ANGULAR_VELOCITY][0]


def faster_than(space: pymunk.Space, speed: float, spin: float = math.inf) -> list[int]:
    """``Body.id`` of every body in ``space`` (sleeping ones too) faster than ``speed`` or
    turning faster than ``spin`` (rad/s), and of some up to ``MARGIN`` below either."""
    buffer = pymunk.batch.Buffer()
    pymunk.batch.get_space_bodies(space, _FIELDS, buffer)
    rows = np.frombuffer(buffer.float_buf(), dtype=np.float64).reshape(-1, _STRIDE)
    squares = rows * rows
    fast = squares[:, _VX] + squares[:, _VX + 1] > (speed * (1 - MARGIN)) ** 2
    if spin < math.inf:
        fast |= squares[:, _W] > (spin * (1 - MARGIN)) ** 2
    return np.frombuffer(buffer.int_buf(), dtype=np.uintp)[fast].tolist()
