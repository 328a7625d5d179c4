"""A replayed game as one self-contained HTML page (``arena replay RECORD --html game.html``).

The page is the player ``arena/replay/player.html`` with the game inlined as JSON: no
network, nothing to install, any browser. Its frames are those of ``arena.replay.film``
at full size (an Angry Birds screenshot is 840 x 480): each Angry Birds shot starts with a
key frame, the screenshot the agent saw before it, whole; every later frame is only the
rectangle that changed since the one before. Frames are lossless WebP (base64), so a key
frame drawn on the page's canvas is our renderer's screenshot to the pixel, and the
21-level game of the naive agent over episode-1 (148 shots, 3,711 frames) is 1.5 MB (a test that
plays it checks the 2 MB bound). Ms. Pac-Man games are filmed the same way, a frame every two ticks, each game
starting with a key frame.

Beside the frames, per shot: the level, the shot number, the recorded score and outcome,
the bird, the release point and tap time, the trajectory the planner of docs/vision.md
(section 6) predicts for the drag, the tap point on it, and our vision's Scene of the key
frame (``vision.segment``: boxes by type); where the agent's decisions were kept beside
the record (:func:`decisions_path`, written by ``arena tournament`` for our bots), what it
aimed at and its note. Per Ms. Pac-Man frame: the tick, score, lives, level, the agent's
move and each ghost's mode (docs/tournaments-and-replays.md, section 7).
"""

from __future__ import annotations

import base64
import io
import json
import math
from collections import defaultdict, deque
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

from arena.bots.planner import TrajectoryPlanner
from arena.replay.film import EVERY, HOLD_MS, PACMAN_EVERY
from arena.replay.record import GAMES, Record, read_record
from arena.replay.verify import ReplayedGame, as_record, replay, replay_pacman
from arena.server.pacman_protocol import TICK_MS
from arena.sim.birds import World
from arena.sim.birds.render import screenshot
from arena.sim.pacman.graph import DIRECTIONS
from arena.sim.pacman.render import Renderer
from arena.vision import segment
from arena.vision.planner_model import STRETCH, TIME_UNIT_MS
from arena.vision.scene import Scene, Sling

PLAYER = "player.html"  # the page's template, package data of arena.replay
DATA_MARK = "/*GAME*/null"  # where the template takes the game's JSON
MOVES = (*DIRECTIONS, "keep going")  # the wire's moves 0-4 (docs/pacman.md)


class Reel:
    """Frames as patches: a key frame whole, any other the rectangle that changed since the
    frame before (``[x, y, webp]``; ``[]`` for a frame equal to the one before)."""

    def __init__(self) -> None:
        self.frames: list[list] = []
        self.keys: list[int] = []  # the indices of the key frames
        self.bytes = 0  # of the encoded images
        self._last: np.ndarray | None = None

    def add(self, image: np.ndarray, key: bool = False) -> int:
        """Keep an RGB frame; returns its index."""
        last, self._last = self._last, image
        if key or last is None or last.shape != image.shape:
            self.keys.append(len(self.frames))
            self.frames.append([0, 0, self._encode(image)])
            return len(self.frames) - 1
        rows, cols = np.nonzero(np.any(image != last, axis=2))
        if not len(rows):
            self.frames.append([])
        else:
            y0, y1, x0, x1 = rows.min(), rows.max() + 1, cols.min(), cols.max() + 1
            self.frames.append([int(x0), int(y0), self._encode(image[y0:y1, x0:x1])])
        return len(self.frames) - 1

    @property
    def size(self) -> tuple[int, int]:
        """(height, width) of the frames."""
        return self._last.shape[:2] if self._last is not None else (0, 0)

    def _encode(self, image: np.ndarray) -> str:
        out = io.BytesIO()
        Image.fromarray(np.ascontiguousarray(image)).save(out, "WEBP", lossless=True, method=2)
        self.bytes += out.tell()
        return base64.b64encode(out.getvalue()).decode("ascii")


def decisions_path(record: Path) -> Path:
    """Where the agent's decisions of a record are kept: ``RECORD.decisions`` beside it (JSON
    lines ``{"level", "shot": [fx, fy, dx, dy, t1, t2], "target": [x, y] | null, "note"}``; not
    ``.jsonl``, so that no reader of records takes it for one)."""
    return record.with_suffix(".decisions")


