"""arena pacman render / play / validate and arena serve pacman, through the command line's parser."""

import json

from arena.cli import build_parser


def run(argv):
    args = build_parser().parse_args(argv)
    return args, args.run(args)


def test_validate(capsys, tmp_path):
    _, code = run(["pacman", "validate", "pink", "4"])
    out = capsys.readouterr().out
    assert code == 0 and "220 pills + 4 power pills" in out and "234 pills" in out
    bad = tmp_path / "bad.txt"
    bad.write_text("#####\n#P...\n#####\n")
    _, code = run(["pacman", "validate", str(bad)])
    assert code == 1 and "the border is open" in capsys.readouterr().err


def test_render(tmp_path):
    _, code = run(["pacman", "render", "orange", "-o", str(tmp_path / "o.png")])
    assert code == 0 and (tmp_path / "o.png").read_bytes()[:4] == b"\x89PNG"


def test_play_json(capsys):
    _, code = run(["pacman", "play", "--policy", "random", "-n", "3", "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert code == 0 and summary["episodes"] == 3 and summary["score_mean"] > 0


def test_serve_parser():
    args = build_parser().parse_args(["serve", "pacman", "--port", "0", "--realtime", "--record", "r"])
    assert (args.port, args.realtime, args.record, args.rules) == (0, True, "r", "thesis")
