"""What every command of the command line shares: how a command is added, its help's
format, and the options that mean the same everywhere (seed, host and port, workers and
backend, a competition round's options; server/round.py has the round's semantics)."""

from __future__ import annotations

import argparse
import errno
import logging
import re
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from arena.birds.training import DIFFICULTIES, parse_difficulties
from arena.bots.pacman.ensemble import SELECTIONS
from arena.errors import ArenaError
from arena.files import parse_levels
from arena.jobs import BACKENDS
from arena.sim.pacman.ghosts import POLICIES

_MARKUP = re.compile(r"``(.*?)``|:(?:func|mod|class|meth|attr):`~?(.*?)`|\*\*(.*?)\*\*")


def plain(text: str | None) -> str:
    """A docstring as plain text for a help screen: no reStructuredText markup.

    >>> plain("``arena replay`` re-simulates (:func:`arena.replay.verify.replay`), **exactly**")
    'arena replay re-simulates (arena.replay.verify.replay), exactly'
    """
    return _MARKUP.sub(lambda m: next(g for g in m.groups() if g is not None), text or "").strip()


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Descriptions as written; every option's help line ends with its default."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        # a default worth saying: not None, not a flag's False, not an empty list (0 and 0.0 are)
        shown = not (
            action.default is None
            or action.default is False
            or action.default == argparse.SUPPRESS
            or action.default in ([], ())
        )
        if shown and action.option_strings and "default" not in text and "%(default)" not in text:
            text += " (default: %(default)s)"
        return text


def add_command(
    subparsers: argparse._SubParsersAction, name: str, help: str, description: str | None = None
) -> argparse.ArgumentParser:
    """A (sub)command's parser, the same way everywhere: a one-line help for the list of
    commands, the description (a module docstring) in plain text, our help format."""
    return subparsers.add_parser(name, help=help, description=plain(description or help), formatter_class=HelpFormatter)


def add_subcommands(parser: argparse.ArgumentParser, dest: str, metavar: str = "COMMAND") -> argparse._SubParsersAction:
    return parser.add_subparsers(dest=dest, required=True, metavar=metavar)


def add_seed(
    parser: argparse.ArgumentParser, what: str = "the random seed: the same seed gives the same results"
) -> None:
    parser.add_argument("--seed", type=int, default=0, help=what)


def add_generated(parser: argparse.ArgumentParser, default_dir: str) -> None:
    """``--difficulty`` and ``--generated-dir`` for ``--levels generated:A-B`` (arena/birds/training.py)."""
    parser.add_argument(
        "--difficulty",
        type=parse_difficulties,
        default=DIFFICULTIES,
        metavar="1-5",
        help="generated:A-B's difficulties, taken in turn by seed (seed s: the (s mod count)-th; default 1-5)",
    )
    parser.add_argument(
        "--generated-dir",
        metavar="DIR",
        help=f"where generated:A-B's levels are written and reused (default: {default_dir})",
    )


def add_address(parser: argparse.ArgumentParser, port: int, what: str = "the game server") -> None:
    parser.add_argument("--host", default="127.0.0.1", help=f"the host of {what}")
    parser.add_argument("--port", type=port_number, default=port, help=f"the port of {what} (0-65535)")


def add_watch(parser: argparse.ArgumentParser, port: int) -> None:
    """--watch [PORT]: the server's live page (server/watch.py) on the server's host."""
    parser.add_argument(
        "--watch",
        nargs="?",
        type=port_number,
        const=port,
        metavar="PORT",
        help=f"serve a live page of every connection's screenshot, shots and score on http://HOST:PORT/ "
        f"(default port {port}; 0: a free one, printed in the log)",
    )


def port_number(text: str) -> int:
    """A TCP port, 0-65535 (0: any free one), for argparse."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a port is a whole number 0-65535, got {text!r}") from None
    if not 0 <= n <= 65535:
        raise argparse.ArgumentTypeError(f"port {n} is out of range: a port is 0-65535")
    return n


@contextmanager
def listening(host: str, port: int) -> Iterator[None]:
    """Around a server's start on ``host``:``port``: a port that is taken or not ours to
    take, or a host that is not this machine's, becomes one line saying which option to change."""
    try:
        yield
    except OSError as e:
        if e.errno == errno.EADDRINUSE:
            raise ArenaError(f"port {port} is in use (another server?); choose another with --port") from None
        if e.errno == errno.EACCES:
            raise ArenaError(f"port {port} needs administrator rights; choose one from 1024 up with --port") from None
        if e.errno in (errno.EADDRNOTAVAIL, socket.EAI_NONAME):
            raise ArenaError(f"cannot listen on host {host}: {e.strerror}; choose another with --host") from None
        raise


