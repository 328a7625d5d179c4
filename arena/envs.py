"""Every Gymnasium environment of the project, registered under ``arena/...`` ids.

Importing this module registers them (Gymnasium 1.x has no entry-point plugins):

    >>> import gymnasium as gym
    >>> import arena.envs
    >>> gym.register_envs(arena.envs)  # the same import, spelled so linters keep it
    >>> env = gym.make("arena/AngryBirds-v0", observation="symbolic")
    >>> sorted(ENV_IDS)[:3]
    ['arena/AngryBirds-v0', 'arena/BoyanChain13-v0', 'arena/BoyanChain98-v0']

- ``arena/AngryBirds-v0``: one level of the Angry Birds simulator, one step a shot
  (``sim.birds.env``);
- ``arena/MsPacman-tile-v0``: the Ms. Pac-Man tile engine, one step a tick (``sim.pacman.env``),
  batched by ``gym.make_vec(..., vectorization_mode="vector_entry_point")`` (``sim.pacman.vector_env``);
- the RL library's domains (``rl.gym_adapters.DOMAIN_IDS``): Mountain Car (the thesis'
  and Gymnasium's), the inverted pendulum, Boyan's chains, the puddle world.

The registration lives here, not beside the environments, because sim and rl import
no other package of the project (docs/index.md, section 3).
"""

from __future__ import annotations

import gymnasium as gym

from arena.rl.gym_adapters import DOMAIN_IDS

# id -> (entry point, keyword arguments)
ENV_IDS: dict[str, tuple[str, dict]] = {
    "arena/AngryBirds-v0": ("arena.sim.birds.env:AngryBirdsEnv", {}),
    "arena/MsPacman-tile-v0": ("arena.sim.pacman.env:MsPacmanTileEnv", {}),
    **{env_id: ("arena.rl.gym_adapters:DomainEnv", {"factory": factory}) for env_id, factory in DOMAIN_IDS.items()},
}
# id -> the vector env that ``gym.make_vec(id, vectorization_mode="vector_entry_point")`` builds
VECTOR_ENTRY_POINTS: dict[str, str] = {"arena/MsPacman-tile-v0": "arena.sim.pacman.vector_env:MsPacmanTileVectorEnv"}


def register() -> None:
    """Register every environment of ``ENV_IDS`` (idempotent; done on import)."""
    for env_id, (entry_point, kwargs) in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id, entry_point=entry_point, vector_entry_point=VECTOR_ENTRY_POINTS.get(env_id), kwargs=kwargs
            )


register()
