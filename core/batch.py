"""What a batch of cases shares: arrays with the case axis first, and memos of what alike cases compute alike."""

from __future__ import annotations

import collections
import contextlib
import ctypes
import os
from collections.abc import Iterator

import numpy as np


def stack(arrays) -> np.ndarray:
    """``arrays`` stacked on a new leading case axis, a fresh array as ``numpy.stack`` gives; without its
    overhead when they are one array (a batch of one, or a study's shared bridge), which a solve pays a
    score of times."""
    arrays = list(arrays)
    first = arrays[0]
    if len(arrays) == 1:
        return np.asarray(first)[None].copy()
    if all(array is first for array in arrays):  # one bridge's or vehicle's array, through a whole study
        first = np.asarray(first)
        stacked = np.empty((len(arrays), *first.shape), dtype=first.dtype)
        stacked[...] = first
        return stacked
    return np.stack(arrays)


def read_only(*arrays) -> tuple:
    """``arrays``, marked read-only: a memo's values are shared by every grid that asks for them."""
    for array in arrays:
        array.flags.writeable = False
    return arrays


_MISSING = object()


class Memo:
    """What alike cases of a study compute alike, kept by a hashable key (primitives, or objects never
    modified once built, which it then holds) and forgotten all at once when ``size`` keys, or arrays of
    ``max_bytes`` in all, are held: a study repeats a few keys, and neither a server nor a day of traffic
    (whose events rarely repeat) may grow without bound."""

    def __init__(self, size: int, max_bytes: int = 16 * 2**20):
        self.size, self.max_bytes, self._values, self._bytes = size, max_bytes, {}, 0

    def get(self, key, compute):
        """The value kept for ``key``, else ``compute()``, kept; nothing is kept for a key of None."""
        if key is None:
            return compute()
        value = self._values.get(key, _MISSING)  # read once: another thread may clear the memo meanwhile
        if value is _MISSING:
            value = compute()
            size = _array_bytes(value)
            if len(self._values) >= self.size or self._bytes + size > self.max_bytes:
                self._values.clear()
                self._bytes = 0
            self._values[key] = value
            self._bytes += size
        return value


def _array_bytes(value) -> int:
    """The bytes of the arrays in ``value`` (an array, or a tuple of them); 0 for anything else."""
    if isinstance(value, np.ndarray):
        return value.nbytes
    if isinstance(value, tuple):
        return sum(_array_bytes(item) for item in value)
    return 0


def one_heap() -> None:
    """Let every thread allocate from glibc's one main heap from now on (``mallopt(M_ARENA_MAX, 1)``): each thread
    would otherwise get an arena of its own, which keeps what that thread's work freed, so that threads solving a
    long stream (of events of every size) hold ever more memory; as fast with threads that spend their time in
    compiled kernels. Process-wide, and a no-op off glibc."""
    try:
        ctypes.CDLL("libc.so.6").mallopt(-8, 1)  # M_ARENA_MAX
    except (OSError, AttributeError):
        pass


HELD_FREE = 24 * 2**20  # bytes a long run's resident memory may grow by between two hand-backs of its heap
_after_release = [0]  # the process's resident bytes after its last hand-back (process-wide, as the heap is)


def resident_bytes() -> int | None:
    """This process's resident memory (bytes), or None where /proc is not there to say."""
    try:
        with open("/proc/self/statm") as statm:
            return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError):
        return None


def release_heap() -> None:
    """Hand the heap's free memory back to the system: glibc keeps what a solve's arrays freed, and a long run
    (a day of traffic, a served lecture) would otherwise hold its highest use for good. A no-op off glibc. The
    resident size after it is the mark :func:`bound_heap` measures growth from."""
    try:
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):  # not glibc: the memory is still reused, only not returned
        pass
    _after_release[0] = resident_bytes() or 0


def bound_heap(held: int | None = None) -> bool:
    """Hand the heap's free memory back once the process's resident memory has grown by more than ``held`` bytes
    (HELD_FREE if None) since the last hand-back; True if it did. Called between a long run's events, what it
    holds then grows by at most that, not with the stream's length. The check costs microseconds and a hand-back
    a few ms, needed once in many events, where handing back after every event costs 60 % of a day's time."""
    resident = resident_bytes()
    if resident is None or resident <= _after_release[0] + (HELD_FREE if held is None else held):
        return False
    release_heap()
    return True


def in_order(work, items, *, executor=None, cancelled=None, ahead: int = 64) -> Iterator:
    """``work(item)`` for each of ``items`` (an iterable, read as it is needed), yielded in order. With
    ``executor`` (a concurrent.futures Executor; ``work`` picklable) at most ``ahead`` items are submitted
    beyond those collected, so a long run holds only those. ``cancelled()`` is checked before each is collected:
    once it is true nothing more is yielded, and what was submitted and not collected is cancelled."""
    items = iter(items)
    if executor is None:
        for item in items:
            if cancelled is not None and cancelled():
                return
            yield work(item)
        return
    waiting: collections.deque = collections.deque()
    try:
        while True:
            while len(waiting) < ahead and (item := next(items, _MISSING)) is not _MISSING:
                waiting.append(executor.submit(work, item))
            if not waiting or cancelled is not None and cancelled():
                return
            future = waiting.popleft()
            yield future.result()
            del future  # the result is the caller's now, not held here
    finally:
        for future in waiting:
            future.cancel()


def in_chunks(work, items, per_chunk: int, *, executor=None, cancelled=None, progress=None) -> tuple[list, bool]:
    """``work(chunk)`` (a list of rows) for ``items`` taken ``per_chunk`` at a time, the rows in order, and
    whether every chunk was done. With ``executor`` (a concurrent.futures Executor; ``work`` picklable) the
    chunks all go there at once and are collected in order; ``cancelled()`` is checked before each chunk is
    collected, and ``progress(rows done, items)`` called after it; the chunks not collected are cancelled."""
    chunks = [items[i : i + per_chunk] for i in range(0, len(items), per_chunk)]
    rows: list = []
    done = 0
    with contextlib.closing(in_order(work, chunks, executor=executor, cancelled=cancelled,
                                     ahead=max(1, len(chunks)))) as each:  # fmt: skip
        for part in each:
            rows += part
            done += 1
            if progress is not None:
                progress(len(rows), len(items))
    return rows, done == len(chunks)
