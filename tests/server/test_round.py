"""The round both game servers share: its clock, its roster, its configure reply."""

import pytest

from arena.server.protocol import REFUSED_CONFIGURE
from arena.server.round import Round


def test_the_clock_runs_from_the_start_and_drops_after_the_grace_period():
    r = Round(time_limit=1.5, drop_after=180.0, started=1000.0)  # 90 s round, 3 min grace (docs/protocol.md, section 9)
    assert r.ends_at == 1090.0
    assert not r.time_up(now=1089.99) and r.time_up(now=1090.0)
    assert not r.over(now=1269.99) and r.over(now=1270.0)
    unlimited = Round(started=1000.0)
    assert unlimited.ends_at is None and not unlimited.time_up(now=1e12) and not unlimited.over(now=1e12)


def test_the_roster_and_the_configure_reply():
    r = Round(number=4, time_limit=0.01, teams=frozenset({28888}))
    assert r.admits(28888) and not r.admits(4242) and not r.admits(None)  # None: not configured yet
    assert Round().admits(None) and Round().admits(4242)
    assert r.configure_reply(8) == bytes([4, 1, 8])  # 0.6 s rounds up to a whole minute
    assert Round(number=2).configure_reply(21) == bytes([2, 127, 21]) and REFUSED_CONFIGURE == bytes(3)


def test_a_negative_time_limit_is_an_error():
    with pytest.raises(ValueError, match="time limit"):
        Round(time_limit=-1)
