"""arena serve birds|pacman: a game server on a TCP port, one game per connection.

birds speaks the 2014 AIBIRDS protocol and the Science Birds / Phy-Q dialect alike (told
apart by each client's own bytes, or pinned with --dialect; docs/protocol.md, section 2);
pacman speaks the AIBIRDS framing with the Ms. Pac-Man messages. Both write a JSON-lines
record per connection with --record DIR, for arena replay. Each logs a line per connection,
configure, level (game) played and disconnect; --quiet only warnings, --verbose every
request too (docs/protocol.md, section 12). --watch serves a live page of the games
(docs/tournaments-and-replays.md, section 7.2)."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path
from typing import Any

from arena.cli.options import (
    add_address,
    add_command,
    add_pacman_game_options,
    add_round_options,
    add_seed,
    add_subcommands,
    add_verbosity,
    add_watch,
    listening,
    log_level,
    round_settings,
)
from arena.files import level_paths
from arena.server.birds import ServerConfig, serve
from arena.server.dialects import AUTO, DIALECTS
from arena.server.pacman import PacmanConfig
from arena.server.pacman import serve as serve_pacman
from arena.sim.birds import load_any
from arena.sim.pacman import resolve_mazes


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = add_command(subparsers, "serve", "run a game server", __doc__)
    games = add_subcommands(p, "game", "GAME")

    birds = add_command(games, "birds", "the Angry Birds server, AIBIRDS protocol and Science Birds dialect", __doc__)
    add_address(birds, 2004, "this server")
    birds.add_argument("--levels", default="episode-1", help="bundled pack name or a folder of levels")
    add_round_options(birds)
    birds.add_argument("--realtime", action="store_true", help="run the world with the wall clock")
    birds.add_argument("--record", metavar="DIR", help="write a JSON-lines record per connection here")
    add_seed(birds, "the server's seed (its shot noise)")
    birds.add_argument(
        "--shot-noise",
        type=float,
        default=0.0,
        metavar="DEG",
        help="std of a Gaussian error on each launch's angle, degrees (0: exact, every attempt the same game)",
    )
    birds.add_argument(
        "--dev",
        action="store_true",
        help="Science Birds ground truth as in the game's --dev mode: sprite-name labels, "
        "currentLife, and exact (not noisy) 61 and 62",
    )
    add_watch(birds, 8004)
    birds.add_argument(
        "--dialect",
        choices=[AUTO, *DIALECTS],
        default=AUTO,
        help="the wire dialect of every connection: auto (the default) follows each client; 2014, "
        "science-birds (release-point shots) or science-birds-drag (six-int shots) pins one "
        "(docs/protocol.md, section 2)",
    )
    add_verbosity(birds)
    birds.set_defaults(run=run_birds, kept=kept)

    pacman = add_command(games, "pacman", "the Ms. Pac-Man server (AIBIRDS framing)", __doc__)
    add_address(pacman, 2005, "this server")
    pacman.add_argument(
        "--mazes", nargs="+", help="maze files, names or a set (arcade, arena; default: the arcade's four mazes)"
    )
    pacman.add_argument(
        "--realtime",
        action="store_true",
        help="the Essex pace: a tile step every 160 ms with the latest move (a late move leaves the previous one)",
    )
    pacman.add_argument("--record", metavar="DIR", help="one JSON-lines record per connection")
    add_round_options(pacman)
    add_pacman_game_options(pacman)
    add_watch(pacman, 8005)
    add_verbosity(pacman)
    pacman.set_defaults(run=run_pacman, kept=kept)


def _logging(args: argparse.Namespace) -> None:
    """The servers' log (loggers "arena.server" and "arena.server.pacman") on stderr, at the level
    --quiet or --verbose asks for."""
    level = log_level(args)
    logging.basicConfig(level=level, format="%(asctime)s %(levelname)s %(message)s")
    logging.getLogger("arena.server").setLevel(level)


def _settings(args: argparse.Namespace) -> dict[str, Any]:
    """The config fields both servers take from their options: the address, the clock, the records, the seed
    and the round."""
    record_dir = Path(args.record) if args.record else None
    return dict(
        host=args.host,
        port=args.port,
        realtime=args.realtime,
        record_dir=record_dir,
        seed=args.seed,
        watch=args.watch,
        **round_settings(args),
    )


def run_birds(args: argparse.Namespace) -> int:
    levels = level_paths([args.levels])
    for path in levels:  # a bad level is reported now, not when a client loads it
        load_any(path)
    _logging(args)
    with listening(args.host, args.port):
        serve(
            ServerConfig(
                levels=levels, shot_noise=args.shot_noise, dev=args.dev, dialect=args.dialect, **_settings(args)
            )
        )
    return 0


def run_pacman(args: argparse.Namespace) -> int:
    mazes = resolve_mazes(args.mazes)
    _logging(args)
    with listening(args.host, args.port):
        serve_pacman(PacmanConfig(mazes=mazes, rules=args.rules, ghosts=args.ghosts, **_settings(args)))
    return 0


def kept(args: argparse.Namespace) -> str:
    return f"server stopped; every game's record is in {args.record}" if args.record else "server stopped"
