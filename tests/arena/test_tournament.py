"""``arena tournament``: the files and table of a tiny tournament, the simulated time budget,
kill-and-resume, external bots, bad input, and the backends giving the same results."""

import csv
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from arena.cli import main
from arena.replay.record import read_record
from arena.sim.birds import LEVELS
from arena.tournament.config import Bot, TournamentConfig, pack_label, pack_levels, parse_bots, plan, run_seed
from arena.tournament.report import summarise
from arena.tournament.run import play_run, run_tournament

ROOT = Path(__file__).resolve().parents[2]
TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))


@pytest.fixture
def pack(tmp_path):
    """A two-level pack: the tutorial's first two levels."""
    folder = tmp_path / "two"
    folder.mkdir()
    for path in TUTORIAL[:2]:
        shutil.copy(path, folder / path.name)
    return str(folder)


def _lines(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]


def _shots(record: Path) -> list[dict]:
    return [e for e in read_record(record).events if e["event"] == "shot" and e["accepted"]]


def test_a_tiny_tournament_writes_its_files_and_table(pack, tmp_path):
    out = tmp_path / "out"
    config = TournamentConfig((Bot("naive"), Bot("angryber2")), (pack,), runs=2, seed=7)
    summary = run_tournament(config, out)
    lines = _lines(out)
    assert len(lines) == 2 * 2 * 2 and summary.runs_played == 4
    assert {(x["bot"], x["run"], x["level"]) for x in lines} == {
        (b, r, n) for b in ("naive", "angryber2") for r in (0, 1) for n in (1, 2)
    }
    for name in ("tournament.json", "summary.md", "summary.csv", "plots/scores-two.png", "plots/wins.png"):
        assert (out / name).stat().st_size > 0, name
    # each run's record: its shots are the line's shots and simulated seconds, and it replays
    for x in lines:
        (record,) = (out / "records" / x["bot"] / str(x["run"]) / "two").glob("*.jsonl")
        shots = [e for e in _shots(record) if e["level"] == x["level"]]
        assert x["shots"] == len(shots) > 0
        assert x["sim_seconds"] == pytest.approx(sum(e["sim_seconds"] for e in shots), abs=1e-3)
        assert x["won"] == any(e["outcome"] == "WON" for e in shots)
    assert main(["replay", str(record)]) == 0
    # Table 7.2's columns, from the lines by the definitions (two runs: IQR is half the range)
    rows = list(csv.DictReader((out / "summary.csv").open()))
    assert len(rows) == 4
    for row in rows:
        a, b = [x["score"] for x in lines if x["bot"] == row["bot"] and x["level"] == int(row["level"])]
        assert float(row["mean"]) == (a + b) / 2 and float(row["median"]) == (a + b) / 2
        assert float(row["std"]) == pytest.approx(abs(a - b) / math.sqrt(2), abs=1e-3)
        assert float(row["iqr"]) == abs(a - b) / 2
        assert (float(row["min"]), float(row["max"])) == (min(a, b), max(a, b))
        level = TUTORIAL[int(row["level"]) - 1]
        assert int(row["three_stars"]) == json.loads(level.read_text())["stars"][2]
    md = (out / "summary.md").read_text()
    assert "| level | 3 stars | bot | mean | std | median | IQR | min | max | won |" in md
    assert "sum of best scores" in md


def test_the_summary_statistics_and_ranking_by_hand():
    lines = [
        {"bot": "a", "pack": "p", "run": r, "level": 1, "score": s, "won": s > 0} for r, s in enumerate([0, 10, 20, 30])
    ] + [{"bot": "b", "pack": "p", "run": 0, "level": 1, "score": 25, "won": True}]
    summary = summarise(lines, ["a", "b"], {"p": TUTORIAL[:1]})
    a, b = summary.rows
    assert (a.mean, a.median, a.iqr, a.min, a.max, a.win_rate) == (15, 15, 15, 0, 30, 0.75)  # Q1 7.5, Q3 22.5
    assert a.std == pytest.approx(math.sqrt(500 / 3))  # (225 + 25 + 25 + 225) / 3
    assert (b.runs, b.std) == (1, 0.0)
    assert [(s.bot, s.best_total) for s in summary.ranking] == [("a", 30), ("b", 25)]


