"""A server's game record re-simulates to the same scores, even when the server was killed."""

import json
import threading
import time

from arena.cli import main
from arena.replay import replay
from server.birds import BirdsServer, ServerConfig
from sim.birds import LEVELS
from tests.server.test_server import Raw, configure, i32

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))


def _play_and_record(tmp_path):
    server = BirdsServer(ServerConfig(levels=TUTORIAL, port=0, record_dir=tmp_path, seed=5))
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
    assert main(["replay", str(record)]) == 0
    assert "3 shots replayed, 0 differ" in capsys.readouterr().out


def test_a_torn_last_line_is_skipped_and_a_changed_score_is_caught(tmp_path, capsys):
    record = _play_and_record(tmp_path)
    lines = record.read_text().splitlines()
    shot = next(i for i, line in enumerate(lines) if json.loads(line)["event"] == "shot")
    changed = json.loads(lines[shot])
    changed["score"] += 10
    lines[shot] = json.dumps(changed)
    record.write_text("\n".join(lines) + "\n" + lines[-1][: len(lines[-1]) // 2])  # killed mid-write
    assert main(["replay", str(record)]) == 1
    assert "1 differ" in capsys.readouterr().out
