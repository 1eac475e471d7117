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


@pytest.mark.parametrize("cores", [1, 2])
@pytest.mark.parametrize("n", [0, 1, 2, 9])
def test_map_gives_every_result_in_order(monkeypatch, cores, n):
    monkeypatch.setattr(threads, "available_cores", lambda: cores)
    caller = threading.get_ident()
    out = list(threads.map_in_two_threads(lambda i: (i * i, threading.get_ident()), range(n)))
    assert [value for value, _ in out] == [i * i for i in range(n)]
    helper = {ident for _, ident in out} - {caller}
    assert bool(helper) == (cores == 2 and n >= 2)
    # the odd items are the helper's: the caller computes the even ones
    if cores == 2 and n >= 2:
        assert all((ident == caller) == (i % 2 == 0) for i, (_, ident) in enumerate(out))


def test_map_holds_at_most_two_results_ahead(monkeypatch):
    import time

    monkeypatch.setattr(threads, "available_cores", lambda: 2)
    started: list[int] = []

    def work(i: int) -> int:
        started.append(i)
        return i

    results = threads.map_in_two_threads(work, list(range(40)))
    assert next(results) == 0
    time.sleep(0.3)  # the caller does not take the next results: the helper must wait
    helper_items = [i for i in started if i % 2 == 1]
    assert helper_items == [1, 3], started
    assert list(results) == list(range(1, 40))


@pytest.mark.parametrize("failing", [0, 1, 6, 7])
def test_map_raises_the_first_failure_in_order(monkeypatch, failing):
    monkeypatch.setattr(threads, "available_cores", lambda: 2)

    def work(i: int) -> int:
        if i == failing:
            raise ValueError(f"item {i}")
        return i

    got: list[int] = []

    def consume() -> None:
        for value in threads.map_in_two_threads(work, list(range(20))):
            got.append(value)

    with pytest.raises(ValueError, match=f"item {failing}"):
        consume()
    assert got == list(range(failing))  # every result before the failure, in order


def test_closing_the_map_early_stops_the_helper(monkeypatch):
    import time

    monkeypatch.setattr(threads, "available_cores", lambda: 2)
    done: list[int] = []

    def work(i: int) -> int:
        time.sleep(0.01)
        done.append(i)
        return i

    results = threads.map_in_two_threads(work, list(range(400)))
    assert [next(results) for _ in range(3)] == [0, 1, 2]
    results.close()  # e.g. the caller's write failed: the helper ends after its item
    count = len(done)
    time.sleep(0.1)
    assert len(done) == count <= 8, done
    assert not any(t.name == "railride-helper" for t in threading.enumerate())
