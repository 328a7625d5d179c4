"""Import Science Birds level files (XML, docs/level-format.md section 7) as our :class:`Level`.

Repair. Published level packs are often not well-formed: ``Camera``, ``Slingshot``
and ``Score`` tags are left unclosed, and the declaration says ``encoding="utf-16"``
over ASCII bytes. Before parsing, the bytes are decoded by their BOM (UTF-8 or
UTF-16; UTF-16 without a BOM is recognised by its zero bytes; anything else is
UTF-8), the XML declaration is blanked out, every ``Camera`` / ``Slingshot`` /
``Score`` start tag is made self-closing and their closing tags are dropped.
Line numbers survive the repair, so parse errors name the file's line. Document
type declarations (entities) are refused.

Mapping. Science Birds puts the origin at the level centre (y up, ground top at
y = -3.5). Our world is framed on the SB camera: W = the camera's ``maxWidth``
(20 without a Camera), H = W * 480 / 840, and with the camera centre (cx, cy)
(default (0, -1))::

    x_ours = x_sb - cx + W / 2        y_ours = y_sb - (cy - H / 2)

Everything - the objects' bounding boxes, the sling post and the ground line -
must lie at least ``MARGIN`` (0.5) inside that frame. If it does not, the frame is
first widened just enough (W = max(maxWidth, content width + 2 MARGIN,
(content height + 2 MARGIN) * 840 / 480), H = W * 480 / 840) and then moved the
least distance from the camera centre that fits everything (cx, cy in the formula
become the centre of the moved frame). ``world.ground`` is y = -3.5 mapped.
Coordinates are rounded to 1e-6.

Elements. The ``Slingshot`` (x, y) is the sling sprite's centre; our sling stands
with its foot at (x, max(ground, y - 1.0)). A ``Platform`` is a static rectangle of
``PLATFORM_SIZE`` times ``|scaleX|`` x ``|scaleY|``, turned by ``rotation`` after
scaling (Unity's order); 0.64 is the side of Science Birds' platform collider (a
0.64 box its loader scales; with 0.62, which some level generators assume, bodies
Science Birds sets near a platform's end fall off it here). Materials are
case-insensitive, type names are exact. Pig types are ``BasicSmall``,
``BasicMedium``, ``BasicBig``; a pig's ``rotation`` is read like a block's. A pig's
``material`` (real files write ``material=""`` or ``"None"`` on pigs and platforms),
the Level's ``width`` (also written ``width ="2"``), the Camera's ``minWidth`` and
``Score highScore`` are ignored;
so are a block's ``scaleX`` / ``scaleY``, which must be numbers but which Science
Birds' loader never reads. ``Trigger`` and ``Horizontal`` elements (bodiless notes a
level generator's fork writes: a point and a flag) are skipped. A Phy-Q novelty
object (``novel_object_N`` as a block, pig or bird type) is refused: novelty objects
are not supported. Errors name the
element by its 0-based index among the elements of its tag, e.g.
``GameObjects/Block[3].material`` (the same index as ``blocks[3]`` in our format;
layout errors from :func:`validate` are renamed so).

Settling. Real files start with bodies 0.010-0.169 units into each other or into
platforms, and some 0.25-0.78 units into the ground; Science Birds' physics pushes
them apart as the level loads. So does the import (:mod:`sim.birds.settle`): bodies
sunk into the ground are lifted onto it, then the level settles with damage off (no
body destroyed, nothing scored) until calm or for at most 5 simulated seconds, and
the bodies' rest positions become the level's (overlaps are not an error). With
``strict``, or for a file with our ``Arena`` extension (an export of a level that is
already overlap-free), the level is taken exactly as written and a start overlap
deeper than 0.01 is an error (``arena levels validate --strict``).

Physics. A level imported from a plain file is played with the ``science-birds``
physics profile (:mod:`sim.birds.physics`: Science Birds' TriangleHole, flat-sided
round blocks and pigs, its friction); one with our ``Arena`` extension with the
profile the extension names (``physics="..."``, default ``arena``), so our own
levels exported and read back play as they were made.

Stars. SB files have no thresholds; with P pigs and B birds they are 5000 P,
5000 P + 10000 floor((B - 1) / 2) and 5000 P + 10000 (B - 1), each raised to at
least 1000 above the previous one.

Our extensions. Science Birds has no hills, level names or star thresholds, and its
loader stops reading at ``</GameObjects>``. What it lacks is written after that, in
``<Arena name="..." stars="10000 20000 30000"><Hill points="x,y x,y ..."/></Arena>``
(SB coordinates; ``physics="science-birds"`` when that is the level's profile); when
an ``Arena`` element is present its name, stars, hills and profile are used, and
``Platform`` elements carrying a ``hill`` attribute (the export's stand-ins for a
hill, so Science Birds shows something there) are skipped. Platform sizes are
rounded to 1e-6 like the coordinates.

Export (:func:`to_science_birds`). The elements come in the order both public loaders
read them, each searching forward from the last (docs/level-format.md, section 7):
``Camera``, ``Score`` (``highScore`` the top star threshold), ``Birds``, ``Slingshot``,
``GameObjects``. The camera is our whole world: ``maxWidth`` =
``minWidth`` = W, x = 0 (the SB origin at the level's horizontal centre), and y
chosen so that our ground maps to SB's -3.5; the sling sprite centre is 1.0 above
its foot; a hill also becomes ``HILL_SLICE``-high platforms, one per run of each
horizontal slice through it. Importing the export gives back an equal level when
(:func:`round_trip_problems`) the world is 840:480 (H = W * 480 / 840 to 1e-6),
everything - objects, terrain, the sling post and the ground line - keeps
``MARGIN`` from the world's edges, and every number is a multiple of 1e-6
(otherwise they come back rounded to 1e-6, or the frame moves as described above).

>>> xml = b'''<?xml version="1.0" encoding="utf-16"?><Level>
... <Camera x="0" y="-1" minWidth="15" maxWidth="17.5">
... <Birds><Bird type="BirdRed"/></Birds><Slingshot x="-5" y="-2.5">
... <GameObjects><Pig type="BasicSmall" x="5" y="-3.275"/></GameObjects></Level>'''
>>> level = parse_science_birds(xml, "demo.xml", strict=True)  # as written, not settled
>>> level.name, level.world, level.sling, level.stars, level.physics
('demo', World(width=17.5, height=10.0, ground=2.5), Sling(x=3.75, y=2.5), (5000, 6000, 7000), 'science-birds')
>>> level.pigs[0]
Pig(size='small', x=13.75, y=2.725, rotation=0.0)
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path
from xml.parsers.expat import ErrorString

from arena.sim.birds.camera import SCREEN_HEIGHT, SCREEN_WIDTH, SLING_HEIGHT, SLING_WIDTH
from arena.sim.birds.geometry import validate
from arena.sim.birds.level import MATERIALS, Block, Hill, Level, LevelError, Pig, Platform, Sling, Tnt, World
from arena.sim.birds.objects import level_objects, terrain_objects
from arena.sim.birds.physics import ARENA, PHYSICS, SCIENCE_BIRDS
from arena.sim.birds.settle import SETTLE_SECONDS, lift_out_of_ground, settle
from arena.sim.birds.shapes import BLOCKS, SB_BIRDS, SB_PIGS

SB_GROUND = -3.5  # y of the ground top in Science Birds coordinates (docs/level-format.md, section 7)
DEFAULT_CAMERA = {"x": 0.0, "y": -1.0, "maxWidth": 20.0}
MARGIN = 0.5  # world units everything keeps from the frame's edges
PLATFORM_SIZE = 0.64  # world units per unit of scaleX / scaleY: Science Birds' platform collider
SLING_DROP = 1.0  # sling sprite centre to foot (world units)
HILL_SLICE = 0.25  # height of the platforms standing in for a hill in an export

NOVELTY = re.compile(r"novel_object", re.I)  # Phy-Q's novelty objects: novel_object_0, ...
ANNOTATIONS = ("Trigger", "Horizontal")  # bodiless notes of a level generator's fork, skipped
_DECLARATION = re.compile(r"^\s*<\?xml[^>]*\?>")
_LOOSE_START = re.compile(r"<(Camera|Slingshot|Score)\b([^>]*?)/?\s*>")
_LOOSE_END = re.compile(r"</(Camera|Slingshot|Score)\s*>")
_OUR_NAMES = re.compile(r"\b(blocks|pigs|tnt|platforms|hills)\[(\d+)\]")
_SB_TAGS = {
    "blocks": "GameObjects/Block",
    "pigs": "GameObjects/Pig",
    "tnt": "GameObjects/TNT",
    "platforms": "GameObjects/Platform",
    "hills": "Arena/Hill",
}
_SB_WHOLE = {"sling": "Slingshot", "birds": "Birds", "pigs": "GameObjects/Pig", "stars": "Arena.stars"}


def load_science_birds(path: str | Path, strict: bool = False) -> Level:
    """Read and import a Science Birds XML level file (``strict``: see :func:`parse_science_birds`)."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise LevelError(str(path), "file", f"cannot read: {e.strerror or e}") from e
    return parse_science_birds(data, str(path), strict)


