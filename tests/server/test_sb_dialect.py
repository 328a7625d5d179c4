"""The Science Birds / Phy-Q dialect against docs/protocol.md, section 4.

Golden bytes are written by hand from the table of docs/protocol.md (never from our encoders); the
flow test drives a live server with a small client of its own, written from that page,
the way the Phy-Q environment does."""

import json
import struct

import pytest

from arena.server import sb_protocol as sb
from arena.server.birds import BirdsServer, ServerConfig
from arena.server.dialects import AIBIRDS_2014, SCIENCE_BIRDS, Fixed, Pack
from arena.sim.birds import LEVELS
from tests.server.test_protocol import GAME_STATES
from tests.server.test_server import Raw

TUTORIAL = sorted((LEVELS / "tutorial").glob("*.json"))
SOLUTION = json.loads((LEVELS / "tutorial" / "solutions" / "01-first-shot.json").read_text())
N = len(TUTORIAL)


def hx(text: str) -> bytes:
    return bytes.fromhex(text)


# -- the table: every id of docs/protocol.md section 4 that Phy-Q uses, with its sizes -------------

# id: (request body bytes after the id, reply bytes) for every fixed layout of section 2;
# None where the size depends on the content
SPEC_SIZES = {
    1: (5, 3),
    2: (4, 1),
    11: (0, None),
    12: (0, 1),
    14: (0, 4),
    15: (0, 4),
    23: (0, None),
    31: (16, 1),
    32: (16, 1),
    33: (None, None),
    34: (0, 1),
    35: (0, 1),
    36: (0, 1),
    38: (20, None),
    41: (16, 1),
    42: (16, 1),
    43: (None, None),
    51: (4, 1),
    52: (0, 1),
    53: (0, 4),
    61: (0, None),
    62: (0, None),
    63: (0, None),
    64: (0, None),
    65: (0, 4),
    66: (None, 1),
    67: (None, 1),
    68: (0, 19),
    69: (0, 4),
}


def test_the_table_serves_every_id_of_the_spec_with_its_sizes():
    assert sorted(SCIENCE_BIRDS) == sorted(SPEC_SIZES)
    for msg, (body, reply) in SPEC_SIZES.items():
        row = SCIENCE_BIRDS[msg]
        assert (row.body.size if isinstance(row.body, Fixed) else None) == body, msg
        assert (struct.calcsize(">" + row.reply.fmt) if isinstance(row.reply, Pack) else None) == reply, msg


def test_the_2014_table_keeps_its_layouts():
    assert AIBIRDS_2014[31].body.size == 24 and AIBIRDS_2014[51].body.size == 1 and AIBIRDS_2014[1].body.size == 4
    assert 13 in AIBIRDS_2014 and 13 not in SCIENCE_BIRDS  # best scores: removed in Science Birds v0.1
    assert not {38, 53, 62, 63, 64, 66, 67, 68, 69} & set(AIBIRDS_2014)


# -- golden requests (the codec our tests and benchmarks use) --------------------------


def test_golden_requests():
    assert sb.configure(2888, 1) == hx("01 00000b48 01")
    assert sb.release_shot(31, 120, 400, 0, 0) == hx("1f 00000078 00000190 00000000 00000000")
    assert sb.release_shot(41, -389, 647, 0, 1500) == hx("29 fffffe7b 00000287 00000000 000005dc")
    assert sb.record_shot(-389, 647, 0, 0, 10) == hx("26 fffffe7b 00000287 00000000 00000000 0000000a")
    # 66: 0.25 = 3e800000, 0.75 = 3f400000, n = 2, ids 3 and -4, level 1, "ab"
    assert sb.novelty_likelihood(0.25, 0.75, [3, -4], 1, "ab") == hx(
        "42 3e800000 3f400000 00000002 00000003 fffffffc 00000001 00000002 6162"
    )
    assert sb.novelty_description("é") == hx("43 00000002 c3a9")
    with pytest.raises(ValueError):
        sb.release_shot(33, 1, 2, 3, 4)


