#!/usr/bin/python3
"""Two builds of bench_cfd side by side (issue 13): each (size, solver set, threads) of
BM_DiscImpellerStep or BM_Couette2DStep in a process of its own, REPS times, the two builds
alternating, so that a slow spell of the machine falls on both; us/cell/step from the wall
time (real_time / cells; older builds' counter took the calling thread's CPU time). Prints CSV
rows: scene, size, set, threads, cells, the medians of A and B, B / A, B's min and max.
Sets as in bench/scaling.py (0 direct + ilu, 5 multigrid + pfmg, ...).
Usage: bench/compare_builds.py BENCH_CFD_A BENCH_CFD_B [REPS] [SCENE] [SIZES] [SETS] [THREADS]
  (e.g. /tmp/base/build/release/bench/bench_cfd build/release/bench/bench_cfd 3 DiscImpellerStep 16,32,64,128 0,5 2)"""
import json
import os
import statistics
import subprocess
import sys


def one(bench, scene, size, solver, threads):
    out = subprocess.run([bench, f"--benchmark_filter=^BM_{scene}/{size}/{solver}(/real_time)?$", "--benchmark_format=json", "--benchmark_min_time=2"],
                         check=True, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS=str(threads))).stdout
    b = json.loads(out)["benchmarks"][0]
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b["time_unit"]]
    return b["real_time"] * scale / b["cells"], int(b["cells"])


def main(a, b, reps="3", scene="DiscImpellerStep", sizes="16,32,64,128", sets="0,5", threads="2"):
    print("scene,size,set,threads,cells,a_us_per_cell_step,b_us_per_cell_step,b_over_a,b_min,b_max")
    for size in sizes.split(","):
        for solver in sets.split(","):
            runs = {"a": [], "b": []}
            for _ in range(int(reps)):
                for name, bench in (("a", a), ("b", b)):
                    us, cells = one(bench, scene, size, solver, threads)
                    runs[name].append(us)
            ma, mb = statistics.median(runs["a"]), statistics.median(runs["b"])
            print(f"{scene},{size},{solver},{threads},{cells},{ma:.3f},{mb:.3f},{mb / ma:.3f},{min(runs['b']):.3f},{max(runs['b']):.3f}", flush=True)


if __name__ == "__main__":
    if not 3 <= len(sys.argv) <= 8:
        sys.exit(__doc__)
    main(*sys.argv[1:])
