"""arena replay RECORD: re-simulate a game record of arena serve birds|pacman --record, list
every shot (game) with its recorded and replayed result, and exit 1 if any differs.
--verify prints only the first difference or a one-line summary, for scripts; --render
films the game as an animated GIF or PNG frames, --html writes it as one self-contained
page that plays it in any browser (docs/tournaments-and-replays.md, section 7). A file that is not a record is refused
with one line naming it; a record that ends mid-game (a server killed while a client
played) replays what it has and exits 1 unless --allow-truncated."""

from __future__ import annotations

import argparse
import sys

from arena.cli.options import add_command
from arena.replay.film import FPS, film_pacman, film_record
from arena.replay.page import render_page
from arena.replay.record import Record, read_record
from arena.replay.verify import ReplayedGame, replay, replay_pacman


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = add_command(subparsers, "replay", "re-simulate a record, list every shot, report what differs", __doc__)
    p.add_argument(
        "record",
        help="a .jsonl record of 'arena serve birds --record DIR' or "
        "'arena serve pacman --record DIR' (its header names the game)",
    )
    p.add_argument(
        "--verify",
        action="store_true",
        help="print only the first shot (game, tick) that differs, or a one-line summary",
    )
    p.add_argument(
        "--allow-truncated",
        action="store_true",
        help="exit 0 for a record that ends mid-game when all it has replays (default: exit 1)",
    )
    p.add_argument(
        "--render", metavar="OUT.gif|DIR", help="also film the game: an animated GIF, or PNG frames in a folder"
    )
    p.add_argument(
        "--html",
        metavar="OUT.html",
        help="also write the game as one HTML page that plays it (frames and player inlined, no network)",
    )
    p.add_argument(
        "--fps",
        type=float,
        help=f"frames per second of the animation (default {FPS:g}; Angry Birds: "
        "a frame every 15 physics steps, 2.5 x the game's speed)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """0 when every replayed result matches the record (and it is whole, or --allow-truncated), else 1."""
    record = read_record(args.record)
    for note in record.notes():
        print(note, file=sys.stderr)
    if args.html:
        page = render_page(record, args.html)
        print(f"wrote {page} ({page.stat().st_size / 1e6:.2f} MB): open it in a browser")
    if record.game == "pacman":
        return _run_pacman(record, args)
    path, verify, render = args.record, args.verify, args.render
    if render:
        film, results = film_record(record)
        written = film.write(render, args.fps or FPS)
        print(f"wrote {written} ({len(film.frames)} frames)")
    else:
        results = replay(record)
    differing = [r for r in results if not r.matches]
    levels = len({r.level for r in results})
    if verify:
        if differing:
            print(f"{path}: DIFFERS at {differing[0].describe()}")
        elif not record.truncated:
            print(
                f"{path}: verified, {len(results)} shots on {levels} level(s) replay to the recorded scores "
                f"and outcomes"
            )
    else:
        for r in results:
            mark = "ok" if r.matches else "DIFFERS"
            print(
                f"level {r.level:>2} shot {r.number:>2}  dx={r.shot.dx:>5} dy={r.shot.dy:>5} tap={r.shot.t2:>5}  "
                f"recorded {r.recorded[0]:>6} {r.recorded[1]:<7}  replayed {r.simulated[0]:>6} "
                f"{r.simulated[1]:<7} {mark}"
            )
        print(f"{len(results)} shots replayed, {len(differing)} differ")
    if differing:
        return 1
    return _truncated(record, f"{len(results)} shot(s) before it replay to the recorded scores", args)


def _truncated(record: Record, replayed: str, args: argparse.Namespace) -> int:
    """For a record that ends mid-game: say so in one line; 1 unless --allow-truncated."""
    if record.truncated is None:
        return 0
    where = f"{args.record}:{record.truncated.line}"
    print(f"{where}: the record ends mid-game ({record.truncated.why}); {replayed}")
    return 0 if args.allow_truncated else 1


def _run_pacman(record: Record, args: argparse.Namespace) -> int:
    path, verify, render = args.record, args.verify, args.render
    if render:
        film, games = film_pacman(record)
        print(f"wrote {film.write(render, args.fps or FPS)} ({len(film.frames)} frames)")
    else:
        games = replay_pacman(record)
    differing = [g for g in games if not g.matches]
    if verify:
        if differing:
            print(f"{path}: DIFFERS at {_game_difference(differing[0])}")
        elif not record.truncated:
            print(f"{path}: verified, {len(games)} games replay tick for tick")
    else:
        for g in games:
            ticks, score = g.replayed_end
            recorded = f"{g.recorded_end[1]:>6}" if g.recorded_end else "     -"
            line = (
                f"game {g.number:>2}  maze {g.start_maze} seed {g.seed:<4} {ticks:>6} ticks  recorded {recorded}  "
                f"replayed {score:>6}  "
            )
            print(line + ("ok" if g.matches else f"DIFFERS at {_game_difference(g, game=False)}"))
        print(f"{len(games)} games replayed, {len(differing)} differ")
    if differing:
        return 1
    ticks = sum(g.game.tick for g in games)
    return _truncated(record, f"{len(games)} game(s), {ticks} ticks, before it replay tick for tick", args)


def _game_difference(g: ReplayedGame, game: bool = True) -> str:
    where = f"game {g.number} " if game else ""
    if g.difference is not None:
        return where + g.difference.describe()
    assert g.recorded_end is not None  # no tick differs: the game differs at its recorded end
    return f"{where}the end: recorded {g.recorded_end[0]} ticks, score {g.recorded_end[1]}"
