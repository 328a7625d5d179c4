"""arena train AGENT: train one of our learning agents.

angryber1, angryber2   the thesis' procedure (Sec. 7.4): passes over the levels through the
                       socket, the model saved after every pass (a killed training keeps
                       every finished pass; --model FILE goes on from it); --levels
                       generated:A-B trains on the generated levels of seeds A..B only
                       (never the held-out seeds 1000-1019, docs/agents.md section 12)
rl-pacman              RL-PacMan's two training phases on the engine (Sec. 6.4)
rl-pacman-ensemble     one RL-PacMan table per tactic, for the tactic ensemble"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from pathlib import Path

from tqdm import tqdm

from arena.birds.training import TRAIN_RETRIES, start_agent, train, training_levels
from arena.bots.angryber.features import VARIANTS
from arena.bots.pacman.agent import RLPacman, RLPacmanConfig
from arena.bots.pacman.ensemble import DEFAULT_TACTICS
from arena.bots.pacman.state import TACTICS
from arena.cli.options import add_command, add_generated, add_seed, add_subcommands
from arena.pacman.batch_training import train_batched
from arena.pacman.ensemble import train_ensemble
from arena.pacman.episodes import Episode
from arena.pacman.episodes import train as train_rl_pacman
from arena.progress import progress
from arena.sim.pacman import load_maze, resolve_maze


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    t = add_command(subparsers, "train", "train angryber1/2 (Sec. 7.4), rl-pacman and its ensemble (Sec. 6.4)", __doc__)
    agents = add_subcommands(t, "variant", "AGENT")
    for variant in sorted(VARIANTS):
        v = add_command(agents, variant, f"train {variant} through the socket, the thesis' procedure (Sec. 7.4)")
        v.add_argument(
            "--levels",
            nargs="+",
            default=["episode-1", "episode-2"],
            metavar="PACK_OR_LEVEL",
            help="the levels of every pass: packs, folders, files, or generated:A-B (the levels of seeds A..B)",
        )
        add_generated(v, "generated/ beside --out")
        v.add_argument("--passes", type=int, default=10, help="complete passes over the levels")
        v.add_argument("--retries", type=int, default=TRAIN_RETRIES, help="restarts of a lost level before moving on")
        v.add_argument("--model", metavar="FILE", help="go on from this model instead of an untrained one")
        v.add_argument("--basis", metavar="FILE", help="basis file of an untrained model (default: the package's)")
        v.add_argument(
            "--by-trajectory",
            action="store_true",
            help="an untrained model of one regressor per (target class, bird, trajectory), docs/agents.md section 10",
        )
        v.add_argument(
            "--shot-noise",
            type=float,
            default=0.0,
            metavar="DEG",
            help="the training game's launch-angle noise (degrees)",
        )
        add_seed(v)
        v.add_argument("-o", "--out", required=True, metavar="FILE", help="where the model is saved after every pass")
        v.set_defaults(run=run_angryber, kept=kept_angryber)

    r = add_command(agents, "rl-pacman", "RL-PacMan's two training phases on the engine (Sec. 6.4)")
    _phases(r)
    r.add_argument("--alpha", type=float, default=0.01, help="the step size alpha")
    r.add_argument("--gamma", type=float, default=0.99, help="the discount gamma")
    r.add_argument("--lam", type=float, default=0.8, help="the trace decay lambda")
    r.add_argument("--epsilon", type=float, default=0.0, help="epsilon-greedy exploration")
    r.add_argument(
        "--envs",
        type=int,
        default=1,
        metavar="N",
        help="games played at once by N learners on one table (1: one episode after another, the shipped "
        "table's training; docs/pacman.md section 6)",
    )
    add_seed(r)
    r.add_argument("-o", "--out", required=True, metavar="FILE", help="the Q-table file (.npz) to write")
    r.set_defaults(run=run_rl_pacman)

    e = add_command(agents, "rl-pacman-ensemble", "one RL-PacMan table per tactic, for the tactic ensemble")
    e.add_argument(
        "--tactics",
        nargs="+",
        choices=tuple(TACTICS),
        default=list(DEFAULT_TACTICS),
        help="the tactics, one table each",
    )
    _phases(e)
    add_seed(e)
    e.add_argument("-o", "--out", required=True, metavar="FILE", help="the ensemble file (.npz) to write")
    e.set_defaults(run=run_ensemble)


def _phases(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--maze",
        default="arcade:pink",
        help="maze file or bundled maze (default: the arcade's pink; arena:pink is our own, docs/pacman.md section 5)",
    )
    p.add_argument("--episodes-phase1", type=int, default=1000, metavar="N", help="episodes without ghosts")
    p.add_argument("--episodes-phase2", type=int, default=800, metavar="M", help="episodes with ghosts")


def run_angryber(args: argparse.Namespace) -> int:
    out = Path(args.out)
    paths = training_levels(args.levels, Path(args.generated_dir or out.parent / "generated"), args.difficulty)
    agent = start_agent(args.variant, args.seed, args.model, args.basis, args.by_trajectory)
    print(
        f"training {args.variant} on {len(paths)} levels, {args.passes} passes, up to {args.retries} restarts "
        f"a level -> {out}"
    )
    bars: dict[int, tqdm] = {}

    def reached(k: int, line: str) -> None:  # "level N attempt A ...": the levels reached in pass k
        if k not in bars:
            bars[k] = progress(len(paths), f"pass {k}/{args.passes}", "level")
        bar = bars[k]
        if line.startswith("level "):
            bar.update(int(line.split()[1]) - 1 - bar.n)
            bar.set_postfix_str(line[:60], refresh=False)

    t0 = time.perf_counter()
    for k, results in enumerate(
        train(agent, paths, args.passes, out, args.seed, args.retries, reached, args.shot_noise), 1
    ):
        if k in bars:
            bars[k].update(len(paths) - bars[k].n)
            bars.pop(k).close()
        print(
            f"pass {k}/{args.passes}: won {sum(r.won for r in results)}/{len(results)} levels, "
            f"{sum(r.shots for r in results)} shots, total {sum(r.best_score for r in results)}, "
            f"{agent.ensemble.N} plays learned ({time.perf_counter() - t0:.0f} s)",
            flush=True,
        )
        t0 = time.perf_counter()
    return 0


def _episodes_bar(label: str) -> Callable[[int, int, int, list[Episode]], None]:
    """A progress bar per training phase, with the last 100 episodes' steps, completion and wins."""
    bars: dict[int, tqdm] = {}

    def tell(phase: int, k: int, n: int, episodes: list[Episode]) -> None:
        if phase not in bars:
            bars[phase] = progress(n, f"{label}phase {phase}", "episode")
        bar = bars[phase]
        last = episodes[-100:]
        bar.set_postfix_str(
            f"steps {statistics.fmean(e.steps for e in last):.0f}, completion "
            f"{100 * statistics.fmean(e.completion for e in last):.0f}%, "
            f"wins {100 * statistics.fmean(e.won for e in last):.0f}%",
            refresh=False,
        )
        bar.update()
        if k == n:
            bars.pop(phase).close()

    return tell


