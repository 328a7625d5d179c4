"""What a tournament plays: its bots (ours by name, a user's agent file, or an external
program), its packs, runs and seeds, and the plan of runs (docs/tournaments-and-replays.md).

**Checked before it starts.** A :class:`TournamentConfig` loads and validates every level
of every pack, resolves every agent and finds every external program (the first word of
its command on PATH, or an executable file) as it is made, so that a mistake is one line
before the tournament's folder exists, not a failure in a worker mid-tournament.

**Formats.** ``per-level`` (the thesis' evaluation): our bots play the levels in order, each
with its own time. ``competition`` (an AIBIRDS round): a run is one round over the pack, one
total time (``round_minutes``, default levels x ``level_minutes``) for every level, the bot
picking its levels, its score the sum of its best score per level.

**Seeds.** A run's seed is drawn from (``seed``, bot name, pack, run number) by numpy's
SeedSequence; the bot and the server (its shot noise) are seeded with it.
"""

from __future__ import annotations

import os
import shlex
import shutil
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from arena.agents import AGENTS, is_user_agent, resolve
from arena.errors import UsageError
from arena.files import level_paths, parse_levels
from arena.jobs import check_pool
from arena.sim.birds import load_any

LEVEL_MINUTES = 3.0  # the AIBIRDS budget a level
FORMATS = ("per-level", "competition")


@dataclass(frozen=True)
class Bot:
    """A tournament entrant shown as ``name``: one of ours (``agent`` None: the name is ours),
    a user's agent (``agent``: ``path/to/bot.py[:Class]`` or ``module:Class``, arena.agents),
    or an external ``command`` line (which may use ``{host}``, ``{port}`` and ``{team}``)."""

    name: str
    command: str | None = None
    agent: str | None = None

    @property
    def fixed_port(self) -> bool:
        """Whether the external program cannot be told the port: it gets 2004."""
        return self.command is not None and "{port}" not in self.command

    def settings(self) -> dict:
        """As ``tournament.json`` keeps it (``agent`` only for a user's agent)."""
        return {"name": self.name, "command": self.command, **({"agent": self.agent} if self.agent else {})}

    def check(self) -> None:
        """A UsageError unless the bot can be started: its agent resolves to an Angry Birds
        agent, or its program is on PATH or an executable file."""
        if self.command is None:
            if resolve(self.agent or self.name).game != "birds":
                raise UsageError(
                    f"--bots: {self.agent or self.name} is a Ms. Pac-Man agent; "
                    "a tournament plays Angry Birds level packs"
                )
            return
        try:
            program = (shlex.split(self.command) or [""])[0]
        except ValueError as e:
            raise UsageError(f"--bots: {self.name}: cannot read the command {self.command!r}: {e}") from None
        if os.sep in program:
            if not (os.path.isfile(program) and os.access(program, os.X_OK)):
                raise UsageError(f"--bots: {self.name}: {program!r} is not an executable file")
        elif shutil.which(program) is None:
            raise UsageError(f"--bots: {self.name}: the program {program!r} is not on PATH")


def parse_bots(text: str) -> list[Bot]:
    """Bots from ``naive,angryber2,mine=./my_bot.py,cmd:CMD,label=cmd:CMD``. A command runs
    to the next comma that starts another bot, so a command may itself hold commas.

    >>> [(b.name, b.command) for b in parse_bots("naive,ext=cmd:java -cp a,b X {host}")]
    [('naive', None), ('ext', 'java -cp a,b X {host}')]
    >>> [(b.name, b.agent) for b in parse_bots("naive,mine=arena.bots.naive:NaiveAgent")]
    [('naive', None), ('mine', 'arena.bots.naive:NaiveAgent')]
    """
    bots: list[Bot] = []
    for part in text.split(","):
        label, sep, command = part.partition("cmd:")
        named, eq, ref = part.partition("=")
        ref, named = (ref.strip(), named.strip()) if eq else (part.strip(), "")
        if sep and (label == "" or (label.endswith("=") and label[:-1].strip())):
            name = label[:-1].strip() if label else (shlex.split(command) or [""])[0].rsplit("/", 1)[-1]
            if not command.strip():
                raise UsageError(f"--bots: {part!r}: the command is empty")
            bots.append(Bot(name, command.strip()))
        elif bots and bots[-1].command is not None and not (ref in AGENTS or is_user_agent(ref)):
            bots[-1] = Bot(bots[-1].name, f"{bots[-1].command},{part}")
        elif ref in AGENTS and not named:
            bots.append(Bot(ref))
        elif ref in AGENTS or is_user_agent(ref):
            bots.append(Bot(named or _default_name(ref), agent=ref))
        else:
            raise UsageError(
                f"--bots: unknown bot {part.strip()!r} (ours: {', '.join(sorted(AGENTS))}; "
                "or LABEL=path/to/bot.py[:Class], or cmd:COMMAND, or LABEL=cmd:COMMAND)"
            )
    names = [b.name for b in bots]
    if not bots:
        raise UsageError("--bots: no bot named")
    if len(set(names)) < len(names):
        raise UsageError(
            f"--bots: two bots are called {sorted({n for n in names if names.count(n) > 1})}: "
            "give them labels, LABEL=AGENT or LABEL=cmd:COMMAND"
        )
    return bots


