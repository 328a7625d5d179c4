"""AngryBER's basis functions and its training (thesis Secs. 7.3.4 and 7.4).

:func:`sample_features` collects node features from many scenes of our levels (each level
at rest and after a few random shots, seen through our vision exactly as the agent sees
them), which :class:`arena.bots.angryber.basis.GaussianBasis` clusters (agglomerative,
standardised Euclidean distance) into M = 150 functions per variant.

:func:`train` runs the thesis' training procedure (Sec. 7.4): complete passes over the
levels, staying on a level until it is won (up to ``retries`` restarts), the agent
learning online after every shot, against a server of our own in this process. The
model is saved after every pass, so a killed training keeps every finished pass.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from functools import partial
from pathlib import Path

import numpy as np

from arena.birds.levels import generate_one, generated_path
from arena.birds.solver import Budget
from arena.bots.angryber.agent import AngryBER, shipped_model
from arena.bots.angryber.basis import GaussianBasis
from arena.bots.angryber.features import VARIANTS, features, variant_features
from arena.bots.angryber.tree import build_tree
from arena.bots.play import LevelResult, play
from arena.files import level_paths, number_range, parse_levels
from arena.local import local_birds_server
from arena.sim.birds import PLAYING, Shot, World, load_any
from arena.sim.birds.render import screenshot
from arena.vision import segment

SHOTS_PER_LEVEL = 3  # random shots after the scene at rest, for the basis sample
SAMPLE_SEEDS = 4  # passes over the levels, each with its own random shots
BASIS_SIZE = 150  # M (Sec. 7.3.4)
TRAIN_RETRIES = 10  # restarts of a lost level before training moves on
GENERATED = "generated:"  # a level reference: generated:A-B, the generated levels of seeds A..B
DIFFICULTIES = (1, 2, 3, 4, 5)  # seed s gets DIFFICULTIES[s % 5]
HELD_OUT_SEEDS = range(1000, 1020)  # the generated test levels, never trained on


def parse_seed_range(text: str) -> range:
    """The seeds ``A-B`` (both included) or ``A`` names.

    >>> parse_seed_range("0-41"), parse_seed_range("7")
    (range(0, 42), range(7, 8))
    """
    return number_range(text, 0, "seed")


def parse_difficulties(text: str) -> tuple[int, ...]:
    """Difficulties ``1-5``, ``3`` or ``1,3,5`` (each 1..5), taken in turn by seed."""
    out = tuple(parse_levels(text))
    if max(out) > max(DIFFICULTIES):
        raise ValueError(f"{text!r}: a difficulty is 1..{max(DIFFICULTIES)}")
    return out


def difficulty_of(seed: int, difficulties: tuple[int, ...] = DIFFICULTIES) -> int:
    return difficulties[seed % len(difficulties)]


def generated_levels(seeds: range, folder: Path, difficulties: tuple[int, ...] = DIFFICULTIES) -> list[Path]:
    """The generated levels of ``seeds`` (in seed order), written to ``folder`` unless they are
    there already (``arena levels generate`` writes the same files, docs/level-format.md)."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for seed in seeds:
        d = difficulty_of(seed, difficulties)
        path = generated_path(folder, d, seed)
        if not path.exists():
            generate_one((seed, d, Budget(), folder))
        paths.append(path)
    return paths


def training_seeds(text: str) -> range:
    """The seeds of ``generated:A-B``; a ValueError if they reach into the held-out set."""
    seeds = parse_seed_range(text.removeprefix(GENERATED))
    if seeds.start < HELD_OUT_SEEDS.stop and HELD_OUT_SEEDS.start < seeds.stop:
        raise ValueError(
            f"{text}: seeds {HELD_OUT_SEEDS.start}-{HELD_OUT_SEEDS.stop - 1} are the held-out test set, "
            "never trained on; choose a range outside them"
        )
    return seeds


