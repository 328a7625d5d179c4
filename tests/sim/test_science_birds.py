"""Importing Science Birds XML levels (docs/level-format.md, section 7), including the malformed files real packs hold.

Expected numbers come from the documented mapping (sim/birds/science_birds.py):
W = Camera maxWidth, H = W * 480 / 840, x = x_sb - cx + W/2, y = y_sb - (cy - H/2),
ground = -3.5 mapped, sling foot y = max(ground, y_sb - 1 mapped); widen/shift when
the content does not fit 0.5 inside the frame.
"""

from __future__ import annotations

import pytest

from arena.sim.birds.level import LevelError
from arena.sim.birds.level_json import load, save
from arena.sim.birds.science_birds import load_science_birds, parse_science_birds

# Camera (0, -1), maxWidth 17.5: W = 17.5, H = 10, so x = x_sb + 8.75 and y = y_sb + 6,
# the ground at -3.5 + 6 = 2.5. Objects stand exactly on the ground / on each other at
# Science Birds' body sizes (sim.birds.physics): the Circle is 0.75 high, a BasicSmall 0.45,
# a BasicMedium 0.76.
WELL_FORMED = """<?xml version="1.0" encoding="utf-8"?>
<Level width="2">
  <Camera x="0" y="-1" minWidth="15" maxWidth="17.5"/>
  <Birds>
    <Bird type="BirdRed"/>
    <Bird type="BirdYellow"/>
    <Bird type="BirdBlue"/>
    <Bird type="BirdBlack"/>
  </Birds>
  <Slingshot x="-5" y="-2.5"/>
  <GameObjects>
    <Block type="RectFat" material="wood" x="5" y="-3.285" rotation="0"/>
    <Block type="RectSmall" material="Ice" x="3" y="-3.075" rotation="90"/>
    <Block type="Circle" material="STONE" x="7" y="-3.125" rotation="0"/>
    <Pig type="BasicSmall" x="5" y="-2.845" rotation="0"/>
    <TNT type="" x="1" y="-3.225" rotation="0"/>
    <Platform type="Platform" x="0" y="0" scaleX="2" scaleY="1"/>
    <Pig type="BasicMedium" x="0" y="0.70" rotation="0"/>
    <Block type="Triangle" material="wood" x="-1.5" y="-3.09" rotation="0"/>
  </GameObjects>
</Level>
"""

# What real packs contain: utf-16 declared over ASCII, Camera / Slingshot / Score unclosed.
MALFORMED = """<?xml version="1.0" encoding="utf-16"?>
<Level width="2">
<Camera x="0" y="-1" minWidth="15" maxWidth="17.5">
<Birds>
<Bird type="BirdRed"/>
<Bird type="BirdRed"/>
</Birds>
<Slingshot x="-5" y="-2.5">
<GameObjects>
<Block type="RectMedium" material="wood" x="5.25" y="-3.39" rotation="0"/>
<Pig type="BasicBig" x="5.25" y="-2.8" rotation="0"/>
</GameObjects>
<Score highScore="0">
</Level>
"""


def parse(text: str, source: str = "pack/level-01.xml"):
    """The level exactly as written (strict: no settling), so the mapping shows as it is."""
    return parse_science_birds(text.encode("ascii"), source, strict=True)


def refused(
    data: bytes | str, element: str, *words: str, source: str = "pack/bad.xml", strict: bool = False
) -> LevelError:
    with pytest.raises(LevelError) as info:
        parse_science_birds(data.encode("ascii") if isinstance(data, str) else data, source, strict)
    err = info.value
    assert err.element == element, str(err)
    assert err.source == source and source in str(err)
    for w in words:
        assert w in err.problem, str(err)
    return err


def test_well_formed_counts_and_kinds():
    level = parse(WELL_FORMED)
    assert level.name == "level-01"
    assert len(level.blocks) == 4 and len(level.pigs) == 2 and len(level.tnt) == 1 and len(level.platforms) == 1
    assert [b.shape for b in level.blocks] == ["RectFat", "RectSmall", "Circle", "Triangle"]
    assert [b.material for b in level.blocks] == ["wood", "ice", "stone", "wood"]  # case-insensitive
    assert [b.rotation for b in level.blocks] == [0, 90, 0, 0]
    assert [p.size for p in level.pigs] == ["small", "medium"]
    assert level.birds == ("red", "yellow", "blue", "black")  # shot order kept


