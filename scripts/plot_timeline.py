#!/usr/bin/python3
"""Plot a process timeline (hsgsim run on a case with [[process.stages]]): d10/d50/d90 and the
impeller torque over time, stage boundaries marked, flow re-solves as ticks. Usage:
plot_timeline.py timeline.csv timeline.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, out):
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{src}: no rows")
    t = [float(r["time_s"]) for r in rows]
    fig, (a, b) = plt.subplots(2, 1, figsize=(7.5, 6.2), sharex=True, constrained_layout=True)
    for q, style in (("d10_m", ":"), ("d50_m", "-"), ("d90_m", "--")):
        a.plot(t, [1e3 * float(r[q]) for r in rows], style, color="C0", label=q[:-2])
    a.set_ylabel("granule diameter [mm]")
    a.legend(loc="lower right")
    b.step(t, [float(r["torque_N_m"]) for r in rows], where="post", color="C3", label="torque")
    b.set_ylabel("impeller torque [N m]")
    b.set_xlabel("time [s]")
    ls = b.twinx()
    ls.plot(t, [float(r["liquid_solid_ratio"]) for r in rows], color="C2", alpha=0.7)
    ls.set_ylabel("liquid/solid [-]", color="C2")
    # stage boundaries (a stage's last row is at its end) and flow solves
    last_stage, last_flow = rows[0]["stage"], rows[0]["flow_solves"]
    starts = [(t[0], rows[0]["stage"])]
    for i, (r, x) in enumerate(zip(rows, t)):
        if r["stage"] != last_stage:
            starts.append((t[i - 1], r["stage"]))
            for ax in (a, b):
                ax.axvline(t[i - 1], color="0.5", lw=0.8)
            last_stage = r["stage"]
        if r["flow_solves"] != last_flow:
            b.plot([x], [float(r["torque_N_m"])], "k|", ms=10)
            last_flow = r["flow_solves"]
    for k, (x, name) in enumerate(starts):
        a.text(x, 0.97 - 0.06 * (k % 2), " " + name, va="top", fontsize=8, color="0.3", transform=a.get_xaxis_transform())
    a.set_title(f"granulation over its stages ({rows[-1]['flow_solves']} flow solves, | marks a re-solve)", fontsize=10)
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
