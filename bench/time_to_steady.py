#!/usr/bin/python3
"""The whole-run cost of the transient solver (issue 13): the 800 rpm disc impeller
(cases/disc_impeller_800rpm.toml) from rest to its steady state at 16 x 48 .. 128 x 384 cells,
with the solids pressure explicit and implicit, each run `hsgsim cfd` in a process of its own,
one after another (OMP_NUM_THREADS=1, or --threads: a step's threads). Writes OUT.csv (cells, steps, the steady time, wall
time, us/cell/step, what limited the steps, the steady window's torque, bed height and mean
Theta) and OUT.png (wall time and steps against cells), and prints the grid convergence of the
three finest meshes (scripts/gci.py's Celik procedure) for each mode.

Usage: bench/time_to_steady.py HSGSIM WORKDIR OUT.csv [--meshes 16,32,64,128] [--modes explicit,implicit]
       (modes: explicit, implicit, explicit-amg, implicit-amg, explicit-pfmg, implicit-pfmg: the
       last four with the multigrid pressure and BoomerAMG or the block PFMG for the velocity
       systems)
       [--max-wall S] [--case CASE] [--threads 1|2]
A run whose WORKDIR/<mode>_<nr>x<nz>/ already holds a finished or stopped run is read, not run
again, so that a long study can be resumed or collected; a run stopped by --max-wall
(exit code 130) is reported with its step rate and the steps it would need (the steady time
of the other mode's run of that mesh over the stopped run's mean step so far, at its rate so
far: an estimate, in the columns estimated_steps and estimated_wall_s)."""
import argparse
import collections
import csv
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import gci  # noqa: E402

STEADY = re.compile(r"(?<!NOT )steady at t = ([0-9.eE+-]+) s after (\d+) steps \(([0-9.]+) s wall, ([0-9.]+) us/cell/step\)")
# the modes: the solids pressure, and the solvers (the defaults: direct pressure, ilu)
MODES = {"explicit": {"solids_pressure": "explicit", "pressure_solver": "direct", "velocity_solver": "ilu"},
         "implicit": {"solids_pressure": "implicit", "pressure_solver": "direct", "velocity_solver": "ilu"},
         "explicit-amg": {"solids_pressure": "explicit", "pressure_solver": "multigrid", "velocity_solver": "amg"},
         "implicit-amg": {"solids_pressure": "implicit", "pressure_solver": "multigrid", "velocity_solver": "amg"},
         "explicit-pfmg": {"solids_pressure": "explicit", "pressure_solver": "multigrid", "velocity_solver": "pfmg"},
         "implicit-pfmg": {"solids_pressure": "implicit", "pressure_solver": "multigrid", "velocity_solver": "pfmg"}}
STOPPED = re.compile(r"at t = ([0-9.eE+-]+) s \(step (\d+)\)")


def run_dir(work, mode, nr):
    return os.path.join(work, f"{mode}_{nr}x{3 * nr}")


def run(hsgsim, case, work, mode, nr, max_wall, threads):
    d = run_dir(work, mode, nr)
    log = d + ".log"
    if os.path.exists(log) and (STEADY.search(open(log).read()) or STOPPED.search(open(log).read())):
        return d, log  # done (finished, or stopped at --max-wall): read, not run again
    args = [hsgsim, "--set", f"cfd.mesh.cells_r={nr}", "--set", f"cfd.mesh.cells_z={3 * nr}"]
    for key, value in MODES[mode].items():
        args += ["--set", f"cfd.transient.{key}={value}"]
    args += ["cfd", case, "--out", d] + (["--max-wall", str(max_wall)] if max_wall else [])
    start = time.monotonic()
    with open(log, "w") as f:
        subprocess.run(args, stdout=f, stderr=subprocess.STDOUT, env=dict(os.environ, OMP_NUM_THREADS=str(threads), HSGSIM_PLOTS="off"))
    with open(d + ".wall", "w") as f:
        f.write(f"{time.monotonic() - start:.3f}\n")
    return d, log


def read(d, log, window, n):
    with open(os.path.join(d, "history.csv")) as f:
        rows = list(csv.DictReader(f))
    limits = collections.Counter(r["dt_limit"] for r in rows[1:])
    row = {"cells": None, "steps": None, "steady_time_s": None, "wall_s": None, "us_per_cell_step": None, "finished": False,
           "mean_dt_s": None, "limits": " ".join(f"{k}:{v}" for k, v in limits.most_common())}
    row["cells"] = n
    m = STEADY.search(open(log).read())
    if m:
        row.update(steady_time_s=float(m[1]), steps=int(m[2]), wall_s=float(m[3]), us_per_cell_step=float(m[4]), finished=True)
        row["mean_dt_s"] = row["steady_time_s"] / row["steps"]
        for column, _label in gci.QUANTITIES:
            row[column] = gci.window_mean(d, column, window)[0]
    else:  # stopped (--max-wall): the step rate so far, at the time reached
        m = STOPPED.search(open(log).read())
        if m and os.path.exists(d + ".wall"):
            t, steps, wall = float(m[1]), int(m[2]), float(open(d + ".wall").read())
            row.update(steady_time_s=t, steps=steps, wall_s=wall, mean_dt_s=t / steps, us_per_cell_step=1e6 * wall / (steps * n))
    return row


