"""Stopping a long command (docs/tournaments-and-replays.md, "Stopping"): Ctrl-C (SIGINT to
the process group, as a terminal sends it) or SIGTERM on a real ``arena`` process, once it
is at work, ends it within 2 s, workers included, with exit 130, no traceback, and a line
saying what was kept and the command that resumes; a tournament checks its levels, agents
and programs before its folder exists."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from arena.cli import main
from arena.errors import UsageError
from arena.server.birds import BirdsServer, ServerConfig
from arena.sim.birds import LEVELS
from arena.tournament.config import Bot, TournamentConfig
from arena.tournament.results import open_results
from arena.tournament.run import run_tournament

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))
STOP_SECONDS = 2.0


def start(*words: str) -> subprocess.Popen:
    """``arena WORDS`` in a process group of its own, its output piped."""
    return subprocess.Popen(
        [sys.executable, "-m", "arena", *words],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
        start_new_session=True,
    )


def wait_until(ready, proc: subprocess.Popen, seconds: float = 60) -> None:
    deadline = time.monotonic() + seconds
    while not ready():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the command never got to work"
        time.sleep(0.05)


def stop(proc: subprocess.Popen, signum: int) -> tuple[float, str]:
    """Send ``signum`` (SIGINT to the whole group, as Ctrl-C; SIGTERM to the process, as
    kill does); the seconds until it has exited and its pipes are closed (no worker left
    holding them), and its stderr."""
    sent = time.monotonic()
    if signum == signal.SIGINT:
        os.killpg(proc.pid, signum)
    else:
        proc.send_signal(signum)
    try:
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    return time.monotonic() - sent, err


def lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def assert_stopped(proc: subprocess.Popen, seconds: float, err: str) -> None:
    assert proc.returncode == 130, err
    assert seconds < STOP_SECONDS, f"{seconds:.1f} s to stop"
    assert "Traceback" not in err and "Broken pipe" not in err, err


@pytest.mark.parametrize("signum, workers", [(signal.SIGINT, "2"), (signal.SIGTERM, "1"), (signal.SIGTERM, "2")])
def test_a_stopped_tournament_keeps_its_finished_runs_and_their_summary(tmp_path, signum, workers):
    out = tmp_path / "out"
    words = ["tournament", "--bots", "naive", "--levels", "tutorial", "--runs", "8", "--workers", workers]
    proc = start(*words, "-o", str(out))
    wait_until(lambda: lines(out / "results.jsonl"), proc)
    seconds, err = stop(proc, signum)
    assert_stopped(proc, seconds, err)
    finished = {line["run"] for line in lines(out / "results.jsonl")}
    assert 1 <= len(finished) < 8
    summary = (out / "summary.md").read_text()
    assert summary.count("| naive |") == 7 + 1, "a row per tutorial level, and the ranking's"
    last = err.strip().splitlines()[-1]
    assert last == (
        f"arena tournament: interrupted; kept {len(finished)} finished run(s) in {out}/results.jsonl and their "
        f"summary in {out}/summary.md and summary.csv (a run cut short is played again); resume with: "
        f"arena {' '.join(words)} -o {out}"
    )
    leftover = subprocess.run(["pgrep", "-f", str(out)], capture_output=True, text=True).stdout.split()
    assert not leftover, "no worker is left running"


def test_a_terminated_play_ends_its_game_quietly(serving):
    """naive never wins 05-white-eggs: told to restart it 10000 times, it plays on until stopped."""
    host, port = serving(BirdsServer(ServerConfig(levels=TUTORIAL[4:5], port=0)))
    proc = start("play", "naive", "--host", host, "--port", str(port), "--retries", "10000")
    assert proc.stdout.readline().startswith("level 1 attempt 1 shot 1: ")
    seconds, err = stop(proc, signal.SIGTERM)
    assert_stopped(proc, seconds, err)
    assert err.strip().splitlines()[-1] == "arena play: interrupted; nothing was kept"


def test_a_stopped_experiment_keeps_its_finished_points(tmp_path):
    out = tmp_path / "out"
    words = ["rl", "experiment", "fig4.1", "--runs", "30", "--workers", "2", "-o", str(out)]
    proc = start(*words)
    wait_until(lambda: lines(out / "fig4.1.runs.jsonl"), proc)
    seconds, err = stop(proc, signal.SIGTERM)
    assert_stopped(proc, seconds, err)
    kept = lines(out / "fig4.1.runs.jsonl")
    assert 1 <= len(kept) < 360 and all(unit["points"] for unit in kept)
    assert err.strip().splitlines()[-1] == (
        f"arena rl: interrupted; kept {len(kept)} finished unit(s), their points: {len(kept)} in "
        f"{out}/fig4.1.runs.jsonl; resume with: arena {' '.join(words)}"
    )


def test_stopped_level_generation_says_which_levels_it_made(tmp_path):
    out = tmp_path / "gen"
    words = [
        "levels",
        "generate",
        "--seed",
        "1",
        "--difficulty",
        "2",
        "--count",
        "40",
        "--workers",
        "2",
        "-o",
        str(out),
    ]
    proc = start(*words)
    wait_until(lambda: any(out.glob("*.json")), proc)
    seconds, err = stop(proc, signal.SIGINT)
    assert_stopped(proc, seconds, err)
    made = len(list(out.glob("gen-d2-s*.json")))
    assert err.strip().splitlines()[-1] == (
        f"arena levels: interrupted; kept {made} of 40 level(s) in {out}/ with their solutions; "
        f"the same seeds make the same levels again: arena {' '.join(words)}"
    )


def test_ctrl_c_while_the_command_line_loads_is_one_line():
    proc = start("levels", "list")
    time.sleep(0.3)  # Python is up (its SIGINT handler set), the commands' modules still loading
    seconds, err = stop(proc, signal.SIGINT)
    assert_stopped(proc, seconds, err)
    assert err.strip() == "arena: interrupted while starting; nothing was kept"


@pytest.fixture
def broken(tmp_path):
    """The tutorial pack with its third level's birds misspelt."""
    folder = tmp_path / "pack"
    shutil.copytree(LEVELS / "tutorial", folder)
    level = folder / "03-yellow-wood.json"
    level.write_text(level.read_text().replace('"birds"', '"birdz"', 1))
    return folder


