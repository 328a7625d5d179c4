"""Re-simulating a game record written by ``arena serve birds --record`` or ``arena serve
pacman --record``, read by ``arena.replay.record`` (its header names the game).

Both simulators are deterministic, so every re-simulated result must equal the recorded
one; any difference makes the command ``arena replay`` exit 1.

- Angry Birds: the header's levels (each file found bundled, from the record's folder, or
  at the server's absolute path, with its sha256), ``load_level`` / ``restart`` (the level
  by number, the world's seed and shot noise), ``shot`` (its parameters, and for accepted
  shots the score and outcome the server saw). Replaying refuses a level file whose
  sha256 has changed (format-1 records that kept none replay unchecked), starts a fresh
  world at every load and plays the accepted shots in order; ``arena.replay.film`` films them.
- Ms. Pac-Man: the header's mazes (their text), rules profile and ghost policy,
  ``new_game`` (seed, start maze), ``ticks`` (per tick ``[tick, move, score, lives,
  events]``) and ``game`` (the final tick count and score). Replaying plays every game's
  moves on a fresh ``sim.pacman.Game`` and reports the first tick whose result differs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from arena.errors import ArenaError
from arena.replay.record import LOADS, Record, game_of, read_record
from arena.sim.birds import Shot, ShotResult, World, level_sha256, load_any
from arena.sim.pacman import load_maze, parse_maze_file
from arena.sim.pacman.engine import Game, event_names


class LevelChanged(ArenaError):
    """A record's level file is no longer the one that was played (its sha256 differs)."""


@dataclass(frozen=True)
class Replayed:
    """One accepted shot of an Angry Birds record, re-simulated."""

    level: int
    number: int  # the shot's number in its attempt at the level (1-based; a restart counts afresh)
    shot: Shot
    recorded: tuple[int, str]  # score, outcome
    simulated: tuple[int, str]

    @property
    def matches(self) -> bool:
        return self.recorded == self.simulated

    def describe(self) -> str:
        return (
            f"level {self.level} shot {self.number}: recorded score {self.recorded[0]} {self.recorded[1]}, "
            f"simulated {self.simulated[0]} {self.simulated[1]}"
        )


# ``watch(world, level, shot_number, step, over)``: called before each launch (step 0) and
# after every physics step of the flight (``over`` on the last, once the world has settled)
Watch = Callable[[World, int, int, int, bool], None]


def as_record(record: Record | str | Path, game: str) -> Record:
    """``record`` itself (a RecordError if it is of another game), or the record read from a path."""
    if not isinstance(record, Record):
        return read_record(record, game)
    game_of(record.path, record.game, game)
    return record


def check_level(record: Record, number: int) -> Path:
    """The file of level ``number``, refused if it has changed since it was recorded."""
    path = record.level_file(number)
    recorded = record.levels[number - 1].sha256
    if recorded is None:
        return path
    now = level_sha256(path)
    if now != recorded:
        raise LevelChanged(
            f"level {number} ({path}) has changed since it was played: "
            f"the record has sha256 {recorded}, the file now {now}; refusing to replay"
        )
    return path


def replay(record: Record | str | Path, watch: Watch | None = None) -> list[Replayed]:
    """Re-simulate every accepted shot of an Angry Birds record (read, or its path).

    Every load starts a fresh world from the level file and seed. A level whose file no
    longer has the recorded sha256 raises ``LevelChanged`` before any shot is played."""
    record = as_record(record, "birds")
    loaded = sorted({e["level"] for e in record.events if e["event"] in LOADS})
    levels = {n: load_any(check_level(record, n)) for n in loaded}  # every level checked before any shot
    world, level, number, out = None, 0, 0, []
    for event in record.events:
        kind = event["event"]
        if kind in LOADS:
            world = World(levels[event["level"]], event["seed"], event.get("shot_noise", 0.0))
            level, number = event["level"], 0
        elif kind == "shot" and event["accepted"]:
            assert world is not None  # read_record refuses a shot before any load
            number += 1
            shot = Shot(event["fx"], event["fy"], event["dx"], event["dy"], event["t1"], event["t2"])
            result = _shoot(world, shot, watch, level, number)
            out.append(
                Replayed(level, number, shot, (event["score"], event["outcome"]), (result.score, result.outcome))
            )
    return out


