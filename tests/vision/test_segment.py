"""Scene extraction on rendered screenshots of hand-built levels with known objects.

Expected values come from the world geometry (``px = x ppu``, ``py = 480 - y ppu``,
block sizes of docs/level-format.md section 3 and sim.birds.shapes) and the vision contract's sling rule.
"""

import math

import pytest

from arena.sim.birds.camera import Camera
from arena.sim.birds.objects import block_object, pig_object, terrain_objects
from arena.sim.birds.render import queue_layout
from arena.sim.birds.shapes import BIRD_RADIUS, BLOCKS, PIG_RADIUS, TNT_SIZE
from arena.vision import ABType, Shape, segment
from arena.vision.scene import MATERIAL_TYPES
from tests.vision.frames import CATALOGUE, PIGS, TNTS, bird, catalogue, frame, level, screen

PPU = 40.0  # 21 x 12 world units in 840 x 480


def contract_box(drawn):
    """The vision contract: flood-fill box (W0 - 1, H0 - 1), enlarged (x - w/10, y - h/3, 12 w/10, 4 h/3)."""
    x, y, w0, h0 = drawn
    w, h = w0 - 1, h0 - 1
    ex, ey, ew, eh = x - w // 10, y - h // 3, w // 10 * 12, h // 3 * 4
    x1, y1 = min(x, ex), min(y, ey)
    return (x1, y1, max(x + w, ex + ew) - x1, max(y + h, ey + eh) - y1)


@pytest.fixture(scope="module")
def catalogue_scene():
    lvl, objs = catalogue()
    return lvl, objs, segment(frame(objs, lvl, waiting=("yellow", "blue", "red")))


def test_counts_and_materials(catalogue_scene):
    _, _, scene = catalogue_scene
    want = {m: sum(1 for _, mat, *_ in CATALOGUE if mat == m) for m in ("wood", "ice", "stone")}
    got = {m: sum(1 for o in scene.blocks if o.material == m) for m in want}
    assert got == want
    assert len(scene.pigs) == len(PIGS) and len(scene.tnt) == len(TNTS)
    assert scene.reason == "" and not scene.empty


def test_the_parts_not_asked_for_are_left_empty(catalogue_scene):
    lvl, objs, whole = catalogue_scene
    image = frame(objs, lvl, waiting=("yellow", "blue", "red"))
    pigs = segment(image, {"pigs"})
    assert len(pigs.objects) == len(PIGS) and pigs.objects == whole.pigs  # the same pigs, and nothing else
    assert (pigs.hills, pigs.trajectory, pigs.ground) == ((), (), None)
    assert (pigs.sling, pigs.birds) == (whole.sling, whole.birds)  # the sling and the birds always
    assert segment(image, {"blocks", "tnt"}).objects == tuple(o for o in whole.objects if o.type is not ABType.PIG)
    with pytest.raises(ValueError, match="'walls'"):
        segment(image, {"pigs", "walls"})


def _nearest(scene, x, y):
    return min(scene.objects, key=lambda o: math.dist(o.centre, (x, y)))


@pytest.mark.parametrize("shape, material, x, y, rot", CATALOGUE)
def test_every_block_shape(catalogue_scene, shape, material, x, y, rot):
    lvl, _, scene = catalogue_scene
    sx, sy = screen(lvl, x, y)
    o = _nearest(scene, sx, sy)
    spec = BLOCKS[shape]
    assert o.type is MATERIAL_TYPES[material]
    assert o.hollow == bool(spec.hole)
    if spec.kind == "circle":
        assert o.shape is Shape.CIRCLE
        assert math.dist(o.centre, (sx, sy)) < 0.8
        assert o.radius == pytest.approx(spec.radius * PPU, abs=1.0)
    elif spec.kind == "triangle":
        assert o.shape is Shape.TRIANGLE and len(o.vertices) == 3
        corners = [screen(lvl, vx, vy) for vx, vy in block_object(0, shape, material, x, y, math.radians(rot)).vertices]
        for c in corners:  # every drawn corner has a fitted vertex nearby
            assert min(math.dist(c, v) for v in o.vertices) < 2.5
    else:
        assert o.shape is Shape.RECT
        assert math.dist(o.centre, (sx, sy)) < 0.8
        w, h = spec.width * PPU, spec.height * PPU
        long_angle = math.radians(rot) + (math.pi / 2 if h > w else 0.0)
        assert sorted(o.size) == pytest.approx(sorted((w, h)), abs=1.5)
        if abs(w - h) > 1:
            err = (o.angle - long_angle) % math.pi
            assert min(err, math.pi - err) < math.radians(2)


