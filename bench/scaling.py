#!/usr/bin/python3
"""The transient solver's cost per cell and step against the mesh (issue 13): each (scene, size,
solvers) of bench_cfd's BM_DiscImpellerStep / BM_Couette2DStep in a process of its own (so that
the peak RSS is that size's), REPS times; prints and writes the medians as CSV. Solvers: 0 the
direct pressure + ILU(0), 1 the multigrid pressure + ILU(0), 2 the multigrid pressure + BoomerAMG;
3 and 4 as 0 and 2 with the implicit solids pressure; 5 the multigrid pressure + the block PFMG
(velocity_solver = pfmg), 6 the same with the implicit solids pressure. Each process times at
least 2 s of steps after 50 + 2 untimed ones (bench_cfd.cpp).
THREADS (default 1) is OMP_NUM_THREADS: a step's threads (TwoFluidSpec::threads; 1 or 2; hypre
here is built without OpenMP).
Usage: bench/scaling.py BENCH_CFD OUT.csv [REPS] [SOLVERS] [SCENES] [THREADS]
  (e.g. build/release/bench/bench_cfd out.csv 3 0,1,2 DiscImpellerStep,Couette2DStep 2)"""
import os
import csv
import json
import statistics
import subprocess
import sys

SIZES = {"DiscImpellerStep": [16, 32, 64, 128, 256, 316], "Couette2DStep": [45, 90, 180, 360, 720, 894]}


def one(bench, name, size, solver, threads):
    out = subprocess.run([bench, f"--benchmark_filter=^BM_{name}/{size}/{solver}(/real_time)?$", "--benchmark_format=json", "--benchmark_min_time=2"],
                         check=True, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS=str(threads))).stdout
    b = json.loads(out)["benchmarks"][0]
    return {k: b[k] for k in ("real_time", "us_per_cell_step", "cells", "linear_iterations", "pressure_iterations", "peak_rss_B_per_cell")}


LABELS = {0: ("direct", "ilu"), 1: ("multigrid", "ilu"), 2: ("multigrid", "amg"), 3: ("direct", "ilu"), 4: ("multigrid", "amg"), 5: ("multigrid", "pfmg"),
          6: ("multigrid", "pfmg")}
IMPLICIT = {3, 4, 6}


def main(bench, dest, reps=3, solvers="0,1", scenes=",".join(SIZES), threads="1"):
    rows = []
    for name in scenes.split(","):
        for size in SIZES[name]:
            for solver in (int(s) for s in solvers.split(",")):
                runs = [one(bench, name, size, solver, threads) for _ in range(reps)]
                med = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
                row = {"scene": name, "size": size, "threads": int(threads), "pressure_solver": LABELS[solver][0], "velocity_solver": LABELS[solver][1],
                       "solids_pressure": "implicit" if solver in IMPLICIT else "explicit", "cells": int(med["cells"]),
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
    if not 3 <= len(sys.argv) <= 7:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], *([int(sys.argv[3])] if len(sys.argv) > 3 else []), *sys.argv[4:])
