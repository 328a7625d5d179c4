"""Records are told from anything else by their header (docs/tournaments-and-replays.md,
section 6): ``arena replay`` refuses every other file with one line naming it, replays a
record from any folder, and says where a record ends mid-game; the reader raises nothing
but its own error, whatever the bytes."""

import json
import shutil
import threading
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arena.cli import main
from arena.replay.record import EVENTS, RecordError, read_record
from arena.replay.verify import replay, replay_pacman
from arena.server import pacman_protocol as pp
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.pacman import bundled_maze_paths
from tests.arena.test_replay import PAC_MOVES, TUTORIAL, _play_and_record, _play_pacman_and_record
from tests.pacman.test_server import Raw as PacRaw
from tests.server.test_server import i32

FUZZ = settings(max_examples=100, deadline=None)


def _serve(servers):
    def serve(server):
        threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True).start()
        servers.append(server)
        return server.server_address[:2]

    return serve


@pytest.fixture(scope="module")
def birds_record(tmp_path_factory) -> Path:
    """A record of 3 accepted shots on tutorial level 2 (tests/arena/test_replay.py)."""
    return _play_and_record(tmp_path_factory.mktemp("birds"))


@pytest.fixture(scope="module")
def pacman_record(tmp_path_factory) -> Path:
    """A record of two Ms. Pac-Man games: 100 ticks from maze 1, 20 from maze 3."""
    servers: list = []
    record, _ = _play_pacman_and_record(tmp_path_factory.mktemp("pacman"), _serve(servers))
    for server in servers:
        server.shutdown()
        server.server_close()
    return record


def _lines(record: Path) -> list[bytes]:
    return record.read_bytes().splitlines(keepends=True)


# -- what arena replay says of every file that is not a whole record ---------------------


def test_an_empty_file_is_refused(tmp_path, capsys):
    empty = tmp_path / "empty.jsonl"
    empty.write_bytes(b"")
    assert main(["replay", str(empty), "--verify"]) == 1
    assert capsys.readouterr() == ("", f"arena replay: {empty}:1: an empty file, not a record\n")


def test_a_record_cut_mid_line_says_so_and_how_many_shots_replay(birds_record, tmp_path, capsys):
    lines = _lines(birds_record)
    second = [k for k, line in enumerate(lines) if json.loads(line).get("event") == "shot"][1]
    cut = tmp_path / "cut.jsonl"
    cut.write_bytes(b"".join(lines[:second]) + lines[second][:40])  # killed while writing shot 2
    said = (
        f"{cut}:{second + 1}: the record ends mid-game (a cut line); 1 shot(s) before it replay to the recorded scores"
    )
    assert main(["replay", str(cut), "--verify"]) == 1
    assert capsys.readouterr().out == said + "\n"
    assert main(["replay", str(cut), "--verify", "--allow-truncated"]) == 0
    assert capsys.readouterr().out == said + "\n"
    assert main(["replay", str(cut)]) == 1
    assert capsys.readouterr().out.splitlines()[-2:] == ["1 shots replayed, 0 differ", said]


def test_a_truncated_pacman_record_is_not_taken_for_an_angry_birds_one(pacman_record, tmp_path, capsys):
    data = pacman_record.read_bytes()
    in_header = tmp_path / "header.jsonl"
    in_header.write_bytes(data[: data.index(b"\n") // 2])  # the header holds the mazes' texts: a long line
    assert main(["replay", str(in_header), "--verify"]) == 1
    assert capsys.readouterr() == (
        "",
        f"arena replay: {in_header}:1: the record ends in its header line (a cut line): nothing to replay\n",
    )
    old = tmp_path / "format-1.jsonl"  # as the server wrote it before records had a header
    old.write_text('{"t": 0.0012, "event": "connect", "peer": "127.0.0.1:5", "mazes": ["/le')
    assert main(["replay", str(old), "--verify"]) == 1
    assert capsys.readouterr().err == (
        f"arena replay: {old}:1: the record ends in its connect line (a cut line): nothing to replay\n"
    )
    lines = _lines(pacman_record)
    second_game = [k for k, line in enumerate(lines) if json.loads(line).get("event") == "new_game"][1]
    mid_game = tmp_path / "mid-game.jsonl"
    mid_game.write_bytes(b"".join(lines[: second_game + 1]))  # game 2 has begun, its ticks and its end are lost
    with pytest.raises(RecordError, match=rf"{mid_game}:1: a record of Ms. Pac-Man, not of Angry Birds"):
        replay(mid_game)
    assert main(["replay", str(mid_game), "--verify"]) == 1
    assert capsys.readouterr().out == (
        f"{mid_game}:{second_game + 1}: the record ends mid-game (game 2 has no end); "
        f"2 game(s), 100 ticks, before it replay tick for tick\n"
    )


@pytest.mark.parametrize("text", ['{"hello": 1}', "[1, 2]"])
def test_a_json_file_that_is_no_record_is_refused_in_one_line(tmp_path, capsys, text):
    other = tmp_path / "other.json"
    other.write_text(text + "\n")
    assert main(["replay", str(other), "--verify"]) == 1
    out, err = capsys.readouterr()
    assert out == "" and err.startswith(f"arena replay: {other}:1: not an arena record (") and err.count("\n") == 1


def test_binary_garbage_is_refused_naming_the_file(tmp_path, capsys):
    garbage = tmp_path / "picture.jsonl"
    garbage.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(256)))
    assert main(["replay", str(garbage)]) == 1
    assert capsys.readouterr() == ("", f"arena replay: {garbage}:1: not an arena record (not UTF-8 text)\n")


