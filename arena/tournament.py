"""Tournaments over level packs (issue 13; the thesis' evaluation, Sec. 7.4, Tables 7.2-7.3).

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
never on the machine's speed, the worker count or the order runs are done in. Our bots
restart a lost level until it is won or its time is spent, then go on to the next level.
An external bot manages its own time, as in the competition: it gets the pack's total
(levels x ``level_minutes``) as the round's time, counted by its server in simulated
seconds of shots (once spent, every request is answered 0xFF, the AIBIRDS "time is up");
it is stopped then, once it has left every level at least once, or after the same total
of wall-clock time.

**Seeds.** A run's seed is drawn from (``seed``, bot name, pack, run number) by numpy's
SeedSequence; the bot and the server (its shot noise) are seeded with it.

**Results.** ``DIR/results.jsonl`` gets one line per level played (bot, pack, run, level,
its name, score, won, shots, simulated and wall seconds) written when the run completes,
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
import zlib
from collections.abc import Callable
from contextlib import ExitStack
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import asdict, dataclass, field
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from arena.files import level_paths
from arena.local import birds_server
from arena.play_cmd import AGENTS, parse_levels
from arena.replay import read_record
from arena.tournament_results import append_run, open_results
from arena.tournament_report import Summary, summarise, write_summary

TEAM = 28888  # the sample agent's team id
LEVEL_MINUTES = 3.0  # the AIBIRDS budget a level
AIBIRDS_PORT = 2004  # where a 2014 agent always dials: an external command without {port} gets it
POLL = 0.2  # s between looks at an external bot's progress
MIN_SHOT_SECONDS = 2.0  # every shot on our packs takes longer to settle: bounds our bots' restarts


@dataclass(frozen=True)
class Bot:
    """A tournament entrant: one of ours by ``name``, or an external ``command`` line (which
    may use ``{host}``, ``{port}`` and ``{team}``) shown as ``name``."""

    name: str
    command: str | None = None

    @property
    def fixed_port(self) -> bool:
        """Whether the external program cannot be told the port: it gets 2004."""
        return self.command is not None and "{port}" not in self.command


def parse_bots(text: str) -> list[Bot]:
    """Bots from ``naive,angryber2,cmd:CMD,label=cmd:CMD``. A command runs to the next comma
    that starts another bot, so a command may itself hold commas.

    >>> [(b.name, b.command) for b in parse_bots("naive,ext=cmd:java -cp a,b X {host}")]
    [('naive', None), ('ext', 'java -cp a,b X {host}')]
    """
    bots: list[Bot] = []
    for part in text.split(","):
        label, sep, command = part.partition("cmd:")
        if sep and (label == "" or (label.endswith("=") and label[:-1].strip())):
            name = label[:-1].strip() if label else (shlex.split(command) or [""])[0].rsplit("/", 1)[-1]
            if not command.strip():
                raise ValueError(f"--bots: {part!r}: the command is empty")
            bots.append(Bot(name, command.strip()))
        elif part.strip() in AGENTS:
            bots.append(Bot(part.strip()))
        elif bots and bots[-1].command is not None:
            bots[-1] = Bot(bots[-1].name, f"{bots[-1].command},{part}")
        else:
            raise ValueError(f"--bots: unknown bot {part.strip()!r} (ours: {', '.join(sorted(AGENTS))}; "
                             "or cmd:COMMAND, or LABEL=cmd:COMMAND)")
    names = [b.name for b in bots]
    if not bots:
        raise ValueError("--bots: no bot named")
    if len(set(names)) < len(names):
        raise ValueError(f"--bots: two bots are called {sorted({n for n in names if names.count(n) > 1})}: "
                         "give external ones a label, LABEL=cmd:COMMAND")
    return bots


@dataclass(frozen=True)
class TournamentConfig:
    """What a tournament plays (:meth:`settings`) and how (``workers``, ``backend``)."""

    bots: tuple[Bot, ...]
    packs: tuple[str, ...]
    runs: int = 30
    seed: int = 0
    level_minutes: float = LEVEL_MINUTES
    shot_noise: float = 0.0
    workers: int = 1
    backend: str = "local"
    ray_address: str | None = None

    def __post_init__(self) -> None:
        if self.runs < 1 or self.workers < 1 or self.level_minutes <= 0:
            raise ValueError(f"runs ({self.runs}) and workers ({self.workers}) must be >= 1 and the time a "
                             f"level ({self.level_minutes} min) > 0")
        if self.backend not in ("local", "ray"):
            raise ValueError(f"--backend: {self.backend!r} is not local or ray")
        if not self.packs:
            raise ValueError("--levels: no pack named")
        for pack in self.packs:
            pack_levels(pack)  # an unknown pack is an error now, not in a worker
        labels = [pack_label(pack) for pack in self.packs]
        if len(set(labels)) < len(labels):
            raise ValueError(f"--levels: two packs are called alike ({', '.join(self.packs)})")

    def levels(self, pack: str) -> list[Path]:
        return pack_levels(pack)

    def settings(self) -> dict:
        """Everything the results depend on, as stored in ``tournament.json``: bots, packs
        (with each level file's CRC, so an edited level is noticed), runs, seed, time, noise."""
        return {"bots": [asdict(b) for b in self.bots], "runs": self.runs, "seed": self.seed,
                "level_minutes": self.level_minutes, "shot_noise": self.shot_noise,
                "packs": {pack: {p.name: zlib.crc32(p.read_bytes()) for p in self.levels(pack)}
                          for pack in self.packs}}


@dataclass(frozen=True)
class Run:
    """One unit of work: ``bot`` plays ``pack`` (its ``levels``) as run number ``run``."""

    bot: Bot
    pack: str
    run: int
    levels: tuple[str, ...]
    seed: int
    level_seconds: float
    shot_noise: float
    record_dir: str

    @property
    def key(self) -> tuple[str, str, int]:
        return self.bot.name, self.pack, self.run


def run_seed(seed: int, bot: str, pack: str, run: int) -> int:
    """The run's seed from the tournament's, the bot's name, the pack and the run number."""
    words = [seed, zlib.crc32(bot.encode()), zlib.crc32(pack.encode()), run]
    return int(np.random.SeedSequence(words).generate_state(1)[0])


def pack_levels(pack: str) -> list[Path]:
    """The level files of ``pack``: a bundled pack, a folder or a level file, optionally
    followed by the levels to play, ``episode-1:1-5`` or ``episode-1:7``."""
    ref, sep, which = pack.rpartition(":")
    if not (sep and ref and which[:1].isdigit()):
        return level_paths([pack])
    paths = level_paths([ref])
    numbers = parse_levels(which)
    if max(numbers) > len(paths):
        raise ValueError(f"--levels {pack}: {ref} has {len(paths)} levels")
    return [paths[n - 1] for n in numbers]


def pack_label(pack: str) -> str:
    """A pack's name in results and folder names: a bundled name, a folder's last part, a file's stem."""
    path = Path(pack)
    return (path.stem if path.is_file() else path.name) or pack


def plan(config: TournamentConfig, out_dir: Path) -> list[Run]:
    """Every run, run number by run number, so a partial tournament covers every bot."""
    out = []
    for run in range(config.runs):
        for pack in config.packs:
            levels = tuple(str(p) for p in config.levels(pack))
            for bot in config.bots:
                label = pack_label(pack)
                out.append(Run(bot, label, run, levels, run_seed(config.seed, bot.name, label, run),
                               config.level_minutes * 60, config.shot_noise,
                               str(out_dir / "records" / _safe(bot.name) / str(run) / _safe(label))))
    return out


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


# -- playing a run -----------------------------------------------------------------


@dataclass
class Visit:
    """A stay of the bot on one level, read from a record: from its load until another
    level's (``finished``: the bot moved on); the best winning score (0: never won)."""

    level: int
    start: float
    end: float
    score: int = 0
    won: bool = False
    shots: int = 0
    sim_seconds: float = 0.0
    finished: bool = False


def record_visits(path: Path) -> list[Visit]:
    """The visits of one server record (a torn last line is ignored)."""
    visits: list[Visit] = []
    for e in read_record(path):
        if visits:
            visits[-1].end = e["t"]
        if e["event"] == "load_level" and (not visits or e["level"] != visits[-1].level):
            if visits:
                visits[-1].finished = True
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
        from arena.bots.play import play

        with birds_server(paths, run.seed, folder, shot_noise=run.shot_noise) as server:
            agent = AGENTS[run.bot.name](run.seed, None)
            play(agent, *server.server_address[:2], team=TEAM, retries=int(run.level_seconds // MIN_SHOT_SECONDS),
                 log=None, clock=lambda: server.sim_seconds, level_seconds=run.level_seconds)
    elif run.bot.fixed_port:
        with _port_lock(AIBIRDS_PORT):
            _play_external(run, paths, folder, AIBIRDS_PORT)
    else:
        _play_external(run, paths, folder, 0)
    return result_lines(run, folder_visits(folder))


def result_lines(run: Run, visits: list[Visit]) -> list[dict]:
    """A line per level visited, in level order; a level visited more than once (an external
    bot may come back) counts its best score and all its shots and time, as a competition does."""
    levels: dict[int, dict] = {}
    for v in visits:
        line = levels.setdefault(v.level, {
            "bot": run.bot.name, "pack": run.pack, "run": run.run, "level": v.level,
            "name": Path(run.levels[v.level - 1]).stem, "score": 0, "won": False, "shots": 0,
            "sim_seconds": 0.0, "wall_seconds": 0.0})
        line["score"] = max(line["score"], v.score)
        line["won"] = line["won"] or v.won
        line["shots"] += v.shots
        line["sim_seconds"] = round(line["sim_seconds"] + v.sim_seconds, 4)
        line["wall_seconds"] = round(line["wall_seconds"] + v.end - v.start, 4)
    lines = [levels[k] for k in sorted(levels)]
    for line in lines:
        line["run_lines"] = len(lines)
    return lines


def _play_external(run: Run, paths: list[Path], folder: Path, port: int) -> None:
    """Start the bot's program against a server of its own; stop it when its time is spent or it
    has left every level (or after that much wall time)."""
    budget = run.level_seconds * len(paths)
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
                if len({v.level for v in folder_visits(folder) if v.finished}) == len(paths):
                    break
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


# -- backends -------------------------------------------------------------------------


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
    for lines in _backend(config)(todo):
        append_run(out_dir, lines)
        out.lines += lines
        out.played += 1
        tell(out.skipped + out.played, len(runs))
    return out


def _backend(config: TournamentConfig):
    if config.backend == "ray":
        from arena.tournament_ray import ray_runs

        return lambda todo: ray_runs(todo, config.workers, config.ray_address)
    return lambda todo: local_runs(todo, config.workers)


def local_runs(todo: list, workers: int, work: Callable = play_run):
    """``work(run)`` of each run as it completes (``play_run`` by default): in this process for
    one worker, else in ``workers`` forked processes (forked, not spawned: a worker starts at
    once, with nothing to import, and a caller's script needs no ``if __name__ == "__main__"``
    guard). ``arena rl experiment`` runs its units through the same pool."""
    if workers == 1 or len(todo) <= 1:
        for run in todo:
            yield work(run)
        return
    with ProcessPoolExecutor(workers, mp_context=get_context("fork")) as pool:
        pending = {pool.submit(work, run) for run in todo}
        while pending:
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                yield future.result()


def run_tournament(config: TournamentConfig, out_dir: str | Path, progress: Progress | None = None) -> Summary:
    """Play (or resume) the tournament in ``out_dir`` and write its summary there.

    >>> config = TournamentConfig((Bot("naive"),), ("tutorial",), runs=1)  # doctest: +SKIP
    >>> print(run_tournament(config, "out").markdown())  # doctest: +SKIP
    """
    out_dir = Path(out_dir)
    played = play_tournament(config, out_dir, progress)
    levels = {pack_label(pack): config.levels(pack) for pack in config.packs}
    summary = summarise(played.lines, [b.name for b in config.bots], levels)
    summary.runs_played, summary.runs_skipped = played.played, played.skipped
    write_summary(summary, played.lines, levels, out_dir)
    return summary