def test_a_level_ends_when_its_simulated_time_is_spent(tmp_path):
    """05-white-eggs: the naive agent never wins it (3 birds, each shot 6+ s); with 20 s a level it
    takes shots until 20 s of the world's time have passed, and no more."""
    budget = 20.0
    (run,) = [
        r
        for r in plan(
            TournamentConfig((Bot("naive"),), (str(TUTORIAL[4]),), runs=1, level_minutes=budget / 60), tmp_path
        )
    ]
    (line,) = play_run(run)
    (record,) = Path(run.record_dir).glob("*.jsonl")
    seconds = [e["sim_seconds"] for e in _shots(record)]
    assert not line["won"] and line["shots"] == len(seconds) >= 2
    assert sum(seconds[:-1]) < budget <= sum(seconds)


def test_a_killed_tournament_resumes_without_losing_or_duplicating(pack, tmp_path):
    out = tmp_path / "out"
    argv = [
        sys.executable,
        "-c",
        "from arena.cli import main; main()",
        "tournament",
        "--bots",
        "naive",
        "--levels",
        pack,
        "--runs",
        "12",
        "-o",
        str(out),
    ]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not ((out / "results.jsonl").exists() and len(_lines(out)) >= 4):
            time.sleep(0.01)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    before = _lines(out)
    assert 4 <= len(before) < 24, "killed in the middle"
    # a kill in the middle of an append would leave a run's first lines and a torn one: dropped too
    with open(out / "results.jsonl", "a") as f:
        f.write(json.dumps({**before[-1], "run": 11, "level": 1}) + "\n" + '{"bot": "naive", "pa')
    assert subprocess.run(argv, env=env, capture_output=True).returncode == 0
    after = _lines(out)
    assert after[: len(before)] == before, "finished runs are kept as they were"
    keys = [(x["run"], x["level"]) for x in after]
    assert sorted(keys) == [(r, n) for r in range(12) for n in (1, 2)], "every run once"
    assert all(len(list((out / "records" / "naive" / str(r) / "two").glob("*.jsonl"))) == 1 for r in range(12))
    # the same command again plays nothing
    done = subprocess.run(argv, env=env, capture_output=True, text=True)
    assert "0 runs played now, 12 found done" in done.stdout and _lines(out) == after


def test_an_external_bot_plays_the_pack_through_the_socket(pack, tmp_path, monkeypatch):
    """Our naive agent as an external program (``arena play``), told its port by {port}."""
    monkeypatch.setenv("PYTHONPATH", str(ROOT))
    command = f'{sys.executable} -c "from arena.cli import main; main()" play naive --host {{host}} --port {{port}}'
    (bot,) = parse_bots(f"ext=cmd:{command}")
    summary = run_tournament(TournamentConfig((bot,), (pack,), runs=1), tmp_path / "out")
    lines = _lines(tmp_path / "out")
    assert [(x["bot"], x["level"]) for x in lines] == [("ext", 1), ("ext", 2)]
    assert all(x["shots"] > 0 for x in lines) and summary.ranking[0].bot == "ext"
    assert "level 2" in (tmp_path / "out/records/ext/0/two/agent.log").read_text()


def test_an_external_bot_is_stopped_when_its_simulated_time_is_spent(tmp_path, monkeypatch):
    """The naive agent never wins 05-white-eggs; told to restart it 100 times it would play on,
    but once the pack's 12 s of simulated time are spent the server says the time is up
    (the shot that crossed them plays out: at most one more, under 12 s)."""
    monkeypatch.setenv("PYTHONPATH", str(ROOT))
    command = (
        f'{sys.executable} -c "from arena.cli import main; main()" play naive --retries 100 '
        "--host {host} --port {port}"
    )
    config = TournamentConfig(tuple(parse_bots(f"ext=cmd:{command}")), (str(TUTORIAL[4]),), runs=1, level_minutes=0.2)
    run_tournament(config, tmp_path / "out")
    (line,) = _lines(tmp_path / "out")
    assert not line["won"] and 12 <= line["sim_seconds"] < 24
    assert "the round's time is up" in (tmp_path / "out/records/ext/0/05-white-eggs/agent.log").read_text()


def test_bot_lists():
    bots = parse_bots("naive,cmd:java -cp a.jar,b.jar Agent {host},x=cmd:./bot --port {port}")
    assert [(b.name, b.command, b.fixed_port) for b in bots] == [
        ("naive", None, False),
        ("java", "java -cp a.jar,b.jar Agent {host}", True),
        ("x", "./bot --port {port}", False),
    ]
    assert parse_bots("cmd:/opt/agents/bot.sh")[0].name == "bot.sh"


@pytest.mark.parametrize(
    "text, why",
    [
        ("naive,clever", "unknown bot 'clever'"),
        ("naive,naive", "two bots"),
        ("cmd:java A,cmd:java B", "give them labels"),
        ("cmd: ", "the command is empty"),
    ],
)
def test_bad_bot_lists_say_what(text, why):
    with pytest.raises(ValueError, match=why):
        parse_bots(text)