def _shoot(world: World, shot: Shot, watch: Watch | None, level: int, number: int) -> ShotResult:
    if watch is None:
        return world.shoot(shot)
    watch(world, level, number, 0, False)
    world.begin_shot(shot)
    step, over = 0, False
    while not over:
        over = world.advance()
        step += 1
        watch(world, level, number, step, over)
    assert world.last_result is not None  # advance() sets it as the shot ends
    return world.last_result


# -- Ms. Pac-Man ------------------------------------------------------------------


@dataclass(frozen=True)
class TickDifference:
    """The first tick of a game whose replayed result is not the recorded one."""

    tick: int
    move: int
    recorded: tuple[int, int, int, int]  # tick, score, lives, events
    replayed: tuple[int, int, int, int]

    def describe(self) -> str:
        def show(t):
            return f"tick {t[0]} score {t[1]} lives {t[2]} events {','.join(event_names(t[3])) or '-'}"

        return f"tick {self.tick} (move {self.move}): recorded {show(self.recorded)}, replayed {show(self.replayed)}"


@dataclass
class ReplayedGame:
    """One game of a Ms. Pac-Man record, re-simulated."""

    number: int  # 1-based, in the record's order
    seed: int
    start_maze: int  # 1-based
    game: Game
    difference: TickDifference | None = None
    recorded_end: tuple[int, int] | None = None  # ticks, score of the ``game`` event (None: the record ends first)
    last_move: int | None = None  # the move of the tick last played (0-4)

    @property
    def replayed_end(self) -> tuple[int, int]:
        return self.game.tick, self.game.score

    @property
    def matches(self) -> bool:
        return self.difference is None and self.recorded_end in (None, self.replayed_end)

    def play(self, ticks: list[list[int]], watch: Callable[[ReplayedGame], None] | None = None) -> None:
        """Replay recorded ticks up to the first that differs (``watch`` sees each tick played)."""
        game = self.game
        for tick, move, score, lives, events in ticks:
            if self.difference is not None:
                return
            ev = game.step(move)
            self.last_move = move
            if watch is not None:
                watch(self)
            replayed = (game.tick, game.score, game.lives, ev)
            if replayed != (tick, score, lives, events):
                self.difference = TickDifference(tick, move, (tick, score, lives, events), replayed)


def replay_pacman(
    record: Record | str | Path, watch: Callable[[ReplayedGame], None] | None = None
) -> list[ReplayedGame]:
    """Re-simulate every game of a Ms. Pac-Man record (read, or its path; ``watch`` sees every
    tick played). The mazes are the texts the record keeps (a format-1 record without them:
    the maze files)."""
    record = as_record(record, "pacman")
    mazes = [
        parse_maze_file(m.text, m.name) if m.text is not None else load_maze(record.level_file(m.number))
        for m in record.levels
    ]
    rules, ghosts = record.header["rules"], record.header["ghosts"]
    games: list[ReplayedGame] = []
    for event in record.events:
        kind = event["event"]
        if kind == "new_game":
            seed, start = event["seed"], event["start_maze"]
            game = Game(mazes, rules=rules, ghosts=ghosts, seed=seed, start_maze=start - 1)
            games.append(ReplayedGame(len(games) + 1, seed, start, game))
        elif kind == "ticks":
            games[-1].play(event["ticks"], watch)  # read_record refuses ticks outside a game
        elif kind == "game":
            games[-1].recorded_end = (event["ticks"], event["score"])
    return games
