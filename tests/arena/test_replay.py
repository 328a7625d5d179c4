"""A server's game record re-simulates to the same scores, even when the server was killed."""

import hashlib
import json
import math
import shutil
import threading
import time
from pathlib import Path

import pytest

from arena.cli import main
from arena.replay.verify import replay
from arena.server.birds import BirdsServer, ServerConfig
from arena.sim.birds import LEVELS
from tests.server.test_server import Raw, configure, i32

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))


def _play_and_record(tmp_path, shot_noise=0.0, levels=TUTORIAL):
    server = BirdsServer(ServerConfig(levels=levels, port=0, record_dir=tmp_path, seed=5, shot_noise=shot_noise))
    threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
    raw = Raw(server.server_address[:2])
    configure(raw)
    raw.ask(bytes([51, 2]), 1)  # blue birds: a tap splits them, with the seed's spread
    raw.ask(bytes([31]) + i32(119, 389, -450, 300, 0, 800), 1)
    raw.ask(bytes([41]) + i32(119, 389, -400, 350, 0, 1000), 1)
    raw.ask(b"\x0c", 1)
    raw.ask(bytes([52]), 1)
    raw.ask(bytes([32]) + i32(119, 389, 600, 3250, 0, 900), 1)
    raw.close()
    time.sleep(0.2)
    server.shutdown()
    server.server_close()
    (record,) = tmp_path.glob("*.jsonl")
    return record


