"""RL-PacMan on the engine: episodes, the two-phase training, and the thesis' evaluation.

Everything here drives ``sim.pacman.Game`` directly (no socket), which is what makes
1,800 training episodes a matter of minutes. A *policy* is any ``Callable[[Game], int]``
(the engine's game in, a direction out), so the evaluation tables serve any agent:
:func:`greedy_policy` wraps RL-PacMan; a search agent can use the game as its forward
model.

- Training (Sec. 6.4): phase 1 on pink without ghosts (they never leave the lair),
  phase 2 with the thesis' ghosts, starting from phase 1's table. An episode is one life
  on one level: it ends when the maze is cleared (a win), when she is caught, or
  (truncated) at the level's time limit.
- Table 6.3: single-life episodes per maze: level completion (the share of the maze's
  pills and power pills eaten), wins, steps, score, each with its standard deviation.
- Table 6.4: full games, 3 lives, an extra life every 10,000 points, the levels going on
  through the maze cycle from the row's maze: average and maximum score.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from arena.bots.pacman.agent import RLPacman
from arena.bots.pacman.graph import MazeGraph, maze_graph
from arena.bots.pacman.state import Ghost, View
from arena.sim.pacman import Maze
from arena.sim.pacman.engine import LEVEL_CLEAR, LEVEL_TIMEOUT, PILL, POWER_PILL, Game

Policy = Callable[[Game], int]
NEVER = 10 ** 9  # lair time of ghosts kept out of phase 1
FULL_GAME_TICKS = 100_000  # a safety cap on one full game (about 100 levels at the time limit)


class GameView:
    """The agent's :class:`View` of an engine game (node indices shared, checked once per maze)."""

    def __init__(self) -> None:
        self._graphs: dict[int, tuple[Maze, MazeGraph]] = {}  # id(maze) -> (the maze, kept alive: its id stays its own)

    def __call__(self, game: Game) -> View:
        maze, g = self._graphs.get(id(game.maze), (None, None))
        if maze is not game.maze:
            g = maze_graph(tuple(game.maze.floor_rows))
            if g.tiles != game.graph.tiles:
                raise AssertionError(f"{game.maze.name}: the agent's graph numbers the tiles differently")
            self._graphs[id(game.maze)] = (game.maze, g)
        ghosts = tuple(Ghost(n, d, e) for n, d, e in zip(game.ghost_node, game.ghost_dir, game.edible))
        return View(g, game.pac, game.pac_dir, ghosts, np.frombuffer(game.pellet, np.uint8))


def greedy_policy(agent: RLPacman) -> Policy:
    """RL-PacMan's greedy policy as a :data:`Policy`."""
    view = GameView()
    return lambda game: agent.greedy(view(game))


@dataclass(frozen=True)
class Episode:
    steps: int
    score: int
    completion: float  # share of the maze's pills and power pills eaten, 0..1
    won: bool


def single_life_game(maze: Maze, seed: int, ghosts: bool = True) -> Game:
    """One life on one maze, the thesis' episode (no extra life; no ghosts for phase 1)."""
    overrides = {} if ghosts else {"lair_base": (NEVER,) * 4}
    return Game(maze, rules="thesis", ghosts="thesis", seed=seed, lives=1, extra_life_every=None, **overrides)


def _pellets(game: Game) -> int:
    return game.pills_left + game.power_left


def learn_episode(agent: RLPacman, game: Game, view: GameView | None = None) -> Episode:
    """One learning episode (Algorithm 6.1): act, step, observe, until the episode ends."""
    view = view or GameView()
    total, eaten = _pellets(game), 0
    action = agent.act(view(game))
    while True:
        ev = game.step(action)
        eaten += bool(ev & (PILL | POWER_PILL))
        terminated = bool(game.game_over or ev & LEVEL_CLEAR)
        truncated = not terminated and bool(ev & LEVEL_TIMEOUT)
        nxt = view(game)
        agent.observe(ev, nxt, terminated, truncated)
        if terminated or truncated:
            return Episode(game.tick, game.score, eaten / total, bool(ev & LEVEL_CLEAR))
        action = agent.act(nxt)


def play_episode(policy: Policy, game: Game) -> Episode:
    """One single-life episode of ``policy``, no learning."""
    total, eaten = _pellets(game), 0
    while True:
        ev = game.step(policy(game))
        eaten += bool(ev & (PILL | POWER_PILL))
        if game.game_over or ev & (LEVEL_CLEAR | LEVEL_TIMEOUT):
            return Episode(game.tick, game.score, eaten / total, bool(ev & LEVEL_CLEAR))


