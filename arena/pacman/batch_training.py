"""RL-PacMan's two training phases with N games at once (``arena train rl-pacman --envs N``).

The episodes are :func:`arena.pacman.episodes.train`'s: phase p plays the games of the seeds'
stream ``TRAINING, run, p`` (the same seeds, the same count), each one life on one level with
the same ends (a win, the first death, the level's time limit) and Table 6.2's rewards. They
are played N at a time on :class:`~arena.sim.pacman.batch.BatchGame` (game i as
``single_life_game`` on its seed), the features of all N computed at once
(:func:`~arena.bots.pacman.batch_state.batch_rows`, equal to ``features(view).row``), and
learned by N SARSA(lambda) learners on the agent's one table, each with its own trace
(:class:`~arena.rl.td.ParallelTabularSarsaLambda`). A game that ends starts the next episode
of the phase at once, so the N learners are always at different points of their episodes.

The table is not the sequential one's: an episode learns from a table the other N - 1 are
changing at the same time, and the n-th episode starts before the (n-1)-th has ended
(docs/pacman.md, section 6). N learners in one state add N updates of it at once, a step of
N alpha delta: above 1 that passes the TD target, so N alpha is kept at most 1 (measured: at
N alpha = 2.56 phase 1 no longer clears pink, all its games being the same walk).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from arena.bots.pacman.agent import RLPacman, rewards
from arena.bots.pacman.batch_state import BatchView, batch_rows
from arena.bots.pacman.graph import MazeGraph, maze_graph
from arena.pacman.episodes import NEVER, TRAINING, Episode, episode_seeds
from arena.rl.td import ParallelTabularSarsaLambda
from arena.sim.pacman import Maze
from arena.sim.pacman.batch import BatchGame
from arena.sim.pacman.engine import LEVEL_CLEAR, LEVEL_TIMEOUT, NOOP, PILL, POWER_PILL
from arena.sim.pacman.graph import graph as engine_graph


def train_batched(
    agent: RLPacman,
    maze: Maze,
    episodes_phase1: int,
    episodes_phase2: int,
    envs: int,
    seed: int = 0,
    progress: Callable[[int, int, int, list[Episode]], None] | None = None,
    run: int = 0,
) -> tuple[list[Episode], list[Episode]]:
    """The two phases of Sec. 6.4 on ``maze``, ``envs`` games at once (``agent.learning`` must be
    set); ``progress(phase, k, n, episodes)`` after each episode, the episodes in the order they ended."""
    if not agent.learning:
        raise ValueError(f"train: {agent.name} is not learning (construct it with learning=True)")
    if envs < 1:
        raise ValueError(f"train: --envs must be at least 1, got {envs}")
    if envs * agent.config.alpha > 1:
        raise ValueError(
            f"train: {envs} learners with alpha {agent.config.alpha} step past the TD target: N learners in the "
            f"same state (every game of phase 1 is the same walk) move its value by N alpha delta; "
            f"keep --envs at most {int(1 / agent.config.alpha)}"
        )
    graph = maze_graph(tuple(maze.floor_rows))
    if graph.tiles != engine_graph(maze).tiles:
        raise AssertionError(f"{maze.name}: the agent's graph numbers the tiles differently")
    learners = ParallelTabularSarsaLambda(agent.learner, envs)
    out: tuple[list[Episode], list[Episode]] = ([], [])
    for phase, n in ((1, episodes_phase1), (2, episodes_phase2)):
        seeds = episode_seeds(seed, n, TRAINING, run, phase)
        out[phase - 1].extend(_phase(agent, learners, graph, maze, seeds, phase, progress))
    return out


def _phase(
    agent: RLPacman,
    learners: ParallelTabularSarsaLambda,
    graph: MazeGraph,
    maze: Maze,
    seeds: list[int],
    phase: int,
    progress: Callable[[int, int, int, list[Episode]], None] | None,
) -> list[Episode]:
    """Phase ``phase``'s episodes of ``seeds`` (phase 1 without ghosts), ``learners.n`` at a time
    (fewer once the seeds run out)."""
    m = min(learners.n, len(seeds))
    done_episodes: list[Episode] = []
    if not m:
        return done_episodes
    overrides: dict[str, Any] = {"lair_base": (NEVER,) * 4} if phase == 1 else {}
    game = BatchGame([maze], m, rules="thesis", ghosts="thesis", lives=1, extra_life_every=None, **overrides)
    total = int(game.stack.pills[0] + game.stack.power[0])
    playing = np.arange(m)
    game.reset(playing, seeds[:m])
    started = m
    eaten = np.zeros(m, np.int64)
    state = np.zeros(m, np.int64)
    action = np.full(m, NOOP, np.int64)  # a game with no episode left keeps going (its state is never read)
    state[playing] = _rows(game, graph, playing)
    action[playing] = learners.act(playing, state[playing])
    while len(playing):
        ev = game.step(action)[playing]
        eaten[playing] += (ev & (PILL | POWER_PILL)) > 0
        terminated = game.game_over[playing] | ((ev & LEVEL_CLEAR) > 0)
        truncated = ~terminated & ((ev & LEVEL_TIMEOUT) > 0)
        nxt = _rows(game, graph, playing)
        r = rewards(ev, agent.config)
        learners.observe(playing, state[playing], action[playing], r, nxt, terminated, truncated)
        state[playing] = nxt
        ended = playing[terminated | truncated]
        for i, won in zip(ended.tolist(), ((ev[terminated | truncated] & LEVEL_CLEAR) > 0).tolist()):
            episode = Episode(int(game.tick[i]), int(game.score[i]), int(eaten[i]) / total, won, int(game.level[i]))
            done_episodes.append(episode)
            if progress:
                progress(phase, len(done_episodes), len(seeds), done_episodes)
        again = ended[: max(0, len(seeds) - started)]
        if len(again):
            game.reset(again, seeds[started : started + len(again)])
            started += len(again)
            eaten[again] = 0
            state[again] = _rows(game, graph, again)
        stopped = np.setdiff1d(ended, again)
        action[stopped] = NOOP
        playing = np.setdiff1d(playing, stopped)
        if len(playing):
            action[playing] = learners.act(playing, state[playing])
    return done_episodes


def _rows(game: BatchGame, graph: MazeGraph, games: np.ndarray) -> np.ndarray:
    """The table rows of ``games`` (``features(view).row`` of each)."""
    view = BatchView(
        graph,
        game.pac[games],
        game.pac_dir[games],
        game.ghost_node[games],
        game.ghost_dir[games],
        game.edible[games],
        game.pellet[games],
    )
    return batch_rows(view)


__all__ = ["train_batched"]
