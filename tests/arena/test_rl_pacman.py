"""RL-PacMan on the engine (training, Tables 6.3/6.4) and through the socket (lock-step, real time)."""

import csv

import pytest

from arena.bots.pacman.agent import RLPacman, shipped_model
from arena.bots.pacman.contract import Decision
from arena.bots.pacman.play import play_games
from arena.bots.pacman.state import features
from arena.cli import build_parser, main
from arena.cli.play import PORTS
from arena.pacman.episodes import (
    TABLE_6_3,
    TABLE_6_4,
    TRAINING,
    Episode,
    EpisodeSummary,
    GameObserver,
    GameSummary,
    csv_rows,
    episode_seeds,
    evaluate_episodes,
    full_game,
    markdown,
    run_episode,
    single_life_game,
    table_6_4,
    train,
)
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.sim.pacman import bundled_maze_paths, bundled_mazes


@pytest.fixture(scope="module")
def mazes():
    """RL-PacMan's mazes: the arcade's set, on which the thesis experiments are measured (docs/pacman.md, section 5)."""
    return bundled_mazes("arcade")


def test_summary_statistics_by_hand():
    eps = [Episode(100, 1000, 0.5, False, 0), Episode(300, 3000, 1.0, True, 1)]
    s = EpisodeSummary.of("pink", eps)
    assert (s.completion, s.completion_std, s.wins) == (75.0, 25.0, 50.0)
    assert (s.steps, s.steps_std, s.score, s.score_std) == (200.0, 100.0, 2000.0, 1000.0)
    text = markdown([s], [], seed=7)
    assert "| pink | 75% (±25) | 50% | 200.0 (±100) | 2000.0 (±1000) |" in text
    assert text.startswith("Table 6.3: testing performance (2 single-life episodes per maze, seed 7)")
    assert "Table 6.4" not in text  # no games, no table
    assert csv_rows([s], [])[1] == ["6.3", "pink", 2, 75.0, 25.0, 50.0, 200.0, 100.0, 2000.0, 1000.0, ""]


def test_the_tables_print_the_thesis_rows_beside_ours():
    t63 = [EpisodeSummary.of("light-blue", [Episode(100, 1000, 1.0, True, 1)])]
    t64 = [GameSummary("orange", 2, 3000.0, 4000, 1000.0), GameSummary("dark-blue", 1, 5.0, 5, 0.0)]
    lines = markdown(t63, t64).splitlines()
    # Table 6.3's light blue and Table 6.4's orange as the thesis prints them
    assert lines[lines.index("| light-blue | 100% (±0) | 100% | 100.0 (±0) | 1000.0 (±0) |") + 1] == (
        "| (thesis) | 70% (±24) | 33% | 319.4 (±143) | 2538.4 (±1045) |"
    )
    assert lines[lines.index("| orange | 3000 | 1000 | 4000 |") + 1] == "| (thesis) | 11587 | | 27620 |"
    assert lines[-1] == "| dark-blue | 5 | 0 | 5 |"  # a maze the thesis did not play: no row of its own
    assert csv_rows([], t64)[1] == ["6.4", "orange", 2, "", "", "", "", "", 3000.0, 1000.0, 4000]


class FollowTarget:
    """s5 alone: the first step towards the feature's target."""

    name = "s5"

    def level_started(self, level):
        pass

    def act(self, observation):
        return Decision(features(observation.view).target)

    def observe(self, outcome):
        pass


def test_following_the_target_without_ghosts_clears_pink(mazes):
    e = run_episode(FollowTarget(), single_life_game(mazes[0], 0, ghosts=False))
    assert e.won and e.completion == 1.0 and e.score == 220 * 10 + 4 * 50  # every pill, no ghost to eat
    assert e.level == 1  # cleared: the game has gone on to the next level


def test_evaluation_is_deterministic_for_a_seed(mazes):
    def run():
        return evaluate_episodes(RLPacman.load(shipped_model(), seed=3), mazes[1], 3, seed=7)

    first = run()
    assert first == run()
    assert all(0 < e.completion <= 1 and e.steps > 0 for e in first)
    assert len({e.steps for e in first}) > 1  # the seeds give different games


def test_two_seeds_share_no_episode_and_one_seed_replays_its_own(mazes):
    """Seeds S and S + 1 once shared 99 of 100 episodes (seed + k); now no game seed, and no
    game's first random draw (the ghosts' first choice), of one is among the other's."""
    streams = [(TABLE_6_3,), (TABLE_6_4,), (TRAINING, 0, 1), (TRAINING, 0, 2), (TRAINING, 1, 1)]
    for seed in (0, 1):
        all_seeds = [x for stream in streams for x in episode_seeds(seed, 100, *stream)]
        assert len(set(all_seeds)) == len(all_seeds)  # nor do the uses of one seed share a game

    def first_draws(seed):
        return [single_life_game(mazes[0], x).rng.random() for x in episode_seeds(seed, 100, TABLE_6_3)]

    assert not set(first_draws(0)) & set(first_draws(1))
    assert first_draws(1) == first_draws(1) and episode_seeds(1, 3, TABLE_6_3) == episode_seeds(1, 5, TABLE_6_3)[:3]
    agent = RLPacman.load(shipped_model())
    assert evaluate_episodes(agent, mazes[0], 3, seed=0)[1:] != evaluate_episodes(agent, mazes[0], 2, seed=1)