def add_verbosity(parser: argparse.ArgumentParser) -> None:
    """A server's --quiet and --verbose: its log's level (docs/protocol.md, section 12)."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--quiet", action="store_true", help="log warnings only")
    group.add_argument(
        "--verbose", action="store_true", help="log every request too (default: connections, configures, levels played)"
    )


def log_level(args: argparse.Namespace) -> int:
    """The log level --quiet or --verbose asks for (INFO if neither)."""
    return logging.WARNING if args.quiet else logging.DEBUG if args.verbose else logging.INFO


def add_workers(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--workers", type=positive, default=1, help=f"{what} done at once (processes or Ray tasks)")
    parser.add_argument(
        "--backend", choices=BACKENDS, default="local", help="local processes, or Ray tasks (arena[ray])"
    )
    parser.add_argument("--ray-address", metavar="ADDR", help="an existing Ray cluster (default: a local Ray)")


def add_chart_format(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--chart", choices=("png", "svg", "pdf"), default="png", help="the charts' file format")


def positive(text: str) -> int:
    """A whole number from 1 up, for argparse."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number from 1 up, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number from 1 up, got {n}")
    return n


def level_numbers(text: str) -> list[int]:
    """Level numbers ("1-21", "3", "1,4,7-9"), for argparse."""
    try:
        return parse_levels(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def add_round_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--time-limit",
        type=float,
        default=0.0,
        metavar="MIN",
        help="round time in minutes, fractions allowed (0: none); then every request gets 0xFF "
        "and clients are dropped 3 minutes later",
    )
    parser.add_argument(
        "--round",
        type=int,
        default=1,
        choices=(1, 2, 3, 4),
        help="the round the configure reply names: 1, 2 qualification, 3 group, 4 knock-out",
    )
    parser.add_argument("--teams", metavar="FILE", help="accept only these team ids (one per line, '#' comments)")


def round_settings(args: argparse.Namespace) -> dict:
    """The server config's round fields from the parsed options."""
    return {"time_limit": args.time_limit, "round": args.round, "teams": read_teams(args.teams) if args.teams else None}


def read_teams(path: str) -> set[int]:
    """Team ids, one per line; '#' starts a comment."""
    teams = set()
    for number, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), 1):
        text = line.split("#", 1)[0].strip()
        if text:
            try:
                teams.add(int(text))
            except ValueError:
                raise OSError(f"{path}:{number}: not a team id: {text!r}") from None
    return teams


def add_pacman_game_options(parser: argparse.ArgumentParser) -> None:
    """The Ms. Pac-Man game's options (docs/pacman.md): its rules profile, ghosts and seed."""
    parser.add_argument("--rules", choices=["thesis", "essex"], default="thesis", help="the rules profile")
    parser.add_argument("--ghosts", choices=list(POLICIES), default="thesis", help="the ghosts' policy")
    add_seed(parser)


def add_search_options(parser: argparse.ArgumentParser | argparse._ArgumentGroup, iterations: int) -> None:
    """The options of MCTS (bots/pacman/mcts.py) and of the ensemble (bots/pacman/ensemble.py)."""
    parser.add_argument(
        "--iterations", type=int, default=iterations, help="MCTS: iterations per move (0: the time budget instead)"
    )
    parser.add_argument(
        "--budget-ms",
        type=float,
        default=30.0,
        help="MCTS: time per move when --iterations is 0 (in real time a move has the tile step's 160 ms, "
        "the state's trip through the socket included)",
    )
    parser.add_argument(
        "--act",
        choices=("direct", "table"),
        default="direct",
        help="MCTS: move to the chosen target (direct) or let RL-PacMan's table act on it",
    )
    parser.add_argument(
        "--select",
        choices=SELECTIONS,
        default="move",
        help="ensemble: its bandit chooses a member at each move, by playouts (move), or for each life (life)",
    )


def search_options(args: argparse.Namespace) -> dict:
    """The MCTS and ensemble options of parsed arguments, as agent options (arena.agents)."""
    return {"iterations": args.iterations, "budget_ms": args.budget_ms, "act": args.act, "selection": args.select}
