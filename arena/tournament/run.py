"""Playing a tournament over level packs (the thesis' evaluation, Sec. 7.4, Tables 7.2-7.3).

A *run* is one bot playing one whole pack, its levels in order, through the AIBIRDS socket
against a server started for that run alone (a free port), recorded under
``DIR/records/<bot>/<run>/<pack>/``. Our bots (naive, angryber1, angryber2) are made
afresh for each run, AngryBER from its shipped model, and learn online from level to
level as the thesis' agents do; an external bot (``cmd:...``) is a program started for
the run and pointed at its server.

**Time.** A level's budget is ``level_minutes`` (the AIBIRDS 3 minutes) of *simulated*
play: the world time of the level's shots, from each release until the world has
settled, as the server simulates it (each shot's ``sim_seconds`` in the record; about
6 s a shot on our packs, so 3 minutes are some 30 shots). Loads, restarts, screenshots
and the bot's thinking cost no simulated time, so a run's results depend on its seed,
never on the machine's speed, the worker count or the order runs are done in. In the
``per-level`` format our bots restart a lost level until it is won or its time is spent,
then go on to the next level; in the ``competition`` format they play one round of the
pack's time, picking each next level by ``bots.selection.LevelSelection``. An external bot
manages its own time in either format, as in the competition: it gets the round's time
(levels x ``level_minutes``, or ``round_minutes``), announced by configure and counted by
its server in simulated seconds of shots (once spent, every request is answered 0xFF, the
AIBIRDS "time is up"). It is stopped only then, when it disconnects (its program ends), or
after the same time by the wall clock (for a bot that thinks in real time).

**Results.** ``DIR/results.jsonl`` gets one line per level played (bot, pack, run, level,
its name, score, won, shots, simulated and wall seconds; in a competition one per level of
the pack, played or not, with its ``visits``) written when the run completes,
the run's lines in one append, each line saying how many lines its run has
(``run_lines``); the settings are kept in ``DIR/tournament.json``. Re-running the same
command skips the complete runs; the lines of a run cut short by a kill are dropped and
the run is played again from scratch. A DIR made with other settings is refused.
"""

from __future__ import annotations

import fcntl
import os
import shlex
import shutil
import signal
import subprocess
import tempfile
import time
from collections.abc import Callable
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from arena.agents import make_agent
from arena.bots.play import play
from arena.jobs import run_jobs
from arena.local import birds_server
from arena.replay.page import DecisionLog
from arena.replay.record import read_record
from arena.tournament.config import Run, TournamentConfig, pack_label, plan
from arena.tournament.page import write_report_page
from arena.tournament.report import Summary, summarise, write_summary
from arena.tournament.results import append_run, finished_lines, open_results

TEAM = 28888  # the sample agent's team id
AIBIRDS_PORT = 2004  # where a 2014 agent always dials: an external command without {port} gets it
POLL = 0.2  # s between looks at an external bot and its round's time
MIN_SHOT_SECONDS = 2.0  # every shot on our packs takes longer to settle: bounds our bots' restarts


@dataclass
class Visit:
    """A stay of the bot on one level, read from a record: from its load until another
    level's; the best winning score (0: never won)."""

    level: int
    start: float
    end: float
    score: int = 0
    won: bool = False
    shots: int = 0
    sim_seconds: float = 0.0


def record_visits(path: Path) -> list[Visit]:
    """The visits of one server record (``arena.replay.record``); a record that ends mid-game
    (a server stopped while the bot played, or one still being written) counts what it has."""
    visits: list[Visit] = []
    for e in read_record(path, "birds").events:
        if visits:
            visits[-1].end = e["t"]
        if e["event"] == "load_level" and (not visits or e["level"] != visits[-1].level):
            visits.append(Visit(e["level"], e["t"], e["t"]))
        elif e["event"] == "shot" and e.get("accepted") and visits:
            v = visits[-1]
            v.shots += 1
            v.sim_seconds += e["sim_seconds"]
            if e["outcome"] == "WON":
                v.won, v.score = True, max(v.score, e["score"])
    return visits


def folder_visits(folder: Path) -> list[Visit]:
    """The visits of every record in ``folder``, connection by connection."""
    return [v for path in sorted(folder.glob("*.jsonl")) for v in record_visits(path)]


def play_run(run: Run) -> list[dict]:
    """Play one run from scratch (its old records removed); its result lines, one per level played."""
    folder = Path(run.record_dir)
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    paths = [Path(p) for p in run.levels]
    if run.bot.command is None:
        _play_ours(run, paths, folder)
    elif run.bot.fixed_port:
        with _port_lock(AIBIRDS_PORT):
            _play_external(run, paths, folder, AIBIRDS_PORT)
    else:
        _play_external(run, paths, folder, 0)
    return result_lines(run, folder_visits(folder))


