"""Vision never raises on an array: garbage gives an empty Scene that says why."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from arena.vision import palette, segment


def frames():
    rng = np.random.default_rng(0)
    sky = np.empty((480, 840, 3), np.uint8)
    sky[:] = palette.SKY
    yield "black", np.zeros((480, 840, 3), np.uint8)
    yield "white", np.full((480, 840, 3), 255, np.uint8)
    yield "sky only", sky
    yield "uniform noise", rng.integers(0, 256, (480, 840, 3), dtype=np.uint8)
    yield "noisy sky", np.clip(sky + rng.normal(0, 40, sky.shape), 0, 255).astype(np.uint8)
    blocks = rng.integers(0, 256, (24, 42, 3), dtype=np.uint8)
    yield "random blocks", np.kron(blocks, np.ones((20, 20, 1), np.uint8))
    yield (
        "palette confetti",
        np.array([c for c in vars(palette).values() if isinstance(c, tuple) and len(c) == 3], np.uint8)[
            rng.integers(0, 20, (480, 840))
        ],
    )


@pytest.mark.parametrize("name, image", list(frames()), ids=[f[0] for f in frames()])
def test_garbage_frames(name, image):
    scene = segment(image)
    assert scene.sling is None
    assert scene.reason
    if name != "sky only":  # the menu screen is our sky with nothing on it: a scene without a sling
        assert scene.empty


@pytest.mark.parametrize(
    "thing",
    [
        None,
        "picture",
        np.zeros((480, 840)),
        np.zeros((480, 840, 2), np.uint8),
        np.zeros((4, 4, 3), np.uint8),
        np.full((480, 840, 3), np.nan),
        np.zeros((480, 840, 3), np.float64),
        np.zeros((480, 840, 4), np.uint8),
        np.zeros((0, 840, 3), np.uint8),
    ],
)
def test_wrong_inputs(thing):
    scene = segment(thing)
    assert scene.empty and scene.reason


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(arrays(np.uint8, st.tuples(st.integers(1, 64), st.integers(1, 96), st.sampled_from([3, 4]))))
def test_any_small_array(image):
    segment(image)  # never raises


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(0.0, 1.0))
def test_sky_with_random_rectangles(seed, density):
    rng = np.random.default_rng(seed)
    img = np.empty((480, 840, 3), np.uint8)
    img[:] = palette.SKY
    for _ in range(int(60 * density)):
        x, y = rng.integers(0, 840), rng.integers(0, 480)
        w, h = rng.integers(1, 80), rng.integers(1, 80)
        img[y : y + h, x : x + w] = rng.integers(0, 256, 3)
    segment(img)  # never raises; whatever it finds is a valid Scene
