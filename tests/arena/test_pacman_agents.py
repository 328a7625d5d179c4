"""MCTS and the tactic ensemble on the engine and through the socket; the learning-curve figures."""

import numpy as np
import pytest

from arena.bots.pacman.agent import RLPacman, shipped_model
from arena.bots.pacman.ensemble import TacticEnsemble, TacticPacman
from arena.bots.pacman.mcts import MCTSConfig, MCTSPacman
from arena.bots.pacman.play import play_games
from arena.bots.pacman.state import TACTICS
from arena.cli import main
from arena.cli.play import pace
from arena.pacman.episodes import full_game, run_episode, single_life_game
from arena.pacman.figures import fig_6_5_curves, fig_6_6_curves, trailing_mean
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.pacman import bundled_maze_paths, bundled_mazes
from arena.sim.pacman.engine import Game

PINK_PELLETS = 220 + 4


@pytest.fixture(scope="module")
def mazes():
    return bundled_mazes()


@pytest.fixture(scope="module")
def thesis_mazes():
    """The figures' mazes: the arcade's set, on which Figures 6.5 and 6.6 are measured (docs/pacman.md, section 5)."""
    return bundled_mazes("arcade")


def test_mcts_plays_an_episode_deterministically(mazes):
    def run():
        return run_episode(MCTSPacman(MCTSConfig(iterations=8), seed=2), single_life_game(mazes[0], 5))

    first = run()
    assert first == run() and first.steps > 0 and first.score > 0


def test_mcts_through_the_socket_is_the_engines_game(serving, mazes):
    host, port = serving(PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0, seed=40)))
    (remote,) = play_games(MCTSPacman(MCTSConfig(iterations=6), seed=5), host, port, games=1, max_ticks=150)
    local = run_episode(
        MCTSPacman(MCTSConfig(iterations=6), seed=5), Game(mazes, seed=40), one_level=False, max_ticks=150
    )
    assert (remote.score, remote.ticks) == (local.score, local.steps)


def test_arena_play_mcts_says_how_long_a_game_takes_then_shows_its_ticks(serving, capsys):
    host, port = serving(PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0, seed=40)))
    argv = ["play", "mcts", "--host", host, "--port", str(port), "--iterations", "2", "--max-ticks", "60"]
    assert main(argv) == 0
    out, err = capsys.readouterr()
    first = out.splitlines()[0]
    assert first.startswith("MCTS searches 2 iterations") and first.endswith("(the 60-tick cap)")
    assert "game 1: score" in out and "game 1/1: 100%" in err  # a line a game, and its ticks' progress


def test_an_mcts_game_at_the_competitions_40_ms_takes_minutes():
    # 3 ticks in 4 searched, 40 ms each: 6,000 ticks 180 s, 51,000 ticks 1530 s, 100,000 ticks 3000 s
    line = pace(MCTSPacman(MCTSConfig(budget_ms=40)), False, 100_000)
    assert "decides in 40 ms" in line and "about 3 minutes to 25 minutes" in line
    assert line.endswith("at most 49 minutes (the 100,000-tick cap)")
    assert pace(RLPacman(), False) is None  # RL-PacMan's lock-step game takes seconds
    # the ensemble's bandit per move: 3.1 ms a tick, 20,000 ticks 62 s, 100,000 ticks 310 s
    line = pace(TacticEnsemble([TacticPacman()]), False, 100_000)
    assert line is not None and "about 62 s, at most 5 minutes" in line
    assert pace(TacticEnsemble([TacticPacman()], selection="life"), False) is None
    # in real time every tick is a tile step at the Essex pace, 4 x 40 ms: 10,000 ticks 1600 s, 100,000 ticks 16,000 s
    line = pace(RLPacman(), True)
    assert "every 160 ms" in line and "about 27 minutes" in line and "at most 267 minutes" in line


def test_the_ensemble_rewards_each_life_with_its_score(mazes):
    table = RLPacman.load(shipped_model()).q
    ens = TacticEnsemble(
        [TacticPacman(q=table.copy()), TacticPacman(TACTICS["survival"], q=table.copy())],
        score_scale=1e9,
        selection="life",
    )
    score = run_episode(ens, full_game(mazes, 0, seed=3), one_level=False).score
    lives = 3 + score // 10_000  # 3 lives and an extra one every 10,000 points
    assert ens.counts.sum() == lives and ens.current is None  # the game over ended the last life
    assert min(ens.counts) >= 1  # UCB1 tries each member
    assert ens.sums.sum() * 1e9 == pytest.approx(score)  # the lives' scores add up to the game's


def test_trailing_mean():
    assert trailing_mean(np.array([1.0, 0.0, 1.0, 1.0]), 2).tolist() == [1.0, 0.5, 0.5, 1.0]
    assert trailing_mean(np.array([3.0, 0.0, 0.0]), 100).tolist() == [3.0, 1.5, 1.0]


