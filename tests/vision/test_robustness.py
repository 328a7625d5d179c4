"""Perturbed screenshots (JPEG 60, noise sigma 6, 1-px blur, brightness +-10 %) of a few
fixed frames give the same objects as the clean frames, and the same sling."""

import math

import pytest

from arena.sim.birds import World, load_bundled
from arena.sim.birds.camera import Camera
from arena.sim.birds.render import screenshot
from arena.vision import segment
from arena.vision.perturb import PERTURBATIONS
from tests.vision.frames import catalogue, frame


def fixed_frames():
    lvl, objs = catalogue()
    yield "catalogue", frame(objs, lvl, waiting=("yellow", "blue", "red")), Camera.of(lvl)
    for pack, name in (("tutorial", "02-blue-ice"), ("tutorial", "07-hills")):
        world = World(load_bundled(pack, name))
        yield name, screenshot(world), world.camera


FRAMES = list(fixed_frames())


def kinds(scene):
    return sorted((o.type.label, o.shape.value) for o in scene.objects)


@pytest.mark.parametrize("perturbation", sorted(PERTURBATIONS))
@pytest.mark.parametrize("name, image, camera", FRAMES, ids=[f[0] for f in FRAMES])
def test_same_objects_under_perturbation(perturbation, name, image, camera):
    clean = segment(image)
    seen = segment(PERTURBATIONS[perturbation](image, 7))
    assert kinds(seen) == kinds(clean)
    for o in clean.objects:  # every object where it was, within 2 px
        assert min(math.dist(o.centre, p.centre) for p in seen.objects if p.type is o.type) < 2.0
    assert abs(seen.sling.scale - camera.scale) <= 1
    assert seen.sling_bird is not None and seen.sling_bird.type is clean.sling_bird.type
    assert [b.type for b in seen.queue] == [b.type for b in clean.queue]
    assert abs(seen.ground - clean.ground) <= 1
