"""The agents against each other (issue 11): the naive agent, AngryBER1 and AngryBER2 playing
through the socket, level by level, as the thesis evaluates them (Sec. 7.4, Tables 7.2-7.3).

A *run* is one fresh agent (AngryBER from its trained model, learning online as it plays;
the naive agent with the run's seed) playing one level on a fresh connection until it is
won or its time is spent: the thesis' 3 minutes a level, counted as ``--shots`` shots
(18: about 10 s of the real game a shot). Its score is the winning score, 0 if not won.
Per level and agent: the 3-star threshold, pass rate, mean, std, median, IQR, min and max
of the run scores (the thesis' Table 7.2 columns), as Markdown; then the targets.

``--external CMD`` also plays an external program, e.g. the 2014 Java naive agent run
unmodified (it dials port 2004: keep ``--external-port 2004``). For each pack the server
serves the whole pack, the program plays it for ``--external-minutes``, and every visit
of a level (its loads until it moves on) is a run: its best winning score, or 0. CMD
may use ``{host}``, ``{port}`` and ``{team}``.

    python benchmarks/agents.py [--runs 30] [--packs episode-1 episode-2] [--generated 20]
        [--external "java -cp ... ab.demo.MainEntry -nasc {host} {team}"] [--shot-noise DEG] [--markdown OUT.md]

``--shot-noise DEG`` plays on a server whose shots are not exactly repeatable (each launch's
angle gets a Gaussian error of that std), so that the 30 runs are independent as in the
real game, not only through the agents' own random choices.
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import statistics
import subprocess
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):  # small matrices, many processes
    os.environ.setdefault(_threads, "1")

import numpy as np  # noqa: E402 (after the BLAS threads are set)

from arena.agents import make_agent  # noqa: E402
from arena.birds.training import HELD_OUT_SEEDS, generated_levels  # noqa: E402
from arena.bots.play import play  # noqa: E402
from arena.files import level_paths  # noqa: E402
from arena.local import local_birds_server  # noqa: E402
from arena.tournament.run import folder_visits  # noqa: E402

AGENTS = ("naive", "angryber1", "angryber2")
SHOTS = 18  # 3 minutes of play at about 10 s a shot


@dataclass
class Runs:
    """One agent's runs of one level."""

    scores: list[int] = field(default_factory=list)
    decision_ms: list[float] = field(default_factory=list)
    vision_ms: list[float] = field(default_factory=list)

    def stats(self) -> dict:
        s = np.array(self.scores, float)
        q1, q3 = np.percentile(s, [25, 75]) if len(s) else (0, 0)
        return {
            "runs": len(s),
            "passed": float((s > 0).mean()) if len(s) else 0.0,
            "mean": float(s.mean()) if len(s) else 0.0,
            "std": float(s.std(ddof=1)) if len(s) > 1 else 0.0,
            "median": float(np.median(s)) if len(s) else 0.0,
            "iqr": float(q3 - q1),
            "min": float(s.min()) if len(s) else 0.0,
            "max": float(s.max()) if len(s) else 0.0,
        }


def level_runs(job: tuple[str, str, str | None, list[int], int, float]) -> tuple[str, str, Runs]:
    """Every run of one agent on one level, against a server of its own (with shot noise,
    run k of every agent meets the same noise: its k-th connection's)."""
    name, path, model, seeds, shots, shot_noise = job
    out = Runs()
    with local_birds_server([Path(path)], shot_noise=shot_noise) as (host, port):
        for seed in seeds:
            agent = make_agent(name, seed, model if name != "naive" else None)
            (result,) = play(agent, host, port, levels=[1], retries=shots, log=None, shot_budget=shots)
            out.scores.append(result.best_score if result.won else 0)
            out.decision_ms += result.decision_ms
            out.vision_ms += result.vision_ms
    return name, path, out


