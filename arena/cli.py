"""The ``arena`` command line: simulate, render and demo the Angry Birds simulator.

    arena demo                                  naive and AngryBER2 play a few levels through the socket
    arena sim shot LEVEL --dx -300 --dy 200     simulate one shot, print the outcome
    arena render LEVEL -o first.png             the level's first screenshot
    arena serve birds [--port 2004]             the AIBIRDS-compatible game server
    arena replay RECORD.jsonl [--verify] [--render OUT.gif|DIR]   re-simulate a game record, check, film it
    arena levels list|show|validate|verify|generate|export   level packs (arena levels --help)
    arena vision IMAGE [--json] [--draw OUT.png]   what vision sees in a screenshot
    arena pacman play --policy random           Ms. Pac-Man: play, render, validate mazes
    arena serve pacman [--port 2005]            the Ms. Pac-Man server (AIBIRDS framing)
    arena play naive|angryber1|angryber2 [--port 2004] [--levels 1-21]   an agent plays a birds server
    arena tournament --bots naive,angryber2 --levels episode-1 --runs 30 -o DIR   bots over level packs
    arena train angryber2 --levels episode-1 episode-2 -o model.npz   AngryBER's training (Sec. 7.4)
    arena angryber basis | explain SCREENSHOT [--draw OUT.png]   its basis functions; one decision
    arena train rl-pacman -o qtable.npz          RL-PacMan's two training phases (Sec. 6.4)
    arena eval rl-pacman [--markdown OUT] [--csv OUT]   Tables 6.3 and 6.4
    arena play rl-pacman [--port 2005] [--realtime]     RL-PacMan plays a Ms. Pac-Man server
    arena play mcts [--port 2005] [--budget-ms 30]      MCTS (s5's target by tree search) plays one
    arena eval rl-pacman --agent mcts|ensemble          the tables for the agents beyond the thesis
    arena train rl-pacman-ensemble -o ensemble.npz      one RL-PacMan table per tactic (the ensemble)
    arena figure rl-pacman fig6.5|fig6.6 -o OUT.png     the thesis' learning curves
    arena rl experiment fig4.1|...|all [--scale smoke|paper] -o DIR   the thesis' RL figures (Chs. 2-5)

LEVEL is a level file (our JSON, or Science Birds ``.xml``) or a bundled level named
``PACK/NAME``, e.g. ``tutorial/01-first-shot``.
"""

from __future__ import annotations

import os

# The matrices here are small (AngryBER's 150 x 150, vision's): one BLAS thread a process,
# so that play, training and benchmark processes do not contend on a small machine.
for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from arena import (angryber_cmd, levels_cmd, pacman_agents_cmd, pacman_cmd, play_cmd, rl_pacman_cmd, tournament_cmd,
                   vision_cmd)
from arena.demo import LEVELS, QUICK_LEVELS
from arena.experiments import cmd as experiments_cmd
from arena.files import level_paths, load_level, write_png
from arena.round_options import add_round_options, round_settings
from arena.sim.birds import LevelError, Shot, World, load_any


def cmd_sim_shot(args: argparse.Namespace) -> int:
    level = load_level(args.level)
    world = World(level, seed=args.seed)
    cam = world.camera
    fx, fy = cam.reference_point
    start = time.perf_counter()
    result = world.shoot(Shot(fx, fy, args.dx, args.dy, 0, args.tap))
    wall = time.perf_counter() - start
    x, y, w, h = cam.sling_box
    report = {
        "level": level.name, "score": result.score, "outcome": result.outcome,
        "pigs_left": result.pigs_left, "birds_left": result.birds_left, "destroyed": result.destroyed,
        "trajectory": [[round(px, 2), round(py, 2)] for px, py in result.trajectory],
        "sling": {"x": x, "y": y, "w": w, "h": h}, "reference_point": [fx, fy],
        "sim_seconds": round(result.sim_seconds, 4), "wall_seconds": round(wall, 4),
    }
    if args.json:
        print(json.dumps(report))
    else:
        print(f"{level.name}: {result.outcome}, score {result.score}, {result.pigs_left} pig(s) and "
              f"{result.birds_left} bird(s) left, {len(result.destroyed)} destroyed; "
              f"{result.sim_seconds:.2f} s simulated in {wall * 1000:.0f} ms")
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    from arena.sim.birds.render import screenshot

    write_png(args.output, screenshot(World(load_level(args.level))))
    print(f"wrote {args.output}")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    from arena.demo import run_demo

    return run_demo(args.levels, args.out, args.seed, args.quick)


