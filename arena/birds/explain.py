"""What AngryBER sees and decides in one screenshot (``arena angryber explain``).

Prints the scene tree like the thesis' Table 7.1 (node, level, type, x1..x4) with, per
node, whether it is feasible and by which trajectory (low, high; "egg" for the white
bird's drop), the plays ``n`` of its regressor, the regressor's predicted score (mean),
predictive standard deviation and UCB value (Eq. 7.3.10), the chosen node marked; then
the sling bird, N (total plays) and the shot the agent would send (drag, tap).

:func:`draw` writes the screenshot with the tree over it, like the thesis' Fig. 7.7:
each node's extent box with its name, the parent-child edges between node centres, the
virtual root (a point above the roofs) with its edges, infeasible nodes and their edges
faded (drawn at ``FADED`` opacity, dashed), and the chosen release's predicted path up to
its first collision, with the aim point.

:func:`explain` returns the same facts as plain data (the command's ``--json`` object); an
infinite UCB (an unplayed regressor: ``plays`` 0) is ``None`` there.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from arena.bots.agent import Observation
from arena.bots.angryber.agent import AngryBER, Deliberation, shipped_model
from arena.bots.angryber.ensemble import ranking
from arena.bots.planner import Release, TrajectoryPlanner
from arena.vision.draw import COLOURS
from arena.vision.draw import draw as draw_scene
from arena.vision.scene import Scene

DEFAULT_VARIANT = "angryber2"
FADED = 0.35  # opacity of infeasible nodes and their edges in the drawing
ROOT_RISE_PX = 40  # the virtual root's height above the highest roof's top

# vision.draw's colours by AngryBER's target class; ice lighter, to stand out from the tree's edges
_COLOUR = {**COLOURS, "rolling_wood": COLOURS["wood"], "rolling_stone": COLOURS["stone"], "ice": (0, 160, 255)}
_EDGE, _PATH, _AIM = (40, 40, 40), (255, 230, 0), (255, 60, 0)


def load_agent(model: str | None, variant: str | None) -> tuple[AngryBER, str]:
    """The agent to explain and a line saying where its model came from."""
    if model:
        agent, where = AngryBER.load(model), f"model {model}"
    else:
        shipped = shipped_model(variant or DEFAULT_VARIANT)
        agent, where = AngryBER.load(shipped), f"shipped model {shipped.name}"
    if variant is not None and agent.name != variant:
        raise ValueError(f"--model {model} is an {agent.name} model, not {variant}")
    return agent, where


def explain(agent: AngryBER, scene: Scene, frame: np.ndarray) -> tuple[Deliberation, dict]:
    """The agent's deliberation over one screenshot and everything ``explain`` reports
    about it as plain data (the ``--json`` object)."""
    d = agent.deliberate(scene)
    seen = scene.sling_bird is not None and scene.sling_bird.colour == d.bird
    facts: dict = {
        "variant": agent.name,
        "bird": d.bird,
        "bird_seen": seen,
        "N": agent.ensemble.N,
        "C": agent.ensemble.C,
        "sling": scene.sling is not None,
        "reason": scene.reason,
        "complete_size": d.tree.complete_size,
        "roofs": [d.tree[i].name for i in d.tree.roofs],
    }
    slot = {}  # node -> its target of the largest UCB value (a node has two when split by trajectory)
    for k in ranking(d.ucb, d.mean)[::-1]:
        slot[d.targets[k].node.id] = int(k)
    nodes = []
    for node in d.tree:
        row = {
            "name": node.name,
            "level": node.level,
            "type": node.target_class,
            "extent": [round(v, 1) for v in node.extent],
            "parents": [d.tree[p].name for p in node.parents],
            "children": [d.tree[c].name for c in node.children],
            **{f"x{j + 1}": round(float(d.features[node.id, j]), 3) for j in range(4)},
            "feasible": node.id in slot,
            "chosen": d.chosen is not None and slot.get(node.id) == d.chosen,
        }
        if node.id in slot:
            k, t = slot[node.id], d.targets[slot[node.id]]
            row.update(
                trajectory=t.trajectory,
                egg=t.egg,
                aim=[round(v, 1) for v in t.aim],
                drag=list(t.release.drag),
                plays=agent.ensemble.regressor(node.target_class, d.bird, t.trajectory).n,
                mean=float(d.mean[k]),
                std=math.sqrt(max(float(d.variance[k]), 0.0)),
                ucb=float(d.ucb[k]) if math.isfinite(d.ucb[k]) else None,
            )
        nodes.append(row)
    facts["nodes"] = nodes
    decision = agent.act(Observation(frame, scene, 1, 0)) if scene.sling is not None else None
    facts["shot"] = (
        None
        if decision is None
        else {
            "node": d.targets[d.chosen].node.name if d.chosen is not None else None,
            "drag": list(decision.shot[2:4]),
            "tap_ms": decision.shot[5],
            "aim": [round(v, 1) for v in decision.target] if decision.target else None,
            "note": decision.note,
        }
    )
    return d, facts


def table(facts: dict) -> str:
    """The nodes as the thesis' Table 7.1, with the decision's columns."""
    head = (
        f"{'Node':6} {'Level':>5}  {'Type':13} {'x1':>7} {'x2':>6} {'x3':>7} {'x4':>6}  "
        f"{'Feasible':8} {'Trajectory':10} {'n':>4} {'Mean':>8} {'Std':>7} {'UCB':>8}"
    )
    lines = [head, "-" * len(head)]
    for r in facts["nodes"]:
        cells = (
            f"{r['name']:6} {r['level']:>5}  {r['type']:13} {r['x1']:>7.0f} {r['x2']:>6.3f} {r['x3']:>7.0f} "
            f"{r['x4']:>6.3f}  "
        )
        if r["feasible"]:
            ucb = "inf" if r["ucb"] is None else f"{r['ucb']:.0f}"
            path = r["trajectory"] + (" egg" if r["egg"] else "")
            cells += f"{'yes':8} {path:10} {r['plays']:>4} {r['mean']:>8.0f} {r['std']:>7.0f} {ucb:>8}"
            cells += "  <- chosen" if r["chosen"] else ""
        else:
            cells += f"{'no':8} {'-':10} {'-':>4} {'-':>8} {'-':>7} {'-':>8}"
        lines.append(cells)
    return "\n".join(lines)


def describe(facts: dict, origin: str) -> str:
    """The readable report: the agent, the table, the bird, N and the shot."""
    out = [f"{facts['variant']}: {origin}"]
    if not facts["sling"]:
        out.append(f"no sling in the screenshot ({facts['reason'] or 'nothing found'}): nothing to decide")
    nodes = facts["nodes"]
    feasible = [r for r in nodes if r["feasible"]]
    out.append(
        f"scene tree: {len(nodes)} nodes ({facts['complete_size']} before the reduction), virtual root "
        f"over {', '.join(facts['roofs'])}; {len(feasible)} feasible"
        if nodes
        else "scene tree: empty"
    )
    if nodes:
        out += ["", table(facts), ""]
    if facts["sling"]:
        bird = facts["bird"] + ("" if facts["bird_seen"] else " (no bird of a known colour seen: planned as one)")
        out.append(f"sling bird: {bird}; N = {facts['N']} plays; C = {facts['C']:g}")
    if any(r["ucb"] is None for r in feasible):
        out.append(
            "UCB inf: the node's regressor (type, bird) has never been played (n = 0), so Eq. 7.3.10's "
            "exploration term is infinite; ties go to the larger mean, then the first node"
        )
    shot = facts["shot"]
    if shot is not None:
        what = f"chosen: {shot['node']}" if shot["node"] else "no feasible node: the fallback shot"
        out.append(f"{what}: drag ({shot['drag'][0]}, {shot['drag'][1]}), tap {shot['tap_ms']} ms ({shot['note']})")
    elif facts["sling"]:
        out.append("no shot: nothing to aim at (no feasible node and no pig)")
    return "\n".join(out)


def draw(
    frame: np.ndarray,
    scene: Scene,
    d: Deliberation,
    release: Release | None,
    aim: tuple | None,
    planner: TrajectoryPlanner,
) -> np.ndarray:
    """``frame`` (RGB) with the objects' outlines, the tree and the chosen path drawn over it."""
    out = draw_scene(frame, scene, labels=False)
    faded = out.copy()
    feasible = {t.node.id for t in d.targets}
    chosen = d.targets[d.chosen].node.id if d.chosen is not None else None
    roofs = [d.tree[i] for i in d.tree.roofs]
    root = None
    if roofs:
        top = min(n.extent[1] for n in roofs)
        root = (round(float(np.mean([n.centre[0] for n in roofs]))), max(6, round(top - ROOT_RISE_PX)))
    for node in d.tree:  # edges first, boxes over them
        layer = out if node.id in feasible else faded
        ends = [d.tree[p].centre for p in node.parents] or ([root] if root else [])
        for p in ends:
            _line(layer, p, node.centre, _EDGE, dashed=node.id not in feasible)
    for node in d.tree:
        layer = out if node.id in feasible else faded
        x0, y0, x1, y1 = (round(v) for v in node.extent)
        colour = _COLOUR.get(node.target_class, _EDGE)
        if node.id in feasible:
            cv2.rectangle(layer, (x0, y0), (x1, y1), colour, 2 if node.id == chosen else 1)
        else:
            for a, b in (((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))):
                _line(layer, a, b, colour, dashed=True)
        cv2.putText(layer, node.name, (x0, max(8, y0 - 2)), cv2.FONT_HERSHEY_PLAIN, 0.7, colour, 1, cv2.LINE_AA)
    out = cv2.addWeighted(faded, FADED, out, 1 - FADED, 0)
    if root:
        cv2.circle(out, root, 4, _EDGE, -1)
        cv2.putText(out, "root", (root[0] + 6, root[1] + 4), cv2.FONT_HERSHEY_PLAIN, 0.8, _EDGE, 1, cv2.LINE_AA)
    if release is not None and scene.sling is not None:
        hit = planner.first_hit(scene, release)
        x_end = hit.point[0] if hit else out.shape[1] - 1
        pts = [(x, y) for x, y in planner.path(scene.sling, release, x_end) if 0 <= y < out.shape[0]]
        if len(pts) > 1:
            cv2.polylines(out, [np.round(np.array(pts)).astype(np.int32)], False, _PATH, 2, cv2.LINE_AA)
        if aim is not None:
            cv2.drawMarker(out, (round(aim[0]), round(aim[1])), _AIM, cv2.MARKER_TILTED_CROSS, 12, 2)
    return out


def _line(img: np.ndarray, a, b, colour, dashed: bool, dash: float = 4.0) -> None:
    """A line from ``a`` to ``b``, dashed (``dash`` px on, ``dash`` off) or solid."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if not dashed:
        cv2.line(img, tuple(np.round(a).astype(int)), tuple(np.round(b).astype(int)), colour, 1, cv2.LINE_AA)
        return
    length = float(np.hypot(*(b - a)))
    for s in np.arange(0.0, length, 2 * dash):
        p, q = a + (b - a) * s / length, a + (b - a) * min(s + dash, length) / length
        cv2.line(img, tuple(np.round(p).astype(int)), tuple(np.round(q).astype(int)), colour, 1, cv2.LINE_AA)
