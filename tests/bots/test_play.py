"""The play driver against a live in-process server (127.0.0.1, port 0): the naive agent
plays tutorial levels, a level whose pigs are out of reach, an agent that never shoots,
and a round whose time runs out; the requests it sends, and the scenes it keeps."""

import json
import logging
import time
from collections import Counter

import numpy as np
import pytest

from arena.bots.naive import NaiveAgent
from arena.bots.play import StartScenes, play, summary
from arena.server.birds import BirdsServer, ServerConfig
from arena.sim.birds import LEVELS, World, from_dict, load_bundled, save, to_dict
from arena.sim.birds.render import screenshot
from arena.vision import segment
from arena.vision.segmentation import PARTS

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))
TEAM = 28888


@pytest.fixture
def start(serving):
    """start(levels, **config) -> (server, host, port), shut down after the test."""

    def _start(levels, **overrides):
        server = BirdsServer(ServerConfig(levels=levels, port=0, body_timeout=0.5, **overrides))
        host, port = serving(server)
        return server, host, port

    return _start


class Idle:
    """An agent that never finds a shot."""

    name = "idle"

    def __init__(self):
        self.started = []

    def level_started(self, level):
        self.started.append(level)

    def act(self, observation):
        return None

    def observe(self, outcome):
        raise AssertionError("no shot, no outcome")


def shots_recorded(folder):
    return [
        e
        for f in folder.glob("*.jsonl")
        for e in map(json.loads, f.read_text().splitlines())
        if e.get("event") == "shot"
    ]


def test_the_naive_agent_plays_two_tutorial_levels_and_moves_on_after_a_win(start, tmp_path):
    server, host, port = start(TUTORIAL[:2], record_dir=tmp_path)
    lines = []
    began = time.perf_counter()
    results = play(NaiveAgent(seed=0), host, port, TEAM, [1, 2], log=lines.append)
    assert time.perf_counter() - began < 15
    assert [r.level for r in results] == [1, 2]
    first = results[0]
    assert first.won and first.shots >= 1 and first.attempts >= 1
    # the score it read (message 65) is the one the server put on the scoreboard
    assert server.scoreboard.team(TEAM)[0] == first.best_score > 0
    assert results[1].shots >= 1  # it went on to level 2
    if results[1].won:
        assert server.scoreboard.team(TEAM)[1] == results[1].best_score
    shots = shots_recorded(tmp_path)
    assert len(shots) == sum(r.shots for r in results)
    assert all(s["accepted"] and s["dx"] < 0 and s["msg"] == "cshoot" for s in shots)
    assert sum(" shot " in line for line in lines) == len(shots)
    assert len(first.decision_ms) == first.shots
    assert all(0 <= v <= d for v, d in zip(first.vision_ms, first.decision_ms))
    table = summary(results)
    assert table.splitlines()[0].split()[:3] == ["level", "score", "won"]
    assert table.splitlines()[-1].split()[0] == "total"


def out_of_reach_level(folder):
    """Tutorial 1 with its two pigs moved to the far right on the ground (about 780 px,
    beyond the planner's reach of about 700 px at that height), walled off by stone."""
    level = to_dict(load_bundled("tutorial", "01-first-shot"))
    level["pigs"] = [{"size": "small", "x": 19.3, "y": 1.25}, {"size": "small", "x": 19.9, "y": 1.25}]
    level["blocks"] = [{"shape": "RectBig", "material": "stone", "x": 17.0, "y": 2.04, "rotation": 90.0}]
    path = folder / "out-of-reach.json"
    save(from_dict(level), path)
    return path


def test_the_naive_agent_never_stalls_on_a_level_whose_pigs_are_out_of_reach(start, tmp_path):
    records = tmp_path / "records"
    records.mkdir()
    server, host, port = start([out_of_reach_level(tmp_path)], record_dir=records)
    lines = []
    (result,) = play(NaiveAgent(seed=1), host, port, TEAM, [1], retries=2, log=lines.append)
    assert not result.won and result.attempts == 3 and result.stalls == 0
    assert result.shots == 3 * 3  # every bird of every attempt was shot
    shots = shots_recorded(records)
    assert len(shots) == 9 and all(s["accepted"] and s["dx"] < 0 for s in shots)
    assert all("farthest reachable point towards the pigs" in line for line in lines if " shot " in line)


class Shown(NaiveAgent):
    """The naive agent looking at ``looks_at``, keeping what it was shown and the shots it chose."""

    def __init__(self, looks_at):
        super().__init__(seed=1)
        self.looks_at, self.shown, self.shots = looks_at, [], []

    def act(self, observation):
        decision = super().act(observation)
        self.shown.append(observation)
        self.shots.append(decision.shot)
        return decision


