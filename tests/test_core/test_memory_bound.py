"""Every case the solver accepts fits its memory budget: solved in a process that may not grow by more.

The child process caps its own address space (RLIMIT_AS) at its size after start-up plus the
budget, so an allocation beyond the budget fails there with MemoryError instead of passing unseen.
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from vbi import Case
from vbi.budget import MEMORY_BUDGET, batch_size, cost

ROOT = Path(__file__).resolve().parents[2]

CHILD = """
import json, resource, sys
from vbi import Case, simulate
case, method, update = Case(**json.loads(sys.argv[1])), sys.argv[2], sys.argv[3]
simulate(Case(), method=method)  # the libraries loaded: this is the baseline
with open("/proc/self/status") as status:
    size = next(int(line.split()[1]) * 1024 for line in status if line.startswith("VmSize:"))
resource.setrlimit(resource.RLIMIT_AS, (size + int(sys.argv[4]), resource.RLIM_INFINITY))
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
result = simulate(case, method=method, update=update, max_iterations=int(sys.argv[5]), memory_budget=int(sys.argv[4]))
grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) * 1024
print(json.dumps({"grown": grown, "samples": len(result.t), "route": result.route}))
"""

# Near the top of a budget, and quick: the most samples (slow crossings, many modes) on each route.
HEAVY = [
    ({"modes": 20, "alpha": 0.0003}, "iterative", "auto", 200, MEMORY_BUDGET),
    ({"vehicle": "five-axle", "modes": 20, "alpha": 0.01}, "iterative", "gmres", 200, MEMORY_BUDGET // 2),
    ({"modes": 20, "alpha": 0.0005}, "iterative", "anderson", 200, MEMORY_BUDGET // 4),
    ({"modes": 10, "alpha": 0.0004}, "monolithic", "auto", 1, MEMORY_BUDGET // 4),
]


@pytest.mark.parametrize(("inputs", "method", "update", "iterations", "budget"), HEAVY,
                         ids=["gmres", "gmres-five-axle", "anderson", "monolithic"])  # fmt: skip
def test_a_case_near_the_budget_is_solved_within_it(inputs, method, update, iterations, budget):
    estimate = cost(Case(**inputs).crossing(), method, update)
    assert 0.5 * budget < estimate.bytes <= budget  # it is a heavy case, and it is accepted
    done = subprocess.run(
        [sys.executable, "-c", CHILD, json.dumps(inputs), method, update, str(budget), str(iterations)],
        capture_output=True, text=True, cwd=ROOT, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    measured = json.loads(done.stdout)
    assert measured["grown"] < budget
    assert measured["grown"] < 1.25 * estimate.bytes  # the estimate is a fair guide, not a loose bound


SWEEP_CHILD = """
import json, resource, sys
from vbi import Case, simulate
from vbi.parametric import sweep
base, gammas = Case(**json.loads(sys.argv[1])), json.loads(sys.argv[2])
sweep({"gamma": gammas[:2]}, Case())  # the libraries loaded: this is the baseline
with open("/proc/self/status") as status:
    size = next(int(line.split()[1]) * 1024 for line in status if line.startswith("VmSize:"))
resource.setrlimit(resource.RLIMIT_AS, (size + int(sys.argv[3]), resource.RLIM_INFINITY))
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
table = sweep({"gamma": gammas}, base)
grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) * 1024
print(json.dumps({"grown": grown, "complete": table.complete}))
"""


def test_a_sweeps_batch_of_heavy_cases_fits_the_budget():
    base, gammas = {"modes": 20, "alpha": 0.002}, np.linspace(0.3, 0.9, 13).tolist()
    crossings = [Case(**base, gamma=gamma).crossing() for gamma in gammas]
    assert len({crossing.batch_key() for crossing in crossings}) == 1  # one batch ...
    each, fallback = cost(crossings[0], "iterative", "march").bytes, cost(crossings[0], "monolithic").bytes
    assert batch_size(crossings[0], 96) == len(gammas)  # ... of them all, sized to fit
    assert 0.75 * MEMORY_BUDGET < len(gammas) * each + fallback <= MEMORY_BUDGET
    done = subprocess.run([sys.executable, "-c", SWEEP_CHILD, json.dumps(base), json.dumps(gammas), str(MEMORY_BUDGET)],
                          capture_output=True, text=True, cwd=ROOT, timeout=300)  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    measured = json.loads(done.stdout)
    assert measured["complete"] and measured["grown"] < MEMORY_BUDGET


HEAP = """
import numpy as np
from vbi.batch import bound_heap, resident_bytes
bound_heap(held=0)  # the mark: the resident size after a hand-back
blocks = [np.ones(8_000) for _ in range(4_000)]  # 64 kB each: from the heap, not mapped on their own
kept = blocks[::50]  # what a long run still holds, scattered through what it freed
del blocks
before = resident_bytes()
print(before, bound_heap(), resident_bytes(), bound_heap(), len(kept))
"""


def test_the_heap_is_handed_back_once_the_resident_size_grows_past_the_bound():
    """A long run's events free what glibc keeps (about 250 MB a process by 50 000 lorries, before the bound):
    once the process has grown by more than the bound since the last hand-back, the free pages go back to the
    system; right after, nothing is done (the heap's free bytes stay counted as free: they cannot be the test)."""
    done = subprocess.run([sys.executable, "-c", HEAP], capture_output=True, text=True, check=True, cwd=ROOT)
    before, handed, after, again, _ = done.stdout.split()
    assert handed == "True" and again == "False"
    assert int(before) - int(after) > 200 * 2**20  # nearly all of the 250 MB freed
