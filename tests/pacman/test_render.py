"""Screenshots and the symbolic state."""

import json

import numpy as np

from arena.sim.pacman import bundled_mazes, parse_cs188
from arena.sim.pacman.engine import Game
from arena.sim.pacman.render import GHOST_COLOURS, PACMAN_COLOUR, Renderer, screenshot, write_png


def test_screenshot_size_and_colours():
    mazes = bundled_mazes()
    game = Game(mazes)
    image = screenshot(game)
    assert image.shape == (248, 224, 3) and image.dtype == np.uint8  # 8 px tiles: 28 x 31 -> 224 x 248
    assert tuple(image[0, 0]) == mazes[0].colour  # the top-left wall in the pink maze's colour
    c, r = mazes[0].start
    assert tuple(image[r * 8 + 4, c * 8 + 4]) == PACMAN_COLOUR
    hc, hr = mazes[0].ghost_homes[1]
    assert tuple(image[hr * 8 + 3, hc * 8 + 4]) == GHOST_COLOURS[1]  # Pinky waits in the lair (Blinky is out)
    assert Renderer(tile=4).render(game).shape == (124, 112, 3)


def test_png(tmp_path):
    game = Game(parse_cs188("%%%%%\n%P.G%\n%%%%%"))
    write_png(tmp_path / "x.png", screenshot(game))
    assert (tmp_path / "x.png").read_bytes()[:4] == b"\x89PNG"


def test_symbolic_state_is_json():
    game = Game(bundled_mazes())
    state = json.loads(json.dumps(game.state()))
    assert state["pacman"] == {"pos": [13, 23], "dir": "west"}
    assert [g["name"] for g in state["ghosts"]] == ["Blinky", "Pinky", "Inky", "Sue"]
    assert not state["ghosts"][0]["in_lair"]  # Blinky starts outside (docs/pacman.md, section 3)
    assert state["ghosts"][1]["lair_time"] == 10 and state["ghosts"][1]["in_lair"]
    assert len(state["pills"]) == 220 and len(state["power_pills"]) == 4
    assert (state["lives"], state["score"], state["tick"], state["maze"]) == (3, 0, 0, "pink")
