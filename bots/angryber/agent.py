"""AngryBER, the thesis' Algorithm 7.2, as an agent that plays through the socket.

For every bird on the sling:

1. the scene's objects (our vision's :class:`~vision.scene.Scene` of the screenshot);
2. the scene tree and its features (Alg. 7.1, Sec. 7.3.2: :mod:`bots.angryber.tree`,
   :mod:`bots.angryber.features`), the variant's three columns;
3. the feasible nodes, each with the shot that reaches it (Sec. 7.3.3,
   :mod:`bots.angryber.feasibility`);
4. the target by UCB over the feasible nodes' regressors (Eq. 7.3.10,
   :meth:`Ensemble.choose`), the regressor being the node's (target class, bird);
5. the tap time (Sec. 7.3.5, :mod:`bots.angryber.tap`);
6. the shot, and the score it earned;
7. online learning of the chosen regressor (Eqs. 7.3.14-7.3.15, :meth:`Ensemble.update`).

When no node is feasible (everything sheltered behind hills, say) the agent shoots as
the naive agent's fallback does (a reachable pig, else the farthest reachable point
towards the pigs) and learns nothing from that shot.

One departure, for our simulator's sake. The real game is noisy: the same shot played
again lands differently, so an agent that stays on a level until it is won (Sec. 7.4)
meets new outcomes on each retry. Our simulator is exact, and for red and black birds
nothing in Algorithm 7.2 is random, so a lost attempt would be replayed shot for shot for
ever. On a retry of a level (its second attempt on, also when the agent comes back to it
after other levels, as in a competition round) the agent therefore

- does not shoot, as its k-th shot, a node by a trajectory it shot it with as its k-th
  shot in an earlier attempt of the level (a node within ``SAME_NODE_PX`` of it): it takes
  the same node by its other trajectory (low for high, high for low) when that reaches it
  (the node's UCB value is the same), else the feasible node of the next largest UCB value,
  while there is one;
- moves its aim point by up to ``RETRY_JITTER_PX`` in each direction, inside the chosen
  node, drawn from its seeded generator.

``departure=False`` switches both off: every attempt plays plain UCB (Eq. 7.3.10), as the
thesis' agent does, for judging the departure against what shot noise alone gives
(docs/agents.md, section 10).

>>> from arena.bots.angryber.basis import GaussianBasis
>>> import numpy as np
>>> agent = AngryBER.untrained("angryber2", GaussianBasis(np.zeros((1, 3)), np.ones((1, 3))))
>>> agent.name, agent.ensemble.N
('angryber2', 0)
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from arena.bots.agent import Decision, Observation, Outcome
from arena.bots.angryber.basis import GaussianBasis
from arena.bots.angryber.ensemble import BIRDS, Ensemble, ranking
from arena.bots.angryber.feasibility import Target, feasible_targets, other_trajectory
from arena.bots.angryber.features import VARIANTS, features, variant_features
from arena.bots.angryber.tap import tap_time
from arena.bots.angryber.tree import SceneTree, build_tree
from arena.bots.planner import Release, TrajectoryPlanner, reachable_aim, shootable
from arena.vision.scene import Point, Scene, Sling

DEFAULT_BIRD = "red"  # a sling bird of no known colour is planned for as a red one
RETRY_JITTER_PX = 10.0  # on a retry, the aim moves this far at most (each axis, inside the node)
SAME_NODE_PX = 15.0  # a node whose centre is this near one shot before counts as the same node
Shooting = tuple[float, float, str]  # a node's centre and the trajectory it was shot by


def shipped_model(variant: str) -> Path:
    """The trained model that ships with the package for ``variant``."""
    return Path(str(resources.files("arena.bots.angryber") / "models" / f"{variant}.npz"))


@dataclass(frozen=True)
class Deliberation:
    """Everything one decision looked at: the tree, every node's four features, the
    feasible targets with their regressor's predicted score, predictive variance and UCB
    value (Eqs. 7.3.7-7.3.10), and the index of the chosen target (None: no target)."""

    bird: str
    tree: SceneTree
    features: np.ndarray
    targets: tuple[Target, ...]
    mean: np.ndarray
    variance: np.ndarray
    ucb: np.ndarray
    chosen: int | None


class AngryBER:
    """AngryBER1 (features x1, x2, x3) or AngryBER2 (x1, x2, x4) over a learned ensemble."""

    def __init__(
        self, ensemble: Ensemble, seed: int | None = 0, planner: TrajectoryPlanner | None = None, departure: bool = True
    ):
        if ensemble.variant not in VARIANTS:
            raise ValueError(f"the model is for {ensemble.variant!r}, not an AngryBER variant ({', '.join(VARIANTS)})")
        if ensemble.basis.D != len(VARIANTS[ensemble.variant]):
            raise ValueError(
                f"the model's basis has {ensemble.basis.D} features, {ensemble.variant} uses "
                f"{len(VARIANTS[ensemble.variant])}"
            )
        self.ensemble = ensemble
        self.name = ensemble.variant
        self.planner = planner or TrajectoryPlanner()
        self.departure = departure  # on a retry: no lost shot repeated, the aim jittered (module doc)
        self.rng = random.Random(seed)
        self._pending: tuple[str, str, np.ndarray, str] | None = None  # the last shot's arm and features
        self._attempt = 0  # of the current level, 1 for the first
        self._shot_nodes: dict[int, list[Shooting]] = {}  # k -> the nodes shot k-th (centre, trajectory)
        self._attempts: dict[int, int] = {}  # level -> its attempts so far, over every visit
        self._nodes: dict[int, dict[int, list[Shooting]]] = {}  # level -> its _shot_nodes

    @classmethod
    def untrained(
        cls, variant: str, basis: GaussianBasis, seed: int | None = 0, by_trajectory: bool = False
    ) -> AngryBER:
        """A fresh agent: every regressor at its prior (Eq. 7.3.4); ``by_trajectory``: one per
        (target class, bird, trajectory), each node's low and high shot an arm of its own."""
        return cls(Ensemble(basis, variant=variant, by_trajectory=by_trajectory), seed)

    @classmethod
    def load(cls, path: str | Path, seed: int | None = 0, departure: bool = True) -> AngryBER:
        """An agent that goes on from a saved model (``save``)."""
        return cls(Ensemble.load(path), seed, departure=departure)

    def save(self, path: str | Path) -> None:
        self.ensemble.save(path)

    # -- Algorithm 7.2 ------------------------------------------------------------------

    def deliberate(self, scene: Scene) -> Deliberation:
        """Steps 1-5 of Algorithm 7.2 without shooting (also what ``arena angryber explain`` shows)."""
        bird = scene.sling_bird.colour if scene.sling_bird and scene.sling_bird.colour in BIRDS else DEFAULT_BIRD
        tree = build_tree(scene.objects)
        x = features(tree)
        targets = tuple(feasible_targets(tree, scene, self.planner, bird)) if scene.sling else ()
        if self.ensemble.by_trajectory:  # each node by each trajectory that reaches it, an arm of its own
            others = (other_trajectory(t, scene, self.planner) for t in targets)
            targets = tuple(u for t, o in zip(targets, others) for u in (t, o) if u is not None)
        if not targets:
            empty = np.zeros(0)
            return Deliberation(bird, tree, x, (), empty, empty, empty, None)
        xv = variant_features(x, self.name)
        candidates = [(t.node.target_class, bird, xv[t.node.id], t.trajectory) for t in targets]
        return Deliberation(bird, tree, x, targets, *self.ensemble.assess(candidates))

    def level_started(self, level: int) -> None:
        self._pending = None
        self._attempt = self._attempts[level] = self._attempts.get(level, 0) + 1
        self._shot_nodes = self._nodes.setdefault(level, {})

    def act(self, observation: Observation) -> Decision | None:
        scene = observation.scene
        sling = scene.sling
        if sling is None:
            return None
        d = self.deliberate(scene)
        if d.chosen is None:
            self._pending = None
            return self._fallback(scene, sling, d.bird)
        k, target = self._untried(scene, d, d.chosen, observation.shots)
        self._shot_nodes.setdefault(observation.shots, []).append((*target.node.centre, target.trajectory))
        retry = self.departure and self._attempt > 1
        aim, release = self._jittered(sling, target) if retry else (target.aim, target.release)
        hit = self.planner.first_hit(scene, release)
        tap = tap_time(d.bird, self.planner, sling, release, aim, hit.point if hit else None, self.rng)
        node, retried = target.node, target is not d.targets[d.chosen]
        self._pending = (node.target_class, d.bird, variant_features(d.features, self.name)[node.id], target.trajectory)
        note = (
            f"{node.name} {node.target_class} at ({aim[0]:.0f}, {aim[1]:.0f}), "
            f"{target.trajectory}{', egg' if target.egg else ''}, {d.bird} tap {tap} ms, "
            f"UCB {d.ucb[k]:.0f} of {len(d.targets)} feasible{', retry: next choice' if retried else ''}"
        )
        return Decision(release.shot(sling, tap), aim, note)

    def _untried(self, scene: Scene, d: Deliberation, chosen: int, shot: int) -> tuple[int, Target]:
        """The UCB choice ``chosen`` and its target, or on a retry the first of the feasible targets in
        UCB order, each followed by its node's other trajectory, that was not this attempt's
        ``shot``-th in an earlier attempt (the choice if all were)."""
        tried = self._shot_nodes.get(shot, [])
        if not self.departure or self._attempt == 1 or not tried:
            return chosen, d.targets[chosen]
        for i in ranking(d.ucb, d.mean):  # the choice first
            cx, cy = d.targets[i].node.centre
            shot_by = {way for x, y, way in tried if math.hypot(cx - x, cy - y) <= SAME_NODE_PX}
            if d.targets[i].trajectory not in shot_by:
                return int(i), d.targets[i]
            other = other_trajectory(d.targets[i], scene, self.planner) if len(shot_by) < 2 else None
            if other is not None and other.trajectory not in shot_by:
                return int(i), other
        return chosen, d.targets[chosen]

    def _jittered(self, sling: Sling, target: Target) -> tuple[Point, Release]:
        """The target's aim moved by up to RETRY_JITTER_PX each way (inside the node's
        extent), with the release of the same trajectory to it; the target's own if the
        planner has none."""
        x0, y0, x1, y1 = target.node.extent
        ax, ay = target.aim
        dx, dy = (self.rng.uniform(-RETRY_JITTER_PX, RETRY_JITTER_PX) for _ in range(2))
        aim = (min(max(ax + dx, x0), x1), ay if target.egg else min(max(ay + dy, y0), y1))  # an egg drops from ay
        releases = self.planner.release_points(sling, aim)
        k = 1 if target.trajectory == "high" else 0
        if len(releases) > k and shootable(sling, releases[k]):
            return aim, releases[k]
        return target.aim, target.release

    def observe(self, outcome: Outcome) -> None:
        """Eqs. 7.3.14-7.3.15: the chosen regressor learns the shot's score."""
        if self._pending is not None:
            c, b, x, way = self._pending
            self.ensemble.update(c, b, x, outcome.reward, way)
            self._pending = None

    def _fallback(self, scene: Scene, sling: Sling, bird: str) -> Decision | None:
        """No feasible node: the low release to the first reachable pig, else to the farthest
        reachable point towards the pigs; a tap by the bird's rule."""
        pigs = [p.centre for p in scene.pigs]
        found = reachable_aim(self.planner, sling, pigs, pigs)
        if found is None:
            return None
        aim, releases, at_pig = found
        what = "pig (no feasible node)" if at_pig else "farthest reachable point"
        release = releases[0]
        hit = self.planner.first_hit(scene, release)
        tap = tap_time(bird, self.planner, sling, release, aim, hit.point if hit else None, self.rng)
        return Decision(
            release.shot(sling, tap), aim, f"{what} at ({aim[0]:.0f}, {aim[1]:.0f}), low, {bird} tap {tap} ms"
        )
