#!/usr/bin/python3
"""Grid convergence index from three transient runs (Celik et al. 2008, J. Fluids Eng. 130,
078001; Roache's safety factor 1.25) of the torque, the bed height and the mean Theta.

    scripts/gci.py FINE_DIR MEDIUM_DIR COARSE_DIR [--window 0.1]

Each DIR is the --out of `hsgsim cfd` on the same case and a different mesh; a quantity of a
run is the mean of its history.csv column over the last `window` seconds, the mesh size
h = (sum of cell areas in the (x, y) plane / N)^(1/2) from fields.csv."""
import argparse
import csv
import math
import sys

QUANTITIES = (("torque_N_m", "torque [N m]"), ("bed_height_m", "bed height [m]"), ("mean_theta_m2_s2", "mean Theta [m2/s2]"))


def window_mean(d, column, window):
    """The mean of history.csv's `column` over the run's last `window` seconds, and the end time."""
    with open(f"{d}/history.csv") as f:
        rows = list(csv.DictReader(f))
    t_end = float(rows[-1]["time_s"])
    vals = [float(r[column]) for r in rows if float(r["time_s"]) > t_end - window]
    return sum(vals) / len(vals), t_end


def size(d):
    """The mean cell size h [m] and the cell count of a run (fields.csv)."""
    with open(f"{d}/fields.csv") as f:
        rows = list(csv.DictReader(f))
    area = sum((float(r["x1_m"]) - float(r["x0_m"])) * (float(r["y1_m"]) - float(r["y0_m"])) for r in rows)
    return math.sqrt(area / len(rows)), len(rows)


def celik(h, f):
    """Celik's procedure for h = (fine, medium, coarse) and the values f on them: a dict with the
    apparent order p, the extrapolated value, the relative change fine-medium, GCI_fine and
    whether the convergence is monotone; None when two meshes give the same value."""
    (h1, h2, h3), (f1, f2, f3) = h, f
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0.0 or e32 == 0.0:
        return None
    s = math.copysign(1.0, e32 / e21)
    p = 2.0
    for _ in range(100):
        q = math.log((r21 ** p - s) / (r32 ** p - s))
        p = abs(math.log(abs(e32 / e21)) + q) / math.log(r21)
    ext = (r21 ** p * f1 - f2) / (r21 ** p - 1.0)
    ea = abs((f1 - f2) / f1)
    # the fine pair changing more than the coarse one is not convergence, whatever p says
    return {"order": p, "extrapolated": ext, "change": ea, "gci": 1.25 * ea / (r21 ** p - 1.0), "monotone": s > 0, "r21": r21, "r32": r32,
            "converging": abs(e21) < abs(e32)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dirs", nargs=3)
    ap.add_argument("--window", type=float, default=0.1)
    a = ap.parse_args()
    sizes = [size(d) for d in a.dirs]
    h = [s[0] for s in sizes]
    if not (h[0] < h[1] < h[2]):
        sys.exit("gci.py: give the runs fine, medium, coarse")
    print(f"mesh, cells, h_m, end_s (means over the last {a.window:g} s)")
    for name, d, (hk, n) in zip(("fine", "medium", "coarse"), a.dirs, sizes):
        print(f"{name}, {n}, {hk:.4g}, {window_mean(d, 'torque_N_m', a.window)[1]:.4g}")
    for column, label in QUANTITIES:
        f = [window_mean(d, column, a.window)[0] for d in a.dirs]
        print(f"{label}: fine {f[0]:.6g}, medium {f[1]:.6g}, coarse {f[2]:.6g}")
        g = celik(h, f)
        if g is None:
            print("  two meshes give the same value: no order can be computed")
            continue
        print(f"  ratio r21 {g['r21']:.3f}, r32 {g['r32']:.3f}; {'monotone' if g['monotone'] else 'OSCILLATORY'} convergence; apparent order p {g['order']:.3f}")
        if not g["converging"]:
            print("  NOT CONVERGING: the fine pair differs more than the coarse pair; the order and GCI below mean nothing")
        print(f"  extrapolated {g['extrapolated']:.6g}; relative change fine-medium {g['change']:.3%}; GCI_fine {g['gci']:.3%} (+- {g['gci'] * abs(f[0]):.3g})")


if __name__ == "__main__":
    main()
