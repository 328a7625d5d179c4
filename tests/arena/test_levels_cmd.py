"""``arena levels``: list, show, validate, verify, generate, export (run through its parser)."""

from __future__ import annotations

import json
import re

import cv2
import pytest

from arena.birds.levels import solution_path
from arena.cli import build_parser
from arena.sim.birds import LEVELS, bundled_levels, bundled_packs, load
from arena.sim.birds.camera import Camera
from arena.sim.birds.generator import rest_problem
from arena.sim.birds.science_birds import load_science_birds

OPEN_PIG = {
    "version": 1,
    "name": "open pig",
    "world": {"width": 21, "height": 12, "ground": 1.0},
    "sling": {"x": 3.0, "y": 1.0},
    "birds": ["red", "red"],
    "stars": [1],
    "pigs": [{"size": "medium", "x": 13.0, "y": 1.35}],
}


def run(*argv: str) -> int:
    args = build_parser().parse_args(["levels", *argv])
    return args.run(args)


def test_the_levels_group_registers_its_subcommands(capsys):
    parser = build_parser()
    with pytest.raises(SystemExit):
        parser.parse_args(["levels", "--help"])
    help_text = capsys.readouterr().out
    for command in ("list", "show", "validate", "verify", "generate", "export"):
        assert command in help_text
    with pytest.raises(SystemExit):
        parser.parse_args(["levels", "generate", "--seed", "1", "--difficulty", "6", "-o", "x"])


def test_list_names_every_bundled_level(capsys):
    assert run("list") == 0
    out = capsys.readouterr().out
    for pack in bundled_packs():
        for path in bundled_levels(pack):
            assert f"{pack}/{path.stem}" in out
    assert "WON" in out


def test_show_prints_a_summary_and_writes_the_screenshot(tmp_path, capsys):
    out = tmp_path / "keep.png"
    assert run("show", "episode-2/12-keep", "-o", str(out)) == 0
    text = capsys.readouterr().out
    level = load(LEVELS / "episode-2" / "12-keep.json")
    assert level.name in text and "stone" in text and "solution: WON" in text and "arena physics" in text
    assert cv2.imread(str(out)).shape == (480, 840, 3)


def test_show_names_the_science_birds_physics_of_an_imported_file(tmp_path, capsys):
    xml = tmp_path / "plain.xml"
    xml.write_text(
        '<Level><Camera x="0" y="-1" minWidth="20" maxWidth="20"/><Birds><Bird type="BirdRed"/></Birds>'
        '<Slingshot x="-7" y="-2.5"/><GameObjects><Pig type="BasicSmall" x="2" y="-3.275"/></GameObjects>'
        "</Level>",
        encoding="ascii",
    )
    assert run("show", str(xml), "-o", str(tmp_path / "plain.png")) == 0
    assert "science-birds physics" in capsys.readouterr().out


def test_validate_passes_the_bundled_packs_and_fails_a_bad_file(tmp_path, capsys):
    assert run("validate", "tutorial", "episode-1", "episode-2") == 0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**OPEN_PIG, "birds": ["purple"]}))
    good = tmp_path / "good.json"
    good.write_text(json.dumps(OPEN_PIG))
    assert run("validate", str(good), str(bad)) == 1
    captured = capsys.readouterr()
    assert f"{bad}: birds[0]: unknown bird 'purple'" in captured.err and f"ok   {good}" in captured.out


def test_validate_rest_catches_a_level_that_does_not_stand(tmp_path, capsys):
    falling = tmp_path / "falling.json"
    falling.write_text(
        json.dumps(
            {**OPEN_PIG, "blocks": [{"shape": "RectSmall", "material": "wood", "x": 9.0, "y": 4.0, "rotation": 0}]}
        )
    )
    assert run("validate", str(falling)) == 0
    assert run("validate", "--rest", str(falling)) == 1
    assert "at rest" in capsys.readouterr().err


# a pig in reach, and one outside the 2014 planner's envelope: (16.5, 3.9) is (660, 324) px,
# x_n = 541/69 = 7.8406, y_n = 65/69 = 0.9420, v^4 - (x_n^2 + 2 y_n v^2) = -14.4742 (v = 1.005 * 2.79)
OUT_OF_REACH = {**OPEN_PIG, "name": "too far", "pigs": [*OPEN_PIG["pigs"], {"size": "small", "x": 16.5, "y": 3.9}]}
REACH_NUMBERS = ("pigs[1] (small) at (16.5, 3.9) = (660, 324) px", "x_n 7.8406, y_n 0.9420", "= -14.4742")


