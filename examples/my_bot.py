"""A complete Angry Birds agent in a few lines: shoot the pig nearest the sling.

It sees what every AIBIRDS agent sees (the screenshot, as our vision's Scene) and aims
with the 2014 trajectory planner; docs/your-bot.md walks through it.

    arena check-agent examples/my_bot.py
    arena play examples/my_bot.py --port 2004
    arena tournament --bots naive,mine=examples/my_bot.py --levels tutorial --runs 3 -o out
"""

import math

from arena.bots.agent import Decision, Observation, Outcome
from arena.bots.planner import TrajectoryPlanner

TAP = {"yellow": 0.8, "blue": 0.8, "white": 0.9, "black": 0.95}  # of the way to the target


class NearestPig:
    """The nearest pig, by the low trajectory; the high one when the low one has failed twice."""

    name = "nearest-pig"

    def __init__(self):
        self.planner = TrajectoryPlanner()
        self.misses = 0

    def level_started(self, level: int) -> None:
        self.misses = 0

    def act(self, observation: Observation) -> Decision | None:
        scene = observation.scene
        sling = scene.sling
        pigs = sorted(scene.pigs, key=lambda pig: math.dist(pig.centre, sling.reference_point))
        for pig in pigs:
            releases = self.planner.release_points(sling, pig.centre)
            if releases:
                release = releases[-1] if self.misses >= 2 else releases[0]
                bird = scene.sling_bird.colour if scene.sling_bird else ""
                tap = self.planner.tap_time(sling, release, pig.centre, TAP[bird]) if bird in TAP else 0
                return Decision(release.shot(sling, tap), pig.centre, f"pig at {pig.centre}")
        return None  # no pig in reach: the driver looks again

    def observe(self, outcome: Outcome) -> None:
        self.misses = 0 if outcome.reward > 0 else self.misses + 1
