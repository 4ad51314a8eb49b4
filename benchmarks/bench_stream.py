"""A day of traffic: FLM4's long-distance lorries through a 40 m span with 20 modes, fatigue at three sections, in
this process and on a Dask LocalCluster of two workers, timed against the Fig. 4 case in the same run, and the
peak memory for two stream lengths (it must not grow with the stream).

Run:  python benchmarks/bench_stream.py [--lorries 500 5000] [--workers 2]

In process, the stream runs on one thread and on --workers threads (its independent parts side by side; the
compiled kernels let go of the GIL). The Fig. 4 case is timed as the least of five runs of a hundred, the machine's
own speed with its noise left out, so the ratio errs high.

Each stream runs in its own process, so that its peak resident memory is its own (the cluster's workers are
processes of their own: their peak is not in the figure). The lorries come 5 000 a day (208 an hour, exponential
headways with a 2 s least gap): about one gap in ten is quiet (the vibration decays below 1e-6 over it), and the
events between quiet gaps are solved side by side on the cluster.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent  # timing.py's folder, for the stream's own process
STREAM = """
import json, resource, sys, time
sys.path.insert(0, {here!r})
import vbi
from timing import fig4_seconds
from vbi.damage import DetailCategory
from vbi.dashboard.cluster import study_client
from vbi.lorries import flm4
from vbi.stream import run_stream
case = vbi.Case(span=40.0, modes=20)
fig4 = fig4_seconds()
run_stream(case, flm4("long-distance", 3, 208.0), fatigue=["moment@20"])  # compiled and warm
with study_client({workers}) as client:
    executor = None if client is None else client.get_executor(pure=False)
    if executor is not None:  # the workers warm too
        run_stream(case, flm4("long-distance", 40, 208.0, seed=1), fatigue=["moment@20"], executor=executor)
    start = time.perf_counter()
    result = run_stream(case, flm4("long-distance", {lorries}, 208.0), fatigue=["moment@10", "moment@20", "shear@0"],
                        section_modulus_m3=0.05, detail=DetailCategory(71), executor=executor, threads={threads})
    seconds = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
summary = result.summary()
print(json.dumps({{"seconds": seconds, "fig4_ms": 1000 * fig4, "peak_MB": peak, "events": summary["events"],
                  "damage": result.fatigue[1].damage(), "neglected": result.neglected,
                  "damage_amplification": summary["fatigue"][1]["damage_amplification"]}}))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lorries", type=int, nargs="+", default=[500, 5000])
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    for lorries in args.lorries:
        for workers, threads in ((None, 1), (None, args.workers), (args.workers, 1)):
            code = STREAM.format(lorries=lorries, workers=workers, threads=threads, here=str(HERE))
            done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
            row = json.loads(done.stdout.strip().splitlines()[-1])
            per = 1000 * row["seconds"] / lorries
            where = (f"on a LocalCluster of {workers}" if workers is not None else
                     "in this process" + (f" on {threads} threads" if threads > 1 else ", one thread"))  # fmt: skip
            print(f"{lorries} FLM4 long-distance lorries ({row['events']} events), 40 m, 20 modes, 3 sections, "
                  f"{where}: {row['seconds']:.1f} s ({per:.1f} ms a lorry, {per / row['fig4_ms']:.0f}× the Fig. 4 "
                  f"case's {row['fig4_ms']:.2f} ms in the same run); peak {row['peak_MB']:.0f} MB; midspan D = "
                  f"{row['damage']:.6g} (×{row['damage_amplification']:.4f} quasi-static); vibration neglected at "
                  f"quiet gaps ≤ {row['neglected']:.1e} y_st", flush=True)


if __name__ == "__main__":
    main()
