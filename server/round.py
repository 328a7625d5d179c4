"""A competition round, the same for every game server: its number, its clock, its roster.

The AIBIRDS semantics (docs/protocol.md, section 9): configure replies
``[round][time_limit_min][levels]``, or ``[0][0][0]`` for a team id that is not on
the roster (a connection without a listed team then has every other request
refused); once the time limit has passed since the server started, every request is
answered with one byte ``[0xFF]``, and ``drop_after`` seconds later the clients are
dropped. A time limit of 0 means no limit (configure reports 127 minutes).

>>> r = Round(number=3, time_limit=0.5, teams=frozenset({7}), started=100.0)
>>> r.configure_reply(21).hex(), r.admits(7), r.admits(8), r.admits(None)
('030115', True, False, False)
>>> r.time_up(now=129.9), r.time_up(now=130.0), r.over(now=309.9), r.over(now=310.0)
(False, True, False, True)
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from dataclasses import dataclass, field

from arena.server.protocol import configure_reply


@dataclass(frozen=True)
class Round:
    """``number`` 1, 2 qualification, 3 group, 4 knock-out; ``time_limit`` in minutes (fractions
    allowed, 0 = none); ``teams`` the roster (None: every team id); ``drop_after`` in seconds."""

    number: int = 1
    time_limit: float = 0.0
    teams: frozenset[int] | None = None
    drop_after: float = 180.0
    started: float = field(default_factory=time.monotonic)  # monotonic time the round began

    def __post_init__(self) -> None:
        if self.time_limit < 0:
            raise ValueError(f"a round's time limit is >= 0 minutes, got {self.time_limit}")
        if self.drop_after < 0:
            raise ValueError(f"clients are dropped >= 0 s after the time is up, got {self.drop_after}")

    @classmethod
    def of(cls, config, started: float) -> Round:
        """The round of a server's config (``round``, ``time_limit``, ``teams``, ``drop_after``)."""
        teams: Iterable[int] | None = config.teams
        return cls(
            config.round, config.time_limit, None if teams is None else frozenset(teams), config.drop_after, started
        )

    @property
    def ends_at(self) -> float | None:
        """Monotonic time the round's time is up (None: no limit)."""
        return self.started + self.time_limit * 60 if self.time_limit > 0 else None

    def time_up(self, now: float | None = None) -> bool:
        end = self.ends_at
        return end is not None and (time.monotonic() if now is None else now) >= end

    def over(self, now: float | None = None) -> bool:
        """The time is up and so is the grace period: clients are dropped."""
        end = self.ends_at
        return end is not None and (time.monotonic() if now is None else now) >= end + self.drop_after

    def admits(self, team: int | None) -> bool:
        """Whether ``team`` may play (with a roster, a connection that has not configured may not)."""
        return self.teams is None or team in self.teams

    def configure_reply(self, levels: int) -> bytes:
        """``[round][minutes][levels]``; a fractional limit rounds up to whole minutes, no
        limit reads 127 (``protocol.NO_TIME_LIMIT``)."""
        return configure_reply(self.number, self.time_limit, levels)
