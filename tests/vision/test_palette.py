"""Every palette colour has the MBR code the original vision expects (docs/vision.md,
sections 2-3): ``code = 64 (R >> 5) + 8 (G >> 5) + (B >> 5)``."""

import pytest

from arena.vision import palette
from arena.vision.colours import CLASSES

CONTRACT = {  # name in vision.palette: code from docs/vision.md, section 3
    "SKY": 375,
    "GROUND": 11,
    "SLING": 345,
    "SLING_MARK": 64,
    "SLING_FORK": 336,
    "SLING_SHADE": 345,
    "PIG": 376,
    "PIG_SNOUT": 250,
    "WOOD": 481,
    "ICE": 311,
    "STONE": 365,
    "TNT": 410,
    "TNT_RED": 457,
    "TNT_WHITE": 511,
    "BEAK": 488,
    "YELLOW_MARK": 288,
    "WHITE_MARK_A": 508,
    "WHITE_MARK_B": 510,
    "BLACK_MARK": 64,
    "TRAJECTORY": 438,
}
BIRDS = {"red": 385, "blue": 238, "yellow": 497, "white": 490, "black": 0}


@pytest.mark.parametrize("name, code", sorted(CONTRACT.items()))
def test_contract_codes(name, code):
    assert palette.mbr_code(getattr(palette, name)) == code


@pytest.mark.parametrize("colour, code", sorted(BIRDS.items()))
def test_bird_codes(colour, code):
    assert palette.mbr_code(palette.BIRD[colour]) == code


def test_background_uses_no_object_code():
    objects = set(CONTRACT.values()) - {375, 11} | set(BIRDS.values()) | {366, 447, 418, 408, 417, 247, 183}
    for name in ("SKY", "GROUND", "TERRAIN", "TERRAIN_EDGE"):
        assert palette.mbr_code(getattr(palette, name)) not in objects, name


def test_vision_classes_are_distinct_at_15_bits():
    """Vision labels a clean frame by the 15-bit code (r>>3, g>>3, b>>3): no two classes may share one."""
    cells = {(r >> 3, g >> 3, b >> 3) for _, (r, g, b) in CLASSES}
    assert len(cells) == len(CLASSES)