def read_decisions(record: Path) -> dict[tuple, deque]:
    """The decisions kept beside ``record``, by level and shot, in order (none: empty)."""
    path = decisions_path(record)
    out: dict[tuple, deque] = defaultdict(deque)
    if path.is_file():
        for line in path.read_text(encoding="utf-8").splitlines():
            d = json.loads(line)
            out[(d["level"], *d["shot"])].append(d)
    return out


class DecisionLog:
    """An agent (any of ``arena.bots``) whose decisions are also kept, to be written beside the
    record of the game it plays (:meth:`write`); everything else is the agent's own."""

    def __init__(self, agent: Any):
        self.agent = agent
        self.decisions: list[dict] = []

    def __getattr__(self, name: str) -> Any:
        return getattr(self.agent, name)

    def act(self, observation: Any) -> Any:
        decision = self.agent.act(observation)
        if decision is not None:
            target = [round(float(v), 1) for v in decision.target] if decision.target is not None else None
            self.decisions.append(
                {"level": observation.level, "shot": list(decision.shot), "target": target, "note": decision.note}
            )
        return decision

    def write(self, record: Path) -> Path:
        """The decisions as :func:`decisions_path` of ``record``; returns that path."""
        path = decisions_path(record)
        path.write_text("".join(json.dumps(d) + "\n" for d in self.decisions), encoding="utf-8")
        return path


def birds_page(record: Record | str | Path, every: int = EVERY) -> dict:
    """The page's data for an Angry Birds record (read, or its path): its frames (a key frame
    before each accepted shot, then one every ``every`` physics steps and the settled scene)
    and, per shot, what it was."""
    record = as_record(record, "birds")
    reel, shots, scenes = Reel(), [], []

    def watch(world: World, level: int, number: int, step: int, over: bool) -> None:
        if step == 0:
            image = screenshot(world)
            scenes.append(segment(image))
            bird = world.waiting[0] if world.waiting else ""
            shots.append({"frame": reel.add(image, key=True), "level": level, "number": number, "bird": bird})
        elif step % every == 0 or over:
            reel.add(screenshot(world))
        if over:
            shots[-1]["end"] = len(reel.frames) - 1

    replayed = replay(record, watch)
    decisions = read_decisions(record.path)
    events = [e for e in record.events if e["event"] == "shot" and e["accepted"]]
    for shot, scene, event, r in zip(shots, scenes, events, replayed):
        fx, fy, dx, dy, t1, t2 = (event[k] for k in ("fx", "fy", "dx", "dy", "t1", "t2"))
        kept = decisions.get((r.level, fx, fy, dx, dy, t1, t2))
        decision = kept.popleft() if kept else {}
        shot.update(
            score=event["score"],
            outcome=event["outcome"],
            replayed=list(r.simulated),
            release=[fx + dx, fy + dy],
            drag=[dx, dy],
            tap=t2,
            target=decision.get("target"),
            note=decision.get("note"),
            scene=_scene(scene),
            **_planned(scene.sling, dx, dy, t2),
        )
    return _data("birds", record, reel, shots, frame_ms=every * 1000 / 60, speed=2)


def _planned(sling: Sling | None, dx: int, dy: int, tap: int) -> dict:
    """The planner's predicted path for a drag (docs/vision.md, section 6): the parabola
    ``y_n = a x_n^2 + b x_n`` in the sling's normalised coordinates (its reference point and
    scale), which the page draws, and where a tap at ``tap`` ms falls on it; nothing without
    a sling in the scene."""
    none: dict = {"planned": None, "tap_point": None}
    if sling is None or (dx, dy) == (0, 0):
        return none
    planner = TrajectoryPlanner()
    release = planner.release(sling, dx, dy)
    if release.ux <= 0:
        return none
    (rx, ry), s = sling.reference_point, sling.scale
    a, b = -0.5 / release.ux**2, release.uy / release.ux
    planned = {"reference": [rx, ry], "scale": s, "a": round(a, 6), "b": round(b, 6)}
    tap_point = None
    if tap > 0:  # time_at_x solved for x: the bird starts 0.4 s back along its flight
        x = rx - s * STRETCH * math.cos(release.flight_angle) + tap / TIME_UNIT_MS * release.ux * s
        tap_point = [round(x, 1), round(planner.y_at(sling, release, x), 1)]
    return {"planned": planned, "tap_point": tap_point}


