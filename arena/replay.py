"""``arena replay RECORD``: re-simulate a game record written by ``arena serve birds --record``
or ``arena serve pacman --record``; the kind of record is told from its content.

A record is JSON lines, one per event. Both simulators are deterministic, so every
re-simulated result must equal the recorded one; any difference makes the command
exit 1.

- Angry Birds: ``load_level`` / ``restart`` (level file and seed), ``shot`` (its
  parameters, and for accepted shots the score and outcome the server saw).
  Replaying starts a fresh world at every load and plays the accepted shots in order.
- Ms. Pac-Man: ``connect`` (the mazes and their text, the rules profile, the ghost
  policy), ``new_game`` (seed, start maze), ``ticks`` (per tick ``[tick, move, score,
  lives, events]``) and ``game`` (the final tick count and score). Replaying plays
  every game's moves on a fresh ``sim.pacman.Game`` and reports the first tick whose
  result differs.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from sim.birds import Shot, World, load_any
from sim.pacman import load_maze, parse_maze_file
from sim.pacman.engine import Game, event_names


@dataclass(frozen=True)
class Replayed:
    level: int
    shot: Shot
    recorded: tuple[int, str]  # score, outcome
    simulated: tuple[int, str]

    @property
    def matches(self) -> bool:
        return self.recorded == self.simulated


def read_record(path: str | Path) -> list[dict]:
    """The events of a record; a torn last line (a killed server) is skipped."""
    events = []
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    for number, line in enumerate(lines, 1):
        try:
            events.append(json.loads(line))
        except json.JSONDecodeError:
            if number == len(lines):
                break
            raise ValueError(f"{path}:{number}: not a JSON line") from None
    return events


def record_kind(events: list[dict]) -> str:
    """``"pacman"`` or ``"birds"``: a Ms. Pac-Man record names mazes and plays ticks."""
    for event in events:
        if event.get("event") == "connect":
            return "pacman" if "mazes" in event else "birds"
        if event.get("event") in ("new_game", "ticks"):
            return "pacman"
    return "birds"


def replay(path: str | Path) -> list[Replayed]:
    """Re-simulate every accepted shot of an Angry Birds record."""
    world, level, out = None, 0, []
    for event in read_record(path):
        kind = event["event"]
        if kind in ("load_level", "restart"):
            world = World(load_any(event["file"]), event["seed"], event.get("shot_noise", 0.0))
            level = event["level"]
        elif kind == "shot" and event["accepted"]:
            if world is None:
                raise ValueError(f"{path}: a shot before any level was loaded")
            shot = Shot(event["fx"], event["fy"], event["dx"], event["dy"], event["t1"], event["t2"])
            result = world.shoot(shot)
            out.append(Replayed(level, shot, (event["score"], event["outcome"]), (result.score, result.outcome)))
    return out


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

    def play(self, ticks: list[list[int]]) -> None:
        """Replay recorded ticks up to the first that differs."""
        game = self.game
        for tick, move, score, lives, events in ticks:
            if self.difference is not None:
                return
            ev = game.step(move)
            replayed = (game.tick, game.score, game.lives, ev)
            if replayed != (tick, score, lives, events):
                self.difference = TickDifference(tick, move, (tick, score, lives, events), replayed)


def replay_pacman(path: str | Path) -> list[ReplayedGame]:
    """Re-simulate every game of a Ms. Pac-Man record."""
    events = read_record(path)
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
            game = Game(mazes, rules=connect["rules"], ghosts=connect["ghosts"], seed=event["seed"],
                        start_maze=event["start_maze"] - 1)
            games.append(ReplayedGame(len(games) + 1, event["seed"], event["start_maze"], game))
        elif kind in ("ticks", "game"):
            if not games:
                raise ValueError(f"{path}:{number}: a {kind} event before any new_game")
            if kind == "ticks":
                games[-1].play(event["ticks"])
            else:
                games[-1].recorded_end = (event["ticks"], event["score"])
    return games


def run_replay(path: str) -> int:
    if record_kind(read_record(path)) == "pacman":
        return _run_pacman(path)
    results = replay(path)
    for r in results:
        mark = "ok" if r.matches else "DIFFERS"
        print(f"level {r.level:>2}  shot dx={r.shot.dx:>5} dy={r.shot.dy:>5} tap={r.shot.t2:>5}  "
              f"recorded {r.recorded[0]:>6} {r.recorded[1]:<7}  replayed {r.simulated[0]:>6} {r.simulated[1]:<7} {mark}")
    differ = sum(not r.matches for r in results)
    print(f"{len(results)} shots replayed, {differ} differ")
    return 1 if differ else 0


def _run_pacman(path: str) -> int:
    games = replay_pacman(path)
    for g in games:
        ticks, score = g.replayed_end
        recorded = f"{g.recorded_end[1]:>6}" if g.recorded_end else "     -"
        line = (f"game {g.number:>2}  maze {g.start_maze} seed {g.seed:<4} {ticks:>6} ticks  recorded {recorded}  "
                f"replayed {score:>6}  ")
        if g.difference is not None:
            line += f"DIFFERS at {g.difference.describe()}"
        elif not g.matches:
            line += f"DIFFERS at the end: recorded {g.recorded_end[0]} ticks, score {g.recorded_end[1]}"
        else:
            line += "ok"
        print(line)
    differ = sum(not g.matches for g in games)
    print(f"{len(games)} games replayed, {differ} differ")
    return 1 if differ else 0
