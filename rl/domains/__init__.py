"""The benchmark domains (constants per docs/rl.md, section 3)."""

from arena.rl.domains.boyan import BoyanChain, spike_features
from arena.rl.domains.mdp import FiniteMDP, random_mdp
from arena.rl.domains.mountain_car import GYMNASIUM, THESIS, MountainCar, MountainCarConfig
from arena.rl.domains.pendulum import InvertedPendulum, PendulumConfig, angular_acceleration
from arena.rl.domains.puddle import PuddleConfig, PuddleWorld, puddle_penalty

__all__ = [
    "BoyanChain",
    "spike_features",
    "FiniteMDP",
    "random_mdp",
    "MountainCar",
    "MountainCarConfig",
    "THESIS",
    "GYMNASIUM",
    "InvertedPendulum",
    "PendulumConfig",
    "angular_acceleration",
    "PuddleWorld",
    "PuddleConfig",
    "puddle_penalty",
]