def test_bad_input_gets_a_clear_error(pack, tmp_path, capsys):
    assert main(["tournament", "--bots", "naive,clever", "--levels", "tutorial", "-o", str(tmp_path / "a")]) == 2
    assert "unknown bot 'clever'" in capsys.readouterr().err
    assert main(["tournament", "--bots", "naive", "--levels", "tutorial,nowhere", "-o", str(tmp_path / "a")]) == 1
    assert "no such level, pack or folder: 'nowhere'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["tournament", "--bots", "naive", "--levels", "tutorial", "--runs", "0", "-o", str(tmp_path)])
    assert "--runs: must be a whole number from 1 up, got 0" in capsys.readouterr().err
    out = tmp_path / "out"
    config = TournamentConfig((Bot("naive"),), (pack,), runs=1, level_minutes=0.1)
    run_tournament(config, out)
    for other in (
        TournamentConfig((Bot("naive"),), (pack,), runs=2, level_minutes=0.1),
        TournamentConfig((Bot("naive"),), (pack,), runs=1, seed=1, level_minutes=0.1),
    ):
        with pytest.raises(ValueError, match=f"{out} holds a tournament with other settings"):
            run_tournament(other, out)
    assert main(["tournament", "--bots", "naive", "--levels", pack, "--runs", "1", "-o", str(out)]) == 1
    assert "(level_minutes differ)" in capsys.readouterr().err
    with pytest.raises(ValueError, match="the pack .* is inside it"):
        run_tournament(config, Path(pack).parent)
    (Path(pack) / "02-blue-ice.json").write_text((Path(pack) / "01-first-shot.json").read_text())
    with pytest.raises(ValueError, match="packs differ"):  # a level file changed
        run_tournament(config, out)


def test_a_pack_may_name_the_levels_to_play(pack):
    episode = sorted((LEVELS / "episode-1").glob("*.json"))
    assert pack_levels("episode-1:2-4") == episode[1:4]
    assert pack_levels("episode-1:21") == episode[20:]
    assert [p.name for p in pack_levels(f"{pack}:2")] == [TUTORIAL[1].name]
    assert pack_label("episode-1:2-4") == "episode-1:2-4"
    with pytest.raises(ValueError, match="episode-1 has 21 levels"):
        pack_levels("episode-1:20-22")
    with pytest.raises(ValueError, match="not a range of levels"):
        pack_levels("episode-1:0-3")


def test_run_seeds_depend_on_seed_bot_pack_and_run_only():
    s = run_seed(3, "naive", "episode-1", 4)
    assert s == run_seed(3, "naive", "episode-1", 4)
    assert (
        len(
            {
                s,
                run_seed(4, "naive", "episode-1", 4),
                run_seed(3, "angryber2", "episode-1", 4),
                run_seed(3, "naive", "episode-2", 4),
                run_seed(3, "naive", "episode-1", 5),
            }
        )
        == 5
    )


def _played(out: Path) -> list[dict]:
    """The lines without their wall times, in a fixed order."""
    return sorted(
        ({k: v for k, v in x.items() if k != "wall_seconds"} for x in _lines(out)),
        key=lambda x: (x["bot"], x["run"], x["level"]),
    )


@pytest.mark.slow
def test_workers_and_ray_give_the_same_results(pack, tmp_path):
    pytest.importorskip("ray")
    bots = (Bot("naive"), Bot("angryber2"))
    run_tournament(TournamentConfig(bots, (pack,), runs=2, seed=5), tmp_path / "w1")
    run_tournament(TournamentConfig(bots, (pack,), runs=2, seed=5, workers=2), tmp_path / "w2")
    run_tournament(TournamentConfig(bots, (pack,), runs=2, seed=5, workers=2, backend="ray"), tmp_path / "ray")
    assert _played(tmp_path / "w1") == _played(tmp_path / "w2") == _played(tmp_path / "ray")


COMES_BACK = """\
import sys, time
from arena.bots.client import BirdsClient

with BirdsClient(sys.argv[1], int(sys.argv[2])) as game:
    config = game.configure(28888)
    print("minutes", config.time_limit, flush=True)
    for level in range(1, config.levels + 1):  # every level left once
        game.load_level(level)
    game.load_level(1)
    time.sleep(1.0)  # a stop on "every level left" would come now
    print("shot", game.shoot({fx}, {fy}, {dx}, {dy}, {t1}, {t2}), flush=True)
"""