def train(agent: RLPacman, maze: Maze, episodes_phase1: int, episodes_phase2: int, seed: int = 0,
          progress: Callable[[int, int, int, list[Episode]], None] | None = None) -> tuple[list[Episode], list[Episode]]:
    """The two phases of Sec. 6.4 on ``maze``; ``progress(phase, k, n, episodes)`` after each episode."""
    view = GameView()
    out: tuple[list[Episode], list[Episode]] = ([], [])
    for phase, n in ((1, episodes_phase1), (2, episodes_phase2)):
        for k in range(n):
            game = single_life_game(maze, seed * 1_000_003 + phase * 100_000 + k, ghosts=phase == 2)
            out[phase - 1].append(learn_episode(agent, game, view))
            if progress:
                progress(phase, k + 1, n, out[phase - 1])
    return out


def evaluate_episodes(policy: Policy, maze: Maze, episodes: int, seed: int = 0) -> list[Episode]:
    """Table 6.3's episodes: ``episodes`` single lives on ``maze`` with seeds seed, seed+1, ..."""
    return [play_episode(policy, single_life_game(maze, seed + k)) for k in range(episodes)]


def full_game(policy: Policy, mazes: Sequence[Maze], start_maze: int, seed: int,
              max_ticks: int = FULL_GAME_TICKS) -> int:
    """One game as in Table 6.4: 3 lives, an extra life every 10,000 points, the maze cycle
    from ``start_maze``; its score."""
    game = Game(mazes, rules="thesis", ghosts="thesis", seed=seed, start_maze=start_maze)
    while not game.game_over and game.tick < max_ticks:
        game.step(policy(game))
    return game.score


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
        return cls(maze, len(episodes), statistics.fmean(c), statistics.pstdev(c),
                   100 * statistics.fmean(e.won for e in episodes), statistics.fmean(s), statistics.pstdev(s),
                   statistics.fmean(v), statistics.pstdev(v))


@dataclass(frozen=True)
class GameSummary:
    """One row of Table 6.4."""

    maze: str
    games: int
    average: float
    max: int


def table_6_3(policy_for: Callable[[], Policy], mazes: Sequence[Maze], episodes: int = 100,
              seed: int = 0) -> list[EpisodeSummary]:
    """Table 6.3 for ``mazes``; ``policy_for()`` gives a fresh (freshly seeded) policy per maze."""
    return [EpisodeSummary.of(m.name, evaluate_episodes(policy_for(), m, episodes, seed)) for m in mazes]


def table_6_4(policy_for: Callable[[], Policy], mazes: Sequence[Maze], rows: Sequence[int],
              games: int = 50, seed: int = 0, max_ticks: int = FULL_GAME_TICKS) -> list[GameSummary]:
    """Table 6.4: for each row's maze index, ``games`` full games over the cycle ``mazes``,
    each ended after ``max_ticks`` ticks if it lasts that long."""
    out = []
    for i in rows:
        policy = policy_for()
        scores = [full_game(policy, mazes, i, seed + k, max_ticks) for k in range(games)]
        out.append(GameSummary(mazes[i].name, games, statistics.fmean(scores), max(scores)))
    return out


def markdown(t63: Sequence[EpisodeSummary], t64: Sequence[GameSummary]) -> str:
    """Both tables in the thesis' layout (a table without rows is left out)."""
    lines: list[str] = []
    if t63:
        lines += [f"Table 6.3: testing performance ({t63[0].episodes} single-life episodes per maze)", "",
                  "| Maze | Level completion | Wins | # Steps | Score |", "|---|---|---|---|---|"]
        for r in t63:
            lines.append(f"| {r.maze} | {r.completion:.0f}% (±{r.completion_std:.0f}) | {r.wins:.0f}% | "
                         f"{r.steps:.1f} (±{r.steps_std:.0f}) | {r.score:.1f} (±{r.score_std:.0f}) |")
    if t64:
        lines += ([""] if lines else []) + [f"Table 6.4: game score ({t64[0].games} full games per maze)", "",
                                            "| Maze | Average score | Max score |", "|---|---|---|"]
        lines += [f"| {r.maze} | {r.average:.0f} | {r.max} |" for r in t64]
    return "\n".join(lines) + "\n"


def csv_rows(t63: Sequence[EpisodeSummary], t64: Sequence[GameSummary]) -> list[list[object]]:
    """Both tables as CSV rows (one header, one row per table row, blanks where a table has no value)."""
    head = ["table", "maze", "n", "completion_pct", "completion_std", "wins_pct", "steps", "steps_std",
            "score", "score_std", "max_score"]
    rows: list[list[object]] = [head]
    for r in t63:
        rows.append(["6.3", r.maze, r.episodes, round(r.completion, 2), round(r.completion_std, 2), round(r.wins, 2),
                     round(r.steps, 2), round(r.steps_std, 2), round(r.score, 2), round(r.score_std, 2), ""])
    for r in t64:
        rows.append(["6.4", r.maze, r.games, "", "", "", "", "", round(r.average, 2), "", r.max])
    return rows



__all__ = ["Episode", "EpisodeSummary", "GameSummary", "GameView", "Policy", "csv_rows", "evaluate_episodes",
           "full_game", "greedy_policy", "learn_episode", "markdown", "play_episode", "single_life_game",
           "table_6_3", "table_6_4", "train"]
