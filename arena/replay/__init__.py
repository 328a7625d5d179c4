"""Replays of game records: re-simulate and verify them (``verify``), film them (``film``).

Both simulators are deterministic, so a record's every result replays exactly
(docs/tournaments-and-replays.md).
"""