def test_replay_matches_the_record(tmp_path, capsys):
    record = _play_and_record(tmp_path)
    results = replay(record)
    assert len(results) == 3 and all(r.matches for r in results)
    assert [(r.level, r.number) for r in results] == [(2, 1), (2, 2), (2, 1)]  # the restart counts afresh
    assert main(["replay", str(record)]) == 0
    assert "3 shots replayed, 0 differ" in capsys.readouterr().out
    assert main(["replay", str(record), "--verify"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [f"{record}: verified, 3 shots on 1 level(s) replay to the recorded scores and outcomes"]


def test_the_header_keeps_every_level_with_its_sha256_and_the_loads_name_it_by_number(tmp_path):
    header, *events = [json.loads(line) for line in _play_and_record(tmp_path).read_text().splitlines()]
    assert (header["record"], header["game"], header["format"]) == ("arena", "birds", 2)
    assert header["levels"] == [
        {
            "level": k,
            "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
            "bundled": f"tutorial/{path.stem}",
            "file": str(path.resolve()),
        }
        for k, path in enumerate(TUTORIAL, 1)
    ]
    loads = [e for e in events if e["event"] in ("load_level", "restart")]
    assert [(e["event"], e["level"]) for e in loads] == [("load_level", 2), ("restart", 2)]
    assert events[0]["event"] == "connect" and "levels" not in events[0]


def _format_1(record: Path, out: Path, hashes: bool = True) -> Path:
    """``record`` as the server wrote it before records had a header: the connect event names the
    level files, every load its file (and, unless not ``hashes``, its sha256)."""
    header, *events = [json.loads(line) for line in record.read_text().splitlines()]
    events[0]["levels"] = [entry["file"] for entry in header["levels"]]
    for e in events:
        if e["event"] in ("load_level", "restart"):
            entry = header["levels"][e["level"] - 1]
            e["file"] = entry["file"]
            if hashes:
                e["sha256"] = entry["sha256"]
    out.write_text("".join(json.dumps(e) + "\n" for e in events))
    return out


def test_verify_names_the_first_shot_that_differs(tmp_path, capsys):
    record = _play_and_record(tmp_path)
    events = [json.loads(line) for line in record.read_text().splitlines()]
    second = [e for e in events if e.get("event") == "shot"][1]
    score, outcome = second["score"], second["outcome"]
    second["score"] += 10
    record.write_text("\n".join(map(json.dumps, events)) + "\n")
    assert main(["replay", str(record), "--verify"]) == 1
    assert capsys.readouterr().out.splitlines() == [
        f"{record}: DIFFERS at level 2 shot 2: recorded score {score + 10} {outcome}, simulated {score} {outcome}"
    ]


def test_a_changed_level_is_refused_and_an_unhashed_record_replays_with_a_note(tmp_path, capsys):
    levels = tmp_path / "levels"
    levels.mkdir()
    copies = [Path(shutil.copy(path, levels)) for path in TUTORIAL]
    records = tmp_path / "records"
    records.mkdir()
    record = _play_and_record(records, levels=copies)
    played = hashlib.sha256(copies[1].read_bytes()).hexdigest()
    copies[1].write_bytes(copies[1].read_bytes() + b"\n")  # the same level, another file
    now = hashlib.sha256(copies[1].read_bytes()).hexdigest()
    assert main(["replay", str(record), "--verify"]) == 1
    err = capsys.readouterr().err
    assert f"level 2 ({copies[1]}) has changed" in err and played in err and now in err and "refusing" in err
    assert main(["replay", str(_format_1(record, tmp_path / "old.jsonl")), "--verify"]) == 1  # format 1 as well
    assert f"level 2 ({copies[1]}) has changed" in capsys.readouterr().err
    old = _format_1(record, tmp_path / "unhashed.jsonl", hashes=False)
    assert main(["replay", str(old), "--verify"]) == 0
    out, err = capsys.readouterr()
    assert "is a record of format 1" in err and "keeps no sha256 of level(s) 2" in err
    assert out == f"{old}: verified, 3 shots on 1 level(s) replay to the recorded scores and outcomes\n"


@pytest.mark.parametrize("out", ["game.gif", "frames"])
def test_render_films_every_shot(tmp_path, capsys, out):
    """A shot of n physics steps gives ceil(n / 15) + 1 frames (before the launch, every
    15 steps, the settled scene), at half the 840 x 480 screenshot; the GIF shows each
    for 1000 / fps ms, the settled one for 800 ms."""
    from PIL import Image

    record = _play_and_record(tmp_path)
    shots = [json.loads(line) for line in record.read_text().splitlines()]
    steps = [round(e["sim_seconds"] * 60) for e in shots if e.get("event") == "shot"]
    frames = sum(math.ceil(n / 15) + 1 for n in steps)
    assert main(["replay", str(record), "--render", str(tmp_path / out), "--fps", "20"]) == 0
    assert f"({frames} frames)" in capsys.readouterr().out
    if out == "frames":
        pngs = sorted((tmp_path / out).glob("frame-*.png"))
        assert len(pngs) == frames and pngs[-1].name == f"frame-{frames:05d}.png"
        assert {Image.open(p).size for p in pngs} == {(420, 240)}
        return
    gif = Image.open(tmp_path / out)
    assert gif.size == (420, 240) and gif.info["loop"] == 0
    durations = []
    for k in range(gif.n_frames):  # identical neighbours are merged, their durations added
        gif.seek(k)
        durations.append(gif.info["duration"])
    assert gif.n_frames <= frames and sum(durations) == (frames - len(steps)) * 50 + len(steps) * 800


def test_a_noisy_server_record_replays_with_its_seeds(tmp_path):
    """With shot noise every load draws its own world seed, which the record keeps: the
    replay matches; the same record replayed as if exact differs."""
    record = _play_and_record(tmp_path, shot_noise=1.0)
    events = [json.loads(line) for line in record.read_text().splitlines()]
    loads = [e for e in events if e.get("event") in ("load_level", "restart")]
    assert len(loads) == 2 and len({e["seed"] for e in loads}) == 2 and {e["shot_noise"] for e in loads} == {1.0}
    assert all(r.matches for r in replay(record))
    for e in events:
        e.pop("shot_noise", None)
    record.write_text("\n".join(json.dumps(e) for e in events) + "\n")
    assert not all(r.matches for r in replay(record))


def test_a_torn_last_line_is_skipped_and_a_changed_score_is_caught(tmp_path, capsys):
    record = _play_and_record(tmp_path)
    lines = record.read_text().splitlines()
    shot = next(i for i, line in enumerate(lines) if json.loads(line).get("event") == "shot")
    changed = json.loads(lines[shot])
    changed["score"] += 10
    lines[shot] = json.dumps(changed)
    record.write_text("\n".join(lines) + "\n" + lines[-1][: len(lines[-1]) // 2])  # killed mid-write
    assert main(["replay", str(record)]) == 1
    assert "1 differ" in capsys.readouterr().out


# -- Ms. Pac-Man ----------------------------------------------------------------

PAC_MOVES = [1, 1, 4, 4, 3, 2, 0, 4, 1, 3] * 6


def _play_pacman_and_record(tmp_path, serving, **config):
    from arena.server import pacman_protocol as pp
    from arena.server.pacman import PacmanConfig, PacmanServer
    from arena.sim.pacman import bundled_maze_paths
    from tests.pacman.test_server import Raw as PacRaw

    client = PacRaw(
        serving(PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0, record_dir=tmp_path, seed=11, **config)))
    )
    client.ask(b"\x01" + i32(7), 3)
    replies = [pp.decode_tick(client.ask(pp.move(d), 16)) for d in PAC_MOVES]
    replies.append(pp.decode_tick(client.ask(pp.advance(40), 16)))
    client.ask(bytes([51, 3]), 1)  # a second game, from the orange maze
    replies += [pp.decode_tick(client.ask(pp.move(d), 16)) for d in PAC_MOVES[:20]]
    client.close()
    time.sleep(0.3)
    (record,) = tmp_path.glob("*.jsonl")
    return record, replies


def _ticks(record):
    lines = map(json.loads, record.read_text().splitlines())
    return [(n, e) for n, e in enumerate(lines) if e.get("event") == "ticks"]


def test_a_pacman_record_replays_tick_for_tick(tmp_path, serving, capsys):
    from arena.replay.record import read_record
    from arena.replay.verify import replay_pacman
    from arena.sim.pacman import bundled_mazes
    from arena.sim.pacman.engine import Game

    record, replies = _play_pacman_and_record(tmp_path, serving, ghosts="essex", rules="essex")
    assert read_record(record).game == "pacman"
    ticks = [t for _, e in _ticks(record) for t in e["ticks"]]
    assert [t[0] for t in ticks] == list(range(1, 101)) + list(range(1, 21))  # every tick, numbered per game
    # the record holds what the agent was told, and an independent game agrees with it
    local = Game(bundled_mazes(), rules="essex", ghosts="essex", seed=11)
    for k, d in enumerate(PAC_MOVES):
        ev = local.step(d)
        assert ticks[k] == [local.tick, d, local.score, local.lives, ev]
        assert (replies[k].tick, replies[k].score, replies[k].lives, replies[k].events) == (
            local.tick,
            local.score,
            local.lives,
            ev,
        )
    games = replay_pacman(record)
    assert [(g.seed, g.start_maze, g.replayed_end[0]) for g in games] == [(11, 1, 100), (12, 3, 20)]
    assert all(g.matches for g in games) and games[1].recorded_end == games[1].replayed_end
    assert main(["replay", str(record)]) == 0
    out = capsys.readouterr().out
    assert "2 games replayed, 0 differ" in out and "DIFFERS" not in out


def test_a_tampered_pacman_tick_is_reported_exactly(tmp_path, serving, capsys):
    record, _ = _play_pacman_and_record(tmp_path, serving)
    lines = record.read_text().splitlines()
    ((n, advance),) = [(n, e) for n, e in _ticks(record) if len(e["ticks"]) == 40]  # ticks 61-100 of game 1
    advance["ticks"][12][2] += 10  # tick 73: ten more points than were played
    lines[n] = json.dumps(advance)
    tampered = tmp_path / "tampered.jsonl"
    tampered.write_text("\n".join(lines) + "\n")
    assert main(["replay", str(tampered)]) == 1
    out = capsys.readouterr().out
    game_1, game_2, summary = out.splitlines()
    assert "DIFFERS at tick 73 (move 4): recorded tick 73 score" in game_1
    assert game_2.startswith("game  2") and game_2.endswith("ok")  # the second game still verifies
    assert summary == "2 games replayed, 1 differ"
    assert main(["replay", str(record), "--render", str(tmp_path / "pacman.gif")]) == 0
    # a frame every 2 ticks: 100 ticks of game 1 and 20 of game 2 (neither game is over)
    assert "(60 frames)" in capsys.readouterr().out
    from PIL import Image

    assert Image.open(tmp_path / "pacman.gif").size == (224, 248)  # 28 x 31 tiles of 8 px
    assert main(["replay", str(tampered), "--verify"]) == 1
    assert capsys.readouterr().out.startswith(f"{tampered}: DIFFERS at game 1 tick 73 (move 4): recorded tick 73")
    assert main(["replay", str(record)]) == 0  # the original still verifies


def test_a_pacman_record_without_its_maze_files_still_replays(tmp_path, serving):
    from arena.replay.verify import replay_pacman

    record, _ = _play_pacman_and_record(tmp_path, serving)
    lines = [json.loads(line) for line in record.read_text().splitlines()]
    for k, maze in enumerate(lines[0]["levels"]):  # the texts are in the record
        maze.pop("bundled")
        maze["path"] = maze["file"] = str(tmp_path / f"gone-{k}.txt")
    moved = tmp_path / "moved.jsonl"
    moved.write_text("\n".join(map(json.dumps, lines)) + "\n")
    assert all(g.matches for g in replay_pacman(moved))
