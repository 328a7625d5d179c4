"""AngryBER's targets (the thesis' Sec. 7.4, Tables 7.2-7.3), measured by tournaments: for each
shot noise, the naive agent, AngryBER1, AngryBER2 and any external ``--extra-bot`` play
``--packs`` (default both episodes) and the held-out generated levels, ``--runs`` runs each,
and one table says which target holds (arena/birds/targets.py has the arithmetic).

The tournaments go through ``arena.tournament.run_tournament``, each in its own folder under
``-o`` (``noise-<deg>/baseline`` for the naive agent and the external bots, ``noise-<deg>/<models>``
for AngryBER), so a killed benchmark resumes where it stopped.

``--format`` (default both): ``per-level`` plays each level until it is won, one level after
another, as the thesis' training did; ``competition`` plays each pack as one AIBIRDS round of
3 minutes a level (63 for an episode), the agent picking its levels and the score of a level
its best, which is how the thesis measured Tables 7.2-7.3 (Sec. 7.4: "we have tried to comply
with the AIBIRDS competition rules ... a total time of 63 minutes for each episode"). Each
format gets its own tables (``noise-<deg>/<format>/...``; ``per-level`` keeps the old folders).

``--models shipped`` plays the shipped models; ``--models DIR`` plays every subfolder of DIR
that holds ``angryber1.npz`` and ``angryber2.npz`` (one per training seed, docs/agents.md
section 12) and reports the spread across seeds of AngryBER2's lead over AngryBER1.
``--compare-departure`` also plays each AngryBER with its retry departure switched off
(``-plain``: plain UCB on every attempt, docs/agents.md section 10), to judge it against
what shot noise alone gives. The median decision time is measured as benchmarks/agents.py
measures it, on ``--timing-levels`` levels of the first pack, one run each.

    python benchmarks/angryber.py -o OUT [--runs 30] [--shot-noise 0,0.5,1] [--models shipped|DIR]
        [--packs episode-1 episode-2] [--held-out 20] [--extra-bot LABEL=cmd:CMD] [--extra-runs N]
        [--compare-departure] [--format per-level,competition]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

for _threads in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_threads, "1")

sys.path.insert(0, str(Path(__file__).resolve().parent))
from agents import level_runs  # noqa: E402 (benchmarks/agents.py: the decision timing)

from arena.birds.targets import A1, A2, NAIVE, Scores, bot_table, check_table, checks, seed_spread  # noqa: E402
from arena.birds.training import HELD_OUT_SEEDS, generated_levels  # noqa: E402
from arena.bots.angryber.agent import shipped_model  # noqa: E402
from arena.tournament import Bot, TournamentConfig, parse_bots, run_tournament  # noqa: E402
from arena.tournament.config import pack_label, pack_levels  # noqa: E402

TARGET_NOISE = 0.5  # the targets are stated at this shot noise (degrees)
AGENT = '''"""{variant} from {model}, retry departure {state} (written by benchmarks/angryber.py)."""

from arena.bots.angryber.agent import AngryBER


class Trained(AngryBER):
    def __init__(self, seed: int = 0):
        loaded = AngryBER.load({model!r}, seed=seed)
        super().__init__(loaded.ensemble, seed, departure={departure})
'''


def model_sets(spec: str) -> dict[str, Path | None]:
    """``shipped`` -> {"shipped": None}; a folder -> each subfolder with both models."""
    if spec == "shipped":
        return {"shipped": None}
    found = {d.name: d for d in sorted(Path(spec).iterdir()) if all((d / f"{v}.npz").exists() for v in (A1, A2))}
    if not found:
        raise SystemExit(f"--models {spec}: no subfolder holds {A1}.npz and {A2}.npz")
    return found


def angryber_bots(out: Path, name: str, folder: Path | None, departure: bool) -> list[Bot]:
    """AngryBER1 and AngryBER2 of a model set (without the retry departure: their -plain twins):
    ours by name for the shipped models, else a small agent file under ``out/agents`` that
    loads the model."""
    bots = []
    for variant in (A1, A2):
        label = variant if departure else f"{variant}-plain"
        if folder is None and departure:
            bots.append(Bot(variant))
            continue
        model = str((folder / f"{variant}.npz").resolve()) if folder else str(shipped_model(variant))
        path = out / "agents" / f"{name}-{label}.py"
        path.parent.mkdir(parents=True, exist_ok=True)
        state = "on" if departure else "off"
        path.write_text(AGENT.format(variant=variant, model=model, state=state, departure=departure))
        bots.append(Bot(label, agent=f"{path}:Trained"))
    return bots


def decision_median(packs: list[str], levels: int, models: Path | None, noise: float) -> float:
    """AngryBER2's median decision time (ms) over one run of the first ``levels`` levels of the
    first pack, as benchmarks/agents.py times it."""
    model = str(models / f"{A2}.npz") if models else None
    times = []
    for path in pack_levels(packs[0])[:levels]:
        _, _, runs = level_runs((A2, str(path), model, [0], 18, noise))
        times += runs.decision_ms
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", required=True, metavar="DIR", help="the tournaments' folders (resumable)")
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--shot-noise", default="0,0.5,1", metavar="DEG,...", help="shot noise levels (degrees)")
    ap.add_argument("--models", default="shipped", metavar="shipped|DIR", help="a folder of per-seed model folders")
    ap.add_argument("--packs", nargs="+", default=["episode-1", "episode-2"], help="e.g. episode-1:1-5")
    ap.add_argument("--held-out", type=int, default=20, help="held-out generated levels to play (0: none)")
    ap.add_argument("--extra-bot", action="append", default=[], metavar="LABEL=cmd:CMD", help="an external bot")
    ap.add_argument("--extra-runs", type=int, default=0, help="runs of the external bots (0: --runs)")
    ap.add_argument("--compare-departure", action="store_true", help="also play AngryBER without its retry departure")
    ap.add_argument("--timing-levels", type=int, default=10, help="levels timed for the decision time (0: none)")
    ap.add_argument("--format", default="per-level,competition", metavar="F,...", help="tournament formats")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--markdown", metavar="OUT.md", help="write the tables here too")
    args = ap.parse_args()
    out = Path(args.out)
    noises = [float(v) for v in args.shot_noise.split(",")]
    formats = args.format.split(",")
    sets = model_sets(args.models)
    extras = [b for spec in args.extra_bot for b in parse_bots(spec)]
    packs = list(args.packs)
    episodes = [pack_label(p) for p in packs]
    held_out = None
    if args.held_out:
        folder = out / "held-out"
        generated_levels(HELD_OUT_SEEDS[: args.held_out], folder)
        packs.append(str(folder))
        held_out = pack_label(str(folder))
    t0 = time.perf_counter()
    text = []

    def tournament(bots: list[Bot], noise: float, form: str, where: Path, runs: int = args.runs) -> list:
        config = TournamentConfig(
            tuple(bots), tuple(packs), runs, args.seed, shot_noise=noise, workers=args.workers, format=form
        )
        return run_tournament(config, where, chart=".png").rows

    for noise, form in ((n, f) for n in noises for f in formats):
        where = out / f"noise-{noise:g}" / ("" if form == "per-level" else form)
        base = tournament([Bot(NAIVE)], noise, form, where / "baseline")
        if extras:  # a tournament of their own: they play in real time, so fewer runs may do
            base += tournament(extras, noise, form, where / "external", args.extra_runs or args.runs)
        per_set = {}
        for name, folder in sets.items():
            rows = tournament(angryber_bots(out, name, folder, True), noise, form, where / name)
            if args.compare_departure:  # a tournament of their own, so that the one above resumes
                rows += tournament(angryber_bots(out, name, folder, False), noise, form, where / f"{name}-plain")
            per_set[name] = Scores(base + rows)
        first = next(iter(sets.values()))
        timing = None
        if args.timing_levels and form == formats[0]:
            timing = decision_median(args.packs, args.timing_levels, first, noise)
        for name, scores in per_set.items():
            text.append(f"## shot noise {noise:g} degrees, {form} format, models {name}, {args.runs} runs")
            text.append(bot_table(scores, scores.bots, episodes, held_out))
            text.append(
                check_table(checks(scores, episodes, held_out, [b.name for b in extras], timing, form == "competition"))
            )
            if args.compare_departure:
                text.append(departure_table(scores, episodes))
        if len(per_set) > 1:
            head = f"## shot noise {noise:g} degrees, {form} format"
            text.append(f"{head}: AngryBER2 - AngryBER1 across {len(per_set)} training seeds")
            text.append(check_table([seed_spread(per_set, pack).check() for pack in episodes]))
    footer = (
        f"{time.perf_counter() - t0:.0f} s wall; the targets are stated at {TARGET_NOISE:g} degrees; "
        f"counts of 42 levels are scaled to the levels played"
    )
    print("\n\n".join(text) + "\n\n" + footer)
    if args.markdown:
        Path(args.markdown).write_text("\n\n".join(text) + "\n\n" + footer + "\n")


def departure_table(scores: Scores, episodes: list[str]) -> str:
    """Each AngryBER's totals with the retry departure and without it (``-plain``)."""
    lines = ["| bot | " + " | ".join(f"{p} on / off" for p in episodes) + " |", "|---|" + "---|" * len(episodes)]
    for bot in (A1, A2):
        cells = [f"{scores.total(bot, [p]):.0f} / {scores.total(f'{bot}-plain', [p]):.0f}" for p in episodes]
        lines.append(f"| {bot} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
