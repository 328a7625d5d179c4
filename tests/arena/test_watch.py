"""Watching games (docs/tournaments-and-replays.md, section 7): the HTML replay of a record, the
live page of a running server and the tournament's report, opened in a real browser (headless
Chromium, tests/browser.py: without it these tests skip), and the 2 MB bound of a replay."""

import json
import logging
import math
import re
import threading
import time
import urllib.request
from pathlib import Path
from urllib.parse import unquote, urlparse

import numpy as np
import pytest

from arena.bots.naive import NaiveAgent
from arena.bots.planner import TrajectoryPlanner
from arena.bots.play import play
from arena.cli import build_parser, main
from arena.replay.film import EVERY
from arena.replay.page import read_decisions
from arena.replay.record import read_record
from arena.replay.verify import replay
from arena.server import pacman_protocol as pp
from arena.server.birds import BirdsServer, ServerConfig
from arena.server.pacman import PacmanConfig, PacmanServer
from arena.server.protocol import decode_screenshot_header
from arena.server.watch import FRAME_SECONDS, Watch, start_page
from arena.sim.birds import LEVELS
from arena.sim.birds.render import screenshot
from arena.sim.pacman import bundled_maze_paths
from arena.tournament import Bot, TournamentConfig, run_tournament
from arena.vision import segment
from tests.arena.test_replay import PAC_MOVES, _play_pacman_and_record
from tests.browser import canvas, chromium, console_errors, keep_screenshot
from tests.pacman.test_server import Raw as PacRaw
from tests.server.test_server import i32

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))
PAIR = TournamentConfig((Bot("naive"), Bot("angryber2")), ("tutorial:1-2",), runs=1)
WAIT = "const done = arguments[arguments.length - 1];"


@pytest.fixture(scope="module")
def tournament(tmp_path_factory) -> Path:
    """Naive and AngryBER2 over tutorial levels 1-2, one run: its folder (report.html, records with decisions)."""
    out = tmp_path_factory.mktemp("tournament")
    run_tournament(PAIR, out)
    return out


def _record(tournament: Path) -> Path:
    (record,) = (tournament / "records" / "naive" / "0").glob("*/*.jsonl")
    return record


def _shots(record: Path) -> list[dict]:
    return [e for e in read_record(record).events if e["event"] == "shot" and e["accepted"]]


def _frames(shots: list[dict], every: int = EVERY) -> int:
    """The replay's frames: per shot of n physics steps (of 1/60 s), one before the launch, one
    every ``every`` steps and the settled scene: ceil(n / every) + 1."""
    return sum(math.ceil(round(s["sim_seconds"] * 60) / every) + 1 for s in shots)


def _alpha(overlay: np.ndarray, x: float, y: float, r: int = 2) -> int:
    """The most opaque overlay pixel within ``r`` px of (x, y)."""
    x, y = round(x), round(y)
    return int(overlay[max(0, y - r) : y + r + 1, max(0, x - r) : x + r + 1, 3].max())


