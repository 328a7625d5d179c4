"""Colour maps of the real game's sprites, as the ground truth (docs/protocol.md, message 62)
reports them (docs/vision.md, section 9).

Science Birds does not measure an object's colours on the screen: it looks its sprite's name
up in a table of colour histograms made from the game's art and sends that (with the
object's damage stage in the name). A colour is an 8-bit RRRGGGBB code
(``colour_code``). These are the main colours of each intact sprite, the codes that
cover at least 5 % of it, with their shares renormalised to sum to one: a symbolic reader
trained on the real game (such as Phy-Q's) types an object by them. The slingshot,
the ground and the trajectory have no colour map; an object whose sprite has none (an egg)
gets an empty one.

>>> colour_code((255, 255, 255)), colour_code((224, 144, 32)), colour_code((0, 0, 255))
(255, 240, 3)
>>> SPRITE_COLOUR_MAPS["bird_white"][0]
(36, 0.39)
"""

from __future__ import annotations

RGB = tuple[int, int, int]
ColourMap = tuple[tuple[int, float], ...]  # (8-bit colour code, share), largest share first


def colour_code(rgb: RGB) -> int:
    """8-bit RRRGGGBB: 3 bits of red, 3 of green, 2 of blue."""
    r, g, b = rgb
    return (r >> 5) << 5 | (g >> 5) << 2 | b >> 6


SPRITE_COLOUR_MAPS: dict[str, ColourMap] = {
    "pig_small": ((125, 0.86), (84, 0.14)),
    "pig_medium": ((125, 0.87), (36, 0.13)),
    "pig_big": ((125, 0.79), (36, 0.13), (84, 0.08)),
    "bird_red": ((0, 0.41), (250, 0.36), (244, 0.14), (36, 0.09)),
    "bird_blue": ((119, 0.59), (0, 0.33), (36, 0.08)),
    "bird_yellow": ((248, 0.86), (36, 0.14)),
    "bird_black": ((73, 0.72), (36, 0.16), (0, 0.12)),
    "bird_white": ((36, 0.39), (255, 0.26), (21, 0.22), (254, 0.13)),
    "wood": ((136, 0.37), (240, 0.32), (172, 0.18), (204, 0.13)),
    "ice": ((87, 0.37), (19, 0.27), (123, 0.22), (255, 0.14)),
    "stone": ((182, 0.38), (73, 0.31), (146, 0.24), (219, 0.07)),
    "TNT": ((205, 0.25), (68, 0.21), (172, 0.15), (209, 0.13), (136, 0.13), (104, 0.13)),
    "platform": ((36, 0.62), (68, 0.38)),
}


def sprite_colour_map(kind: str, type_: str) -> ColourMap:
    """The colour map of an object of ``kind`` (pig, bird, block, tnt, hill, platform, egg)
    and ``type_`` (a pig's size, a bird's colour, a block's material); () if its sprite has none."""
    key = {
        "pig": f"pig_{type_}",
        "bird": f"bird_{type_}",
        "block": type_,
        "tnt": "TNT",
        "hill": "platform",
        "platform": "platform",
    }.get(kind, "")
    return SPRITE_COLOUR_MAPS.get(key, ())
