"""``arena angryber explain``: the thesis' Table 7.1 for a screenshot, the decision, the drawing."""

import json
import math

import cv2
import numpy as np
import pytest

from arena.birds.training import basis_path
from arena.bots.angryber.agent import AngryBER
from arena.bots.angryber.basis import GaussianBasis
from arena.bots.angryber.ensemble import BIRDS, TARGET_CLASSES
from arena.cli import main
from arena.files import read_image, write_png
from arena.sim.birds import World, load_bundled
from arena.sim.birds.render import screenshot
from arena.vision import segment

LEVELS = ("tutorial/01-first-shot", "episode-1/19-three-materials")  # the second: ice, wood, stone, pigs, TNT
TRAINED_SCORES = {c: 1000.0 * (k + 1) for k, c in enumerate(TARGET_CLASSES)}
X_TRAINED = np.array([300.0, 0.3, 0.2])  # one feature vector (x1, x2, x4) every regressor learned at


@pytest.fixture(scope="module")
def shots(tmp_path_factory):
    """Each level's first screenshot as a PNG file."""
    folder = tmp_path_factory.mktemp("shots")
    out = {}
    for ref in LEVELS:
        path = folder / (ref.replace("/", "-") + ".png")
        write_png(path, screenshot(World(load_bundled(*ref.split("/")))))
        out[ref] = path
    return out


@pytest.fixture(scope="module")
def trained(shots, tmp_path_factory):
    """An angryber2 model whose every regressor learned one shot, the pigs' two, and the
    (stone, blue) regressor one more: a big score at the last stone node of the
    three-materials screenshot (whose bird is blue). N = 35 + 5 + 1 = 41."""
    agent = AngryBER.untrained("angryber2", GaussianBasis.load(basis_path("angryber2")))
    for c in TARGET_CLASSES:
        for b in BIRDS:
            for _ in range(2 if c == "pig" else 1):
                agent.ensemble.update(c, b, X_TRAINED, TRAINED_SCORES[c])
    d = agent.deliberate(segment(read_image(shots["episode-1/19-three-materials"])))
    stone = [t.node for t in d.targets if t.node.target_class == "stone"][-1]
    agent.ensemble.update("stone", "blue", d.features[stone.id, [0, 1, 3]], 30_000)
    path = tmp_path_factory.mktemp("model") / "trained.npz"
    agent.save(path)
    return path


@pytest.fixture(scope="module")
def untrained(tmp_path_factory):
    """An angryber2 model that has learned nothing: every regressor at its prior."""
    path = tmp_path_factory.mktemp("model") / "untrained.npz"
    AngryBER.untrained("angryber2", GaussianBasis.load(basis_path("angryber2"))).save(path)
    return path


def deliberation(png, model):
    return AngryBER.load(model).deliberate(segment(read_image(png)))


def table_rows(out: str) -> list[list[str]]:
    """The table's rows, split into cells (the line after the dashes up to the blank line)."""
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("---")) + 1
    end = lines.index("", start)
    return [line.split() for line in lines[start:end]]


@pytest.mark.parametrize("level", LEVELS)
def test_the_table_has_a_row_per_node_and_marks_the_chosen_one(level, shots, untrained, capsys):
    assert main(["angryber", "explain", str(shots[level]), "--model", str(untrained)]) == 0
    out = capsys.readouterr().out
    header = next(line for line in out.splitlines() if line.startswith("Node")).split()
    assert header[:7] == ["Node", "Level", "Type", "x1", "x2", "x3", "x4"]
    assert {"Feasible", "Mean", "Std", "UCB"} <= set(header)
    d = deliberation(shots[level], untrained)
    rows = table_rows(out)
    assert [r[0] for r in rows] == [n.name for n in d.tree]
    feasible = {t.node.name for t in d.targets}
    assert len(feasible) >= 2
    for r, node in zip(rows, d.tree):
        assert (int(r[1]), r[2]) == (node.level, node.target_class)
        assert float(r[3]) == pytest.approx(node.area * (10 if node.target_class in ("pig", "tnt") else 1), abs=0.5)
        assert r[7] == ("yes" if node.name in feasible else "no")
        # untrained: every regressor is unplayed, so its UCB is infinite (Eq. 7.3.10)
        assert r[12] == ("inf" if node.name in feasible else "-")
    chosen = [r[0] for r in rows if r[-1] == "chosen"]
    # all UCBs infinite and every mean 0 (the prior): the tie rule takes the first feasible node
    assert chosen == [d.targets[d.chosen].node.name] == [next(r[0] for r in rows if r[7] == "yes")]
    assert "never been played" in out and "N = 0 plays" in out