def test_golden_ground_truth_block():
    block = sb.gt_block([{"type": "FeatureCollection", "features": []}])
    text = b'[{"type":"FeatureCollection","features":[]}]' + b"     "
    assert block == len(text).to_bytes(4, "big") + text  # the length counts the 5-character trailer
    assert sb.decode_gt_payload(text) == [{"type": "FeatureCollection", "features": []}]


def test_golden_replies_decode():
    assert sb.decode_state(hx("0d")) is sb.State.EVALUATION_TERMINATED
    assert [(s.value, s.name) for s in sb.State] == list(
        enumerate(
            GAME_STATES  # docs/protocol.md section 6: the 2014 states, then 8-13
            + [
                "NEWTESTSET",
                "NEWTRAININGSET",
                "RESUMETRAINING",
                "NEWTRIAL",
                "REQUESTNOVELTYLIKELIHOOD",
                "EVALUATION_TERMINATED",
            ]
        )
    )
    assert sb.decode_new_set(hx("00000e10 00000000 00000015 00000000 00 00 00")) == (3600, 0, 21, 0, 0, 0, 0)
    for bad in (hx("0e"), hx(""), hx("0505")):
        with pytest.raises(ValueError):
            sb.decode_state(bad)


# -- a Phy-Q client of our own, from docs/protocol.md--------------------------------------


class PhyQ(Raw):
    """The requests of the Phy-Q agent client, byte for byte from docs/protocol.md section 4."""

    def send(self, data: bytes) -> None:
        self.sock.sendall(data)

    def ask(self, request: str, reply: int) -> bytes:
        return super().ask(hx(request), reply)

    def u32(self, request: str) -> int:
        return struct.unpack(">I", self.ask(request, 4))[0]

    def gt(self) -> list:
        n = struct.unpack(">I", self.read(4))[0]
        data = self.read(n)
        assert data[-5:] == b"     "  # the trailer: five spaces (docs/protocol.md section 8)
        return json.loads(data[:-5])

    def screenshot(self) -> tuple[int, int]:
        w, h = struct.unpack(">II", self.read(8))
        self.read(w * h * 3)
        return w, h


@pytest.fixture
def phyq(serving):
    def _open(**config):
        return PhyQ(serving(BirdsServer(ServerConfig(levels=TUTORIAL, port=0, body_timeout=0.5, **config))))

    return _open


def features(truth, label=None):
    (collection,) = truth
    assert collection["type"] == "FeatureCollection"
    return [f for f in collection["features"] if label is None or f["properties"]["label"] == label]


def release(shot) -> tuple[int, int]:
    """The release point of a 2014 drag shot from the reference point: (fx + dx, fy + dy)."""
    return shot["fx"] + shot["dx"], shot["fy"] + shot["dy"]


def test_the_phyq_environment_flow(phyq):
    c = phyq()
    assert c.ask("01 00000b48 01", 3) == bytes([1, 0x7F, N])  # configure, mode 1 (training)
    assert c.ask("02 00000032", 1) == b"\x01"  # simulation speed 50
    assert c.ask("44", 19) == struct.pack(">IIIIBBB", 0, 0, N, 0, 0, 0, 0)  # ready for new set (docs/protocol.md)
    assert c.u32("35") == 1  # load next available level: the first
    assert c.ask("0c", 1) == b"\x05"  # PLAYING
    assert c.u32("0e") == 1 and c.u32("0f") == N
    c.send(hx("3d"))  # ground truth with screenshot
    truth = c.gt()
    assert c.screenshot() == (840, 480)
    (ground,) = features(truth, "Ground")
    assert ground["geometry"] == {} and ground["properties"]["yindex"] == 480 - 40  # ground 1 unit up, 40 px a unit
    (sling,) = features(truth, "Slingshot")
    # the sling box of the camera's doctest for this world (21 x 12, sling at 3, 1): x 113, y 382, 12 x 57
    assert sling["geometry"] == {"type": "Polygon", "coordinates": [[[113, 382], [113, 439], [125, 439], [125, 382]]]}
    objects = features(truth, "Object")
    assert len(objects) == len(features(truth)) - 2  # no trajectory before a shot; every other label "Object"
    assert all(f["geometry"]["type"] == "Polygon" and f["properties"]["colormap"] for f in objects)
    c.send(hx("3e"))  # without screenshot: the next bytes are the next reply
    assert len(features(c.gt())) == len(features(truth))
    rx, ry = release(SOLUTION["shots"][0])
    assert c.ask("1f" + struct.pack(">iiii", rx, ry, 0, 0).hex(), 1) == b"\x01"  # the tutorial's winning shot
    assert c.ask("0c", 1) == b"\x06"  # WON: the release point minus the reference point is the drag
    assert c.u32("41") == SOLUTION["score"]
    assert c.ask("17", 4 + 4 * N) == struct.pack(f">I{N}I", N, SOLUTION["score"], *[0] * (N - 1))
    assert struct.unpack(">i", c.ask("45", 4))[0] == 0  # novelty info: none yet
    assert c.ask("34", 1) == b"\x01" and c.ask("0c", 1) == b"\x05"  # restart
    c.send(sb.record_shot(rx, ry, 0, 0, 10))  # shoot and record a ground truth every 10 frames
    count = struct.unpack(">I", c.read(4))[0]
    frames = [c.gt() for _ in range(count)]
    assert 1 <= count <= sb.MAX_GT_FRAMES
    assert all(len(features(f, "Trajectory")) == 1 for f in frames)
    # the level's first bird keeps its id from the sling into the flight; the pigs keep theirs
    ids_before = {f["properties"]["id"] for f in features(truth)}
    assert "-1000" in ids_before and "-1000" in {f["properties"]["id"] for f in features(frames[0])}
    assert {f["properties"]["id"] for f in features(frames[0])} - {"-3"} <= ids_before
    assert c.ask("0c", 1) == b"\x06" and c.u32("41") == SOLUTION["score"]
    c.close()


