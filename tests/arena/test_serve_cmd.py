"""``arena serve`` and ``arena play`` at a bad port or the wrong game's server: one line each
(docs/protocol.md, section 12), and the servers' --quiet and --verbose."""

import errno
import logging
import os
import socket
import subprocess
import sys

import pytest

from arena.cli import build_parser, main
from arena.cli.options import listening, log_level
from arena.errors import ArenaError
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.pacman import bundled_maze_paths


@pytest.mark.parametrize("game", ["birds", "pacman"])
def test_a_port_in_use_is_one_line_that_names_it_and_the_option(game):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "SDL_AUDIODRIVER": "dummy"}
        done = subprocess.run(
            [sys.executable, "-m", "arena", "serve", game, "--port", str(port)],
            capture_output=True,
            text=True,
            timeout=60,
            env=env,
        )
    assert done.returncode == 1
    assert done.stderr == f"arena serve: port {port} is in use (another server?); choose another with --port\n"


@pytest.mark.parametrize(
    "argv",
    [["serve", "birds", "--port", "99999"], ["serve", "pacman", "--port", "-1"], ["play", "naive", "--port", "65536"]],
)
def test_a_port_out_of_range_is_a_usage_error(argv, capsys):
    with pytest.raises(SystemExit) as stopped:
        main(argv)
    assert stopped.value.code == 2
    err = capsys.readouterr().err
    assert f"argument --port: port {argv[-1]} is out of range: a port is 0-65535" in err
    assert "Traceback" not in err


def test_arena_play_at_the_other_game_s_server_exits_1_with_one_line(serving, capsys):
    host, port = serving(PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0)))
    assert main(["play", "naive", "--port", str(port), "--levels", "1"]) == 1
    out, err = capsys.readouterr()
    assert err == (
        "arena play: this is a Ms. Pac-Man server (it does not know the Angry Birds request 15, the level count); "
        f"is {host}:{port} the Angry Birds server (arena serve birds, port 2004)?\n"
    )
    assert "no sling" not in out


@pytest.mark.parametrize(
    "flags, level", [([], logging.INFO), (["--quiet"], logging.WARNING), (["--verbose"], logging.DEBUG)]
)
@pytest.mark.parametrize("game", ["birds", "pacman"])
def test_quiet_and_verbose_set_the_server_log_s_level(game, flags, level):
    assert log_level(build_parser().parse_args(["serve", game, *flags])) == level


def test_quiet_and_verbose_exclude_each_other(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["serve", "birds", "--quiet", "--verbose"])
    assert "not allowed with argument" in capsys.readouterr().err


def test_a_host_not_of_this_machine_and_a_port_without_the_rights_say_which_option(capsys):
    with pytest.raises(ArenaError, match=r"^cannot listen on host 192\.0\.2\.1: .*; choose another with --host$"):
        with listening("192.0.2.1", 0), socket.socket() as s:
            s.bind(("192.0.2.1", 0))  # TEST-NET-1: the documentation's, no machine's
    with pytest.raises(ArenaError, match=r"^port 80 needs administrator rights; choose one from 1024 up with --port$"):
        with listening("127.0.0.1", 80):
            raise PermissionError(errno.EACCES, "Permission denied")  # what bind says to a user who is not root


def test_dialect_is_auto_or_one_of_the_three_to_pin(capsys):
    # docs/protocol.md, section 2
    assert build_parser().parse_args(["serve", "birds"]).dialect == "auto"
    for name in ("2014", "science-birds", "science-birds-drag"):
        assert build_parser().parse_args(["serve", "birds", "--dialect", name]).dialect == name
    with pytest.raises(SystemExit):
        build_parser().parse_args(["serve", "birds", "--dialect", "science-birds-0.3.8"])
    assert "invalid choice: 'science-birds-0.3.8'" in capsys.readouterr().err