def test_well_formed_mapping():
    level = parse(WELL_FORMED)
    assert level.world.width == pytest.approx(17.5)
    assert level.world.height == pytest.approx(17.5 * 480 / 840)  # 10
    assert level.world.ground == pytest.approx(-3.5 - (-1 - 5))  # 2.5
    rect_fat = level.blocks[0]
    assert rect_fat.x == pytest.approx(5 - 0 + 17.5 / 2)  # 13.75
    assert rect_fat.y == pytest.approx(-3.285 - (-1 - 10 / 2))  # 2.715: its bottom is on the ground
    assert rect_fat.y - 0.43 / 2 == pytest.approx(level.world.ground)
    # the sling: x mapped, foot at max(ground, -2.5 - 1 mapped) = max(2.5, 2.5)
    assert level.sling.x == pytest.approx(-5 + 8.75) and level.sling.y == pytest.approx(2.5)
    # the platform: Science Birds' 0.64 x 0.64 collider times scaleX 2, scaleY 1, centred at (0, 0) mapped
    (platform,) = level.platforms
    assert (platform.x, platform.y) == (pytest.approx(8.75), pytest.approx(6.0))
    assert (platform.width, platform.height) == (pytest.approx(1.28), pytest.approx(0.64))
    assert level.tnt[0].x == pytest.approx(9.75) and level.tnt[0].y == pytest.approx(2.775)
    assert (level.pigs[1].x, level.pigs[1].y) == (pytest.approx(8.75), pytest.approx(6.70))
    assert level.pigs[1].y - 0.76 / 2 == pytest.approx(platform.y + platform.height / 2)  # on the platform


def test_stars_from_pigs_and_birds():
    # P = 2, B = 4: 10000, 10000 + 10000 * floor(3 / 2), 10000 + 10000 * 3
    assert parse(WELL_FORMED).stars == (10000, 20000, 40000)
    # P = 1, B = 2: 5000, 5000 + 0 -> raised to 6000, 5000 + 10000
    assert parse(MALFORMED).stars == (5000, 6000, 15000)


def test_malformed_but_typical_file():
    level = parse(MALFORMED)
    assert level.birds == ("red", "red")
    (block,) = level.blocks
    assert (block.shape, block.material) == ("RectMedium", "wood")
    assert block.x == pytest.approx(5.25 + 8.75) and block.y == pytest.approx(-3.39 + 6)  # 14.0, 2.61
    assert level.pigs[0].size == "big" and level.world.ground == pytest.approx(2.5)


def test_malformed_with_crlf_and_closing_tags():
    crlf = MALFORMED.replace("\n", "\r\n")
    closed = (
        MALFORMED.replace('maxWidth="17.5">', 'maxWidth="17.5"></Camera>')
        .replace('y="-2.5">', 'y="-2.5">\n</Slingshot>')
        .replace('<Score highScore="0">', "<Score></Score>")
    )
    assert parse(crlf) == parse(MALFORMED) == parse(closed)


@pytest.mark.parametrize(
    "encode",
    [
        lambda t: t.encode("utf-16"),  # BOM in the machine's byte order
        lambda t: b"\xfe\xff" + t.encode("utf-16-be"),
        lambda t: b"\xff\xfe" + t.encode("utf-16-le"),
        lambda t: t.encode("utf-16-le"),  # no BOM
        lambda t: b"\xef\xbb\xbf" + t.encode("utf-8"),  # UTF-8 BOM
    ],
)
def test_real_utf16_and_boms(encode):
    text = WELL_FORMED.replace('encoding="utf-8"', 'encoding="utf-16"')
    assert parse_science_birds(encode(text), "pack/level-01.xml", strict=True) == parse(WELL_FORMED)


def test_without_camera_the_frame_is_20_wide():
    level = parse(MALFORMED.replace('<Camera x="0" y="-1" minWidth="15" maxWidth="17.5">', ""))
    h = 20 * 480 / 840
    assert level.world.width == pytest.approx(20) and level.world.height == pytest.approx(h)
    assert level.world.ground == pytest.approx(-3.5 - (-1 - h / 2))
    assert level.blocks[0].x == pytest.approx(5.25 + 10) and level.blocks[0].y == pytest.approx(-3.39 + 1 + h / 2)


def test_camera_centre_moves_the_frame():
    level = parse(MALFORMED.replace('x="0" y="-1" minWidth', 'x="1" y="0" minWidth'))
    assert level.blocks[0].x == pytest.approx(5.25 - 1 + 8.75)
    assert level.world.ground == pytest.approx(-3.5 - (0 - 5))


def test_sling_on_a_raised_position():
    level = parse(MALFORMED.replace('<Slingshot x="-5" y="-2.5">', '<Slingshot x="-5" y="-1.5">'))
    assert level.sling.y == pytest.approx(-1.5 - 1.0 + 6)  # above the ground: y - 1 mapped


def test_content_outside_the_camera_widens_and_shifts_the_frame():
    text = MALFORMED.replace('x="5.25" y="-3.39"', 'x="12" y="-3.39"').replace('x="5.25" y="-2.8"', 'x="12" y="-2.8"')
    text = text.replace('type="RectMedium"', 'type="RectBig"')
    level = parse(text)
    # content x: sling post -5.15 .. RectBig right end 12 + 1.03 = 13.03; plus 0.5 on each side
    w = 13.03 - -5.15 + 2 * 0.5  # 19.18 > 17.5
    h = w * 480 / 840
    left = 13.03 + 0.5 - w  # -5.65: moved right just enough
    # content y: ground -3.5 .. sling top -3.5 + 1.1; the camera's y-frame (-1 -+ h/2) already holds it
    bottom = -1 - h / 2
    assert level.world.width == pytest.approx(w) and level.world.height == pytest.approx(h)
    assert level.blocks[0].x == pytest.approx(12 - left) and level.blocks[0].y == pytest.approx(-3.39 - bottom)
    assert level.sling.x == pytest.approx(-5 - left) and level.world.ground == pytest.approx(-3.5 - bottom)
    assert level.blocks[0].x + 1.03 == pytest.approx(level.world.width - 0.5)
    assert level.sling.x - 0.15 == pytest.approx(0.5)


