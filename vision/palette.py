"""The colours of our screenshots: shared by the renderer (sim.birds.render) and vision.

Every colour is chosen for the MBR code an original AIBIRDS vision expects
(docs/vision.md, sections 2-3): ``code = 64*(R>>5) + 8*(G>>5) + (B>>5)``.
The code each colour must have is pinned in tests/vision/test_palette.py.

>>> mbr_code(WOOD), mbr_code(ICE), mbr_code(STONE), mbr_code(PIG)
(481, 311, 365, 376)
"""

from __future__ import annotations

RGB = tuple[int, int, int]


def mbr_code(rgb: RGB) -> int:
    """The 9-bit colour code of the original MBR vision."""
    r, g, b = rgb
    return 64 * (r >> 5) + 8 * (g >> 5) + (b >> 5)


# background
SKY: RGB = (176, 208, 240)  # code 375, used by no object
GROUND: RGB = (24, 40, 96)  # code 11, a ground training colour of the real-shape vision
TERRAIN: RGB = (72, 56, 40)  # hills and platforms, code 137: no object uses it
TERRAIN_EDGE: RGB = (40, 32, 24)  # code 72

# sling
SLING: RGB = (160, 112, 48)  # code 345
SLING_MARK: RGB = (48, 16, 8)  # code 64, the dark marker inside the sling box
# The fork (docs/vision.md, section 10): two prongs beside the post in an orange-brown the
# 2014 visions ignore (code 336, the real-shape vision's background), joined by a bar to a
# strap down the post in a shade that is sling to them (code 345): both of hue 20-23 degrees,
# the outline BamBirds' newer sling detector looks for.
SLING_FORK: RGB = (160, 64, 16)  # code 336
SLING_SHADE: RGB = (176, 96, 56)  # code 345, the real-shape vision's sling

# blocks: body and 1-px outline. The outline keeps touching blocks apart: its MBR code is
# none of the material's, and the real-shape vision's colour classifier puts it in its
# background class (a grey outline would be stone, a blue one blue bird, which its ice
# components absorb), so touching blocks are separate components there too.
WOOD: RGB = (224, 144, 32)  # code 481
WOOD_EDGE: RGB = (128, 64, 0)  # code 272
ICE: RGB = (144, 216, 240)  # code 311
ICE_EDGE: RGB = (48, 96, 128)  # code 92
STONE: RGB = (168, 168, 168)  # code 365
STONE_EDGE: RGB = (88, 88, 104)  # code 147
BLOCK: dict[str, RGB] = {"wood": WOOD, "ice": ICE, "stone": STONE}
BLOCK_EDGE: dict[str, RGB] = {"wood": WOOD_EDGE, "ice": ICE_EDGE, "stone": STONE_EDGE}

# pigs
PIG: RGB = (160, 232, 0)  # code 376
PIG_SNOUT: RGB = (104, 224, 72)  # code 250, must overlap the pig
PIG_EDGE: RGB = (
    80,
    152,
    8,
)  # code 160, darker green: a background colour of the real-shape vision, so touching pigs stay apart
PIG_EYE: RGB = (40, 40, 40)  # code 73 (never code 0: that is the black bird)

# TNT: a 410 crate with 457 (red) and 511 (white) regions inside
TNT: RGB = (200, 112, 72)  # code 410
TNT_RED: RGB = (232, 48, 40)  # code 457
TNT_WHITE: RGB = (255, 255, 255)  # code 511

# birds: body colour and their required features
BEAK: RGB = (232, 176, 0)  # code 488: red, blue and black birds' beak / fuse
BIRD: dict[str, RGB] = {
    "red": (208, 0, 40),  # code 385
    "blue": (112, 176, 208),  # code 238
    "yellow": (240, 216, 32),  # code 497
    "white": (248, 184, 72),  # code 490
    "black": (0, 0, 0),  # code 0
}
# The real-shape vision's classes of these colours: red, blue and yellow bird exactly as the
# MBR codes say; white (248, 184, 72) is its white-bird training colour (a G below 180 would
# be wood); code-0 black is its background, so the black bird has a core it classes as black.
BLUE_BIRD_RADIUS_PX = 2.9  # the drawn blue bird: <= 28 body pixels (the real-shape vision keeps 2..30)
BLACK_CORE: RGB = (64, 64, 64)  # code 146 (merged into the MBR black bird), real-shape black bird
YELLOW_MARK: RGB = (144, 144, 16)  # code 288, inside the yellow bird
WHITE_MARK_A: RGB = (240, 240, 144)  # code 508, inside the white bird
WHITE_MARK_B: RGB = (240, 240, 208)  # code 510, inside the white bird
BLACK_MARK: RGB = (48, 16, 8)  # code 64, inside the black bird
EGG: RGB = (248, 248, 232)  # code 511

# overlays
SCORE: RGB = (255, 255, 255)  # pure white digits, top right
# Trajectory dots: a light rim, the real-shape vision's trajectory class (grey above 232),
# around a core of code 438 for the MBR vision (which takes only 365, 366 and 438).
TRAJECTORY: RGB = (208, 208, 208)  # code 438
TRAJECTORY_RIM: RGB = (244, 244, 244)  # code 511; a grey of at least 242, as BamBirds' VisionTraj takes
