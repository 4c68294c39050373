#!/usr/bin/python3
"""Answer files of the flagship cases (SUNDIALS style: blessed numbers with a tolerance).

usage: answers.py check ANSWERS.csv OUTDIR     compare a run's outputs with the answers
       answers.py bless ANSWERS.csv OUTDIR     write the run's values (keeps each tolerance)

ANSWERS.csv columns: quantity, value, rtol, what. The quantities, read from the outputs of
`hsgsim run CASE --out OUTDIR`:
  torque_N_m            history.csv torque_N_m, time mean over the last 20 % of the run
                        (one row for a steady scene)
  beta0_c<k>_m2_5_s     network.h5 /network/beta0[k], per compartment (k = 0 .. K-1)
  compartments          the compartment count K (exact)
  d10_end_m, d50_end_m, d90_end_m   summary.csv, the last output time
A run passes when every quantity is within rtol of its answer (|v - a| <= rtol |a|), the
compartment count is equal, and no quantity is missing or extra.
"""
import csv
import sys

import h5py


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def extract(out):
    q = {}
    hist = read_csv(f"{out}/history.csv")
    t = [float(r["time_s"]) for r in hist]
    tq = [float(r["torque_N_m"]) for r in hist]
    t_end = t[-1]
    window = [v for ti, v in zip(t, tq) if ti >= t_end - 0.2 * (t_end - t[0])]
    q["torque_N_m"] = sum(window) / len(window)
    with h5py.File(f"{out}/network.h5", "r") as f:
        beta0 = f["network/beta0"][()]
    q["compartments"] = float(len(beta0))
    for k, b in enumerate(beta0):
        q[f"beta0_c{k}_m2_5_s"] = float(b)
    last = read_csv(f"{out}/summary.csv")[-1]
    for p in ("d10", "d50", "d90"):
        q[f"{p}_end_m"] = float(last[f"{p}_m"])
    return q


def main(mode, answers, out):
    got = extract(out)
    rows = read_csv(answers)
    if mode == "bless":
        tol = {r["quantity"]: (r["rtol"], r["what"]) for r in rows}
        with open(answers, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["quantity", "value", "rtol", "what"])
            for k, v in got.items():
                rtol, what = tol.get(k, ("0" if k == "compartments" else "1e-3", ""))
                w.writerow([k, f"{v:.9g}", rtol, what])
        print(f"blessed {len(got)} quantities into {answers}")
        return 0
    bad = []
    for r in rows:
        k, a, rtol = r["quantity"], float(r["value"]), float(r["rtol"])
        if k not in got:
            bad.append(f"{k}: missing from the outputs")
            continue
        v = got.pop(k)
        ok = abs(v - a) <= rtol * abs(a)
        print(f"{'ok  ' if ok else 'FAIL'} {k:22s} {v:.9g}  answer {a:.9g}  rel {abs(v - a) / abs(a) if a else abs(v):.2e} (rtol {rtol:g})")
        if not ok:
            bad.append(f"{k} = {v:.9g}, answer {a:.9g} (rtol {rtol:g})")
    for k in got:
        bad.append(f"{k}: in the outputs but not in {answers}")
    for b in bad:
        print("FAIL:", b)
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[1] not in ("check", "bless"):
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
