"""The command line: sim shot, render, demo and their errors."""

import json
import subprocess
import sys

import cv2
from PIL import Image

from arena.cli import main
from arena.replay.record import read_record
from arena.sim.birds import World, load_bundled


def test_help_lists_the_subcommands():
    out = subprocess.run([sys.executable, "-m", "arena", "--help"], capture_output=True, text=True, check=True).stdout
    for command in ("demo", "sim", "render"):
        assert command in out


def test_sim_shot_prints_one_json_object(capsys):
    assert main(["sim", "shot", "tutorial/01-first-shot", "--dx", "-400", "--dy", "300", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    for key in (
        "score",
        "outcome",
        "pigs_left",
        "birds_left",
        "destroyed",
        "trajectory",
        "sling",
        "reference_point",
        "sim_seconds",
        "wall_seconds",
    ):
        assert key in report
    cam = World(load_bundled("tutorial", "01-first-shot")).camera
    assert report["sling"] == dict(zip("xywh", cam.sling_box))
    assert report["reference_point"] == list(cam.reference_point)
    assert report["trajectory"][0] == list(cam.reference_point)  # the bird leaves the reference point
    assert report["outcome"] in ("PLAYING", "WON", "LOST") and report["birds_left"] == 2


def test_render_writes_the_first_screenshot(tmp_path, capsys):
    out = tmp_path / "first.png"
    assert main(["render", "tutorial/07-hills", "-o", str(out)]) == 0
    image = cv2.imread(str(out))
    assert image.shape == (480, 840, 3)


def test_a_bad_level_is_reported_with_exit_status_1(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"version": 1, "world": {"width": 21, "height": 12, "ground": 1}, "birds": ["red"]}')
    assert main(["sim", "shot", str(bad), "--dx", "-100", "--dy", "100"]) == 1
    err = capsys.readouterr().err
    assert "bad.json" in err and "sling" in err
    assert main(["render", str(tmp_path / "missing.json"), "-o", str(tmp_path / "x.png")]) == 1


def test_demo_plays_naive_and_angryber2_through_the_socket(tmp_path, capsys):
    assert main(["demo", "--quick", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    lines = [json.loads(line) for line in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert sorted((line["bot"], line["name"]) for line in lines) == [
        (bot, name) for bot in ("angryber2", "naive") for name in ("01-first-shot", "02-blue-ice")
    ]
    for line in lines:  # the printed table has each bot's score of each level
        assert f"{line['score']:,}" in out
    for bot in ("naive", "angryber2"):  # every shot the table counts went through the server
        (record,) = (tmp_path / "records" / bot / "0").glob("*/*.jsonl")
        events = read_record(record).events
        assert sum(e["event"] == "shot" and e["accepted"] for e in events) == sum(
            line["shots"] for line in lines if line["bot"] == bot
        )
    with Image.open(tmp_path / "angryber2.gif") as gif:
        assert gif.size == (420, 240) and gif.n_frames > 1
    assert f"files in {tmp_path}/" in out
    page = record.with_suffix(".html")  # AngryBER2's HTML replay beside its record, its path said last
    assert out.splitlines()[-1] == f"  {page}" and page.stat().st_size > 0
    assert f'href="{page.relative_to(tmp_path)}"' in (tmp_path / "report.html").read_text()


def test_serve_reports_a_missing_pack_and_a_bad_roster(tmp_path, capsys):
    assert main(["serve", "birds", "--levels", str(tmp_path / "nowhere")]) == 1
    assert "no such level, pack or folder" in capsys.readouterr().err
    roster = tmp_path / "teams.txt"
    roster.write_text("28888  # the sample agent\n\nbanana\n")
    assert main(["serve", "birds", "--teams", str(roster), "--port", "0"]) == 1
    assert "teams.txt:3: not a team id: 'banana'" in capsys.readouterr().err


def test_read_teams_skips_comments_and_blank_lines(tmp_path):
    from arena.cli.options import read_teams

    roster = tmp_path / "teams.txt"
    roster.write_text("# roster\n28888\n 42 # another\n\n")
    assert read_teams(str(roster)) == {28888, 42}


def test_serve_pacman_takes_the_round_options(tmp_path, capsys):
    roster = tmp_path / "teams.txt"
    roster.write_text("7\nseven\n")
    assert main(["serve", "pacman", "--teams", str(roster), "--time-limit", "0.5", "--round", "3", "--port", "0"]) == 1
    assert "teams.txt:2: not a team id: 'seven'" in capsys.readouterr().err