def test_the_replay_page_plays_the_record_shot_for_shot(tournament, tmp_path):
    record = _record(tournament)
    shots = _shots(record)
    seen: list[np.ndarray] = []  # our renderer's screenshot before each shot: what the agent saw
    replay(record, lambda world, level, number, step, over: seen.append(screenshot(world)) if step == 0 else None)
    page = tmp_path / "game.html"
    assert main(["replay", str(record), "--html", str(page)]) == 0
    decisions = read_decisions(record)
    with chromium() as driver:
        driver.get(page.as_uri())
        driver.execute_async_script(WAIT + "player.ready.then(() => done())")
        game = driver.execute_script("return {frames: player.game.frames.length, shots: player.game.shots};")
        assert game["frames"] == _frames(shots)
        position = driver.find_element("id", "position").text
        assert position == f"frame 1 / {_frames(shots)}, shot 1 / {len(shots)}"
        rows = driver.find_elements("css selector", "#shots tbody tr")
        cells = [[td.text for td in row.find_elements("css selector", "td.score, td.outcome")] for row in rows]
        assert cells == [[str(s["score"]), s["outcome"]] for s in shots]
        for k in range(len(shots)):  # stepping to shot k shows the screenshot of shot k, to the pixel
            driver.execute_async_script(WAIT + f"player.seekShot({k}).then(() => done())")
            assert np.array_equal(canvas(driver, "frame"), seen[k]), f"shot {k + 1}"
        driver.execute_async_script(WAIT + "player.seekShot(1).then(() => done())")
        first = game["shots"][1]["frame"]
        driver.find_element("id", "step").click()
        assert driver.execute_async_script(WAIT + "player.idle().then(() => done(player.shown()))") == first + 1
        driver.find_element("id", "next-shot").click()
        assert driver.execute_async_script(WAIT + "player.idle().then(() => done(player.shot()))") == 2
        assert np.array_equal(canvas(driver, "frame"), seen[2])

        # the overlays of shot 3 (level 2's first, a blue bird tapped): each drawn only while toggled on
        shot = game["shots"][2]
        (decision,) = [d for d in decisions[(2, *[shots[2][k] for k in ("fx", "fy", "dx", "dy", "t1", "t2")])]]
        assert shot["target"] == decision["target"] and shot["note"] == decision["note"]
        assert decision["note"] in driver.find_element("id", "facts").text
        assert canvas(driver, "overlay", alpha=True)[:, :, 3].max() == 0
        sling = segment(seen[2]).sling
        planner = TrajectoryPlanner()
        release = planner.release(sling, shots[2]["dx"], shots[2]["dy"])
        on_path = [(x, planner.y_at(sling, release, x)) for x in (sling.reference_point[0] + 60, 400)]
        tx, ty = decision["target"]
        box = next(o for o in shot["scene"] if o["type"] == "pig")["box"]
        for name in ("trajectory", "target", "scene"):
            driver.find_element("id", f"show-{name}").click()
            overlay = canvas(driver, "overlay", alpha=True)
            drawn = {
                "trajectory": [_alpha(overlay, x, y) for x, y in on_path],
                "target": [_alpha(overlay, tx + 6, ty, 0), _alpha(overlay, tx, ty + 6, 0)],
                "scene": [_alpha(overlay, box[0], box[1] + box[3] // 2, 1)],
            }
            assert min(drawn[name]) > 0, name
            driver.find_element("id", f"show-{name}").click()
            assert canvas(driver, "overlay", alpha=True)[:, :, 3].max() == 0, name
        for name in ("trajectory", "target", "scene"):
            driver.find_element("id", f"show-{name}").click()
        assert keep_screenshot(driver, "replay-page.png", tmp_path).stat().st_size > 10_000
        assert console_errors(driver) == []


def test_a_pacman_replay_page_shows_every_game_to_its_score(tmp_path, serving):
    record, _ = _play_pacman_and_record(tmp_path, serving)
    games = [e for e in read_record(record).events if e["event"] == "game"]
    page = tmp_path / "pacman.html"
    assert main(["replay", str(record), "--html", str(page)]) == 0
    with chromium() as driver:
        driver.get(page.as_uri())
        driver.execute_async_script(WAIT + "player.ready.then(() => done())")
        rows = driver.find_elements("css selector", "#shots tbody tr")
        assert [row.find_element("css selector", "td.score").text for row in rows] == [str(g["score"]) for g in games]
        frames = driver.execute_script("return player.game.frames.length")
        # a frame at each game's first tick and every second tick (100 and 20 ticks played, no game over)
        assert frames == (1 + 50) + (1 + 10)
        driver.execute_async_script(WAIT + f"player.seekFrame({frames - 1}).then(() => done())")
        facts = driver.find_element("id", "facts").text.split("\n")
        assert facts[:4] == ["game", "2", "tick", "20"] and facts[4:6] == ["score", str(games[1]["score"])]
        assert len([line for line in facts if line in ("in lair", "hunting") or line.startswith("edible")]) == 4
        assert console_errors(driver) == []


def test_the_live_page_shows_the_shots_as_they_are_played(tmp_path, serving):
    server = BirdsServer(ServerConfig(levels=TUTORIAL, port=0, watch=0))
    host, port = serving(server)
    page = start_page(server.watch, "birds")
    try:
        with chromium(1300, 760) as driver:
            driver.get(page.url)
            counts = []
            for level in (1, 2):
                (result,) = play(NaiveAgent(seed=0), host, port, levels=[level], log=None)
                counts.append(result.shots + (counts[-1] if counts else 0))
                deadline = time.monotonic() + 10
                while driver.find_element("id", "total-shots").text != str(counts[-1]):
                    assert time.monotonic() < deadline, (
                        f"the page shows {driver.find_element('id', 'total-shots').text}"
                    )
                    time.sleep(0.05)
            assert counts[0] < counts[1]
            rows = driver.find_elements("css selector", "#connections tbody tr")
            assert len(rows) == 2  # a connection per play
            image = driver.find_element("css selector", "#team-2 img")
            deadline = time.monotonic() + 5
            while not (image.get_attribute("src") or "").startswith("data:image/png"):
                assert time.monotonic() < deadline, "no screenshot on the page"
                time.sleep(0.05)
            time.sleep(3 * FRAME_SECONDS)  # the latest frames, a frame time apart, are on the page
            keep_screenshot(driver, "live-page.png", tmp_path)
            assert console_errors(driver) == []
        deadline = time.monotonic() + 5
        while server.watch.pages:  # the page is closed: the server keeps no frame
            assert time.monotonic() < deadline
            time.sleep(0.05)
    finally:
        page.shutdown()
        page.server_close()


def test_the_report_links_every_game_to_its_replay_or_its_record(tournament):
    record = _record(tournament)
    assert main(["replay", str(record), "--html", str(record.with_suffix(".html"))]) == 0
    run_tournament(PAIR, tournament)  # every run found done: the report is written anew
    with chromium() as driver:
        driver.get((tournament / "report.html").as_uri())
        links = [a.get_attribute("href") for a in driver.find_elements("css selector", "a")]
        images = driver.find_elements("css selector", "img")
        assert len(links) == 4 and len(images) == 2  # a game per level and bot; the scores and the wins
        for link in links + [img.get_attribute("src") for img in images]:
            assert Path(unquote(urlparse(link).path)).is_file(), link
        assert all(driver.execute_script("return arguments[0].naturalWidth", img) > 0 for img in images)
        kinds = sorted(Path(urlparse(link).path).suffix for link in links)
        assert kinds == [".html", ".html", ".jsonl", ".jsonl"]  # naive's game rendered, angryber2's not
        header = driver.find_elements("css selector", "#levels th")[3]  # the mean
        header.click()
        means = [
            float(r.find_elements("css selector", "td")[3].text)
            for r in driver.find_elements("css selector", "#levels tbody tr")
        ]
        assert means == sorted(means)
        header.click()
        means = [
            float(r.find_elements("css selector", "td")[3].text)
            for r in driver.find_elements("css selector", "#levels tbody tr")
        ]
        assert means == sorted(means, reverse=True)
        assert console_errors(driver) == []


def test_a_frame_is_kept_only_for_an_open_page_and_never_waited_for():
    watch = Watch()
    watch.event(1, "connect", {"peer": "127.0.0.1:5"})
    watch.event(
        1, "shot", {"accepted": True, "level": 1, "dx": -500, "dy": 250, "t2": 0, "score": 5000, "outcome": "PLAYING"}
    )
    watch.frame(1, b"no page")
    version, facts, frames = watch.changes(0, 0)
    assert (facts[0]["shots"], facts[0]["score"], frames) == (1, 5000, {})
    watch.opened()
    watch.frame(1, b"kept")
    assert watch.changes(version, 0)[2] == {1: b"kept"}
    with watch._lock:  # a page's thread holds the lock: the frame is dropped at once, not queued
        start = time.perf_counter()
        watch.frame(1, b"dropped")
        assert time.perf_counter() - start < 0.05
    assert watch.changes(0, 0)[2] == {1: b"kept"}
    watch.closed()
    assert watch.changes(0, 0)[2] == {}


def test_a_pacman_server_renders_frames_for_an_open_page_only(serving):
    """Its clients may never ask for a screenshot: the server renders one for the page, a few a second."""
    server = PacmanServer(PacmanConfig(mazes=bundled_maze_paths(), port=0, watch=0))
    client = PacRaw(serving(server))
    client.ask(b"\x01" + i32(7), 3)
    for d in PAC_MOVES[:10]:
        client.ask(pp.move(d), 16)
    version, facts, frames = server.watch.changes(0, 0)
    assert (facts[0]["tick"], facts[0]["games"], frames) == (10, 1, {})  # no page: no frame made
    server.watch.opened()
    for d in PAC_MOVES[:10]:
        client.ask(pp.move(d), 16)
    (frame,) = server.watch.changes(version, 0)[2].values()
    assert decode_screenshot_header(frame[:8]) == (224, 248)
    client.close()


def test_serve_with_watch_logs_the_page_and_serves_it(caplog):
    parse = build_parser().parse_args
    assert [parse(["serve", game, *flag]).watch for game in ("birds", "pacman") for flag in ([], ["--watch"])] == [
        None,
        8004,
        None,
        8005,
    ]
    assert parse(["serve", "birds", "--watch", "0", "--port", "0"]).watch == 0
    server = BirdsServer(ServerConfig(levels=TUTORIAL[:1], port=0, watch=0))
    caplog.set_level(logging.INFO, logger="arena.server")
    thread = threading.Thread(target=server.serve_round, args=("birds", "1 level"), daemon=True)
    thread.start()
    deadline = time.monotonic() + 5
    while not (said := [r.getMessage() for r in caplog.records if "the live page on" in r.getMessage()]):
        assert time.monotonic() < deadline
        time.sleep(0.05)
    url = re.search(r"http://\S+", said[0]).group(0)
    with urllib.request.urlopen(url, timeout=5) as reply:
        assert reply.status == 200 and "arena live" in reply.read().decode()
    server.shutdown()
    thread.join(5)


@pytest.mark.slow
def test_a_21_level_game_replays_in_a_page_under_2_mb(tmp_path):
    """The naive agent over the 21 levels of episode-1 (about 150 shots): its HTML replay stays under 2 MB."""
    run_tournament(TournamentConfig((Bot("naive"),), ("episode-1",), runs=1), tmp_path)
    record = _record(tmp_path)
    page = tmp_path / "game.html"
    assert main(["replay", str(record), "--html", str(page)]) == 0
    assert len({s["level"] for s in _shots(record)}) == 21
    assert page.stat().st_size < 2_000_000
    data = json.loads(re.search(r"const GAME = (.*);\n", page.read_text()).group(1))
    assert len(data["frames"]) == _frames(_shots(record))
