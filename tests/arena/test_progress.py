"""arena/progress.py: a live bar on a terminal; on a log or pipe a plain line every 5 %."""

from __future__ import annotations

import io
import re

from arena.progress import progress


class Log(io.StringIO):
    """A stream that is not a terminal (a log file, a pipe)."""

    def isatty(self) -> bool:
        return False


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def percents(text: str) -> list[int]:
    return [int(re.match(r"runs: +(\d+)%", line)[1]) for line in text.splitlines()]


def shown(stream: io.StringIO, total: int, initial: int = 0) -> str:
    """What a bar of ``total`` runs, ``initial`` of them done before, writes while the rest end one by one."""
    with progress(total, "runs", "run", initial=initial, stream=stream) as bar:
        for _ in range(total - initial):
            bar.update()
    return stream.getvalue()


def test_a_log_gets_a_line_every_5_percent_and_no_carriage_returns():
    text = shown(Log(), 100)
    assert "\r" not in text and text.endswith("\n")
    assert percents(text) == list(range(0, 101, 5))
    assert "100/100" in text.splitlines()[-1] and all(line.endswith("run/s]") for line in text.splitlines())


def test_a_log_shows_the_end_once_when_the_steps_miss_it():
    lines = shown(Log(), 33).splitlines()  # a line every ceil(1.65) = 2 runs: 0, 2, ..., 32, 33
    assert len(lines) == 18 and lines[-1].count("33/33") == 1 and "32/33" in lines[-2]


def test_a_resumed_run_steps_by_5_percent_of_the_work_left():
    assert percents(shown(Log(), 100, initial=60)) == list(range(60, 101, 2))  # 40 left: a line every 2


def test_a_terminal_gets_a_bar_redrawn_in_place():
    text = shown(Terminal(), 10)
    assert text.startswith("\r") and text.endswith("\n") and text.count("\n") == 1
    last = text.rstrip("\n").rsplit("\r", 1)[1]
    assert last.startswith("runs: 100%") and "10/10" in last
