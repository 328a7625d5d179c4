"""One registry for every agent, a user's agent named by its file or module, and
check-agent's report of every breach of the contract (docs/your-bot.md)."""

import textwrap
from pathlib import Path

import pytest

from arena.agents import AGENTS, load_class, make_agent, resolve
from arena.bots.naive import NaiveAgent
from arena.check_agent import check_agent
from arena.cli import main
from arena.errors import UsageError
from arena.tournament import Bot, TournamentConfig, parse_bots, run_tournament

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "my_bot.py"

BAD = """
import time
from arena.bots.agent import Decision

class Bad:
    name = "bad"
    def level_started(self, level):
        self.level = level
    def act(self, observation):
        if self.level == 1:
            return (1, 2, 3, 4, 5, 6)                      # a tuple, not a Decision
        if self.level == 2:
            raise RuntimeError("boom")                     # an exception
        if self.level == 3 and observation.shots == 0:
            time.sleep(0.3)                                # too slow for --decision-seconds 0.2
        return Decision((900, 300, -50, 50, 0, 0))         # pressed outside the screenshot
    def observe(self, outcome):
        raise KeyError("no")
"""


def write(tmp_path, text, name="bot.py"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def test_ours_by_name_and_every_game_in_one_registry():
    assert {"naive", "angryber1", "angryber2"} <= set(AGENTS)
    assert isinstance(make_agent("naive", seed=3), NaiveAgent)
    assert all(spec.game in ("birds", "pacman") for spec in AGENTS.values())


def test_a_file_a_file_with_its_class_and_a_module_with_its_class(tmp_path, monkeypatch):
    assert resolve(str(EXAMPLE)).name == "nearest-pig"
    two = write(
        tmp_path,
        """
        class One:
            name = "one"
            def level_started(self, level): pass
            def act(self, observation): return None
            def observe(self, outcome): pass
        class Two(One):
            name = "two"
            def __init__(self, seed=0): self.seed = seed
        """,
        "two.py",
    )
    with pytest.raises(UsageError, match="exactly one agent class.*One, Two"):
        load_class(str(two))
    agent = make_agent(f"{two}:Two", seed=7)
    assert agent.name == "two" and agent.seed == 7  # made with seed= when it takes one
    monkeypatch.syspath_prepend(str(tmp_path))
    assert make_agent("two:One").name == "one"


@pytest.mark.parametrize(
    "ref, why",
    [
        ("nobody", "unknown agent 'nobody'"),
        ("missing.py", "missing.py does not exist"),
        ("no_such_module_here:Bot", "cannot import 'no_such_module_here'"),
        (f"{EXAMPLE}:Nope", "has no class 'Nope'"),
    ],
)
def test_a_bad_agent_name_says_what(ref, why):
    with pytest.raises(UsageError, match=why):
        resolve(ref)


def test_a_file_that_fails_to_import_says_so(tmp_path):
    broken = write(tmp_path, "import no_such_module\n")
    with pytest.raises(UsageError, match=r"importing it failed: ModuleNotFoundError"):
        resolve(str(broken))


def test_the_example_bot_passes_the_check_and_wins_the_tutorial():
    report = check_agent(str(EXAMPLE))
    assert report.ok, report.text()
    assert len(report.results) == 3 and report.decisions >= 3
    assert "ok: no breach of the agent contract" in report.text()


def test_every_breach_is_reported_with_where_it_happened(tmp_path):
    report = check_agent(str(write(tmp_path, BAD)), levels="tutorial:1-3", decision_seconds=0.2)
    rules = {b.rule for b in report.breaches}
    assert "act must return a Decision or None, not tuple" in rules
    assert "act raised RuntimeError: boom" in rules
    assert any(r.startswith("act took 0.") and "more than the 0.2 s" in r for r in rules)
    assert "the press point (900, 300) is outside the 840 x 480 screenshot" in rules
    assert not any("observe raised" in r for r in rules)  # no shot was ever sent, so nothing to observe
    wheres = {b.where for b in report.breaches}
    assert {"level 1 shot 1", "level 2 shot 1", "level 3 shot 1"} <= wheres


def test_an_agent_without_the_contract_is_named_missing(tmp_path):
    report = check_agent(str(write(tmp_path, "class Half:\n    def act(self, o): return None\n")) + ":Half")
    assert [b.rule for b in report.breaches] == ["the agent lacks observe, level_started, name (a str)"]


def test_check_agent_exit_status(tmp_path, capsys):
    assert main(["check-agent", str(EXAMPLE), "--levels", "tutorial:1"]) == 0
    assert main(["check-agent", str(write(tmp_path, BAD)), "--levels", "tutorial:1"]) == 1
    assert "breach(es) of the agent contract" in capsys.readouterr().out


def test_a_users_file_plays_a_tournament_beside_ours(tmp_path):
    bots = parse_bots(f"naive,mine={EXAMPLE}")
    assert bots == [Bot("naive"), Bot("mine", agent=str(EXAMPLE))]
    summary = run_tournament(TournamentConfig(tuple(bots), ("tutorial:1-2",), runs=1, workers=2), tmp_path / "out")
    assert {s.bot for s in summary.ranking} == {"naive", "mine"}
    assert (tmp_path / "out" / "records" / "mine" / "0").is_dir()


def test_arena_play_takes_a_users_file(capsys):
    from arena.local import local_birds_server
    from arena.sim.birds import bundled_levels

    with local_birds_server(bundled_levels("tutorial")[:1]) as (host, port):
        assert main(["play", str(EXAMPLE), "--host", host, "--port", str(port)]) == 0
    out = capsys.readouterr().out
    assert "level 1" in out and "WON" in out  # the nearest pig falls to the first shot of the tutorial
