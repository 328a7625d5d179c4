"""Ms. Pac-Man agents on the engine: the one episode loop, the two-phase training, and the
thesis' evaluation.

Everything here drives ``sim.pacman.Game`` directly (no socket), which is what makes
1,800 training episodes a matter of minutes. Every agent is an agent of the contract
(bots/pacman/contract.py): :func:`run_episode` drives it exactly as the socket loop
(bots/pacman/play.py) does, on a :class:`GameObserver`'s observations of the engine.

- Training (Sec. 6.4): phase 1 on pink without ghosts (they never leave the lair),
  phase 2 with the thesis' ghosts, starting from phase 1's table. An episode is one life
  on one level: it ends when the maze is cleared (a win), when she is caught, or
  (truncated) at the level's time limit.
- Table 6.3: single-life episodes per maze: level completion (the share of the maze's
  pills and power pills eaten), wins, steps, score, each with its standard deviation.
- Table 6.4: full games, 3 lives, an extra life every 10,000 points, the levels going on
  through the maze cycle from the row's maze: average and maximum score.

Every episode's game seed comes from numpy's ``SeedSequence`` of the run's seed S
(:func:`episode_seeds`): one stream per use (training, Table 6.3, Table 6.4, the baseline
games), spawned once per episode. Two seeds share no episode, and the same seed plays the
same episodes (docs/pacman.md, section 7).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from arena.bots.pacman.agent import RLPacman
from arena.bots.pacman.contract import Agent, Decision, Observation, Outcome
from arena.bots.pacman.graph import MazeGraph, maze_graph
from arena.bots.pacman.state import Ghost, View
from arena.progress import counter
from arena.sim.pacman import Maze
from arena.sim.pacman.engine import LEVEL_CLEAR, LEVEL_TIMEOUT, PILL, POWER_PILL, Game

NEVER = 10**9  # lair time of ghosts kept out of phase 1
TRAINING, TABLE_6_3, TABLE_6_4, GAMES = range(4)  # the streams of episode seeds under one seed


class TimedAgent:
    """An agent whose decisions are timed (ms, into ``ms``); otherwise the agent itself."""

    def __init__(self, agent: Agent, ms: list[float]):
        self.agent, self.ms, self.name = agent, ms, agent.name

    def level_started(self, level: int) -> None:
        self.agent.level_started(level)

    def act(self, observation: Observation) -> Decision | None:
        t0 = time.perf_counter()
        decision = self.agent.act(observation)
        self.ms.append(1000 * (time.perf_counter() - t0))
        return decision

    def observe(self, outcome: Outcome) -> None:
        self.agent.observe(outcome)


def episode_seeds(seed: int, n: int, *stream: int) -> list[int]:
    """The game seeds of ``n`` episodes: the child ``stream`` (a path of spawn keys, e.g.
    ``TRAINING, run, phase``) of ``SeedSequence(seed)``, spawned once per episode, each child's
    first 64-bit word. Episode k's seed is the same for any ``n``.

    >>> episode_seeds(0, 3, TABLE_6_3)[:2] == episode_seeds(0, 2, TABLE_6_3)
    True
    >>> set(episode_seeds(0, 100, TABLE_6_3)) & set(episode_seeds(1, 100, TABLE_6_3))
    set()
    """
    parent = np.random.SeedSequence(seed, spawn_key=stream)  # = SeedSequence(seed).spawn(...)[i] ... down the path
    return [int(child.generate_state(1, np.uint64)[0]) for child in parent.spawn(n)]


FULL_GAME_TICKS = 100_000  # a safety cap on one full game (about 100 levels at the time limit)


class GameObserver:
    """The agent's :class:`Observation` of an engine game (node indices shared, checked once per maze)."""

    def __init__(self) -> None:
        self._graphs: dict[int, tuple[Maze, MazeGraph]] = {}  # id(maze) -> (the maze, kept alive: its id stays its own)

    def __call__(self, game: Game) -> Observation:
        kept = self._graphs.get(id(game.maze))
        if kept is not None and kept[0] is game.maze:
            g = kept[1]
        else:
            g = maze_graph(tuple(game.maze.floor_rows))
            if g.tiles != game.graph.tiles:
                raise AssertionError(f"{game.maze.name}: the agent's graph numbers the tiles differently")
            self._graphs[id(game.maze)] = (game.maze, g)
        ghosts = tuple(Ghost(n, d, e) for n, d, e in zip(game.ghost_node, game.ghost_dir, game.edible))
        view = View(g, game.pac, game.pac_dir, ghosts, np.frombuffer(game.pellet, np.uint8))
        return Observation(view, game.tick, game.level, game.score, game.lives)


@dataclass(frozen=True)
class Episode:
    """How an episode went: its ticks, the score, the share of the first level's pills and
    power pills eaten on it (0..1), whether she cleared that level, the level it ended on."""

    steps: int
    score: int
    completion: float
    won: bool
    level: int


