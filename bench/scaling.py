#!/usr/bin/python3
"""The transient solver's cost per cell and step against the mesh (issue 13): each (scene, size,
pressure solver) of bench_cfd's BM_DiscImpellerStep / BM_Couette2DStep in a process of its own
(so that the peak RSS is that size's), REPS times; prints and writes the medians as CSV.
Usage: bench/scaling.py BENCH_CFD OUT.csv [REPS]   (e.g. build/release/bench/bench_cfd)"""
import csv
import json
import statistics
import subprocess
import sys

SIZES = {"DiscImpellerStep": [16, 32, 64, 128, 256, 316], "Couette2DStep": [45, 90, 180, 360, 720, 894]}


def one(bench, name, size, solver):
    out = subprocess.run([bench, f"--benchmark_filter=^BM_{name}/{size}/{solver}$", "--benchmark_format=json", "--benchmark_min_time=1"],
                         check=True, capture_output=True, text=True).stdout
    b = json.loads(out)["benchmarks"][0]
    return {k: b[k] for k in ("real_time", "us_per_cell_step", "cells", "linear_iterations", "pressure_iterations", "peak_rss_B_per_cell")}


def main(bench, dest, reps=3):
    rows = []
    for name, sizes in SIZES.items():
        for size in sizes:
            for solver in (0, 1):
                runs = [one(bench, name, size, solver) for _ in range(reps)]
                med = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
                row = {"scene": name, "size": size, "pressure_solver": "multigrid" if solver else "direct", "cells": int(med["cells"]),
                       "ms_per_step": med["real_time"], "us_per_cell_step": med["us_per_cell_step"],
                       "us_per_cell_step_min": min(r["us_per_cell_step"] for r in runs), "us_per_cell_step_max": max(r["us_per_cell_step"] for r in runs),
                       "linear_iterations": med["linear_iterations"], "pressure_iterations": med["pressure_iterations"],
                       "peak_rss_kB_per_cell": med["peak_rss_B_per_cell"] / 1024.0}
                rows.append(row)
                print(",".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in row.values()), flush=True)
    with open(dest, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) == 4 else 3)