def test_after_the_first_screenshot_vision_looks_for_what_the_agent_reads(start, tmp_path):
    """The first screenshot's whole scene is kept (:class:`StartScenes`); later ones are looked at
    for the naive agent's parts alone, the stone block left out, and it shoots the same shots."""
    path = out_of_reach_level(tmp_path)
    agents = {}
    for parts in (PARTS, NaiveAgent.looks_at):
        server, host, port = start([path])
        agents[parts] = Shown(parts)
        play(agents[parts], host, port, TEAM, [1], retries=0, log=None)
    everything, naive = agents[PARTS], agents[NaiveAgent.looks_at]
    assert [o.shots for o in naive.shown] == [0, 1, 2] and naive.shots == everything.shots
    for whole, seen in zip(everything.shown, naive.shown):
        assert whole.scene == segment(whole.frame) and np.array_equal(seen.frame, whole.frame)
        assert seen.scene == (whole.scene if seen.shots == 0 else segment(seen.frame, NaiveAgent.looks_at))
    assert len(naive.shown[0].scene.blocks) == 1 and all(not o.scene.blocks for o in naive.shown[1:])


def test_an_agent_without_a_shot_restarts_the_level_then_moves_on(start):
    server, host, port = start(TUTORIAL[:2])
    agent = Idle()
    began = time.perf_counter()
    results = play(agent, host, port, TEAM, [1, 2], retries=1, patience=3, wait=0.01, log=None)
    assert time.perf_counter() - began < 10
    assert [(r.level, r.attempts, r.stalls, r.shots, r.won) for r in results] == [
        (1, 2, 2, 0, False),
        (2, 2, 2, 0, False),
    ]
    assert agent.started == [1, 1, 2, 2]


def test_play_stops_cleanly_when_the_time_is_up(start):
    server, host, port = start(TUTORIAL, time_limit=0.3 / 60, drop_after=5)  # a 0.3 s round
    lines = []
    began = time.perf_counter()
    results = play(Idle(), host, port, TEAM, None, patience=10_000, wait=0.01, log=lines.append)
    assert time.perf_counter() - began < 5
    assert lines == ["the round's time is up"]
    assert [(r.level, r.shots, r.won) for r in results] == [(1, 0, False)]


def test_levels_the_server_does_not_have_are_an_error(start):
    server, host, port = start(TUTORIAL[:2])
    with pytest.raises(ValueError, match=r"levels \[3\] are not on the server \(it has 1-2\)"):
        play(NaiveAgent(), host, port, TEAM, [1, 3], log=None)


class Observing(NaiveAgent):
    """The naive agent, told every outcome."""

    observes = True

    def __init__(self, seed):
        super().__init__(seed)
        self.outcomes = []

    def observe(self, outcome):
        self.outcomes.append(outcome)


@pytest.mark.parametrize("observing", [True, False])
def test_the_play_loop_asks_the_state_once_a_shot_and_the_score_if_anyone_reads_it(start, caplog, tmp_path, observing):
    """Per shot: screenshot, shot, state, and the score if the attempt ended or the agent observes
    (the naive agent does not); an attempt begins with its screenshot (no state before its first
    shot), and no score again when the shot's own state and score have ended it."""
    caplog.set_level(logging.DEBUG, logger="arena.server")
    server, host, port = start([out_of_reach_level(tmp_path)])
    agent = Observing(seed=1) if observing else NaiveAgent(seed=1)
    (result,) = play(agent, host, port, TEAM, [1], retries=2, log=None)
    assert (result.attempts, result.shots, result.won) == (3, 9, False)  # 3 attempts of 3 birds, each lost
    asked = Counter(
        m.split(" request ")[1].split()[1].split("(")[0]
        for m in (r.getMessage() for r in caplog.records)
        if " request " in m
    )
    assert (asked["screenshot"], asked["drag_shot"], asked["state"], asked["restart_level"]) == (9, 9, 9, 2)
    assert asked["level_score"] == (9 if observing else 3)  # every shot's, or the 3 that lost an attempt
    if observing:
        assert [o.state.name for o in agent.outcomes] == ["PLAYING", "PLAYING", "LOST"] * 3


def test_start_scenes_segment_a_picture_once_and_keep_the_last_few(tmp_path):
    frames = [screenshot(World(load_bundled("tutorial", name))) for name in ("01-first-shot", "02-blue-ice")]
    scenes = StartScenes(size=1)
    first = scenes.scene(frames[0])
    assert first == segment(frames[0]) and first.sling is not None
    assert scenes.scene(frames[0].copy()) is first  # the same pixels: the scene kept
    assert scenes.scene(frames[1]) == segment(frames[1]) != first
    again = scenes.scene(frames[0])  # pushed out by the other picture: segmented afresh
    assert again == first and again is not first
