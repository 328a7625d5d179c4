"""Worker pools for tournaments and experiments: the same jobs in this process, in forked
local processes, or as Ray tasks, their results yielded as each job completes.

``work(job)`` must be a module-level function (a Ray task or a forked worker runs it) and
a job's result must depend on the job alone (its seed inside), never on the pool, so the
same jobs give the same results on any backend and any number of workers.

>>> list(run_jobs([-3, 1, -2], abs, workers=2, ordered=True))
[3, 1, 2]

Ray is an optional extra (``pip install 'arena[ray]'``): a local Ray is started for the
jobs (``workers`` CPUs), or an existing cluster is joined (``address``); on a cluster every
node must have arena installed and see the output folder.
"""

from __future__ import annotations

import signal
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from multiprocessing import get_context
from typing import Any, TypeVar

from arena.errors import UsageError

Job = TypeVar("Job")
BACKENDS = ("local", "ray")


def run_jobs(
    jobs: Iterable[Job],
    work: Callable[[Job], Any],
    workers: int = 1,
    backend: str = "local",
    address: str | None = None,
    ordered: bool = False,
) -> Iterator[Any]:
    """``work(job)`` of every job, yielded as each completes (``ordered``: in the jobs' order,
    each as soon as those before it are done)."""
    check_pool(workers, backend, address)
    todo = list(jobs)
    if ordered:
        return _in_order(run_jobs(enumerate(todo), _Numbered(work), workers, backend, address))
    if backend == "ray":
        return ray_jobs(todo, work, workers, address)
    return local_jobs(todo, work, workers)


def check_pool(workers: int, backend: str = "local", address: str | None = None) -> None:
    """A pool's settings, checked before any work starts."""
    if workers < 1:
        raise UsageError(f"--workers must be at least 1, got {workers}")
    if backend not in BACKENDS:
        raise UsageError(f"--backend must be local or ray, got {backend!r}")
    if address and backend != "ray":
        raise UsageError("--ray-address needs --backend ray")


@dataclass(frozen=True)
class _Numbered:
    """``work`` of a numbered job, with its number (picklable when ``work`` is)."""

    work: Callable

    def __call__(self, numbered: tuple[int, Any]) -> tuple[int, Any]:
        number, job = numbered
        return number, self.work(job)


def _in_order(numbered: Iterator[tuple[int, Any]]) -> Iterator[Any]:
    waiting, turn = {}, 0
    for number, result in numbered:
        waiting[number] = result
        while turn in waiting:
            yield waiting.pop(turn)
            turn += 1


def leave_interrupts_to_the_parent() -> None:
    """A forked worker's signals: it ignores Ctrl-C (its parent stops the pool, so no worker
    prints a traceback) and SIGTERM ends it at once, whatever handler it inherited (the
    command line's turns SIGTERM into KeyboardInterrupt; a pool is stopped with SIGTERM)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def local_jobs(todo: list, work: Callable, workers: int) -> Iterator[Any]:
    """In this process for one worker, else in ``workers`` forked processes (forked, not
    spawned: a worker starts at once, with nothing to import, and a caller's script needs
    no ``if __name__ == "__main__"`` guard). On Ctrl-C, SIGTERM or a job's error the pool is
    stopped at once (its workers get SIGTERM, whose default ends them): no job is left running
    behind the caller. When every job is done the workers leave on their own."""
    if workers == 1 or len(todo) <= 1:
        for job in todo:
            yield work(job)
        return
    pool = get_context("fork").Pool(min(workers, len(todo)), initializer=leave_interrupts_to_the_parent)
    try:
        yield from pool.imap_unordered(work, todo)
        pool.close()
    except BaseException:  # Ctrl-C, a job's error, or the caller stopped reading
        pool.terminate()
        raise
    finally:
        pool.join()


def ray_jobs(todo: list, work: Callable, workers: int, address: str | None = None) -> Iterator[Any]:
    """As Ray tasks of one CPU each, on a local Ray of ``workers`` CPUs or the cluster at ``address``."""
    try:
        import ray
    except ImportError:
        raise UsageError("--backend ray needs Ray, an optional extra: pip install 'arena[ray]'") from None
    if not todo:
        return
    started = not ray.is_initialized()
    if started and address:
        ray.init(address=address, log_to_driver=False)
    elif started:
        ray.init(
            num_cpus=workers,
            include_dashboard=False,
            log_to_driver=False,
            runtime_env={"env_vars": {"OPENBLAS_NUM_THREADS": "1"}},
        )
    try:
        task = ray.remote(num_cpus=1)(work)
        pending = [task.remote(job) for job in todo]
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for ref in ready:
                yield ray.get(ref)
    finally:
        if started:
            ray.shutdown()