def test_a_ground_truth_every_frame_and_every_tenth_agree(phyq):
    c = phyq()
    c.ask("01 00000b48 01", 3)
    counts = []
    for every in (1, 10, 7):
        assert c.ask("33 00000001", 1) == b"\x01"
        c.send(sb.record_shot(-300, 600, 0, 0, every))
        counts.append(struct.unpack(">I", c.read(4))[0])
        for _ in range(counts[-1]):
            c.gt()
    steps = counts[0]  # a ground truth after every step of the shot
    assert steps < sb.MAX_GT_FRAMES and counts[1:] == [steps // 10, steps // 7]
    c.close()


def test_refused_requests_keep_their_reply_shapes(phyq):
    c = phyq(teams={1})
    assert c.ask("01 00000002 00", 3) == b"\x00\x00\x00"  # not on the roster
    c.send(hx("3d"))
    assert c.gt() == sb.EMPTY_GROUND_TRUTH and c.screenshot() == (0, 0)
    assert c.ask("26" + "00" * 20, 4) == b"\x00\x00\x00\x00"  # 38: no ground truths
    assert c.ask("44", 19) == bytes(19)
    assert c.ask("17", 4 + 4 * N) == struct.pack(">I", N) + bytes(4 * N)  # a score of 0 for each level
    c.close()


def test_shots_before_a_level_and_38_without_frames_are_refused(phyq):
    c = phyq()
    c.ask("01 00000b48 00", 3)
    assert c.ask("1f" + struct.pack(">iiii", -300, 600, 0, 0).hex(), 1) == b"\x00"  # no level loaded
    assert c.ask("33 00000001", 1) == b"\x01"
    assert c.ask("26" + struct.pack(">iiiii", -300, 600, 0, 0, 0).hex(), 4) == bytes(4)  # every 0 frames
    assert c.ask("0c", 1) == b"\x05"  # nothing was shot
    assert c.ask("33 00000063", 1) == b"\x00"  # no level 99
    c.close()


def test_load_next_level_runs_through_the_pack_and_wraps_to_level_1(phyq):
    # docs/protocol.md, message 53: past the last level the game goes back to the first
    c = phyq()
    c.ask("01 00000b48 01", 3)
    assert [c.u32("35") for _ in range(N + 2)] == [*range(1, N + 1), 1, 2]
    assert c.u32("0e") == 2 and c.ask("0c", 1) == b"\x05"  # level 2, PLAYING


def test_load_next_level_after_the_last_level_is_lost(phyq):
    c = phyq()
    c.ask("01 00000b48 01", 3)
    assert c.ask("33" + struct.pack(">I", N).hex(), 1) == b"\x01"  # the last level
    for _ in range(8):  # every bird shot into the ground far left: the level is lost
        if c.ask("0c", 1) != b"\x05":
            break
        c.ask("1f" + struct.pack(">iiii", 200, 470, 0, 0).hex(), 1)
    assert c.ask("0c", 1) == b"\x07"  # LOST
    assert c.u32("35") == 1 and c.u32("0e") == 1 and c.ask("0c", 1) == b"\x05"  # level 1, PLAYING


def test_novelty_reports_are_read_whole(phyq):
    c = phyq()
    c.ask("01 00000b48 01", 3)
    c.send(sb.novelty_likelihood(0.25, 0.75, [3, -4, 7], 2, "a new bird"))
    assert c.read(1) == b"\x01"
    assert c.ask(sb.novelty_description("ok").hex(), 1) == b"\x01"
    assert c.u32("0f") == N  # in step
    c.close()


def test_a_novelty_report_of_absurd_counts_ends_the_connection(phyq):
    c = phyq()
    c.ask("01 00000b48 01", 3)
    c.send(hx("42 3e800000 3f400000 7fffffff"))  # 2^31 - 1 object ids: the rest cannot be read
    assert c.read(1) == b"\x00"
    assert c.sock.recv(1) == b""  # then the end of the stream
    c.close()


def test_dev_labels_life_and_noise(phyq):
    c = phyq(dev=True)
    c.ask("01 00000b48 01", 3)
    c.ask("33 00000001", 1)
    c.send(hx("3e"))
    exact = c.gt()
    labels = {f["properties"]["label"] for f in features(exact)}
    assert {"Ground", "Slingshot", "pig_basic_small_1", "bird_red_1", "wood_rect_small_1"} <= labels
    assert all("currentLife" in f["properties"] for f in features(exact) if f["properties"]["label"] != "Ground")
    c.send(hx("3e"))
    assert c.gt() == exact  # 62 with --dev is exact, every time
    c.send(hx("40"))
    noisy = c.gt()
    moved = 0
    for a, b in zip(features(exact), features(noisy)):
        assert a["properties"]["id"] == b["properties"]["id"]
        if a["properties"]["label"].startswith(("pig", "wood", "ice", "stone", "TNT")):
            pa, pb = a["geometry"]["coordinates"][0], b["geometry"]["coordinates"][0]
            shift = {(q[0] - p[0], q[1] - p[1]) for p, q in zip(pa, pb)}
            assert len(shift) == 1 and all(abs(d) <= 1 for d in shift.pop())  # one shift, within 1 px
            moved += pa != pb
            assert abs(sum(m["percent"] for m in b["properties"]["colormap"]) - 1) < 1e-3
        else:
            assert a["geometry"] == b["geometry"]  # birds, ground, sling: no shift
    assert moved >= 1
    c.close()


def test_a_2014_and_a_science_birds_connection_play_the_same_server(serving):
    address = serving(BirdsServer(ServerConfig(levels=TUTORIAL, port=0)))
    old, new = PhyQ(address), PhyQ(address)
    assert old.ask("01 000070d8", 3) == bytes([1, 0x7F, N])
    assert new.ask("01 00000b48 01", 3) == bytes([1, 0x7F, N])
    assert old.ask("33 01", 1) == b"\x01" and new.ask("33 00000001", 1) == b"\x01"
    s = SOLUTION["shots"][0]
    assert old.ask("1f" + struct.pack(">6i", s["fx"], s["fy"], s["dx"], s["dy"], 0, 0).hex(), 1) == b"\x01"
    assert new.ask("1f" + struct.pack(">4i", *release(s), 0, 0).hex(), 1) == b"\x01"
    assert old.ask("0e", 1) == b"\x01" and new.ask("0e", 4) == hx("00000001")
    assert old.ask("17", 4 * N)[:4] == new.ask("17", 4 + 4 * N)[4:8] == SOLUTION["score"].to_bytes(4, "big")
    old.send(hx("3d"))  # one ground-truth schema for both
    assert features(old.gt(), "Slingshot") and old.screenshot() == (840, 480)
    old.close()
    new.close()