def test_validate_warns_of_a_pig_out_of_reach_in_an_imported_level(tmp_path, capsys):
    json_file = tmp_path / "far.json"
    json_file.write_text(json.dumps(OUT_OF_REACH))
    assert run("export", str(json_file), "-o", str(tmp_path / "far.xml")) == 0
    capsys.readouterr()
    assert run("validate", str(json_file), str(tmp_path / "far.xml")) == 0
    captured = capsys.readouterr()
    for path in (json_file, tmp_path / "far.xml"):
        line = next(t for t in captured.err.splitlines() if t.startswith(f"warn {path} "))
        assert "too far" in line and all(part in line for part in REACH_NUMBERS), line
        assert f"ok   {path}" in captured.out
    assert "FAIL" not in captured.err


def test_validate_fails_a_generated_level_with_a_pig_out_of_reach(tmp_path, capsys):
    generated = tmp_path / "gen-d2-s3.json"
    generated.write_text(json.dumps({**OUT_OF_REACH, "name": "generated 3 (difficulty 2)"}))
    assert run("validate", str(generated)) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"FAIL {generated} (generated 3 (difficulty 2)): ") and all(p in err for p in REACH_NUMBERS)


def test_validate_fails_a_bundled_level_with_a_pig_out_of_reach(tmp_path, monkeypatch, capsys):
    import arena.birds.levels

    pack = tmp_path / "birds" / "pack"
    pack.mkdir(parents=True)
    (pack / "01-far.json").write_text(json.dumps(OUT_OF_REACH))
    (pack / "02-near.json").write_text(json.dumps(OPEN_PIG))
    monkeypatch.setattr(arena.birds.levels, "LEVELS", tmp_path / "birds")  # this folder stands for levels/birds
    assert run("validate", str(pack)) == 1
    captured = capsys.readouterr()
    assert captured.err.startswith(f"FAIL {pack / '01-far.json'} (too far): ")
    assert all(part in captured.err for part in REACH_NUMBERS)
    assert f"ok   {pack / '02-near.json'}" in captured.out and "01-far" not in captured.out


def test_verify_replay_of_the_bundled_solutions(capsys):
    assert run("verify", "--replay", "episode-1", "episode-2") == 0
    captured = capsys.readouterr()
    assert "42/42 recorded solutions replay to a win" in captured.out
    assert "replay:  50%|" in captured.err and "replay: 100%|" in captured.err  # progress on stderr


def test_verify_records_a_solution_calibrates_and_reports_what_it_cannot_win(tmp_path, capsys):
    (tmp_path / "a-open.json").write_text(json.dumps(OPEN_PIG))
    far = {**OPEN_PIG, "pigs": [{"size": "small", "x": 20.3, "y": 1.25}], "birds": ["red"]}
    (tmp_path / "b-far.json").write_text(json.dumps(far))
    assert run("verify", str(tmp_path), "--calibrate", "--workers", "1", "--budget", "300") == 1
    captured = capsys.readouterr()
    assert "1/2 levels won" in captured.out and "cannot win" in captured.err and "b-far" in captured.err
    assert "verify:  50%|" in captured.err and "verify: 100%|" in captured.err  # a line a level in a log
    record = json.loads(solution_path(tmp_path / "a-open.json").read_text())
    assert record["outcome"] == "WON" and record["level"] == "a-open" and len(record["shots"]) == 1
    level = load(tmp_path / "a-open.json")
    assert level.stars[0] == 5000 and level.stars[2] == round(0.9 * record["score"], -3)
    assert not solution_path(tmp_path / "b-far.json").exists()
    assert run("verify", "--replay", str(tmp_path / "a-open.json")) == 0


def test_generate_is_deterministic_and_its_levels_validate_and_replay(tmp_path, capsys):
    assert run("generate", "--seed", "5", "--difficulty", "2", "--count", "2", "-o", str(tmp_path / "a")) == 0
    assert "generate:  50%|" in capsys.readouterr().err
    assert run("generate", "--seed", "6", "--difficulty", "2", "-o", str(tmp_path / "b"), "--workers", "1") == 0
    name = "gen-d2-s6.json"
    assert (tmp_path / "a" / name).read_text() == (tmp_path / "b" / name).read_text()
    assert (tmp_path / "a" / "solutions" / name).read_text() == (tmp_path / "b" / "solutions" / name).read_text()
    assert sorted(p.name for p in (tmp_path / "a").glob("*.json")) == ["gen-d2-s5.json", name]
    capsys.readouterr()
    assert run("validate", "--rest", str(tmp_path / "a")) == 0
    assert run("verify", "--replay", str(tmp_path / "a")) == 0


def test_export_to_science_birds_round_trips_every_bundled_episode_level(tmp_path, capsys):
    assert run("export", "episode-1", "episode-2", "--format", "science-birds", "-o", str(tmp_path)) == 0
    assert "warning" not in capsys.readouterr().err
    for pack in ("episode-1", "episode-2"):
        for path in bundled_levels(pack):
            back = load_science_birds(tmp_path / f"{path.stem}.xml")
            assert back == load(path), path.stem


