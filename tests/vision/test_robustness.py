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


@pytest.mark.parametrize("perturbation", sorted(PERTURBATIONS))
def test_narrow_ice_keeps_its_width(perturbation):
    """tutorial/02-blue-ice stands ice columns 9 px wide: a blurred outline with the fill's
    border row is of the blue bird's colour, which must not eat the fill: every side within
    8 % of the clean frame's (a 9 px column seen 6 px wide has an IoU under 0.7)."""
    name, image, _ = FRAMES[1]
    clean = segment(image)
    seen = segment(PERTURBATIONS[perturbation](image, 7))
    for o in clean.objects:
        p = min((p for p in seen.objects if p.type is o.type), key=lambda p: math.dist(o.centre, p.centre))
        assert all(abs(a - b) <= 0.08 * b for a, b in zip(p.size, o.size)), (o, p)
    assert not [b for b in seen.birds if b.colour == "blue" and b not in (*seen.queue, seen.sling_bird)]


@pytest.mark.parametrize("perturbation", sorted(PERTURBATIONS))
def test_black_bird_on_the_sling(perturbation):
    """The black bird on the sling sits between the fork's prongs (docs/vision.md, section 10):
    blurred beside it they are of its mark's colour, and JPEG breaks its dark rim."""
    world = World(load_bundled("episode-1", "05-stone-cold"))
    seen = segment(PERTURBATIONS[perturbation](screenshot(world), 7))
    assert seen.sling_bird is not None and seen.sling_bird.colour == "black"
    assert math.dist(seen.sling_bird.centre, world.camera.reference_point) <= 1.0
    assert [b.colour for b in seen.queue] == [b.colour for b in segment(screenshot(world)).queue]