def test_with_a_trained_model_the_chosen_node_has_the_largest_ucb(shots, trained, capsys):
    png = shots["episode-1/19-three-materials"]
    assert main(["angryber", "explain", str(png), "--model", str(trained)]) == 0
    out = capsys.readouterr().out
    d = deliberation(png, trained)
    by_name = {t.node.name: k for k, t in enumerate(d.targets)}
    ucb = {}
    for r in table_rows(out):
        if r[0] in by_name:
            k, n = by_name[r[0]], 2 if r[2] in ("pig", "stone") else 1
            assert int(r[9]) == n
            expected = d.mean[k] + 3000 * math.sqrt(2 * math.log(41) / n)  # Eq. 7.3.10, C = 3000, N = 41
            assert float(r[12]) == pytest.approx(expected, abs=0.5)
            assert float(r[11]) == pytest.approx(math.sqrt(d.variance[k]), abs=0.5)
            ucb[r[0]] = float(r[12])
    chosen = [r[0] for r in table_rows(out) if r[-1] == "chosen"]
    assert chosen == [d.targets[d.chosen].node.name]
    assert ucb[chosen[0]] == max(ucb.values())
    assert d.targets[d.chosen].node.target_class == "stone"  # the regressor that learned the big score
    assert "N = 41 plays" in out


def test_json_gives_the_same_facts(shots, untrained, capsys):
    png = shots["tutorial/01-first-shot"]
    assert main(["angryber", "explain", str(png), "--json", "--model", str(untrained)]) == 0
    facts = json.loads(capsys.readouterr().out)
    d = deliberation(png, untrained)
    assert [n["name"] for n in facts["nodes"]] == [n.name for n in d.tree]
    assert [n["name"] for n in facts["nodes"] if n["feasible"]] == [t.node.name for t in d.targets]
    assert all(n["ucb"] is None and n["plays"] == 0 for n in facts["nodes"] if n["feasible"])
    target = d.targets[d.chosen]
    assert [n["name"] for n in facts["nodes"] if n["chosen"]] == [target.node.name]
    assert facts["bird"] == "red" and facts["N"] == 0 and facts["sling"]
    assert facts["shot"]["drag"] == list(target.release.drag) and facts["shot"]["tap_ms"] == 0  # red: no tap
    assert facts["roofs"] == [d.tree[i].name for i in d.tree.roofs]


def test_draw_puts_the_tree_over_the_screenshot(shots, untrained, tmp_path, capsys):
    png, out = shots["episode-1/19-three-materials"], tmp_path / "tree.png"
    assert main(["angryber", "explain", str(png), "--draw", str(out), "--model", str(untrained)]) == 0
    before, after = read_image(png).astype(int), read_image(out).astype(int)
    assert after.shape == (480, 840, 3)
    changed = np.abs(after - before).sum(2) > 0
    for node in deliberation(png, untrained).tree:  # every box's top edge is drawn over
        x0, y0, x1, _ = (round(v) for v in node.extent)
        assert changed[y0, x0 : x1 + 1].any(), node.name
    assert not changed[:150].any()  # the sky far above the structures (the root stays near the roofs)


def test_a_blank_image_has_no_sling_and_no_crash(tmp_path, capsys):
    blank = tmp_path / "blank.png"
    cv2.imwrite(str(blank), np.zeros((480, 840, 3), np.uint8))
    assert main(["angryber", "explain", str(blank), "--draw", str(tmp_path / "drawn.png")]) == 2
    assert "no sling" in capsys.readouterr().out
    assert main(["angryber", "explain", str(blank), "--json"]) == 2
    facts = json.loads(capsys.readouterr().out)
    assert facts["sling"] is False and facts["nodes"] == [] and facts["shot"] is None


def test_bad_input_is_reported_with_exit_status_1(shots, tmp_path, capsys):
    assert main(["angryber", "explain", str(tmp_path / "missing.png")]) == 1
    assert "missing.png" in capsys.readouterr().err
    other = tmp_path / "angryber1.npz"
    AngryBER.untrained("angryber1", GaussianBasis.load(basis_path("angryber1"))).save(other)
    png = str(shots["tutorial/01-first-shot"])
    assert main(["angryber", "explain", png, "--model", str(other), "--variant", "angryber2"]) == 1
    assert "an angryber1 model, not angryber2" in capsys.readouterr().err
    assert main(["angryber", "explain", png, "--model", str(basis_path("angryber2"))]) == 1
    assert "angryber2-basis.npz" in capsys.readouterr().err