def _play_ours(run: Run, paths: list[Path], folder: Path) -> None:
    """Our bot, in this process, against a server of its own: one round of the pack's time
    (competition), or each level with its own time, a lost level restarted within it."""
    serve: dict[str, Any] = {"play_seconds": run.round_seconds} if run.competition else {}
    pace: dict[str, Any] = (
        {"round_seconds": run.round_seconds}
        if run.competition
        else {"retries": int(run.level_seconds // MIN_SHOT_SECONDS), "level_seconds": run.level_seconds}
    )
    # our client sends no mode byte: its server need not wait 20 ms for one (docs/protocol.md, section 2)
    with birds_server(paths, run.seed, folder, shot_noise=run.shot_noise, mode_byte_wait=0.0, **serve) as server:
        agent = DecisionLog(make_agent(run.bot.agent or run.bot.name, run.seed))
        play(agent, *server.server_address[:2], team=TEAM, log=None, clock=lambda: server.sim_seconds, **pace)
    for record in folder.glob("*.jsonl"):  # the one connection's: what the agent aimed at, for its HTML replay
        agent.write(record)


def result_lines(run: Run, visits: list[Visit]) -> list[dict]:
    """A line per level visited, in level order (in a competition, per level of the pack, with
    its ``visits``); a level visited more than once counts its best score and all its shots and
    time, as a competition does."""
    levels: dict[int, dict] = {}

    def line_of(level: int) -> dict:
        return levels.setdefault(
            level,
            {
                "bot": run.bot.name,
                "pack": run.pack,
                "run": run.run,
                "level": level,
                "name": Path(run.levels[level - 1]).stem,
                "score": 0,
                "won": False,
                "shots": 0,
                "sim_seconds": 0.0,
                "wall_seconds": 0.0,
                **({"visits": 0} if run.competition else {}),
            },
        )

    for level in range(1, len(run.levels) + 1) if run.competition else ():
        line_of(level)
    for v in visits:
        line = line_of(v.level)
        line["score"] = max(line["score"], v.score)
        line["won"] = line["won"] or v.won
        line["shots"] += v.shots
        line["sim_seconds"] = round(line["sim_seconds"] + v.sim_seconds, 4)
        line["wall_seconds"] = round(line["wall_seconds"] + v.end - v.start, 4)
        if run.competition:
            line["visits"] += 1
    lines = [levels[k] for k in sorted(levels)]
    for line in lines:
        line["run_lines"] = len(lines)
    return lines


def _play_external(run: Run, paths: list[Path], folder: Path, port: int) -> None:
    """Start the bot's program against a server of its own for the round; stop it when the round's
    simulated time is spent or as much wall time has passed, unless it has ended (disconnected) before."""
    budget = run.round_seconds
    with ExitStack() as stack:
        try:
            server = stack.enter_context(birds_server(paths, run.seed, folder, port, run.shot_noise, budget))
        except OSError as e:
            raise OSError(f"{run.bot.name}: cannot serve on port {port}: {e}") from e
        host, bound = server.server_address[:2]
        fields = {"host": host, "port": bound, "team": TEAM}
        argv = [word.format(**fields) for word in shlex.split(run.bot.command)]
        env = {**os.environ, "ARENA_HOST": host, "ARENA_PORT": str(bound), "ARENA_TEAM": str(TEAM)}
        log = stack.enter_context(open(folder / "agent.log", "wb"))
        try:
            proc = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        except OSError as e:
            raise OSError(f"{run.bot.name}: cannot start {argv[0]!r}: {e}") from e
        deadline = time.monotonic() + budget
        try:
            while proc.poll() is None and time.monotonic() < deadline and not server.play_time_spent:
                time.sleep(POLL)
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


class _port_lock:
    """One run at a time on a fixed port on this machine (a file lock in the temp folder)."""

    def __init__(self, port: int):
        self.path = Path(tempfile.gettempdir()) / f"arena-tournament-port-{port}.lock"

    def __enter__(self) -> None:
        self.file = open(self.path, "w")
        fcntl.flock(self.file, fcntl.LOCK_EX)

    def __exit__(self, *exc) -> None:
        fcntl.flock(self.file, fcntl.LOCK_UN)
        self.file.close()


Progress = Callable[[int, int], None]  # (runs done, runs in all)


@dataclass
class Played:
    """What :func:`play_tournament` did: every result line, and how many runs it played now."""

    lines: list[dict] = field(default_factory=list)
    played: int = 0
    skipped: int = 0


def play_tournament(config: TournamentConfig, out_dir: Path, progress: Progress | None = None) -> Played:
    """Play every run not yet complete in ``out_dir``, appending each run's lines as it ends."""
    out = Played(open_results(config, out_dir))
    done = {(line["bot"], line["pack"], line["run"]) for line in out.lines}
    runs = plan(config, out_dir)
    todo = [r for r in runs if r.key not in done]
    out.skipped = len(runs) - len(todo)
    tell = progress or (lambda k, n: None)
    tell(out.skipped, len(runs))
    for lines in run_jobs(todo, play_run, config.workers, config.backend, config.ray_address):
        append_run(out_dir, lines)
        out.lines += lines
        out.played += 1
        tell(out.skipped + out.played, len(runs))
    return out


def run_tournament(
    config: TournamentConfig, out_dir: str | Path, progress: Progress | None = None, chart: str = ".png"
) -> Summary:
    """Play (or resume) the tournament in ``out_dir`` and write its summary there (the charts as
    ``chart``: .png, .svg or .pdf), e.g.
    ``run_tournament(TournamentConfig((Bot("naive"),), ("tutorial",), runs=1), "out")``.
    Interrupted (KeyboardInterrupt: Ctrl-C, or SIGTERM through the command line), it writes
    the summary of the runs finished so far, its tables without the charts, and re-raises."""
    out_dir = Path(out_dir)
    levels = {pack_label(pack): config.levels(pack) for pack in config.packs}
    bots = [b.name for b in config.bots]
    try:
        played = play_tournament(config, out_dir, progress)
    except KeyboardInterrupt:  # the finished runs as they are on disk (the signal may come between append and count)
        finished = finished_lines(out_dir)
        if finished:
            write_summary(summarise(finished, bots, levels, config.competition), finished, levels, out_dir, charts=None)
        raise
    summary = summarise(played.lines, bots, levels, config.competition)
    summary.runs_played, summary.runs_skipped = played.played, played.skipped
    write_summary(summary, played.lines, levels, out_dir, chart)
    summary.files.append(write_report_page(summary, played.lines, out_dir))
    return summary
