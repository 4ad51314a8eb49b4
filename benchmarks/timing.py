"""Timing for the benchmarks: medians, because these machines are shared and noisy."""

import statistics
import time
import timeit


def median_seconds(function, repeats: int) -> float:
    """Median wall time of ``function()`` over ``repeats`` runs, after one warm-up run."""
    function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def loosest_tolerance(solve, error, target: float, floor: float) -> tuple[float, float]:
    """The loosest rtol, halving from 0.1 down to ``floor``, at which ``error(solve(rtol))`` ≤ ``target``.

    Returns the rtol and the error there: the baseline is timed at the accuracy it needs, no tighter.
    """
    rtol = 1e-1
    while error(solve(rtol)) > target and rtol > floor:
        rtol /= 2
    return rtol, error(solve(rtol))


def fig4_seconds() -> float:
    """The Fig. 4 case's solve time: the least of five runs of a hundred after twenty warm-ups, the machine's own
    speed with its noise left out (so a ratio to it errs high)."""
    import vbi

    for _ in range(20):
        vbi.simulate()
    return min(timeit.repeat(vbi.simulate, number=100, repeat=5)) / 100
