"""The command line's contract: every command registered one way, help in plain text with
every option's help line and default, one line on stderr for our errors (exit 1, 2 for a
usage error); Ctrl-C and SIGTERM are tests/arena/test_interrupts.py's."""

import argparse

import pytest

from arena.cli import COMMANDS, build_parser, main


def parsers(parser=None, path=("arena",)):
    """Every (sub)command's parser, with its command path."""
    parser = parser or build_parser()
    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from parsers(sub, (*path, name))


ALL = list(parsers())


def test_every_command_module_registers_the_same_way():
    for module in COMMANDS:
        assert callable(module.add_parser), module.__name__
    leaves = [(path, p) for path, p in ALL if not any(isinstance(a, argparse._SubParsersAction) for a in p._actions)]
    assert {" ".join(path[1:]) for path, _ in leaves} == {  # every command of the README and docs/
        "demo",
        "play",
        "tournament",
        "replay",
        "check-agent",
        "serve birds",
        "serve pacman",
        "sim shot",
        "render",
        "vision",
        "angryber basis",
        "angryber explain",
        "rl experiment",
        "eval rl-pacman",
        "figure rl-pacman",
        *(f"levels {c}" for c in ("list", "show", "validate", "verify", "generate", "export")),
        *(f"pacman {c}" for c in ("play", "render", "validate", "convert")),
        *(f"train {a}" for a in ("angryber1", "angryber2", "rl-pacman", "rl-pacman-ensemble")),
    }
    for path, p in leaves:
        assert callable(p.get_default("run")), f"{' '.join(path)} sets no run"


@pytest.mark.parametrize("path, parser", ALL, ids=lambda x: " ".join(x) if isinstance(x, tuple) else "")
def test_help_is_plain_text_and_every_option_says_what_it_is(path, parser):
    text = parser.format_help()
    for markup in ("``", ":func:", ":mod:", ":class:", ":meth:"):
        assert markup not in text, f"{' '.join(path)} --help shows {markup}"
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
            continue
        assert action.help, f"{' '.join(path)}: {action.dest} has no help line"
        shown = not (action.default is None or action.default is False or action.default in ([], ()))
        if shown and action.option_strings:
            assert "default" in parser._get_formatter()._expand_help(action), (
                f"{' '.join(path)}: {action.option_strings[0]} does not show its default"
            )


def test_a_zero_default_is_shown_too():
    help_text = build_parser()._subparsers._group_actions[0].choices["play"].format_help()
    assert "the agent's random seed (default: 0)" in " ".join(help_text.split())


def test_our_errors_are_one_line_with_exit_1_and_usage_errors_exit_2(tmp_path, capsys):
    assert main(["render", str(tmp_path / "missing.json"), "-o", str(tmp_path / "x.png")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("arena render: ") and "missing.json" in err
    assert (
        main(["tournament", "--bots", "naive", "--levels", "tutorial", "--ray-address", "a:1", "-o", str(tmp_path)])
        == 2
    )
    assert capsys.readouterr().err == "arena tournament: --ray-address needs --backend ray\n"
    with pytest.raises(SystemExit) as stop:  # argparse's own usage errors: exit 2 as well
        main(["play"])
    assert stop.value.code == 2


def test_charts_in_svg_on_request(tmp_path, capsys):
    out = tmp_path / "t"
    assert (
        main(
            ["tournament", "--bots", "naive", "--levels", "tutorial:1", "--runs", "1", "--chart", "svg", "-o", str(out)]
        )
        == 0
    )
    assert (out / "plots" / "wins.svg").read_text().lstrip().startswith("<?xml")
