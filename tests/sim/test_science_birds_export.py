"""Exports read by the two public Science Birds loaders (docs/level-format.md, section 7).

:class:`Reader` walks a file node by node as .NET's ``XmlReader`` does (whitespace between
elements is a node; an empty element has no end node); :func:`load_xml_level` follows
``LevelLoader.LoadXmlLevel`` step by step as docs/level-format.md describes it: Science
Birds' own reads ``Camera``, ``Birds``, ``Slingshot``, ``GameObjects``, each searched
forward from the last; Phy-Q's copy reads ``Score highScore`` after ``Camera`` as well,
and a missing attribute is a FormatException (here ``FormatError``)."""

from __future__ import annotations

import re

import pytest

from arena.sim.birds import LEVELS
from arena.sim.birds.level_json import load
from arena.sim.birds.science_birds import parse_science_birds, to_science_birds

NODE = re.compile(r"<\?.*?\?>|<(/?)(\w+)((?:\s+[\w:]+\s*=\s*\"[^\"]*\")*)\s*(/?)>|[^<]+", re.S)
ATTRIBUTE = re.compile(r"([\w:]+)\s*=\s*\"([^\"]*)\"")


class FormatError(ValueError):
    """What ``Convert.ToDouble`` throws on a value that is not a number."""


class Reader:
    """The nodes of a document in order: ("element", name, attributes), ("end", name), ("text", ...)."""

    def __init__(self, text: str):
        self.nodes = []
        for m in NODE.finditer(text):
            if m.group(0).startswith("<?"):
                self.nodes.append(("declaration", "", {}))
            elif m.group(2):
                kind = "end" if m.group(1) else "element"
                self.nodes.append((kind, m.group(2), dict(ATTRIBUTE.findall(m.group(3)))))
            else:
                self.nodes.append(("text", "", {}))
        self.at = -1

    def read(self) -> bool:
        self.at += 1
        return self.at < len(self.nodes)

    def read_to_following(self, name: str) -> bool:
        while self.read():
            if self.nodes[self.at][:2] == ("element", name):
                return True
        return False

    @property
    def local_name(self) -> str:
        return self.nodes[self.at][1] if self.at < len(self.nodes) else ""

    def number(self, attribute: str) -> float:
        """MoveToAttribute, then Convert.ToDouble of its value (an absent one leaves the node's empty value)."""
        value = self.nodes[self.at][2].get(attribute, "") if self.at < len(self.nodes) else ""
        try:
            return float(value)
        except ValueError:
            raise FormatError(f"{attribute}: {value!r}") from None


def load_xml_level(text: str, score: bool) -> dict[str, object]:
    """LoadXmlLevel: Science Birds' (``score`` False) or Phy-Q's (``score`` True)."""
    r, level = Reader(text), {"birds": [], "objects": []}
    r.read_to_following("Level")
    r.read_to_following("Camera")
    level["camera"] = [r.number(a) for a in ("x", "y", "minWidth", "maxWidth")]
    if score:
        r.read_to_following("Score")
        level["highScore"] = r.number("highScore")
    r.read_to_following("Birds")
    r.read()
    while r.read():
        if r.local_name == "Birds":
            break
        level["birds"].append(r.nodes[r.at][2].get("type"))
        r.read()
    r.read_to_following("Slingshot")
    level["slingshot"] = (r.number("x"), r.number("y"))
    r.read_to_following("GameObjects")
    r.read()
    while r.read():
        if r.local_name == "GameObjects":
            break
        level["objects"].append((r.local_name, r.number("x"), r.number("y")))
        r.read()
    return level


TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))


def test_the_elements_of_an_export_come_in_the_loaders_order():
    level = load(TUTORIAL[0])
    text = to_science_birds(level)
    tags = [m.group(2) for m in NODE.finditer(text) if m.group(2) and not m.group(1)]
    top = [t for t in tags if t not in ("Bird", "Block", "Pig", "TNT", "Platform", "Hill")]
    assert top == ["Level", "Camera", "Score", "Birds", "Slingshot", "GameObjects", "Arena"]
    assert f'<Score highScore="{level.stars[2]}"' in text  # the 3-star threshold


@pytest.mark.parametrize("path", TUTORIAL, ids=[p.stem for p in TUTORIAL])
@pytest.mark.parametrize("score", [False, True], ids=["science-birds", "phy-q"])
def test_both_loaders_read_every_bird_and_object_of_an_export(path, score):
    level = load(path)
    text = to_science_birds(level)
    read = load_xml_level(text, score)
    assert read["birds"] == ["Bird" + b.capitalize() for b in level.birds]  # BirdRed, ... in shot order
    kinds = [k for k, *_ in read["objects"]]
    stand_ins = text.count(' hill="')  # a hill's platforms
    assert kinds == ["Block"] * len(level.blocks) + ["Pig"] * len(level.pigs) + ["TNT"] * len(level.tnt) + [
        "Platform"
    ] * (len(level.platforms) + stand_ins)
    assert read.get("highScore", level.stars[2]) == level.stars[2]


def test_phyq_rejects_a_file_without_score_and_science_birds_does_not():
    text = re.sub(r"\s*<Score [^>]*/>", "", to_science_birds(load(TUTORIAL[0])))
    assert "<Score" not in text
    assert load_xml_level(text, score=False)["birds"]
    with pytest.raises(FormatError):
        load_xml_level(text, score=True)


def test_the_import_reads_files_with_and_without_score():
    level = load(TUTORIAL[0])
    text = to_science_birds(level)
    without = re.sub(r"\s*<Score [^>]*/>", "", text)
    assert parse_science_birds(text.encode(), "with.xml") == level
    assert parse_science_birds(without.encode(), "without.xml") == level
