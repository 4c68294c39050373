#!/usr/bin/python3
"""Two builds of bench_cfd side by side (issue 13): each (size, solver set, threads) of
BM_DiscImpellerStep or BM_Couette2DStep in a process of its own, REPS times, the two builds
alternating, so that a slow spell of the machine falls on both; us/cell/step from the wall
time (real_time / cells; older builds' counter took the calling thread's CPU time). Prints CSV
rows: scene, size, set, threads, cells, the medians of A and B, B / A, B's min and max.
Sets as in bench/scaling.py (0 direct + ilu, 5 multigrid + pfmg, ...).
Usage: bench/compare_builds.py BENCH_CFD_A BENCH_CFD_B [REPS] [SCENE] [SIZES] [SETS] [THREADS]
  (e.g. /tmp/base/build/release/bench/bench_cfd build/release/bench/bench_cfd 3 DiscImpellerStep 16,32,64,128 0,5 2)"""
import statistics
import sys

from scaling import one  # (this folder): one benchmark process, its fields


def wall_us_per_cell(bench, scene, size, solver, threads):
    r = one(bench, scene, size, solver, threads)
    return r["real_time"] * 1e3 / r["cells"], int(r["cells"])  # (the step benchmarks' unit: ms)


def main(a, b, reps="3", scene="DiscImpellerStep", sizes="16,32,64,128", sets="0,5", threads="2"):
    print("scene,size,set,threads,cells,a_us_per_cell_step,b_us_per_cell_step,b_over_a,b_min,b_max")
    for size in sizes.split(","):
        for solver in sets.split(","):
            runs = {"a": [], "b": []}
            for _ in range(int(reps)):
                for name, bench in (("a", a), ("b", b)):
                    us, cells = wall_us_per_cell(bench, scene, size, solver, threads)
                    runs[name].append(us)
            ma, mb = statistics.median(runs["a"]), statistics.median(runs["b"])
            print(f"{scene},{size},{solver},{threads},{cells},{ma:.3f},{mb:.3f},{mb / ma:.3f},{min(runs['b']):.3f},{max(runs['b']):.3f}", flush=True)


if __name__ == "__main__":
    if not 3 <= len(sys.argv) <= 8:
        sys.exit(__doc__)
    main(*sys.argv[1:])