def training_levels(refs: list[str], folder: Path, difficulties: tuple[int, ...] = DIFFICULTIES) -> list[Path]:
    """The levels of ``refs``: packs, folders and files, and ``generated:A-B`` ranges (generated
    into ``folder``), in order."""
    out: list[Path] = []
    for ref in refs:
        if ref.startswith(GENERATED):
            out += generated_levels(training_seeds(ref), folder, difficulties)
        else:
            out += level_paths([ref])
    return list(dict.fromkeys(out))


def basis_path(variant: str, folder: Path | None = None) -> Path:
    """Where the basis of ``variant`` lives (default: the package's models folder)."""
    return (folder or shipped_model(variant).parent) / f"{variant}-basis.npz"


def sample_features(paths: list[Path], seeds: int = SAMPLE_SEEDS, shots: int = SHOTS_PER_LEVEL) -> np.ndarray:
    """Every tree node's (x1, x2, x3, x4) in the scenes our vision sees of ``paths``: each
    level at rest, then after each of ``shots`` random full-drag shots (release angle
    uniform in 5..70 degrees), for ``seeds`` seeds."""
    rows = []
    for seed in range(seeds):
        rng = np.random.default_rng(seed)
        for path in paths:
            world = World(load_any(path), seed=seed)
            for k in range(shots + 1):
                if seed == 0 or k > 0:  # the scene at rest once
                    rows.append(features(build_tree(segment(screenshot(world)).objects)))
                if k == shots or world.state != PLAYING or not world.waiting:
                    break
                cam = world.camera
                theta, length = math.radians(rng.uniform(5, 70)), 10 * cam.sling_box[3]
                world.shoot(
                    Shot(*cam.reference_point, round(-length * math.cos(theta)), round(length * math.sin(theta)))
                )
    return np.concatenate(rows) if rows else np.zeros((0, 4))


def fit_bases(
    X: np.ndarray, size: int = BASIS_SIZE, folder: Path | None = None
) -> Iterator[tuple[str, GaussianBasis, Path]]:
    """Each variant's basis of ``size`` functions fitted to the node features ``X`` and
    saved (default: the package's models folder); yields (variant, basis, path)."""
    if folder:
        folder.mkdir(parents=True, exist_ok=True)
    for variant in VARIANTS:
        basis = GaussianBasis.fit(variant_features(X, variant), size)
        path = basis_path(variant, folder)
        basis.save(path)
        yield variant, basis, path


def start_agent(
    variant: str, seed: int, model: str | None = None, basis: str | None = None, by_trajectory: bool = False
) -> AngryBER:
    """The agent training goes on from: ``model``, else an untrained one on ``basis``
    (default: the package's basis of ``variant``), split by trajectory with ``by_trajectory``."""
    if model:
        agent = AngryBER.load(model, seed=seed)
        if agent.name != variant:
            raise ValueError(f"--model {model} is an {agent.name} model, not {variant}")
        return agent
    return AngryBER.untrained(variant, GaussianBasis.load(basis or basis_path(variant)), seed, by_trajectory)


def train(
    agent: AngryBER,
    paths: list[Path],
    passes: int,
    out: Path,
    seed: int = 0,
    retries: int = TRAIN_RETRIES,
    log: Callable[[int, str], None] | None = None,
    shot_noise: float = 0.0,
) -> Iterator[list[LevelResult]]:
    """Sec. 7.4's passes over ``paths``; after each, the model is saved to ``out`` and the
    pass's level results are yielded. ``log(pass, line)`` gets a line per shot. ``shot_noise``
    (degrees) makes the server's game noisy, as the real game is (docs/protocol.md, section 7)."""
    out.parent.mkdir(parents=True, exist_ok=True)
    with local_birds_server(paths, seed=seed, shot_noise=shot_noise) as (host, port):
        for k in range(1, passes + 1):
            results = play(agent, host, port, retries=retries, log=partial(log, k) if log else None)
            agent.save(out)
            yield results