def external_runs(
    command: str, paths: list[Path], minutes: float, port: int, shot_noise: float = 0.0
) -> dict[str, Runs]:
    """An external agent plays the pack for ``minutes``; its visits of each level, from the record."""
    out = {str(p): Runs() for p in paths}
    with tempfile.TemporaryDirectory() as folder:
        with local_birds_server(paths, record_dir=Path(folder), port=port, shot_noise=shot_noise) as (host, bound):
            proc = subprocess.Popen(
                shlex.split(command.format(host=host, port=bound, team=28888)),
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
            try:
                proc.wait(timeout=minutes * 60)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        for visit in folder_visits(Path(folder)):
            if visit.finished:  # the visit in progress when time ran out had no fair chance
                out[str(paths[visit.level - 1])].scores.append(visit.score)
    return out


def three_star(path: str) -> int:
    return json.loads(Path(path).read_text())["stars"][2]


def markdown(title: str, results: dict[str, dict[str, Runs]], names: list[str], paths: list[str]) -> str:
    lines = [
        f"### {title}",
        "",
        "| level | 3 stars | " + " | ".join(f"{n} pass / mean / std / median / IQR / min / max" for n in names) + " |",
        "|---|---|" + "---|" * len(names),
    ]
    for path in paths:
        cells = []
        for n in names:
            s = results[n][path].stats()
            cells.append(
                f"{s['passed']:.0%} / {s['mean']:.0f} / {s['std']:.0f} / {s['median']:.0f} / "
                f"{s['iqr']:.0f} / {s['min']:.0f} / {s['max']:.0f}"
            )
        lines.append(f"| {Path(path).stem} | {three_star(path)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def targets(results: dict[str, dict[str, Runs]], paths: list[str]) -> list[str]:
    def mean(n, p):
        return results[n][p].stats()["mean"]

    out = []
    for n in results:
        st = [results[n][p].stats() for p in paths]
        out.append(
            f"{n}: total of means {sum(s['mean'] for s in st):.0f}, levels passed in >= 90 % of runs "
            f"{sum(s['passed'] >= 0.9 for s in st)}/{len(paths)}, 3 stars reached (max) "
            f"{sum(s['max'] >= three_star(p) for s, p in zip(st, paths))}/{len(paths)}, "
            f"(median) {sum(s['median'] >= three_star(p) for s, p in zip(st, paths))}/{len(paths)}"
        )

    def total(name: str) -> float:
        return sum(mean(name, p) for p in paths)

    for a in ("angryber1", "angryber2"):
        for b in [n for n in results if n not in ("angryber1", "angryber2")]:
            if a in results:
                better = sum(mean(a, p) > mean(b, p) for p in paths)
                ratio = total(a) / max(1.0, total(b))
                out.append(f"{a} vs {b}: higher mean on {better}/{len(paths)} levels, total {ratio - 1:+.1%}")
    if "angryber1" in results and "angryber2" in results:
        out.append(f"angryber2 vs angryber1: total {total('angryber2') / max(1.0, total('angryber1')) - 1:+.1%}")
    return out


def held_out(count: int, folder: Path) -> list[str]:
    """The first ``count`` of the held-out generated levels (seeds 1000.., difficulties 1..5 in
    turn, arena/birds/training.py), never trained on."""
    return [str(p) for p in generated_levels(HELD_OUT_SEEDS[:count], folder)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--packs", nargs="+", default=["episode-1", "episode-2"])
    ap.add_argument("--agents", nargs="+", default=list(AGENTS), choices=AGENTS)
    ap.add_argument(
        "--model",
        action="append",
        default=[],
        metavar="VARIANT=FILE",
        help="an AngryBER model other than the shipped one, e.g. angryber2=model.npz",
    )
    ap.add_argument("--shots", type=int, default=SHOTS, help=f"a run's budget in shots (default {SHOTS})")
    ap.add_argument("--generated", type=int, default=20, help="generated levels to play too (0: none)")
    ap.add_argument("--external", metavar="CMD", help="an external agent's command line")
    ap.add_argument("--external-minutes", type=float, default=20.0, help="its play time per pack")
    ap.add_argument("--external-port", type=int, default=2004)
    ap.add_argument(
        "--shot-noise",
        type=float,
        default=0.0,
        metavar="DEG",
        help="the server's launch-angle noise (std, degrees; default 0: exact)",
    )
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--markdown", metavar="OUT.md", help="write the tables here too")
    args = ap.parse_args()
    models = dict(m.split("=", 1) for m in args.model)
    t0 = time.perf_counter()
    sections, report = [], []
    with tempfile.TemporaryDirectory() as gen_folder:
        sets = [(pack, [str(p) for p in level_paths([pack])]) for pack in args.packs]
        if args.generated:
            sets.append((f"{args.generated} generated levels", held_out(args.generated, Path(gen_folder))))
        for title, paths in sets:
            jobs = [
                (n, p, models.get(n), list(range(args.runs)), args.shots, args.shot_noise)
                for n in args.agents
                for p in paths
            ]
            results: dict[str, dict[str, Runs]] = {n: {} for n in args.agents}
            with ProcessPoolExecutor(args.workers) as pool:
                for name, path, runs in pool.map(level_runs, jobs):
                    results[name][path] = runs
            if args.external and not title.endswith("generated levels"):
                results["external"] = external_runs(
                    args.external, [Path(p) for p in paths], args.external_minutes, args.external_port, args.shot_noise
                )
            names = list(results)
            sections.append(markdown(title, results, names, paths))
            report.append(f"## {title}")
            report += targets(results, paths)
            for n in args.agents:
                d = [t for r in results[n].values() for t in r.decision_ms]
                v = [t for r in results[n].values() for t in r.vision_ms]
                report.append(
                    f"{n}: decision median {statistics.median(d):.1f} ms (p90 {np.percentile(d, 90):.1f}), "
                    f"vision median {statistics.median(v):.1f} ms ({statistics.median(v) / statistics.median(d):.0%})"
                )
    text = "\n\n".join(sections)
    print(text)
    print()
    print("\n".join(report))
    print(
        f"\n{time.perf_counter() - t0:.0f} s wall, {args.runs} runs per level and agent, {args.shots} shots a run, "
        f"shot noise {args.shot_noise:g} degrees"
    )
    if args.markdown:
        Path(args.markdown).write_text(text + "\n\n" + "\n".join(report) + "\n")


if __name__ == "__main__":
    main()