def single_life_game(maze: Maze, seed: int, ghosts: bool = True) -> Game:
    """One life on one maze, the thesis' episode (no extra life; no ghosts for phase 1)."""
    overrides: dict[str, Any] = {} if ghosts else {"lair_base": (NEVER,) * 4}
    return Game(maze, rules="thesis", ghosts="thesis", seed=seed, lives=1, extra_life_every=None, **overrides)


def full_game(mazes: Sequence[Maze], start_maze: int, seed: int) -> Game:
    """A game as in Table 6.4: 3 lives, an extra life every 10,000 points, the maze cycle from ``start_maze``."""
    return Game(mazes, rules="thesis", ghosts="thesis", seed=seed, start_maze=start_maze)


def run_episode(
    agent: Agent, game: Game, one_level: bool = True, max_ticks: int | None = None, observer: GameObserver | None = None
) -> Episode:
    """The episode loop every engine-side use shares (for a learner, Algorithm 6.1's inner loop):
    ``level_started``, then per tick ``act``, the engine's step, ``observe``.

    The episode ends (terminated) at game over and, with ``one_level``, when the level is
    cleared; it is cut short (truncated) at the level's time limit with ``one_level``, and
    at ``max_ticks`` ticks of the game."""
    observer = observer or GameObserver()
    total, eaten, won, first_level = game.pills_left + game.power_left, 0, False, True
    agent.level_started(game.maze_index + 1)
    observation = observer(game)
    while True:
        decision = agent.act(observation)
        ev = game.step(None if decision is None else decision.direction)
        if first_level:
            eaten += bool(ev & (PILL | POWER_PILL))
            if ev & (LEVEL_CLEAR | LEVEL_TIMEOUT):
                first_level, won = False, bool(ev & LEVEL_CLEAR)
        terminated = game.game_over or bool(one_level and ev & LEVEL_CLEAR)
        truncated = not terminated and (
            bool(one_level and ev & LEVEL_TIMEOUT) or (max_ticks is not None and game.tick >= max_ticks)
        )
        observation = observer(game)
        agent.observe(Outcome(ev, observation, terminated, truncated))
        if terminated or truncated:
            return Episode(game.tick, game.score, eaten / total, won, game.level)


def train(
    agent: RLPacman,
    maze: Maze,
    episodes_phase1: int,
    episodes_phase2: int,
    seed: int = 0,
    progress: Callable[[int, int, int, list[Episode]], None] | None = None,
    run: int = 0,
) -> tuple[list[Episode], list[Episode]]:
    """The two phases of Sec. 6.4 on ``maze`` (``agent.learning`` must be set), the games of
    phase p from the seeds' stream ``TRAINING, run, p``; ``progress(phase, k, n, episodes)``
    after each episode."""
    if not agent.learning:
        raise ValueError(f"train: {agent.name} is not learning (construct it with learning=True)")
    observer = GameObserver()
    out: tuple[list[Episode], list[Episode]] = ([], [])
    for phase, n in ((1, episodes_phase1), (2, episodes_phase2)):
        for k, game_seed in enumerate(episode_seeds(seed, n, TRAINING, run, phase)):
            game = single_life_game(maze, game_seed, ghosts=phase == 2)
            out[phase - 1].append(run_episode(agent, game, observer=observer))
            if progress:
                progress(phase, k + 1, n, out[phase - 1])
    return out


def evaluate_episodes(
    agent: Agent, maze: Maze, episodes: int, seed: int = 0, played: Callable[[], None] | None = None
) -> list[Episode]:
    """Table 6.3's episodes: ``episodes`` single lives on ``maze`` with the seeds' stream
    ``TABLE_6_3`` (the same games on every maze's row); ``played()`` after each."""
    observer = GameObserver()
    out = []
    for game_seed in episode_seeds(seed, episodes, TABLE_6_3):
        out.append(run_episode(agent, single_life_game(maze, game_seed), observer=observer))
        if played:
            played()
    return out


@dataclass(frozen=True)
class EpisodeSummary:
    """One row of Table 6.3 (percentages 0..100; std = population standard deviation)."""

    maze: str
    episodes: int
    completion: float
    completion_std: float
    wins: float
    steps: float
    steps_std: float
    score: float
    score_std: float

    @classmethod
    def of(cls, maze: str, episodes: Sequence[Episode]) -> EpisodeSummary:
        c = [100 * e.completion for e in episodes]
        s = [e.steps for e in episodes]
        v = [e.score for e in episodes]
        return cls(
            maze,
            len(episodes),
            statistics.fmean(c),
            statistics.pstdev(c),
            100 * statistics.fmean(e.won for e in episodes),
            statistics.fmean(s),
            statistics.pstdev(s),
            statistics.fmean(v),
            statistics.pstdev(v),
        )


@dataclass(frozen=True)
class GameSummary:
    """One row of Table 6.4 (std = population standard deviation of the scores)."""

    maze: str
    games: int
    average: float
    max: int
    std: float