def test_fig_6_5_curves(thesis_mazes):
    c0, c8 = fig_6_5_curves(thesis_mazes[0], lams=(0.0, 0.8), runs=2, episodes=4, seed=1)
    assert c0.runs.shape == c8.runs.shape == (2, 4) and c0.x.tolist() == [1, 2, 3, 4]
    # a clear takes a step per pellet at least; an unfinished episode ends at the level's 1000 steps
    assert c0.runs.min() >= PINK_PELLETS and c8.runs.max() <= 1000
    assert not np.array_equal(c0.runs, c8.runs)  # same seeds: only lambda differs


@pytest.mark.slow
def test_fig_6_5_steps_fall_as_lambda_08_learns(thesis_mazes):
    # lambda = 0.8 stays at the level's 1000-step limit for its first episodes, then falls
    # (docs/pacman.md, section 8). Settled, a clear takes the thesis' 260 steps or so (the
    # arcade's pink has its 220 pills), plus what is left of epsilon's detours (0.05 x 0.995^k).
    (c8,) = fig_6_5_curves(thesis_mazes[0], lams=(0.8,), runs=3, episodes=250, seed=0)
    assert c8.mean[:30].mean() > 950 and PINK_PELLETS < c8.mean[-30:].mean() < 270


def test_fig_6_6_curves(thesis_mazes):
    told = []
    completion, wins = fig_6_6_curves(
        thesis_mazes[0],
        runs=1,
        episodes_phase1=2,
        episodes_phase2=6,
        seed=0,
        window=3,
        progress=lambda k, n: told.append(k),
    )
    assert told == list(range(2 + 6 + 1))  # (0, 8) first, then after each episode of both phases
    assert completion.runs.shape == wins.runs.shape == (1, 6)
    assert ((0 < completion.runs) & (completion.runs <= 100)).all() and ((0 <= wins.runs) & (wins.runs <= 100)).all()


def test_figure_and_eval_commands(tmp_path, capsys):
    out = tmp_path / "f.png"
    assert main(["figure", "rl-pacman", "fig6.5", "-o", str(out), "--runs", "1", "--episodes", "2"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "fig6.5:  50%|" in capsys.readouterr().err  # 3 lambdas x 2 episodes: a line each in a log
    assert main(["eval", "rl-pacman", "--agent", "mcts", "--iterations", "4", "--episodes", "1", "--games", "0"]) == 0
    out, err = capsys.readouterr()
    assert "| orange |" in out and "Table 6.3:  67%|" in err and "Table 6.4" not in err  # one episode a maze


def test_eval_plays_one_member_of_the_ensemble_and_times_its_decisions(capsys):
    argv = ["eval", "rl-pacman", "--agent", "ensemble", "--members", "greedy", "--episodes", "1", "--games", "0"]
    assert main([*argv, "--select", "life"]) == 0
    out, err = capsys.readouterr()
    assert "| (thesis) | 70% (±24) | 33% | 319.4 (±143) | 2538.4 (±1045) |" in out  # light blue's row in the thesis
    # one single life on each of the three mazes, each played by the one member
    assert "ensemble lives per tactic: greedy 3 (" in err and "thesis" not in err.split("lives per tactic")[1]
    assert " decisions: median " in err


def test_eval_tells_which_members_the_move_bandit_followed(capsys):
    argv = ["eval", "rl-pacman", "--agent", "ensemble", "--members", "thesis", "greedy", "--episodes", "1"]
    assert main([*argv, "--games", "0"]) == 0
    err = capsys.readouterr().err
    followed = err.split("followed per tactic: ")[1].split("\n")[0]  # e.g. "thesis 12, greedy 30"
    names, counts = zip(*(part.split() for part in followed.split(", ")))
    assert names == ("thesis", "greedy") and sum(map(int, counts)) > 0  # they disagree somewhere in 3 lives


@pytest.mark.parametrize(
    "words, why",
    [
        (
            ["--agent", "ensemble", "--model", "q.npz"],
            "--model is RL-PacMan's Q-table; the ensemble's file is --ensemble FILE",
        ),
        (["--ensemble", "e.npz"], "--ensemble and --members are the ensemble's; --agent is rl-pacman"),
        (["--agent", "mcts", "--members", "greedy"], "--ensemble and --members are the ensemble's; --agent is mcts"),
    ],
)
def test_eval_refuses_a_file_option_of_another_agent(words, why, capsys):
    """A file given to the wrong option would be ignored silently and the shipped one played."""
    assert main(["eval", "rl-pacman", *words, "--episodes", "1", "--games", "0"]) == 2
    assert why in capsys.readouterr().err
