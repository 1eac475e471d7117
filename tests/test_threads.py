"""Tests of railride.threads: the helper thread's results, order and errors.

Reference: the same callables run one after the other in the calling thread.
"""

from __future__ import annotations

import threading

import pytest

from railride import threads


@pytest.mark.parametrize("cores", [1, 2])
def test_results_in_order_and_where_they_ran(monkeypatch, cores):
    monkeypatch.setattr(threads, "available_cores", lambda: cores)
    caller = threading.get_ident()
    first, second = threads.in_two_threads(lambda: ("a", threading.get_ident()),
                                           lambda: ("b", threading.get_ident()))
    assert first == ("a", caller)
    assert second[0] == "b"
    assert (second[1] == caller) == (cores == 1)


@pytest.mark.parametrize("cores", [1, 2])
@pytest.mark.parametrize("failing", ["first", "second"])
def test_an_error_of_either_reaches_the_caller(monkeypatch, cores, failing):
    monkeypatch.setattr(threads, "available_cores", lambda: cores)
    done = []

    def work(name: str) -> str:
        if name == failing:
            raise ValueError(name)
        done.append(name)
        return name

    with pytest.raises(ValueError, match=failing):
        threads.in_two_threads(lambda: work("first"), lambda: work("second"))
    # with two cores both ran to completion before the caller saw the error
    if cores == 2:
        assert done == ["second" if failing == "first" else "first"]


def test_available_cores_is_a_positive_count():
    assert isinstance(threads.available_cores(), int) and threads.available_cores() >= 1


@pytest.mark.parametrize(("value", "expected_at_most"), [("1", 1), ("2", 2), ("", None),
                                                         ("many", None), ("0", None)])
def test_omp_num_threads_caps_the_cores(monkeypatch, value, expected_at_most):
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    free = threads.available_cores()
    monkeypatch.setenv("OMP_NUM_THREADS", value)
    cores = threads.available_cores()
    assert cores == (free if expected_at_most is None else min(free, expected_at_most))


@pytest.mark.parametrize("cores", [1, 2])
@pytest.mark.parametrize("n", [0, 1, 2, 7])
def test_for_each_works_every_item_once(monkeypatch, cores, n):
    monkeypatch.setattr(threads, "available_cores", lambda: cores)
    seen: list[tuple[int, int]] = []
    lock = threading.Lock()

    def work(item: int) -> None:
        with lock:
            seen.append((item, threading.get_ident()))

    threads.for_each_in_two_threads(work, list(range(n)))
    assert sorted(item for item, _ in seen) == list(range(n))
    helper = {ident for _, ident in seen} - {threading.get_ident()}
    assert bool(helper) == (cores == 2 and n >= 2)


def test_for_each_stops_the_other_thread_after_a_failure(monkeypatch):
    # the caller's items fail at once; the helper's share must end after its current
    # item, not run all of them (an interrupted sweep waited for half its values)
    import time

    monkeypatch.setattr(threads, "available_cores", lambda: 2)
    done: list[int] = []

    def work(item: int) -> None:
        if item % 2 == 0:           # the caller's share (items 0, 2, 4, ...)
            time.sleep(0.05)
            raise KeyboardInterrupt
        time.sleep(0.02)
        done.append(item)

    with pytest.raises(KeyboardInterrupt):
        threads.for_each_in_two_threads(work, list(range(200)))
    assert len(done) < 10, done