def test_a_record_of_a_relative_level_folder_replays_from_anywhere_and_after_the_tree_moves(
    tmp_path, monkeypatch, capsys
):
    tree = tmp_path / "tree"
    (tree / "tut").mkdir(parents=True)
    for path in TUTORIAL:
        shutil.copy(path, tree / "tut")
    monkeypatch.chdir(tree)  # the server is given `--levels tut --record records`
    record = _play_and_record(Path("records"), levels=sorted(Path("tut").glob("*.json")))
    assert read_record(record).levels[1].path == "../tut/02-blue-ice.json"
    monkeypatch.chdir(tmp_path)
    assert main(["replay", str(tree / record), "--verify"]) == 0
    moved = shutil.move(tree, tmp_path / "moved")
    assert main(["replay", str(Path(moved) / record), "--verify"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [line.split(": ", 1)[1] for line in out] == [
        "verified, 3 shots on 1 level(s) replay to the recorded scores and outcomes"
    ] * 2


def test_a_pacman_game_after_a_load_is_the_records_one_game(tmp_path, serving, capsys):
    """A client loads maze 1 before it plays (as arena play does): the game the connection
    started with is left unplayed, and leaves no trace."""
    server = PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0, record_dir=tmp_path, seed=11))
    client = PacRaw(serving(server))
    client.ask(b"\x01" + i32(7), 3)
    assert client.ask(bytes([51, 1]), 1) == b"\x01"
    for d in PAC_MOVES:
        client.ask(pp.move(d), 16)
    client.close()
    time.sleep(0.3)
    (record,) = tmp_path.glob("*.jsonl")
    events = read_record(record).events
    assert [(e["seed"], e["start_maze"]) for e in events if e["event"] == "new_game"] == [(11, 1)]
    assert [(g.seed, g.replayed_end[0]) for g in replay_pacman(record)] == [(11, 60)]
    assert main(["replay", str(record)]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "1 games replayed, 0 differ"


def test_a_record_of_the_other_game_is_refused(birds_record):
    with pytest.raises(RecordError, match=rf"^{birds_record}:1: a record of Angry Birds, not of Ms. Pac-Man$"):
        read_record(birds_record, "pacman")


# -- the reader raises nothing but its own error ----------------------------------------


@pytest.fixture(scope="module")
def scratch(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("fuzz") / "record.jsonl"


def _read(data: bytes, path: Path):
    """The record in ``data`` (written to ``path``), or the RecordError it gets (anything else fails the test)."""
    path.write_bytes(data)
    try:
        return read_record(path)
    except RecordError as e:
        return e


@FUZZ
@given(st.binary(max_size=600))
def test_random_bytes_are_read_or_refused_with_our_error(scratch, data):
    _read(data, scratch)


json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=4),
    max_leaves=12,
)
events = st.fixed_dictionaries(
    {
        "t": st.floats(0, 100) | st.text(max_size=2),
        "event": st.sampled_from(sorted({*EVENTS["birds"], *EVENTS["pacman"]})),
    },
    optional={
        k: json_values | st.integers(-2, 6)
        for k in ("level", "seed", "accepted", "start_maze", "ticks", "score", "fx", "outcome")
    },
)


@FUZZ
@given(st.sampled_from(["birds", "pacman"]), st.lists(events, max_size=8))
def test_random_events_after_a_real_header_are_read_or_refused(scratch, birds_record, pacman_record, game, lines):
    header = _lines(birds_record if game == "birds" else pacman_record)[0]
    _read(header + b"".join(json.dumps(e).encode() + b"\n" for e in lines), scratch)


@FUZZ
@given(st.data())
def test_shuffled_lines_are_read_or_refused(scratch, birds_record, pacman_record, data):
    lines = data.draw(st.permutations(_lines(data.draw(st.sampled_from([birds_record, pacman_record])))))
    _read(b"".join(lines), scratch)


def test_a_record_cut_at_every_offset_keeps_its_whole_lines(scratch, birds_record):
    data = birds_record.read_bytes()
    header_end = data.index(b"\n")
    for k in range(len(data) + 1):
        got = _read(data[:k], scratch)
        if k < header_end:
            assert isinstance(got, RecordError), k
            continue
        whole = data[:k].count(b"\n")
        tail = data[:k][data[:k].rfind(b"\n") + 1 :]
        assert not isinstance(got, RecordError), (k, got)
        if got.truncated is None:  # cut at a line's end (or just before its newline)
            assert len(got.lines) == whole - 1 + (tail != b""), k
        else:
            assert (got.truncated.line, len(got.lines)) == (whole + 1, whole - 1), k


@FUZZ
@given(st.data())
def test_a_pacman_record_cut_anywhere_is_read_or_refused(scratch, pacman_record, data):
    whole = pacman_record.read_bytes()
    got = _read(whole[: data.draw(st.integers(0, len(whole)))], scratch)
    if not isinstance(got, RecordError):
        last = got.events[-1]["event"] if got.events else None
        assert got.truncated is not None or last in (None, "connect", "configure", "game", "disconnect"), last
