"""Progress of long commands on stderr, with tqdm: on a terminal a live bar redrawn in place;
in a log file or a pipe (stderr not a terminal) a plain line every 5 % of the work, with no
carriage returns.

>>> import io
>>> log = io.StringIO()
>>> with progress(4, "runs", "run", stream=log) as bar:
...     for _ in range(4):
...         shown = bar.update()
>>> [line.split("|")[0] for line in log.getvalue().splitlines()]
['runs:   0%', 'runs:  25%', 'runs:  50%', 'runs:  75%', 'runs: 100%']
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from typing import TextIO

from tqdm import tqdm

STEP = 0.05  # of the work between two lines in a log


class _Lines(tqdm):
    """tqdm for a log: each display a line of its own, only when the count has moved (tqdm
    displays once more when it closes; ``leave=False`` keeps it from clearing the line with
    a carriage return)."""

    _shown: float | None = None

    def display(self, msg: str | None = None, pos: int | None = None) -> None:
        if self.n != self._shown:
            self._shown = self.n
            self.fp.write(f"{self}\n")
            self.fp.flush()


def progress(total: int, desc: str, unit: str = "it", *, initial: int = 0, stream: TextIO | None = None) -> tqdm:
    """A tqdm bar for ``total`` items named ``desc`` counted in ``unit`` on ``stream`` (stderr):
    live when the stream is a terminal, else a line at the start, after every 5 % of the work
    and at the end. ``initial``: items already done (a resumed run), which do not count toward
    the rate. Use it as a context manager or close it; ``bar.update(n)`` after n more items,
    ``bar.set_postfix_str(...)`` for a word on the work."""
    stream = sys.stderr if stream is None else stream
    if stream.isatty():
        return tqdm(total=total, desc=desc, unit=unit, initial=initial, file=stream, dynamic_ncols=True)
    every = max(1, math.ceil(STEP * (total - initial)))
    return _Lines(
        total=total,
        desc=desc,
        unit=unit,
        initial=initial,
        file=stream,
        ascii=True,
        leave=False,
        mininterval=0,
        miniters=every,
        maxinterval=math.inf,
    )


def say(line: str) -> None:
    """Print ``line`` on stdout, flushed, above any live bar (a bar on the same terminal is
    redrawn below it rather than broken up)."""
    tqdm.write(line, file=sys.stdout)
    sys.stdout.flush()


def counter(total: int, progress: Callable[[int, int], None] | None) -> Callable[[], None]:
    """A ``done()`` to call after each of ``total`` items, which tells ``progress(done, total)``
    (the form of :class:`Tally`), first ``(0, total)`` at once: nothing was done before.

    >>> done = counter(2, lambda k, n: print(f"{k}/{n}"))
    0/2
    >>> done(); done()
    1/2
    2/2
    """
    count = 0
    if progress:
        progress(0, total)

    def done() -> None:
        nonlocal count
        count += 1
        if progress:
            progress(count, total)

    return done


class Tally:
    """A ``(done, total)`` callback, as tournaments and experiments report their work, that
    drives a :func:`progress` bar; the first call's ``done`` are the items found already done.

    >>> import io
    >>> log = io.StringIO()
    >>> with Tally("units", "unit", stream=log) as tell:
    ...     for done in (1, 2, 3):
    ...         tell(done, 3)
    >>> [line.split("|")[0] for line in log.getvalue().splitlines()]
    ['units:  33%', 'units:  67%', 'units: 100%']
    """

    def __init__(self, desc: str, unit: str, stream: TextIO | None = None):
        self.desc, self.unit, self.stream = desc, unit, stream
        self.bar: tqdm | None = None

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None:
            self.bar = progress(total, self.desc, self.unit, initial=done, stream=self.stream)
        self.bar.update(done - self.bar.n)

    def __enter__(self) -> Tally:
        return self

    def __exit__(self, *exc: object) -> None:
        if self.bar is not None:
            self.bar.close()