def repair(data: bytes, source: str) -> str:
    """Decode the bytes and make the usual malformations well-formed XML text."""
    try:
        if data.startswith((b"\xff\xfe", b"\xfe\xff")):
            text = data.decode("utf-16")
        elif data[:1] == b"<" and data[1:2] == b"\x00" or data[:2] == b"\x00<":  # UTF-16 without a BOM
            text = data.decode("utf-16-le" if data[1:2] == b"\x00" else "utf-16-be")
        else:
            text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise LevelError(source, "xml", f"not UTF-8 or UTF-16 text: {e.reason} at byte {e.start}") from e
    text = _DECLARATION.sub(lambda m: re.sub(r"\S", " ", m[0]), text)  # blank it: lines and columns stay
    if "<!DOCTYPE" in text or "<!ENTITY" in text:
        raise LevelError(source, "xml", "document type declarations are not allowed")
    return _LOOSE_END.sub("", _LOOSE_START.sub(r"<\1\2/>", text))


class _Elements:
    """Reads attributes of SB elements, raising LevelError named like ``GameObjects/Block[3].x``."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, element: str, problem: str) -> LevelError:
        return LevelError(self.source, element, problem)

    def number(self, e: ET.Element, name: str, where: str, default: float | None = None) -> float:
        raw = e.get(name)
        if raw is None:
            if default is None:
                raise self.fail(f"{where}.{name}", "missing")
            return default
        try:
            value = float(raw)
        except ValueError:
            raise self.fail(f"{where}.{name}", f"not a number: {raw!r}") from None
        if not math.isfinite(value):
            raise self.fail(f"{where}.{name}", f"not a finite number: {raw!r}")
        return value

    def choice(self, e: ET.Element, name: str, where: str, table: dict[str, str], what: str, fold: bool = False) -> str:
        raw = e.get(name)
        if raw is not None and NOVELTY.match(raw):
            raise self.fail(f"{where}.{name}", f"{what} {raw!r} is a novelty object: novelty objects are not supported")
        if fold and raw is not None:
            raw = raw.lower()
        if raw not in table:
            raise self.fail(f"{where}.{name}", f"unknown {what} {raw!r} (one of {', '.join(table)})")
        return table[raw]


def parse_science_birds(
    data: bytes, source: str, strict: bool = False, settle_seconds: float = SETTLE_SECONDS
) -> Level:
    """Import Science Birds XML ``data``; ``source`` names the file in errors and gives the level name.

    Bodies sunk into the ground are lifted onto it and the level settles for at most
    ``settle_seconds`` (module docstring, "Settling"), unless ``strict`` or the file
    carries our ``Arena`` extension: then it is taken exactly as written and any
    overlap is an error."""
    try:
        root = ET.fromstring(repair(data, source))
    except ET.ParseError as error:
        line, column = error.position
        raise LevelError(
            source, "xml", f"not well-formed XML at line {line} column {column + 1}: {ErrorString(error.code)}"
        ) from None
    r = _Elements(source)
    if root.tag != "Level":
        raise r.fail(root.tag, "not a Science Birds level: the root element must be <Level>")

    cam_el = root.find("Camera")
    cam = {k: (v if cam_el is None else r.number(cam_el, k, "Camera", v)) for k, v in DEFAULT_CAMERA.items()}
    if cam["maxWidth"] <= 0:
        raise r.fail("Camera.maxWidth", f"must be positive, got {cam['maxWidth']}")
    sling_el = root.find("Slingshot")
    if sling_el is None:
        raise r.fail("Slingshot", "missing: a level needs a sling")
    sling_x = r.number(sling_el, "x", "Slingshot")
    sling_foot = max(SB_GROUND, r.number(sling_el, "y", "Slingshot") - SLING_DROP)
    birds = tuple(
        r.choice(b, "type", f"Birds/Bird[{i}]", SB_BIRDS, "bird") for i, b in enumerate(root.findall("Birds/Bird"))
    )

    arena = root.find("Arena")
    blocks, pigs, tnt, platforms = [], [], [], []
    materials = {m: m for m in MATERIALS}
    shapes = {name: name for name in BLOCKS}
    counts: dict[str, int] = {}
    for e in root.findall("GameObjects/*"):
        i = counts[e.tag] = counts.get(e.tag, -1) + 1
        where = f"GameObjects/{e.tag}[{i}]"
        if e.tag in ANNOTATIONS:
            continue
        x, y = r.number(e, "x", where), r.number(e, "y", where)
        rotation = r.number(e, "rotation", where, 0.0)
        if e.tag == "Block":
            r.number(e, "scaleX", where, 1.0), r.number(e, "scaleY", where, 1.0)  # read, unused (as in SB)
            material = r.choice(e, "material", where, materials, "material", fold=True)
            blocks.append(Block(r.choice(e, "type", where, shapes, "block type"), material, x, y, rotation))
        elif e.tag == "Pig":
            pigs.append(Pig(r.choice(e, "type", where, SB_PIGS, "pig type"), x, y, rotation))
        elif e.tag == "TNT":
            tnt.append(Tnt(x, y, rotation))
        elif e.tag == "Platform":
            if arena is not None and e.get("hill") is not None:
                continue  # a stand-in for one of the Arena hills
            w = PLATFORM_SIZE * abs(r.number(e, "scaleX", where, 1.0))  # a negative scale mirrors
            h = PLATFORM_SIZE * abs(r.number(e, "scaleY", where, 1.0))
            platforms.append(Platform(x, y, round(w, 6), round(h, 6), rotation))
        else:
            raise r.fail(where, "unknown game object (Block, Pig, TNT or Platform)")

    name, thresholds, hills, physics = Path(source).stem, stars(len(pigs), len(birds)), (), SCIENCE_BIRDS
    if arena is not None:
        name, thresholds, hills, physics = _arena(r, arena, name, thresholds)
    # The level in SB coordinates; the frame decides the shift into ours.
    sb = Level(
        name,
        World(1.0, 1.0, 0.0),
        Sling(sling_x, sling_foot),
        birds,
        thresholds,
        hills,
        tuple(platforms),
        tuple(blocks),
        tuple(pigs),
        tuple(tnt),
        source,
        physics,
    )
    exact = strict or arena is not None
    if not exact:
        sb = lift_out_of_ground(sb, SB_GROUND)
    width, left, bottom = frame(sb, cam["x"], cam["y"], cam["maxWidth"])
    level = shifted(sb, width, -left, -bottom)
    try:
        validate(level, strict=exact)
        if not exact and settle_seconds > 0:
            level = settle(level, settle_seconds)
            validate(level, strict=False)
    except LevelError as e:

        def sb_name(text: str) -> str:
            return _OUR_NAMES.sub(lambda m: f"{_SB_TAGS[m[1]]}[{m[2]}]", text)

        element = _SB_WHOLE.get(e.element) or sb_name(e.element)
        raise LevelError(source, element, sb_name(e.problem)) from None
    return level


def _arena(r: _Elements, arena: ET.Element, name: str, thresholds: tuple[int, ...]):
    """Name, stars, hills and physics profile from our ``Arena`` extension element."""
    name = arena.get("name", name)
    physics = arena.get("physics", ARENA)
    if physics not in PHYSICS:
        raise r.fail("Arena.physics", f"unknown physics profile {physics!r} (one of {', '.join(PHYSICS)})")
    stars = arena.get("stars")
    if stars is not None:
        try:
            thresholds = tuple(int(v) for v in stars.split())
        except ValueError:
            raise r.fail("Arena.stars", f"expected whole numbers, got {stars!r}") from None
    hills = []
    for i, h in enumerate(arena.findall("Hill")):
        try:
            points = tuple((float(x), float(y)) for x, y in (p.split(",") for p in (h.get("points") or "").split()))
        except ValueError:
            raise r.fail(f"Arena/Hill[{i}].points", f"expected 'x,y x,y ...', got {h.get('points')!r}") from None
        if not all(math.isfinite(v) for p in points for v in p):
            raise r.fail(f"Arena/Hill[{i}].points", "not finite numbers")
        hills.append(Hill(points))
    return name, thresholds, tuple(hills), physics


def stars(pigs: int, birds: int) -> tuple[int, int, int]:
    """Derived star thresholds (see the module docstring), strictly ascending."""
    base = 5000 * pigs
    out = [base, base + 10000 * ((birds - 1) // 2), base + 10000 * (birds - 1)]
    for k in (1, 2):
        out[k] = max(out[k], out[k - 1] + 1000)
    return tuple(out)  # type: ignore[return-value]


def frame(sb: Level, cam_x: float, cam_y: float, max_width: float) -> tuple[float, float, float]:
    """(W, left, bottom): the frame in SB coordinates that holds the level (module docstring)."""
    boxes = [o.bounds() for o in level_objects(sb) + terrain_objects(sb)]
    s = sb.sling
    boxes.append((s.x - SLING_WIDTH / 2, s.y, s.x + SLING_WIDTH / 2, s.y + SLING_HEIGHT))
    x0, x1 = min(b[0] for b in boxes), max(b[2] for b in boxes)
    y0, y1 = min(SB_GROUND, *(b[1] for b in boxes)), max(SB_GROUND, *(b[3] for b in boxes))
    aspect = SCREEN_HEIGHT / SCREEN_WIDTH
    width = max(max_width, x1 - x0 + 2 * MARGIN, (y1 - y0 + 2 * MARGIN) / aspect)
    height = width * aspect
    left = min(max(cam_x - width / 2, x1 + MARGIN - width), x0 - MARGIN)
    bottom = min(max(cam_y - height / 2, y1 + MARGIN - height), y0 - MARGIN)
    return width, left, bottom


def shifted(sb: Level, width: float, dx: float, dy: float) -> Level:
    """The SB-coordinate level moved by (dx, dy) into a world ``width`` wide (ours)."""

    def at(o):
        return replace(o, x=round(o.x + dx, 6), y=round(o.y + dy, 6))

    world = World(round(width, 6), round(width * SCREEN_HEIGHT / SCREEN_WIDTH, 6), round(SB_GROUND + dy, 6))
    hills = tuple(Hill(tuple((round(x + dx, 6), round(y + dy, 6)) for x, y in h.vertices)) for h in sb.hills)
    return replace(
        sb,
        world=world,
        sling=at(sb.sling),
        hills=hills,
        platforms=tuple(at(p) for p in sb.platforms),
        blocks=tuple(at(b) for b in sb.blocks),
        pigs=tuple(at(p) for p in sb.pigs),
        tnt=tuple(at(t) for t in sb.tnt),
    )


# ---------------------------------------------------------------------------
# export

_SB_BIRD_NAMES = {ours: sb for sb, ours in SB_BIRDS.items()}
_SB_PIG_NAMES = {ours: sb for sb, ours in SB_PIGS.items()}


def _num(v: float) -> str:
    """A coordinate as written: to 1e-6, the shortest text that reads back the same."""
    return repr(round(v, 6) + 0.0)


def hill_slices(hill: Hill, slice_height: float = HILL_SLICE) -> list[tuple[float, float, float, float]]:
    """Rectangles (x centre, y centre, width, height) filling a hill slice by slice: each
    horizontal slice becomes one rectangle per run of the polygon across its middle."""
    pts = list(hill.vertices)
    y0, y1 = min(p[1] for p in pts), max(p[1] for p in pts)
    n = max(1, math.ceil((y1 - y0) / slice_height - 1e-9))
    h = (y1 - y0) / n
    out = []
    for k in range(n):
        y = y0 + (k + 0.5) * h
        xs = sorted(
            ax + (y - ay) * (bx - ax) / (by - ay)
            for (ax, ay), (bx, by) in zip(pts, pts[1:] + pts[:1])
            if (ay <= y) != (by <= y)
        )
        out += [((a + b) / 2, y, b - a, h) for a, b in zip(xs[::2], xs[1::2]) if b - a > 1e-6]
    return out


def round_trip_problems(level: Level) -> list[str]:
    """Why importing ``to_science_birds(level)`` would not give back exactly ``level``."""
    problems = []
    w = level.world
    if round(w.width * SCREEN_HEIGHT / SCREEN_WIDTH, 6) != w.height:
        problems.append(
            f"the world is {w.width} x {w.height}, not 840:480: its height comes back as "
            f"{round(w.width * SCREEN_HEIGHT / SCREEN_WIDTH, 6)}"
        )
    boxes = [o.bounds() for o in level_objects(level) + terrain_objects(level)]
    s = level.sling
    boxes.append((s.x - SLING_WIDTH / 2, s.y, s.x + SLING_WIDTH / 2, s.y + SLING_HEIGHT))
    x0, x1 = min(b[0] for b in boxes), max(b[2] for b in boxes)
    y0, y1 = min(w.ground, *(b[1] for b in boxes)), max(w.ground, *(b[3] for b in boxes))
    if x0 < MARGIN - 1e-6 or y0 < MARGIN - 1e-6 or x1 > w.width - MARGIN + 1e-6 or y1 > w.height - MARGIN + 1e-6:
        problems.append(
            f"the content spans x {x0:.3f}..{x1:.3f}, y {y0:.3f}..{y1:.3f}: closer than {MARGIN} "
            f"to the edges of the {w.width} x {w.height} world, so the frame moves"
        )
    numbers = [w.width, w.ground, s.x, s.y] + [v for h in level.hills for p in h.vertices for v in p]
    placed: list[Platform | Block | Pig | Tnt] = [*level.platforms, *level.blocks, *level.pigs, *level.tnt]
    numbers += [v for o in placed for v in (o.x, o.y)]
    numbers += [v for p in level.platforms for v in (p.width, p.height)]
    if any(round(v, 6) != v for v in numbers):
        problems.append("some numbers are not multiples of 1e-6: they come back rounded")
    return problems


def to_science_birds(level: Level) -> str:
    """The level as a Science Birds XML document (see "Export" in the module docstring)."""
    w = level.world
    height = w.width * SCREEN_HEIGHT / SCREEN_WIDTH
    dx, dy = w.width / 2, w.ground - SB_GROUND  # ours = SB + (dx, dy)
    root = ET.Element("Level", width="2")
    ET.SubElement(root, "Camera", x="0", y=repr(height / 2 - dy), minWidth=_num(w.width), maxWidth=_num(w.width))
    ET.SubElement(root, "Score", highScore=str(level.stars[-1]))  # the top star
    birds = ET.SubElement(root, "Birds")
    for bird in level.birds:
        ET.SubElement(birds, "Bird", type=_SB_BIRD_NAMES[bird])
    ET.SubElement(root, "Slingshot", x=_num(level.sling.x - dx), y=_num(level.sling.y - dy + SLING_DROP))
    objects = ET.SubElement(root, "GameObjects")
    for b in level.blocks:
        ET.SubElement(
            objects,
            "Block",
            type=b.shape,
            material=b.material,
            x=_num(b.x - dx),
            y=_num(b.y - dy),
            rotation=_num(b.rotation),
        )
    for p in level.pigs:
        ET.SubElement(
            objects,
            "Pig",
            type=_SB_PIG_NAMES[p.size],
            x=_num(p.x - dx),
            y=_num(p.y - dy),
            rotation=_num(p.rotation) if p.rotation else "0",
        )
    for t in level.tnt:
        ET.SubElement(objects, "TNT", type="", x=_num(t.x - dx), y=_num(t.y - dy), rotation=_num(t.rotation))
    for plat in level.platforms:
        ET.SubElement(
            objects,
            "Platform",
            type="Platform",
            x=_num(plat.x - dx),
            y=_num(plat.y - dy),
            rotation=_num(plat.rotation),
            scaleX=repr(plat.width / PLATFORM_SIZE),
            scaleY=repr(plat.height / PLATFORM_SIZE),
        )
    for i, hill in enumerate(level.hills):
        for x, y, sw, sh in hill_slices(hill):
            ET.SubElement(
                objects,
                "Platform",
                type="Platform",
                x=_num(x - dx),
                y=_num(y - dy),
                rotation="0",
                scaleX=repr(sw / PLATFORM_SIZE),
                scaleY=repr(sh / PLATFORM_SIZE),
                hill=str(i),
            )
    profile = {} if level.physics == ARENA else {"physics": level.physics}
    stars = " ".join(str(s) for s in level.stars)
    arena = ET.SubElement(root, "Arena", {"name": level.name, "stars": stars, **profile})
    for hill in level.hills:
        ET.SubElement(arena, "Hill", points=" ".join(f"{_num(x - dx)},{_num(y - dy)}" for x, y in hill.vertices))
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def save_science_birds(level: Level, path: str | Path) -> None:
    """Write ``to_science_birds(level)`` to ``path`` (UTF-8)."""
    Path(path).write_text(to_science_birds(level), encoding="utf-8")
