"""``arena play``: the level list, the agent table, and a play against a live server."""

import pytest

from arena.agents import AGENTS
from arena.cli import main
from arena.files import parse_levels
from arena.server.birds import BirdsServer, ServerConfig
from arena.sim.birds import LEVELS

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))


@pytest.mark.parametrize(
    "text, levels", [("1-21", list(range(1, 22))), ("3", [3]), ("1,4,7-9", [1, 4, 7, 8, 9]), (" 2 , 2-3 ", [2, 3])]
)
def test_level_lists(text, levels):
    assert parse_levels(text) == levels


@pytest.mark.parametrize(
    "text, why",
    [
        ("", "'' is not a level number"),
        ("a-3", "'a-3' is not a level"),
        ("0", "from 1 up"),
        ("5-2", "'5-2' is not a range"),
        ("1,,2", "''"),
    ],
)
def test_bad_level_lists_say_which_part(text, why):
    with pytest.raises(ValueError, match=why):
        parse_levels(text)


def test_the_registry_names_every_game_s_agents():
    assert {n for n, spec in AGENTS.items() if spec.game == "birds"} == {"naive", "angryber1", "angryber2"}
    assert {n for n, spec in AGENTS.items() if spec.game == "pacman"} == {"rl-pacman", "mcts", "ensemble"}


def test_a_missing_or_wrong_model_is_a_clear_error(capsys, tmp_path):
    assert main(["play", "angryber2", "--model", str(tmp_path / "none.npz")]) == 1
    assert "none.npz: no such file" in capsys.readouterr().err
    (tmp_path / "bad.npz").write_bytes(b"not a model")
    assert main(["play", "angryber1", "--model", str(tmp_path / "bad.npz")]) == 1
    assert "bad.npz: not a readable .npz file" in capsys.readouterr().err


def test_the_naive_agent_takes_no_model(capsys):
    assert main(["play", "naive", "--model", "m.npz"]) == 2  # a usage error
    assert "the naive agent learns nothing" in capsys.readouterr().err


def test_no_server_is_a_clear_error(capsys):
    server = BirdsServer(ServerConfig(levels=TUTORIAL[:1], port=0))
    port = server.server_address[1]
    server.server_close()  # a port nobody listens on
    assert main(["play", "naive", "--port", str(port)]) == 1
    assert f"cannot reach the server at 127.0.0.1:{port}" in capsys.readouterr().err


def test_play_naive_prints_shots_and_a_summary(capsys, serving):
    host, port = serving(BirdsServer(ServerConfig(levels=TUTORIAL[:3], port=0)))
    assert (
        main(["play", "naive", "--host", host, "--port", str(port), "--levels", "1,3", "--seed", "2", "--retries", "1"])
        == 0
    )
    captured = capsys.readouterr()
    assert "levels:  50%|" in captured.err and "levels: 100%|" in captured.err  # 1 of the 2 levels, then both
    out = captured.out.splitlines()
    assert any(line.startswith("level 1 attempt 1 shot 1: ") for line in out)
    assert any(line.startswith("level 3 attempt 1 shot 1: ") for line in out)
    header = next(i for i, line in enumerate(out) if line.split()[:2] == ["level", "score"])
    rows = [line.split() for line in out[header:]]
    assert [r[0] for r in rows if r[0].isdigit()] == ["1", "3"]
    assert rows[-1][0] == "total"