def cmd_serve_birds(args: argparse.Namespace) -> int:
    import logging

    from arena.server.birds import ServerConfig, serve

    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s")
    levels = level_paths([args.levels])
    for path in levels:  # a bad level is reported now, not when a client loads it
        load_any(path)
    serve(ServerConfig(levels=levels, host=args.host, port=args.port, realtime=args.realtime,
                       record_dir=Path(args.record) if args.record else None, seed=args.seed,
                       shot_noise=args.shot_noise, dev=args.dev, **round_settings(args)))
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    from arena.replay import run_replay

    return run_replay(args.record, args.verify, args.render, args.fps)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="arena", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    demo = sub.add_parser("demo", help="the naive agent and AngryBER2 play a few bundled levels through the socket")
    demo.add_argument("--levels", default=LEVELS, metavar="PACK[:LEVELS]",
                      help=f"a pack and the levels to play (default {LEVELS})")
    demo.add_argument("--out", metavar="DIR", help="where the results, records and GIF go (default: a new temporary folder)")
    demo.add_argument("--seed", type=int, default=0)
    demo.add_argument("--quick", action="store_true", help=f"two tutorial levels ({QUICK_LEVELS}) and a coarser GIF")
    demo.set_defaults(run=cmd_demo)

    sim = sub.add_parser("sim", help="run the simulator directly")
    sim_sub = sim.add_subparsers(dest="sim_command", required=True, metavar="SIM_COMMAND")
    shot = sim_sub.add_parser("shot", help="simulate one shot from the reference point")
    shot.add_argument("level", help="level file or PACK/NAME")
    shot.add_argument("--dx", type=int, required=True, help="drag in x, screenshot pixels (negative: pull left)")
    shot.add_argument("--dy", type=int, required=True, help="drag in y, screenshot pixels (positive: pull down)")
    shot.add_argument("--tap", type=int, default=0, help="tap time in ms after release (0: no tap)")
    shot.add_argument("--seed", type=int, default=0)
    shot.add_argument("--json", action="store_true", help="print one JSON object")
    shot.set_defaults(run=cmd_sim_shot)

    serve = sub.add_parser("serve", help="run a game server")
    serve_sub = serve.add_subparsers(dest="game", required=True, metavar="GAME")
    pacman_cmd.add_serve_parser(serve_sub)
    birds = serve_sub.add_parser("birds", help="the Angry Birds server, AIBIRDS protocol (default port 2004)")
    birds.add_argument("--host", default="127.0.0.1")
    birds.add_argument("--port", type=int, default=2004)
    birds.add_argument("--levels", default="episode-1", help="bundled pack name or a folder of levels (default: episode-1)")
    add_round_options(birds)
    birds.add_argument("--realtime", action="store_true", help="run the world with the wall clock")
    birds.add_argument("--record", metavar="DIR", help="write a JSON-lines record per connection here")
    birds.add_argument("--seed", type=int, default=0)
    birds.add_argument("--shot-noise", type=float, default=0.0, metavar="DEG",
                       help="std of a Gaussian error on each launch's angle, degrees (default 0: exact, "
                            "every attempt the same game)")
    birds.add_argument("--dev", action="store_true",
                       help="Science Birds ground truth as in the game's --dev mode: sprite-name labels, "
                            "currentLife, and exact (not noisy) 61 and 62")
    birds.set_defaults(run=cmd_serve_birds)

    levels_cmd.add_parser(sub)
    vision_cmd.add_parser(sub)
    pacman_cmd.add_parser(sub)
    play_sub, train_sub = play_cmd.add_parser(sub), angryber_cmd.add_parsers(sub)
    rl_pacman_cmd.add_play_parser(play_sub)
    rl_pacman_cmd.add_train_parser(train_sub)
    rl_pacman_cmd.add_eval_parser(sub)
    pacman_agents_cmd.add_parsers(sub, train_sub, play_sub)
    tournament_cmd.add_parser(sub)
    experiments_cmd.add_parser(sub)

    replay = sub.add_parser("replay", help="re-simulate a game server's record, list every shot and report what "
                                           "differs (exit 1)")
    replay.add_argument("record", help="a .jsonl record of 'arena serve birds --record DIR' or "
                                       "'arena serve pacman --record DIR' (told apart by its content)")
    replay.add_argument("--verify", action="store_true",
                        help="print only the first shot (game, tick) that differs, or a one-line summary")
    replay.add_argument("--render", metavar="OUT.gif|DIR",
                        help="also film the game: an animated GIF, or PNG frames in a folder")
    replay.add_argument("--fps", type=float, help="frames per second of the animation (default 10; Angry Birds: "
                                                  "a frame every 15 physics steps, 2.5 x the game's speed)")
    replay.set_defaults(run=cmd_replay)

    render = sub.add_parser("render", help="write a level's first screenshot as PNG")
    render.add_argument("level", help="level file or PACK/NAME")
    render.add_argument("-o", "--output", required=True, help="PNG file to write")
    render.set_defaults(run=cmd_render)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except LevelError as e:
        print(f"arena: bad level: {e}", file=sys.stderr)
        return 1
    except (OSError, ValueError) as e:
        print(f"arena: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
