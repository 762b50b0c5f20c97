"""A process pool that survives its workers: one task per job, and a worker that dies (killed
for memory, a crash in a native library) costs only the job it was running.

When a worker dies the pool is broken and every unfinished job fails with it. The jobs that
were running then (each worker notes its job in a shared slot) are suspects: each is run again
alone, in a pool of its own, and reported as ``died`` only if that pool breaks too; the jobs
that had not started are simply run again. Workers ignore Ctrl-C (the parent stops them) and
die with the parent (``PR_SET_PDEATHSIG`` on Linux, a watch on the parent elsewhere).
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from typing import Any, TypeVar

J = TypeVar("J")
R = TypeVar("R")

_PR_SET_PDEATHSIG = 1
_slot = -1
_slots: Any = None


def run_isolated(task: Callable[[J], R], jobs: Sequence[J], workers: int,
                 died: Callable[[J], R]) -> Iterator[R]:
    """``task(job)`` of every job on ``workers`` processes, in completion order; ``died(job)``
    stands for the result of a job whose process died while running it alone."""
    queue, alone, idle_breaks = list(jobs), [], 0
    while queue or alone:
        if alone:
            batch, width = [alone.pop(0)], 1
        else:
            batch, queue, width = queue, [], workers
        outcome = yield from _round(task, batch, width)
        if outcome is None:
            continue
        finished, running = outcome
        left = [j for j in batch if j not in finished and j not in running]
        if width == 1 and running:
            yield died(batch[0])
            continue
        idle_breaks = 0 if running else idle_breaks + 1
        if idle_breaks > 1:  # broken twice with no job running: no worker can run at all
            yield from (died(job) for job in left)
            left = []
        alone += running
        queue = left + queue


def _round(task: Callable[[J], R], batch: list[J], width: int):
    """Run ``batch`` in one pool, yielding results; returns None, or when the pool broke the
    jobs finished and the jobs that were running."""
    context = multiprocessing.get_context()
    slots = context.Array("l", [-1] * width, lock=False)
    counter = context.Value("i", 0)
    pool = ProcessPoolExecutor(max_workers=width, mp_context=context, initializer=_start,
                               initargs=(slots, counter, os.getpid()))
    finished: list[J] = []
    try:
        futures = {}
        for i, job in enumerate(batch):
            futures[pool.submit(_tracked, task, i, job)] = job
        for future in as_completed(futures):
            result = future.result()
            finished.append(futures[future])
            yield result
    except BrokenProcessPool:
        running = [batch[i] for i in slots if 0 <= i < len(batch)]
        return finished, [j for j in running if j not in finished]
    except BaseException:
        _stop(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return None


def _stop(pool: ProcessPoolExecutor) -> None:
    """Kill the workers now (on Ctrl-C or an error of the parent)."""
    for process in list(getattr(pool, "_processes", {}).values()):
        process.kill()


def _start(slots, counter, parent: int) -> None:
    """Worker initialiser: a slot to note the running job in, no Ctrl-C, die with the
    parent, and stderr to the null device: a native crash's dump (a Rust or C backtrace of
    hundreds of lines) would flood the run's output, while the trip's row says that its
    process died and ``analyse`` of that file alone shows the crash."""
    global _slot, _slots
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 2)
    os.close(null)
    with counter.get_lock():
        _slot = counter.value
        counter.value += 1
    _slots = slots
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    else:
        threading.Thread(target=_watch, args=(parent,), daemon=True).start()
    if os.getppid() != parent:  # the parent died before the line above
        os._exit(1)


def _watch(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)


def _tracked(task: Callable[[J], R], index: int, job: J) -> R:
    if 0 <= _slot < len(_slots):
        _slots[_slot] = index
    try:
        return task(job)
    finally:
        if 0 <= _slot < len(_slots):
            _slots[_slot] = -1