@pytest.mark.parametrize("size, x, y", PIGS)
def test_pigs_are_circles_of_their_size(catalogue_scene, size, x, y):
    lvl, _, scene = catalogue_scene
    sx, sy = screen(lvl, x, y)
    o = _nearest(scene, sx, sy)
    assert o.type is ABType.PIG and o.shape is Shape.CIRCLE
    assert math.dist(o.centre, (sx, sy)) < 0.8
    assert o.radius == pytest.approx(PIG_RADIUS[size] * PPU, abs=1.0)


def test_tnt(catalogue_scene):
    lvl, _, scene = catalogue_scene
    ((x, y, _),) = TNTS
    o = scene.tnt[0]
    assert math.dist(o.centre, screen(lvl, x, y)) < 0.8
    assert o.size == pytest.approx((TNT_SIZE * PPU, TNT_SIZE * PPU), abs=1.0)


def test_sling_box_scale_and_reference_point(catalogue_scene):
    lvl, _, scene = catalogue_scene
    drawn = Camera.of(lvl).sling_drawn  # the post the renderer draws
    box = contract_box(drawn)
    assert scene.sling.drawn == drawn
    assert scene.sling.bbox == box
    assert scene.sling.scale == box[2] + box[3]
    assert scene.sling.reference_point == (int(box[0] + 0.5 * box[2]), int(box[1] + 0.65 * box[2]))


def test_ground_level(catalogue_scene):
    _, _, scene = catalogue_scene
    assert scene.ground == 480 - 1.0 * PPU


def test_birds_on_the_sling_and_in_the_queue(catalogue_scene):
    lvl, _, scene = catalogue_scene
    assert scene.sling_bird.type is ABType.YELLOW_BIRD
    assert [b.colour for b in scene.queue] == ["blue", "red"]
    assert math.dist(scene.sling_bird.centre, scene.sling.reference_point) < 1.5
    for b, (colour, cx, cy, r) in zip(scene.queue, queue_layout(lvl, ["yellow", "blue", "red"])[1:]):
        assert math.dist(b.centre, (cx, cy)) < 1.0 and b.radius == pytest.approx(r, abs=1.0)
    assert scene.flying == ()


@pytest.mark.parametrize("colour", sorted(BIRD_RADIUS))
def test_bird_in_flight(colour):
    lvl = level()
    scene = segment(frame([bird(colour, 10.0, 7.0)], lvl, waiting=("red",)))
    (b,) = scene.flying
    assert b.colour == colour
    assert math.dist(b.centre, screen(lvl, 10.0, 7.0)) < 1.0
    drawn = 2.9 if colour == "blue" else BIRD_RADIUS[colour] * PPU  # blue: vision contract, <= 30 px
    assert b.radius == pytest.approx(drawn, abs=1.0)


def test_trajectory_dots_lie_on_the_drawn_path():
    lvl = level()
    path = [(3.0 + 0.1 * k, 1.3 + 0.3 * (0.1 * k) - 0.01 * (0.1 * k) ** 2) for k in range(120)]
    scene = segment(frame([pig_object(0, "small", 18.0, 1.25)], lvl, trajectory=path))
    assert len(scene.trajectory) >= 30
    for x, y in scene.trajectory:
        wx = x / PPU
        assert min(abs(y - screen(lvl, px, py)[1]) for px, py in path if abs(px - wx) < 0.06) < 2.0


def test_hills_and_platforms_as_polygons():
    hill = {"vertices": [[8, 1], [11, 1], [10, 2.5], [9, 2.5]]}
    platform = {"x": 15, "y": 5, "width": 3, "height": 0.3, "rotation": 0}
    lvl = level(hills=[hill], platforms=[platform])
    scene = segment(frame([], lvl))
    assert len(scene.hills) == 2 and all(h.type is ABType.HILL for h in scene.hills)
    for t in terrain_objects(lvl):
        corners = [screen(lvl, x, y) for x, y in t.vertices]
        h = min(scene.hills, key=lambda o: math.dist(o.centre, corners[0]))
        for c in corners:
            assert min(math.dist(c, v) for v in h.vertices) < 2.0


@pytest.mark.parametrize("ppu", [40.0, 30.0, 24.0])
def test_any_zoom(ppu):
    lvl = level(width=840 / ppu, height=480 / ppu)
    objs = [
        block_object(0, "RectSmall", "wood", 8.0, 1.11, 0.0),
        block_object(1, "RectSmall", "wood", 8.85, 1.11, 0.0),
        block_object(2, "SquareSmall", "ice", 12.0, 1.215, 0.3),
        pig_object(3, "medium", 14.0, 1.35),
    ]
    scene = segment(frame(objs, lvl, waiting=("red", "blue")))
    assert [o.type for o in scene.objects] == [ABType.WOOD, ABType.WOOD, ABType.ICE, ABType.PIG]
    assert scene.sling.bbox == contract_box(Camera.of(lvl).sling_drawn)
    assert scene.ground == round(480 - ppu)
    assert scene.sling_bird.colour == "red" and [b.colour for b in scene.queue] == ["blue"]
