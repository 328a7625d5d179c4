"""A client of one game at the other game's server is told so at once (docs/protocol.md,
section 12): the server does not know its game's probe (Angry Birds 15, Ms. Pac-Man 73),
answers 00 and closes, and our client says which server it reached."""

import time

import pytest

from arena.bots.client import BirdsClient, UnknownRequest, WrongGame
from arena.bots.naive import NaiveAgent
from arena.bots.pacman.baselines import RandomPacman
from arena.bots.pacman.play import PacmanClient, play_games
from arena.bots.play import play
from arena.server.birds import BirdsServer, ServerConfig
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.birds import LEVELS
from arena.sim.pacman import bundled_maze_paths

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))


@pytest.fixture
def birds(serving):
    return serving(BirdsServer(ServerConfig(levels=TUTORIAL[:2], port=0)))


@pytest.fixture
def pacman(serving):
    return serving(PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0)))


class Starts(NaiveAgent):
    def __init__(self):
        super().__init__(seed=0)
        self.started = []

    def level_started(self, level):
        self.started.append(level)


def test_an_angry_birds_agent_at_the_ms_pac_man_server_is_told_at_once(pacman):
    host, port = pacman
    agent, lines = Starts(), []
    began = time.perf_counter()
    with pytest.raises(
        WrongGame, match=rf"^this is a Ms\. Pac-Man server .*request 15.* is {host}:{port} the Angry Birds"
    ):
        play(agent, host, port, levels=[1], log=lines.append)
    assert time.perf_counter() - began < 2  # no screenshots without a sling, no restarts
    assert agent.started == [] and lines == []


def test_a_ms_pac_man_agent_at_the_angry_birds_server_is_told_at_once(birds):
    host, port = birds
    with pytest.raises(
        WrongGame, match=rf"^this is an Angry Birds server .*request 73.* is {host}:{port} the Ms\. Pac-Man"
    ):
        play_games(RandomPacman(), host, port, games=1)


@pytest.mark.parametrize("mode", [None, 1])  # the 2014 dialect and Science Birds
def test_each_client_s_check_passes_at_its_own_server(birds, pacman, mode):
    with BirdsClient(*birds) as client:
        client.configure(28888, mode)
        client.check_game()
        assert client.state().name == "LEVEL_SELECTION"  # the connection serves on
    with PacmanClient(*pacman) as client:
        client.configure(28888)
        client.check_game()
        assert client.pacman_state()["tick"] == 0


def test_00_then_the_end_of_the_stream_is_an_unknown_request_not_a_short_reply(pacman):
    with BirdsClient(*pacman) as client:
        client.configure(28888)
        with pytest.raises(UnknownRequest, match="does not know request 65") as caught:
            client.level_score()  # four bytes expected: 00, then the close
        assert caught.value.request == 65 and client.sock is None