# The thesis' own rows (Tables 6.3 and 6.4, 100 episodes and 50 games a maze), printed beside ours.
THESIS_6_3 = {
    "pink": EpisodeSummary("pink", 100, 80, 24, 40, 348.7, 153, 2292.3, 977),
    "light-blue": EpisodeSummary("light-blue", 100, 70, 24, 33, 319.4, 143, 2538.4, 1045),
    "orange": EpisodeSummary("orange", 100, 80, 20, 25, 360.8, 155, 2515.7, 1011),
}
THESIS_6_4 = {"pink": (9665, 20860), "light-blue": (12753, 38840), "orange": (11587, 27620)}


def table_6_3(
    agent_for: Callable[[], Agent],
    mazes: Sequence[Maze],
    episodes: int = 100,
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> list[EpisodeSummary]:
    """Table 6.3 for ``mazes``; ``agent_for()`` gives the agent for each maze (a fresh, freshly
    seeded one); ``progress(done, total)`` after each episode."""
    played = counter(len(mazes) * episodes, progress)
    return [EpisodeSummary.of(m.name, evaluate_episodes(agent_for(), m, episodes, seed, played)) for m in mazes]


def table_6_4(
    agent_for: Callable[[], Agent],
    mazes: Sequence[Maze],
    rows: Sequence[int],
    games: int = 50,
    seed: int = 0,
    max_ticks: int = FULL_GAME_TICKS,
    progress: Callable[[int, int], None] | None = None,
) -> list[GameSummary]:
    """Table 6.4: for each row's maze index, ``games`` full games over the cycle ``mazes``
    with the seeds' stream ``TABLE_6_4``, each ended after ``max_ticks`` ticks if it lasts
    that long; ``progress(done, total)`` after each game."""
    out = []
    observer = GameObserver()
    played = counter(len(rows) * games, progress)
    seeds = episode_seeds(seed, games, TABLE_6_4)
    for i in rows:
        agent = agent_for()
        scores = []
        for game_seed in seeds:
            game = full_game(mazes, i, game_seed)
            scores.append(run_episode(agent, game, one_level=False, max_ticks=max_ticks, observer=observer).score)
            played()
        out.append(GameSummary(mazes[i].name, games, statistics.fmean(scores), max(scores), statistics.pstdev(scores)))
    return out


def markdown(t63: Sequence[EpisodeSummary], t64: Sequence[GameSummary], seed: int = 0) -> str:
    """Both tables in the thesis' layout, each title with the ``seed`` they were played with
    (a table without rows is left out); below a row of a maze the thesis played, its own
    numbers (``THESIS_6_3``, ``THESIS_6_4``)."""
    lines: list[str] = []
    if t63:
        lines += [
            f"Table 6.3: testing performance ({t63[0].episodes} single-life episodes per maze, seed {seed})",
            "",
            "| Maze | Level completion | Wins | # Steps | Score |",
            "|---|---|---|---|---|",
        ]
        for r in t63:
            for name, row in ((r.maze, r), ("(thesis)", THESIS_6_3.get(r.maze))):
                if row is not None:
                    lines.append(
                        f"| {name} | {row.completion:.0f}% (±{row.completion_std:.0f}) | {row.wins:.0f}% | "
                        f"{row.steps:.1f} (±{row.steps_std:.0f}) | {row.score:.1f} (±{row.score_std:.0f}) |"
                    )
    if t64:
        lines += ([""] if lines else []) + [
            f"Table 6.4: game score ({t64[0].games} full games per maze, seed {seed})",
            "",
            "| Maze | Average score | Std | Max score |",
            "|---|---|---|---|",
        ]
        for g in t64:
            lines.append(f"| {g.maze} | {g.average:.0f} | {g.std:.0f} | {g.max} |")
            if g.maze in THESIS_6_4:
                lines.append("| (thesis) | {} | | {} |".format(*THESIS_6_4[g.maze]))
    return "\n".join(lines) + "\n"


def csv_rows(t63: Sequence[EpisodeSummary], t64: Sequence[GameSummary]) -> list[list[object]]:
    """Both tables as CSV rows (one header, one row per table row, blanks where a table has no value)."""
    head: list[object] = [
        "table",
        "maze",
        "n",
        "completion_pct",
        "completion_std",
        "wins_pct",
        "steps",
        "steps_std",
        "score",
        "score_std",
        "max_score",
    ]
    rows: list[list[object]] = [head]
    for r in t63:
        rows.append(
            [
                "6.3",
                r.maze,
                r.episodes,
                round(r.completion, 2),
                round(r.completion_std, 2),
                round(r.wins, 2),
                round(r.steps, 2),
                round(r.steps_std, 2),
                round(r.score, 2),
                round(r.score_std, 2),
                "",
            ]
        )
    for g in t64:
        rows.append(["6.4", g.maze, g.games, "", "", "", "", "", round(g.average, 2), round(g.std, 2), g.max])
    return rows


__all__ = [
    "Episode",
    "EpisodeSummary",
    "GameObserver",
    "GameSummary",
    "THESIS_6_3",
    "THESIS_6_4",
    "csv_rows",
    "episode_seeds",
    "evaluate_episodes",
    "full_game",
    "markdown",
    "run_episode",
    "single_life_game",
    "table_6_3",
    "table_6_4",
    "train",
]
