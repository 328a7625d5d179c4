"""``arena replay RECORD``: re-simulate a game record written by ``arena serve birds --record``.

A record is JSON lines, one per event: ``load_level`` / ``restart`` (level file and
seed), ``shot`` (its parameters, and for accepted shots the score and outcome the
server saw). Replaying starts a fresh world at every load and plays the accepted
shots in order; since the simulator is deterministic, every re-simulated score and
outcome must equal the recorded one.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from sim.birds import Shot, World, load_any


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


def replay(path: str | Path) -> list[Replayed]:
    """Re-simulate every accepted shot of a record."""
    world, level, out = None, 0, []
    for event in read_record(path):
        kind = event["event"]
        if kind in ("load_level", "restart"):
            world, level = World(load_any(event["file"]), event["seed"]), event["level"]
        elif kind == "shot" and event["accepted"]:
            if world is None:
                raise ValueError(f"{path}: a shot before any level was loaded")
            shot = Shot(event["fx"], event["fy"], event["dx"], event["dy"], event["t1"], event["t2"])
            result = world.shoot(shot)
            out.append(Replayed(level, shot, (event["score"], event["outcome"]), (result.score, result.outcome)))
    return out


def run_replay(path: str) -> int:
    results = replay(path)
    for r in results:
        mark = "ok" if r.matches else "DIFFERS"
        print(f"level {r.level:>2}  shot dx={r.shot.dx:>5} dy={r.shot.dy:>5} tap={r.shot.t2:>5}  "
              f"recorded {r.recorded[0]:>6} {r.recorded[1]:<7}  replayed {r.simulated[0]:>6} {r.simulated[1]:<7} {mark}")
    differ = sum(not r.matches for r in results)
    print(f"{len(results)} shots replayed, {differ} differ")
    return 1 if differ else 0