def estimate(rows):
    """For a stopped run: the steps and wall time to the steady time of the other mode's
    finished run on its mesh, at the stopped run's mean step so far (t / steps: the early
    steps are shorter, so this overestimates a little) and its rate so far (the process's wall
    time, start-up included)."""
    for r in rows:
        if r["finished"] or not r["steps"]:
            continue
        other = [o for o in rows if o["mesh"] == r["mesh"] and o["finished"]]
        if other:
            steps = other[0]["steady_time_s"] / r["mean_dt_s"]
            r["estimated_steps"] = round(steps)
            r["estimated_wall_s"] = steps * r["wall_s"] / r["steps"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("hsgsim")
    ap.add_argument("work")
    ap.add_argument("out")
    ap.add_argument("--meshes", default="16,32,64,128")
    ap.add_argument("--modes", default="explicit,implicit")
    ap.add_argument("--max-wall", type=float, default=0)
    ap.add_argument("--case", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases", "disc_impeller_800rpm.toml"))
    ap.add_argument("--window", type=float, default=0.3)
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    rows = []
    for mode in a.modes.split(","):
        for nr in (int(x) for x in a.meshes.split(",")):
            d, log = run(a.hsgsim, a.case, a.work, mode, nr, a.max_wall, a.threads)
            r = {"mode": mode, "mesh": f"{nr}x{3 * nr}", **read(d, log, a.window, 3 * nr * nr)}
            rows.append(r)
            print(", ".join(f"{k} {v:.5g}" if isinstance(v, float) else f"{k} {v}" for k, v in r.items()), flush=True)
    estimate(rows)
    for r in rows:
        if "estimated_steps" in r:
            print(f"{r['mode']} {r['mesh']} stopped at t = {r['steady_time_s']:.4g} s after {r['steps']} steps: estimated {r['estimated_steps']} steps, "
                  f"{r['estimated_wall_s']:.0f} s to the steady state")
    fields = ["mode", "mesh", "cells", "finished", "steps", "steady_time_s", "mean_dt_s", "wall_s", "us_per_cell_step", "estimated_steps", "estimated_wall_s",
              "limits"] + [c for c, _ in gci.QUANTITIES]
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    for mode in a.modes.split(","):
        done = [r for r in rows if r["mode"] == mode and r["finished"]]
        if len(done) < 3:
            continue
        fine = sorted(done, key=lambda r: -r["cells"])[:3]
        dirs = [run_dir(a.work, mode, int(r["mesh"].split("x")[0])) for r in fine]
        h = [gci.size(d)[0] for d in dirs]
        for column, label in gci.QUANTITIES:
            g = gci.celik(h, [r[column] for r in fine])
            if g:
                print(f"{mode}, {label}: {', '.join(f'{r[column]:.5g}' for r in fine)} (fine to coarse); order {g['order']:.2f}, "
                      f"extrapolated {g['extrapolated']:.5g}, GCI_fine {g['gci']:.2%}{'' if g['monotone'] else ' (oscillatory)'}{'' if g['converging'] else ' NOT CONVERGING'}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    names = {"explicit": "explicit solids pressure", "implicit": "implicit solids pressure",
             "explicit-amg": "explicit, PFMG + AMG", "implicit-amg": "implicit, PFMG + AMG",
             "explicit-pfmg": "explicit, PFMG + block PFMG", "implicit-pfmg": "implicit, PFMG + block PFMG"}
    for mode in a.modes.split(","):
        done = [r for r in rows if r["mode"] == mode and r["finished"]]
        est = [r for r in rows if r["mode"] == mode and "estimated_steps" in r]
        line = ax[0].loglog([r["cells"] for r in done], [r["wall_s"] for r in done], "o-", label=names.get(mode, mode))[0]
        ax[1].loglog([r["cells"] for r in done], [r["steps"] for r in done], "o-", color=line.get_color(), label=names.get(mode, mode))
        if est and done:  # a stopped run: its estimate, hollow and dashed
            for k, key in ((0, "estimated_wall_s"), (1, "estimated_steps")):
                ax[k].loglog([done[-1]["cells"], est[0]["cells"]], [done[-1]["wall_s" if k == 0 else "steps"], est[0][key]], "o--", mfc="none",
                             color=line.get_color(), label="estimated from a stopped run" if k == 0 else None)
    ax[0].set_xlabel("cells")
    ax[0].set_ylabel("wall time to the steady state [s]")
    ax[1].set_xlabel("cells")
    ax[1].set_ylabel("steps to the steady state")
    for x in ax:
        x.grid(True, which="both", alpha=0.3)
        x.legend()
    fig.suptitle("disc impeller, 800 rpm, from rest to steady (this 2-core VM)")
    fig.tight_layout()
    fig.savefig(os.path.splitext(a.out)[0] + ".png", dpi=120)


if __name__ == "__main__":
    main()