def run_rl_pacman(args: argparse.Namespace) -> int:
    maze = load_maze(resolve_maze(args.maze))
    config = RLPacmanConfig(alpha=args.alpha, gamma=args.gamma, lam=args.lam, epsilon=args.epsilon)
    agent = RLPacman(config, seed=args.seed, learning=True)
    out = Path(args.out)
    print(
        f"training rl-pacman on {maze.name}: {args.episodes_phase1} episodes without ghosts, "
        f"{args.episodes_phase2} with{f', {args.envs} games at once' if args.envs > 1 else ''} -> {out}"
    )
    t0 = time.perf_counter()
    if args.envs == 1:
        train_rl_pacman(agent, maze, args.episodes_phase1, args.episodes_phase2, args.seed, _episodes_bar(""))
    else:
        train_batched(agent, maze, args.episodes_phase1, args.episodes_phase2, args.envs, args.seed, _episodes_bar(""))
    agent.save(out)
    wall = time.perf_counter() - t0
    print(f"{agent.episodes} episodes in {wall:.1f} s ({agent.episodes / max(wall, 1e-9):.1f} episodes/s) -> {out}")
    return 0


def run_ensemble(args: argparse.Namespace) -> int:
    maze = load_maze(resolve_maze(args.maze))
    t0 = time.perf_counter()
    tellers: dict[str, Callable[[int, int, int, list[Episode]], None]] = {}

    def tell(name: str, phase: int, k: int, n: int, episodes: list[Episode]) -> None:
        tellers.setdefault(name, _episodes_bar(f"{name} "))(phase, k, n, episodes)

    ensemble = train_ensemble(args.tactics, maze, args.episodes_phase1, args.episodes_phase2, args.seed, tell)
    ensemble.save(args.out)
    print(
        f"{len(args.tactics)} tactic tables ({', '.join(args.tactics)}) in {time.perf_counter() - t0:.0f} s "
        f"-> {args.out}"
    )
    return 0


def kept_angryber(args: argparse.Namespace) -> str:
    return (
        f"{args.out} holds the model of the last finished pass; go on from it with "
        f"arena train {args.variant} --model {args.out} -o {args.out}"
    )