def test_a_broken_level_stops_a_tournament_before_its_folder_exists(broken, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["tournament", "--bots", "naive", "--levels", str(broken), "--runs", "1", "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert err == f"arena tournament: {broken}/03-yellow-wood.json: birds: no bird: a level needs at least one\n"
    assert not out.exists()


@pytest.mark.parametrize(
    "command, why",
    [
        ("no-such-program-here {host} {port}", "the program 'no-such-program-here' is not on PATH"),
        ("./no/such/bot.sh {host}", "'./no/such/bot.sh' is not an executable file"),
        ('java "-jar', "cannot read the command"),
    ],
)
def test_an_external_bot_s_program_is_found_before_the_folder_exists(command, why, tmp_path, capsys):
    out = tmp_path / "out"
    with pytest.raises(UsageError, match=why):
        TournamentConfig((Bot("ext", command=command),), ("tutorial",), runs=1)
    assert main(["tournament", "--bots", f"naive,ext=cmd:{command}", "--levels", "tutorial", "-o", str(out)]) == 2
    assert capsys.readouterr().err.startswith(f"arena tournament: --bots: ext: {why.split(' is ')[0]}")
    assert not out.exists()


def test_a_folder_in_which_no_run_finished_takes_the_fixed_levels(broken, tmp_path):
    out = tmp_path / "out"
    level = broken / "03-yellow-wood.json"
    good = TournamentConfig((Bot("naive"),), (str(broken / "01-first-shot.json"),), runs=1)
    open_results(good, out)  # a tournament that stopped before a run finished: its settings alone
    (out / "records" / "gone").mkdir(parents=True)  # an unfinished run's records
    level.write_text(level.read_text().replace('"birdz"', '"birds"', 1))
    fixed = TournamentConfig((Bot("naive"),), (str(broken),), runs=1, level_minutes=0.1)
    summary = run_tournament(fixed, out)
    assert not (out / "records" / "gone").exists()
    assert summary.runs_played == 1 and [r.level for r in summary.rows] == list(range(1, 8))
    assert json.loads((out / "tournament.json").read_text()) == json.loads(json.dumps(fixed.settings()))
    level.write_text(level.read_text().replace('"stars"', '"stars" ', 1))  # a run has finished now
    with pytest.raises(ValueError, match="packs differ"):
        run_tournament(fixed, out)