def _default_name(ref: str) -> str:
    """A user's agent's name in results: its class, else its file's stem."""
    where, _, cls = ref.rpartition(":")
    return cls if where else Path(ref).stem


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
    format: str = "per-level"
    round_minutes: float | None = None  # competition: a round's time (None: levels x level_minutes)

    def __post_init__(self) -> None:
        if self.runs < 1 or self.level_minutes <= 0:
            raise UsageError(f"runs ({self.runs}) must be >= 1 and the time a level ({self.level_minutes} min) > 0")
        if self.format not in FORMATS:
            raise UsageError(f"--format: {self.format!r} is not a format ({', '.join(FORMATS)})")
        if self.round_minutes is not None and (self.format != "competition" or self.round_minutes <= 0):
            raise UsageError(
                f"--round-minutes ({self.round_minutes}): a round's time, > 0, with --format competition only"
            )
        check_pool(self.workers, self.backend, self.ray_address)
        for bot in self.bots:  # a missing file, class or program is an error now, not in a worker
            bot.check()
        if not self.packs:
            raise ValueError("--levels: no pack named")
        for pack in self.packs:  # an unknown pack or a bad level is an error now, not in a worker
            for path in pack_levels(pack):
                load_any(path)
        labels = [pack_label(pack) for pack in self.packs]
        if len(set(labels)) < len(labels):
            raise ValueError(f"--levels: two packs are called alike ({', '.join(self.packs)})")

    def levels(self, pack: str) -> list[Path]:
        return pack_levels(pack)

    def round_seconds(self, pack: str) -> float:
        """The round's time over ``pack`` in simulated seconds: ``round_minutes``, else its levels x
        ``level_minutes`` (what an external bot gets in either format)."""
        minutes = self.round_minutes if self.round_minutes is not None else self.level_minutes * len(self.levels(pack))
        return minutes * 60

    def settings(self) -> dict:
        """Everything the results depend on, as stored in ``tournament.json``: bots, packs
        (with each level file's CRC, so an edited level is noticed), runs, seed, time, noise;
        the format and round's minutes for a competition (a per-level tournament's are as before)."""
        competition = {"format": self.format, "round_minutes": self.round_minutes} if self.competition else {}
        return {
            "bots": [b.settings() for b in self.bots],
            "runs": self.runs,
            "seed": self.seed,
            "level_minutes": self.level_minutes,
            "shot_noise": self.shot_noise,
            **competition,
            "packs": {pack: {p.name: zlib.crc32(p.read_bytes()) for p in self.levels(pack)} for pack in self.packs},
        }

    @property
    def competition(self) -> bool:
        return self.format == "competition"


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
    round_seconds: float = 0.0  # the round's simulated time over the pack
    competition: bool = False  # our bots play a round (else each level with its own time)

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
                out.append(
                    Run(
                        bot,
                        label,
                        run,
                        levels,
                        run_seed(config.seed, bot.name, label, run),
                        config.level_minutes * 60,
                        config.shot_noise,
                        str(record_folder(out_dir, bot.name, run, label)),
                        config.round_seconds(pack),
                        config.competition,
                    )
                )
    return out


def record_folder(out_dir: Path, bot: str, run: int, pack: str) -> Path:
    """Where the records of ``bot``'s run ``run`` over ``pack`` (its label) go: ``records/<bot>/<run>/<pack>``."""
    return out_dir / "records" / _safe(bot) / str(run) / _safe(pack)


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)
