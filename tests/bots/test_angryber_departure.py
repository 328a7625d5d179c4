"""AngryBER's retry departure (docs/agents.md, section 10) and its switch: on a retry of a
level the agent with the departure does not repeat the first attempt's first shot (another
node, or the same node by its other trajectory); without it, exactly the shot of the first
attempt again (plain UCB, Eq. 7.3.10, nothing learned in between)."""

import math

from arena.bots.agent import Observation
from arena.bots.angryber.agent import AngryBER, shipped_model
from arena.sim.birds import World, load_bundled
from arena.sim.birds.render import screenshot
from arena.vision import segment


def first_shots(departure: bool):
    agent = AngryBER.load(shipped_model("angryber2"), seed=3, departure=departure)
    frame = screenshot(World(load_bundled("episode-1", "19-three-materials")))
    obs = Observation(frame, segment(frame), 1, 0)
    agent.level_started(1)
    first = agent.act(obs)
    agent.level_started(1)  # the same level again, nothing observed: a retry
    return first, agent.act(obs)


def test_with_the_departure_a_retry_does_not_repeat_the_first_shot():
    first, second = first_shots(departure=True)
    another_node = math.dist(first.target, second.target) > 15
    other_way = ("low" in first.note) != ("low" in second.note)  # the note names the trajectory
    assert another_node or other_way


def test_without_it_a_retry_repeats_the_first_attempts_shot():
    first, second = first_shots(departure=False)
    assert second.target == first.target
    assert second.shot[:4] == first.shot[:4]  # the same release (the tap may be drawn anew)
