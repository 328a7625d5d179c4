"""Re-simulating a game record written by ``arena serve birds --record`` or ``arena serve
pacman --record``; the kind of record is told from its content.

A record is JSON lines, one per event. Both simulators are deterministic, so every
re-simulated result must equal the recorded one; any difference makes the command
``arena replay`` exit 1.

- Angry Birds: ``load_level`` / ``restart`` (level file, its sha256 and the seed),
  ``shot`` (its parameters, and for accepted shots the score and outcome the server
  saw). Replaying refuses a level file whose sha256 has changed (older records carry
  none, and replay unchecked), starts a fresh world at every load and plays the
  accepted shots in order; ``arena.replay.film`` films them.
- Ms. Pac-Man: ``connect`` (the mazes and their text, the rules profile, the ghost
  policy), ``new_game`` (seed, start maze), ``ticks`` (per tick ``[tick, move, score,
  lives, events]``) and ``game`` (the final tick count and score). Replaying plays
  every game's moves on a fresh ``sim.pacman.Game`` and reports the first tick whose
  result differs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from arena.files import read_lines
from arena.sim.birds import Shot, ShotResult, World, level_sha256, load_any
from arena.sim.pacman import load_maze, parse_maze_file
from arena.sim.pacman.engine import Game, event_names


class LevelChanged(ValueError):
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


def record_kind(events: list[dict]) -> str:
    """``"pacman"`` or ``"birds"``: a Ms. Pac-Man record names mazes and plays ticks."""
    for event in events:
        if event.get("event") == "connect":
            return "pacman" if "mazes" in event else "birds"
        if event.get("event") in ("new_game", "ticks"):
            return "pacman"
    return "birds"


def unhashed_levels(events: list[dict]) -> list[int]:
    """The levels whose loads carry no sha256 (a record from before the server kept them)."""
    return sorted({e["level"] for e in events if e["event"] in ("load_level", "restart") and "sha256" not in e})


def check_level(event: dict) -> None:
    """Refuse a load event whose level file has changed since it was recorded."""
    recorded = event.get("sha256")
    if recorded is None:
        return
    now = level_sha256(event["file"])
    if now != recorded:
        raise LevelChanged(
            f"level {event['level']} ({event['file']}) has changed since it was played: "
            f"the record has sha256 {recorded}, the file now {now}; refusing to replay"
        )


def replay(record: str | Path | list[dict], watch: Watch | None = None) -> list[Replayed]:
    """Re-simulate every accepted shot of an Angry Birds record (a path, or its events).

    Every load starts a fresh world from the level file and seed. A level whose file no
    longer has the recorded sha256 raises ``LevelChanged`` before any shot is played."""
    events = read_lines(record) if isinstance(record, (str, Path)) else record
    loads = [e for e in events if e["event"] in ("load_level", "restart")]
    for event in {(e["file"], e.get("sha256")): e for e in loads}.values():  # every level checked before any shot
        check_level(event)
    levels = {file: load_any(file) for file in dict.fromkeys(e["file"] for e in loads)}  # each file read once
    world, level, number, out = None, 0, 0, []
    for event in events:
        kind = event["event"]
        if kind in ("load_level", "restart"):
            world = World(levels[event["file"]], event["seed"], event.get("shot_noise", 0.0))
            level, number = event["level"], 0
        elif kind == "shot" and event["accepted"]:
            if world is None:
                raise ValueError(
                    f"{record if isinstance(record, (str, Path)) else 'the record'}: a shot before any level was loaded"
                )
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
            if watch is not None:
                watch(self)
            replayed = (game.tick, game.score, game.lives, ev)
            if replayed != (tick, score, lives, events):
                self.difference = TickDifference(tick, move, (tick, score, lives, events), replayed)


def replay_pacman(path: str | Path, watch: Callable[[ReplayedGame], None] | None = None) -> list[ReplayedGame]:
    """Re-simulate every game of a Ms. Pac-Man record (``watch`` sees every tick played)."""
    events = read_lines(path)
    connect = next((e for e in events if e["event"] == "connect"), None)
    if connect is None or "mazes" not in connect:
        raise ValueError(f"{path}: no connect event naming the mazes: not a Ms. Pac-Man record")
    files = connect["mazes"]
    texts = connect.get("maze_texts")
    mazes = [parse_maze_file(t, f) for t, f in zip(texts, files)] if texts else [load_maze(f) for f in files]
    games: list[ReplayedGame] = []
    for number, event in enumerate(events, 1):
        kind = event["event"]
        if kind == "new_game":
            game = Game(
                mazes,
                rules=connect["rules"],
                ghosts=connect["ghosts"],
                seed=event["seed"],
                start_maze=event["start_maze"] - 1,
            )
            games.append(ReplayedGame(len(games) + 1, event["seed"], event["start_maze"], game))
        elif kind in ("ticks", "game"):
            if not games:
                raise ValueError(f"{path}:{number}: a {kind} event before any new_game")
            if kind == "ticks":
                games[-1].play(event["ticks"], watch)
            else:
                games[-1].recorded_end = (event["ticks"], event["score"])
    return games
