"""Two pieces of array work at once on a two-core machine (a helper thread).

numpy releases the GIL inside its array operations (ufuncs, ``take``, ``compress``, the
FFTs), so two independent pieces of large array work run at once on two threads: the
synthetic profile's transforms on the run's grid (four axles, FFTs of ~300,000 points)
split their axles in two with :func:`in_two_threads`; the results never depend on the
split (each piece writes its own outputs). The record CSV's batches of rows are formatted
on two threads and written in order (:func:`map_in_two_threads`): 0.13-0.15 s on one
thread, 0.10-0.13 s on two, for a 20-minute record at 200 Hz (measured; an earlier
measurement found two threads slower while OpenBLAS's idle threads spun on the second
core, which the command line now prevents). The modal recursion, many small array steps,
stays on one thread: the GIL changes hands at every step.
"""

from __future__ import annotations

import functools
import os
import threading
from collections.abc import Callable, Iterator, Sequence
from contextlib import AbstractContextManager
from typing import Any, TypeVar

__all__ = ["available_cores", "for_each_in_two_threads", "in_two_threads", "map_in_two_threads",
           "one_blas_thread"]

First = TypeVar("First")
Second = TypeVar("Second")
Item = TypeVar("Item")
Result = TypeVar("Result")

_AHEAD = 2
"""Results the helper of :func:`map_in_two_threads` may hold before the caller takes them."""


def available_cores() -> int:
    """CPUs this process may use [-].

    Its affinity mask (where the OS has one), at most ``OMP_NUM_THREADS`` when that is set
    to a positive integer: a process told to use one thread (``OMP_NUM_THREADS=1``, as a
    Dask worker's nanny and batch schedulers set it) gets no helper thread either.
    """
    affinity = getattr(os, "sched_getaffinity", None)
    cores = len(affinity(0)) if affinity is not None else (os.cpu_count() or 1)
    limit = os.environ.get("OMP_NUM_THREADS", "").strip()
    if limit.isdigit() and int(limit) > 0:
        cores = min(cores, int(limit))
    return cores


def in_two_threads(first: Callable[[], First],
                   second: Callable[[], Second]) -> tuple[First, Second]:
    """Run ``second`` on a helper thread while ``first`` runs in the caller; return both.

    With one core available both run in the caller, ``first`` then ``second``. An
    exception of either is raised in the caller once both have finished (the caller's
    own first).

    Parameters
    ----------
    first, second : callable
        Independent pieces of work without arguments.

    Returns
    -------
    tuple
        ``(first(), second())``.
    """
    if available_cores() < 2:
        return first(), second()
    results: list[Second] = []
    errors: list[BaseException] = []

    def helper_work() -> None:
        try:
            results.append(second())
        except BaseException as exc:  # re-raised in the calling thread
            errors.append(exc)

    helper = threading.Thread(target=helper_work, name="railride-helper", daemon=True)
    helper.start()
    try:
        mine = first()
    finally:
        helper.join()
    if errors:
        raise errors[0]
    return mine, results[0]


def for_each_in_two_threads(work: Callable[[Item], object], items: Sequence[Item]) -> None:
    """``work(item)`` for every item, alternate items on a helper thread.

    The items' work must be independent (each writes its own outputs), so that a result
    does not depend on which thread computed it: chunks of spectra
    (:mod:`railride.comfort.window_quantile`), a sweep's values
    (:mod:`railride.pipeline.p95_over_values`). With fewer than two items, or one core,
    everything runs in the caller, in order.

    Parameters
    ----------
    work : callable
        Called once per item; its return value is ignored.
    items : sequence
        What to work on.
    """
    stop = threading.Event()    # set by the first failure (or Ctrl-C): the other thread
                                # ends after its current item instead of its whole share

    def share(mine: Sequence[Item]) -> Callable[[], None]:
        def run() -> None:
            try:
                for item in mine:
                    if stop.is_set():
                        return
                    work(item)
            except BaseException:
                stop.set()
                raise
        return run

    if len(items) < 2:
        share(items)()
        return
    in_two_threads(share(items[0::2]), share(items[1::2]))


def map_in_two_threads(work: Callable[[Item], Result],
                       items: Sequence[Item]) -> Iterator[Result]:
    """``work(item)`` for every item, in order; alternate items computed on a helper thread.

    The ordered form of :func:`for_each_in_two_threads`, for work whose results are used in
    order (the blocks of a record CSV, written as they come): the caller computes the even
    items while the helper computes the odd ones, at most :data:`_AHEAD` results ahead of
    the caller (the memory held stays bounded). A failure of either thread is raised in
    the caller, and closing the iterator early (or an exception in the caller's loop)
    stops the helper after its current item. With fewer than two items, or one core,
    everything runs in the caller.

    Parameters
    ----------
    work : callable
        Called once per item; independent of the others.
    items : sequence
        What to work on.

    Yields
    ------
    object
        ``work(items[0])``, ``work(items[1])``, …
    """
    if len(items) < 2 or available_cores() < 2:
        for item in items:
            yield work(item)
        return
    stop = threading.Event()
    room = threading.Semaphore(_AHEAD)
    done = threading.Condition()
    results: dict[int, tuple[bool, Any]] = {}

    def helper_work() -> None:
        for index in range(1, len(items), 2):
            while not room.acquire(timeout=0.05):
                if stop.is_set():
                    return
            if stop.is_set():
                return
            try:
                outcome: tuple[bool, Any] = (True, work(items[index]))
            except BaseException as exc:  # re-raised in the calling thread
                outcome = (False, exc)
            with done:
                results[index] = outcome
                done.notify()
            if not outcome[0]:
                return

    helper = threading.Thread(target=helper_work, name="railride-helper", daemon=True)
    helper.start()
    try:
        for index, item in enumerate(items):
            if index % 2 == 0:
                yield work(item)
                continue
            with done:
                while index not in results:
                    done.wait()
                ok, value = results.pop(index)
            room.release()
            if not ok:
                raise value
            yield value
    finally:
        stop.set()
        helper.join()


@functools.cache
def _controller() -> Any:
    """The process's BLAS thread pools, inspected once.

    threadpoolctl's inspection reads /proc/self/maps: about 1 ms a time, 0.3 s of a
    100-value sweep that asked at each call.
    """
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def one_blas_thread() -> AbstractContextManager[Any]:
    """Context in which BLAS runs on one thread (threadpoolctl), the controller reused.

    railride's matrices are small (up to a few hundred rows): BLAS threads cost more CPU
    than they save and spin on the cores the array work needs, and with one thread the
    last digit of a product does not depend on the machine's thread count. The libraries
    are those loaded at the first call (numpy's and scipy's BLAS, loaded by then).
    """
    return _controller().limit(limits=1, user_api="blas")