def _script(tmp_path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return f"{sys.executable} {path} {{host}} {{port}}"


@pytest.mark.parametrize("competition", [False, True])
def test_an_external_bot_plays_until_it_disconnects_not_until_it_has_left_every_level(
    pack, tmp_path, monkeypatch, competition
):
    """A program that leaves both levels, comes back to level 1 a second later and wins it with the
    level's solution shot is let play on, in either format; configure told it the round's time:
    2 levels x 3 minutes (or the competition's --round-minutes)."""
    monkeypatch.setenv("PYTHONPATH", str(ROOT))
    solution = json.loads((LEVELS / "tutorial" / "solutions" / "01-first-shot.json").read_text())
    command = _script(tmp_path, "comes_back.py", COMES_BACK.format(**solution["shots"][0]))
    extra = {"format": "competition", "round_minutes": 4.5} if competition else {}
    config = TournamentConfig(tuple(parse_bots(f"ext=cmd:{command}")), (pack,), runs=1, **extra)
    summary = run_tournament(config, tmp_path / "out")
    log = (tmp_path / "out/records/ext/0/two/agent.log").read_text()
    assert log.splitlines() == [f"minutes {5 if competition else 6}", "shot True"]
    one, two = _lines(tmp_path / "out")
    assert (one["level"], one["won"], one["shots"], one["score"]) == (1, True, 1, solution["score"])
    assert (two["level"], two["won"], two["shots"]) == (2, False, 0)
    assert summary.ranking[0].best_total == solution["score"]
    if competition:
        assert (one["visits"], two["visits"]) == (2, 1)


def test_an_external_bot_that_never_disconnects_is_stopped_after_the_rounds_wall_time(tmp_path, monkeypatch):
    """A program that loads level 1 and then waits: no shot, so no simulated time passes; it is stopped
    once the round's time (one level x 0.02 min: 1.2 s) has passed by the wall clock."""
    monkeypatch.setenv("PYTHONPATH", str(ROOT))
    waits = "import sys, time\nfrom arena.bots.client import BirdsClient\n"
    waits += "with BirdsClient(sys.argv[1], int(sys.argv[2])) as game:\n"
    waits += "    game.configure(28888)\n    game.load_level(1)\n    time.sleep(60)\n"
    command = _script(tmp_path, "waits.py", waits)
    config = TournamentConfig(tuple(parse_bots(f"ext=cmd:{command}")), (str(TUTORIAL[0]),), runs=1, level_minutes=0.02)
    start = time.monotonic()
    run_tournament(config, tmp_path / "out")
    assert 1.2 <= time.monotonic() - start < 20
    (line,) = _lines(tmp_path / "out")
    assert (line["level"], line["shots"], line["score"]) == (1, 0, 0)


def test_the_competition_format_scores_the_best_of_each_level_in_one_round(tmp_path):
    """Our naive agent, one round over the tutorial (7 levels x 3 minutes): it plays every level,
    comes back to some, and its score is the sum over levels of the best winning score its
    record shows; the round ends once its 1260 simulated seconds are spent."""
    config = TournamentConfig((Bot("naive"),), ("tutorial",), runs=1, seed=3, format="competition")
    summary = run_tournament(config, tmp_path / "out")
    lines = _lines(tmp_path / "out")
    (record,) = (tmp_path / "out/records/naive/0/tutorial").glob("*.jsonl")
    shots = _shots(record)
    best = {
        n: max([e["score"] for e in shots if e["level"] == n and e["outcome"] == "WON"] or [0]) for n in range(1, 8)
    }
    assert [x["level"] for x in lines] == list(range(1, 8))
    assert {x["level"]: x["score"] for x in lines} == best
    (standing,) = summary.ranking
    assert standing.mean_run_total == standing.best_total == sum(best.values()) > 0
    assert sum(x["visits"] for x in lines) > 7, "it came back to levels"
    seconds = [e["sim_seconds"] for e in shots]
    assert sum(seconds[:-1]) < 7 * 180 <= sum(seconds)
    md = (tmp_path / "out/summary.md").read_text()
    assert "| 1 | naive | " in md and "sum of best scores (mean a run)" in md and "1/1" in md


def test_round_minutes_need_the_competition_format(tmp_path, capsys):
    argv = ["tournament", "--bots", "naive", "--levels", "tutorial", "-o", str(tmp_path / "a")]
    assert main([*argv, "--round-minutes", "10"]) == 2
    assert "with --format competition only" in capsys.readouterr().err
    assert main([*argv, "--format", "competition", "--round-minutes", "0"]) == 2
    assert not (tmp_path / "a").exists()
