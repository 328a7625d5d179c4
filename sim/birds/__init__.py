"""A headless Angry Birds simulator: levels, physics, scoring and rendering."""

from arena.sim.birds.launch import Shot, ShotResult
from arena.sim.birds.level import Level, LevelError
from arena.sim.birds.level_files import LEVELS, bundled_levels, bundled_packs, level_sha256, load_any, load_bundled
from arena.sim.birds.level_json import from_dict, load, save, to_dict
from arena.sim.birds.world import LOST, PLAYING, WON, World

__all__ = [
    "Level",
    "LevelError",
    "from_dict",
    "load",
    "load_any",
    "save",
    "to_dict",
    "Shot",
    "World",
    "ShotResult",
    "PLAYING",
    "WON",
    "LOST",
    "bundled_packs",
    "bundled_levels",
    "level_sha256",
    "load_bundled",
    "LEVELS",
]