def test_export_one_level_to_a_file_and_back_to_json(tmp_path, capsys):
    xml = tmp_path / "hills.xml"
    assert run("export", "tutorial/07-hills", "-o", str(xml)) == 0
    text = xml.read_text()
    assert "<Arena" in text and 'hill="0"' in text and "BirdYellow" in text
    assert run("export", str(xml), "--format", "json", "-o", str(tmp_path / "hills.json")) == 0
    assert load(tmp_path / "hills.json") == load(LEVELS / "tutorial" / "07-hills.json")


def test_export_warns_when_the_round_trip_is_not_exact(tmp_path, capsys):
    # tutorial 02 has x = 17.200000000000003: it comes back rounded to 1e-6
    assert run("export", "tutorial/02-blue-ice", "-o", str(tmp_path / "ice.xml")) == 0
    assert "multiples of 1e-6" in capsys.readouterr().err
    back = load_science_birds(tmp_path / "ice.xml")
    assert back.blocks[7].x == 17.2


def test_validate_reads_science_birds_files_and_names_bad_extension_elements(tmp_path, capsys):
    assert run("export", "tutorial/07-hills", "-o", str(tmp_path / "good.xml")) == 0
    text = (tmp_path / "good.xml").read_text()
    stars = re.search(r'stars="[0-9 ]+"', text).group(0)
    (tmp_path / "stars.xml").write_text(text.replace(stars, 'stars="many"'))
    (tmp_path / "hill.xml").write_text(text.replace('points="-2.5,-3.5 ', 'points="-2.5;-3.5 '))
    assert run("validate", str(tmp_path / "good.xml")) == 0
    assert run("validate", str(tmp_path / "stars.xml"), str(tmp_path / "hill.xml")) == 1
    err = capsys.readouterr().err
    assert "stars.xml: Arena.stars: expected whole numbers" in err
    assert "hill.xml: Arena/Hill[0].points" in err


def test_verify_keeps_a_better_recorded_solution(tmp_path, capsys):
    level = tmp_path / "open.json"
    level.write_text(json.dumps(OPEN_PIG))
    assert run("verify", str(level), "--workers", "1") == 0
    best = json.loads(solution_path(level).read_text())
    # a weaker search (one coarse pass) must not overwrite the better recorded solution
    assert run("verify", str(level), "--workers", "1", "--budget", "5", "--beams", "1") == 0
    assert json.loads(solution_path(level).read_text())["score"] == best["score"]


def test_validate_strict_refuses_a_start_overlap_that_a_plain_validate_settles(tmp_path, capsys):
    # a real-pack shape: a pig 0.025 units into the block it stands on (RectSmall top at -3.28;
    # Science Birds' BasicSmall, which an imported level plays with, is 0.45 high)
    xml = tmp_path / "overlap.xml"
    xml.write_text(
        '<Level><Camera x="0" y="-1" minWidth="20" maxWidth="20"/><Birds><Bird type="BirdRed"/></Birds>'
        '<Slingshot x="-7" y="-2.5"/><GameObjects>'
        '<Block type="RectSmall" material="wood" x="2" y="-3.39" rotation="0"/>'
        '<Pig type="BasicSmall" x="2" y="-3.08"/></GameObjects></Level>',
        encoding="ascii",
    )
    assert run("validate", str(xml)) == 0
    assert run("validate", "--strict", str(xml)) == 1
    err = capsys.readouterr().err
    assert f"{xml}: GameObjects/Pig[0]: overlaps GameObjects/Block[0] by 0.025" in err


def test_our_packs_and_their_science_birds_exports_are_strict_clean(tmp_path, capsys):
    assert run("export", "tutorial", "-o", str(tmp_path)) == 0
    assert run("validate", "--strict", "tutorial", "episode-1", "episode-2", str(tmp_path)) == 0


def test_an_export_without_our_extension_loads_as_science_birds_would_and_stands(tmp_path, capsys):
    # Science Birds ignores what follows </GameObjects>; without the Arena element the
    # file is a plain SB level: it settles on import and must stay where our level has it.
    assert run("export", "episode-1/08-pyramid-scheme", "-o", str(tmp_path / "pyramid.xml")) == 0
    text = (tmp_path / "pyramid.xml").read_text()
    assert "<Arena" in text
    plain = tmp_path / "plain.xml"
    plain.write_text(re.sub(r"<Arena\b[^>]*/>|<Arena\b.*?</Arena>", "", text, flags=re.S), encoding="utf-8")
    assert "<Arena" not in plain.read_text()
    ours, settled = load(LEVELS / "episode-1" / "08-pyramid-scheme.json"), load_science_birds(plain)
    assert settled.blocks != ours.blocks  # it did settle (by the solver's slop) ...
    ppu = Camera.of(ours).ppu
    for a, b in zip(ours.blocks + ours.pigs, settled.blocks + settled.pigs):
        assert abs(a.x - b.x) * ppu < 2 and abs(a.y - b.y) * ppu < 2, (a, b)  # ... by under 2 px
    assert rest_problem(settled, seconds=10, tolerance_px=2) is None