def test_tall_content_widens_the_frame_for_the_height():
    text = MALFORMED.replace(
        '<Pig type="BasicBig" x="5.25" y="-2.8" rotation="0"/>',
        '<Pig type="BasicBig" x="5.25" y="-2.8" rotation="0"/>\n'
        '<Platform type="Platform" x="2" y="7" scaleX="1" scaleY="1"/>',
    )
    level = parse(text)
    # content y: ground -3.5 .. platform top 7 + 0.64 / 2 = 7.32 -> H = 10.82 + 1, W = H * 840 / 480
    h = 7.32 - -3.5 + 2 * 0.5
    assert level.world.height == pytest.approx(h) and level.world.width == pytest.approx(h * 840 / 480)
    assert level.platforms[0].y + 0.32 == pytest.approx(h - 0.5)


def test_load_from_a_file_and_save_as_json(tmp_path):
    path = tmp_path / "Level 07.xml"
    path.write_text(MALFORMED, encoding="ascii")
    level = load_science_birds(path)
    assert level.name == "Level 07" and level.source == str(path)
    save(level, tmp_path / "level-07.json")
    assert load(tmp_path / "level-07.json") == level


# ---------------------------------------------------------------------------
# bad input


def test_unknown_block_type():
    refused(
        WELL_FORMED.replace('type="RectSmall"', 'type="RectHuge"'),
        "GameObjects/Block[1].type",
        "unknown block type",
        "'RectHuge'",
    )


def test_unknown_material():
    refused(WELL_FORMED.replace('material="STONE"', 'material="gold"'), "GameObjects/Block[2].material", "'gold'")


def test_unknown_bird():
    refused(WELL_FORMED.replace("BirdBlue", "BirdGreen"), "Birds/Bird[2].type", "unknown bird", "'BirdGreen'")


def test_unknown_pig_type():
    refused(WELL_FORMED.replace("BasicMedium", "KingPig"), "GameObjects/Pig[1].type", "unknown pig type")


def test_unknown_game_object():
    refused(MALFORMED.replace("<GameObjects>", '<GameObjects>\n<Egg x="0" y="0"/>'), "GameObjects/Egg[0]", "unknown")


def test_bad_number():
    refused(WELL_FORMED.replace('x="7"', 'x="seven"'), "GameObjects/Block[2].x", "not a number")
    refused(WELL_FORMED.replace('x="1" y="-3.225"', 'x="nan" y="-3.225"'), "GameObjects/TNT[0].x", "not a finite")
    refused(
        WELL_FORMED.replace('<Pig type="BasicSmall" x="5" ', '<Pig type="BasicSmall" '),
        "GameObjects/Pig[0].x",
        "missing",
    )


def test_missing_slingshot():
    refused(MALFORMED.replace('<Slingshot x="-5" y="-2.5">', ""), "Slingshot", "missing", "sling")


def test_no_pig_no_bird():
    refused(MALFORMED.replace('<Pig type="BasicBig" x="5.25" y="-2.8" rotation="0"/>', ""), "GameObjects/Pig", "no pig")
    refused(MALFORMED.replace('<Bird type="BirdRed"/>', ""), "Birds", "no bird")


def test_layout_errors_use_science_birds_names():
    text = WELL_FORMED.replace('x="3" y="-3.075" rotation="90"', 'x="5" y="-3.075" rotation="90"')  # into RectFat
    refused(text, "GameObjects/Block[1]", "overlaps GameObjects/Block[0]", strict=True)
    refused(
        WELL_FORMED.replace('x="1" y="-3.225"', 'x="1" y="-3.4"'),
        "GameObjects/TNT[0]",
        "overlaps the ground",
        strict=True,
    )


@pytest.mark.parametrize(
    "data", [b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xd8", b"\x00\x01\x02\x03 garbage", b"this is not a level", b""]
)
def test_garbage_bytes(data):
    refused(data, "xml")


def test_parse_error_names_the_line():
    lines = WELL_FORMED.splitlines()
    lines[9] = '  <Slingshot x="-5" y="-2.5"'  # line 10 loses its ">" -> the next line's "<" is an error
    err = refused("\n".join(lines), "xml", "line 11")
    assert "column" in err.problem


def test_wrong_root_element():
    refused("<Levels><Level/></Levels>", "Levels", "<Level>")


def test_document_type_declarations_are_refused():
    refused('<!DOCTYPE Level [<!ENTITY a "aaaa">]><Level>&a;</Level>', "xml", "not allowed")


def test_missing_file(tmp_path):
    with pytest.raises(LevelError) as info:
        load_science_birds(tmp_path / "nope.xml")
    assert info.value.element == "file" and "nope.xml" in str(info.value)