def test_full_game_has_three_lives(mazes):
    game = full_game(mazes, 0, seed=0)
    assert game.lives == 3 and game.rules.extra_life_every == 10_000
    e = run_episode(RLPacman.load(shipped_model()), game, one_level=False, max_ticks=3000)
    assert e.steps <= 3000 and (game.game_over or e.steps == 3000) and e.score >= 0
    (row,) = table_6_4(lambda: RLPacman.load(shipped_model()), mazes, [2], games=2, seed=0)
    assert row.maze == "orange" and row.games == 2 and row.max >= row.average > 0


def test_a_learning_episode_updates_the_table(mazes):
    agent = RLPacman(seed=0, learning=True)
    before = agent.q.copy()
    e = run_episode(agent, single_life_game(mazes[0], 0, ghosts=False))
    assert e.steps > 0 and agent.episodes == 1 and (agent.q != before).any()


def test_a_playing_agent_learns_nothing(mazes):
    agent = RLPacman.load(shipped_model())
    before = agent.q.copy()
    run_episode(agent, single_life_game(mazes[0], 0))
    assert agent.episodes == 1800 and (agent.q == before).all()


def test_train_needs_a_learning_agent(mazes):
    with pytest.raises(ValueError, match="not learning"):
        train(RLPacman(seed=0), mazes[0], 1, 1)


def test_train_and_eval_commands(tmp_path, capsys):
    out = tmp_path / "q.npz"
    assert main(["train", "rl-pacman", "--episodes-phase1", "3", "--episodes-phase2", "2", "-o", str(out)]) == 0
    assert RLPacman.load(out).episodes == 5
    md, table = tmp_path / "t.md", tmp_path / "t.csv"
    assert (
        main(
            [
                "eval",
                "rl-pacman",
                "--model",
                str(out),
                "--episodes",
                "2",
                "--games",
                "1",
                "--markdown",
                str(md),
                "--csv",
                str(table),
            ]
        )
        == 0
    )
    assert "Table 6.3" in md.read_text() and "| light-blue |" in md.read_text()
    rows = list(csv.reader(table.open()))
    assert [r[:2] for r in rows[1:]] == [
        ["6.3", "pink"],
        ["6.3", "light-blue"],
        ["6.3", "orange"],
        ["6.4", "pink"],
        ["6.4", "light-blue"],
        ["6.4", "orange"],
    ]
    assert main(["eval", "rl-pacman", "--model", str(tmp_path / "none.npz")]) == 1


def test_train_keeps_the_angryber_variants():
    args = build_parser().parse_args(["train", "angryber2", "--levels", "episode-1", "-o", "m.npz"])
    assert args.variant == "angryber2" and args.levels == ["episode-1"]
    args = build_parser().parse_args(["play", "naive", "--port", "2004"])
    assert args.agent == "naive" and args.port == 2004
    args = build_parser().parse_args(["play", "rl-pacman"])
    assert args.port is None and PORTS["pacman"] == 2005  # the Ms. Pac-Man server's port unless --port


def test_lock_step_play_through_the_socket_is_the_engines_game(serving, mazes):
    """Only the protocol, yet the same game as greedy play on the engine with the same seed."""
    host, port = serving(PacmanServer(PacmanConfig(mazes=bundled_maze_paths("arcade"), port=0, seed=40)))
    (remote,) = play_games(RLPacman.load(shipped_model(), seed=5), host, port, games=1, max_ticks=400)
    from arena.sim.pacman.engine import Game

    game = Game(mazes, seed=40)  # the server's seed: the first game the connection plays
    local = run_episode(RLPacman.load(shipped_model(), seed=5), game, one_level=False, max_ticks=400)
    assert (remote.score, remote.ticks) == (local.score, local.steps) and remote.moves == game.tick


def test_real_time_play_decides_within_the_tick(serving):
    host, port = serving(
        PacmanServer(PacmanConfig(mazes=bundled_maze_paths("arcade"), port=0, realtime=True, tick_ms=20))
    )
    (r,) = play_games(
        RLPacman.load(shipped_model()), host, port, games=1, realtime=True, max_ticks=40, tick_seconds=0.02
    )
    assert r.ticks >= 40 and r.moves >= 20
    assert r.late <= len(r.decision_ms) // 10 and max(r.decision_ms) < 40


def test_play_stops_cleanly_when_the_rounds_time_is_up(serving):
    """A 0.6 s round in real time: the game in play ends there with what it scored so far."""
    host, port = serving(
        PacmanServer(PacmanConfig(mazes=bundled_maze_paths("arcade"), port=0, realtime=True, time_limit=0.01))
    )
    results = play_games(RLPacman.load(shipped_model()), host, port, games=3, realtime=True)
    assert len(results) == 1 and results[0].time_up
    assert 0 < results[0].ticks < 100 and results[0].moves > 0


def test_the_observer_follows_fresh_maze_objects_of_other_layouts():
    """Mazes loaded afresh and dropped: CPython gives a new maze the address (id) of a freed
    one, so a cache keyed by id alone served pink's graph to a light-blue game."""
    from arena.sim.pacman import load_maze

    observer, paths = GameObserver(), bundled_maze_paths()
    for k in range(40):
        game = single_life_game(load_maze(paths[k % 2]), k)
        assert observer(game).view.graph.tiles == game.graph.tiles, f"game {k} on {game.maze.name}"
        del game
