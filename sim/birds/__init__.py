"""A headless Angry Birds simulator: levels, physics, scoring and rendering."""

from sim.birds.level import Level, LevelError, from_dict, load, save, to_dict

__all__ = ["Level", "LevelError", "from_dict", "load", "save", "to_dict"]