def _scene(scene: Scene) -> list[dict]:
    """The Scene as boxes by type (``[x, y, w, h]``), for the page's overlay."""
    found = [*scene.hills, *scene.objects, *scene.queue, *scene.flying]
    if scene.sling_bird:
        found.append(scene.sling_bird)
    boxes = [{"type": o.type.label, "box": list(o.bbox)} for o in found]
    if scene.sling:
        boxes.append({"type": "sling", "box": list(scene.sling.bbox)})
    return boxes


def pacman_page(record: Record | str | Path, every: int = PACMAN_EVERY) -> dict:
    """The page's data for a Ms. Pac-Man record: a frame every ``every`` ticks (a key frame
    at each game's start, the last of each game kept) with its tick, score, lives, move and
    the ghosts' modes; per game, its first and last frame, seed, start maze and score."""
    record = as_record(record, "pacman")
    reel, renderer = Reel(), Renderer()
    games: list[dict] = []
    info: list[dict] = []

    def watch(g: ReplayedGame) -> None:
        game = g.game
        first = not games or games[-1]["number"] != g.number
        if not (first or game.tick % every == 0 or game.game_over):
            return
        if first:
            games.append({"number": g.number, "seed": g.seed, "start_maze": g.start_maze})
        games[-1]["frame" if first else "end"] = reel.add(renderer.render(game), key=first)
        games[-1].setdefault("end", games[-1]["frame"])
        games[-1]["score"] = game.score
        state = game.state()
        info.append(
            {
                "game": g.number,
                "tick": game.tick,
                "score": game.score,
                "lives": game.lives,
                "level": game.level + 1,
                "move": MOVES[g.last_move] if g.last_move is not None else "",
                "ghosts": [[ghost["name"], _mode(ghost)] for ghost in state["ghosts"]],
            }
        )

    replay_pacman(record, watch)
    return _data("pacman", record, reel, games, frame_ms=every * TICK_MS, speed=4, info=info)


def _data(game: str, record: Record, reel: Reel, shots: list[dict], frame_ms: float, speed: float, **more) -> dict:
    """What the player reads: the game, the frames (``keys`` the key frames), the shots (games),
    a frame's time at the game's own pace, the default speed and the hold at a shot's end."""
    if not shots:
        raise ValueError(f"{record.path}: nothing to show: the record has no accepted shot (no game played)")
    height, width = reel.size
    title = f"{record.path.name}, {GAMES[game]} on {record.levels[0].name.split('/')[0]}"
    return dict(
        game=game,
        title=title,
        width=width,
        height=height,
        frames=reel.frames,
        keys=reel.keys,
        shots=shots,
        frame_ms=round(frame_ms),
        hold_ms=HOLD_MS,
        speed=speed,
        **more,
    )


def _mode(ghost: dict) -> str:
    """A ghost's mode as the symbolic state tells it: in the lair, edible (ticks left) or hunting."""
    if ghost["in_lair"]:
        return "in lair"
    return f"edible {ghost['edible_time']}" if ghost["edible_time"] > 0 else "hunting"


def page_data(record: Record | str | Path) -> dict:
    """The page's data for a record of either game."""
    record = record if isinstance(record, Record) else read_record(record)
    return birds_page(record) if record.game == "birds" else pacman_page(record)


def write_page(data: dict, out: str | Path) -> Path:
    """The player with ``data`` inlined, written to ``out``; returns the path."""
    template = (files("arena.replay") / PLAYER).read_text(encoding="utf-8")
    game = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(template.replace(DATA_MARK, game, 1), encoding="utf-8")
    return out


def render_page(record: Record | str | Path, out: str | Path) -> Path:
    """Re-simulate a record of either game and write its HTML replay to ``out``."""
    return write_page(page_data(record), out)
