#!/usr/bin/python3
"""Maps of alpha_s, Theta and |u_s| of a 2D flow: plot_maps.py fields.csv maps.png, or for several
flows at once (one Python start): plot_maps.py f1.csv f2.csv ... m1.png m2.png ..."""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def draw(src, out):
    d = np.genfromtxt(src, delimiter=",", names=True)
    nx, ny = int(d["i"].max()) + 1, int(d["j"].max()) + 1
    xe = np.unique(np.concatenate([d["x0_m"], d["x1_m"]]))
    ye = np.unique(np.concatenate([d["y0_m"], d["y1_m"]]))
    fields = [("alpha_s", "alpha_s [-]", "viridis"), ("theta_m2_s2", "Theta [m2/s2]", "magma"), ("speed_m_s", "|u_s| [m/s]", "plasma")]
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.5), constrained_layout=True)
    for ax, (k, label, cmap) in zip(axes, fields):
        z = np.zeros((ny, nx))
        z[d["j"].astype(int), d["i"].astype(int)] = d[k]
        m = ax.pcolormesh(xe * 1e3, ye * 1e3, z, cmap=cmap, shading="flat")
        ax.set_aspect("equal")
        ax.set_xlabel("r or x [mm]")
        ax.set_ylabel("z or y [mm]")
        fig.colorbar(m, ax=ax, label=label)
    fig.savefig(out, dpi=110)
    plt.close(fig)


args = sys.argv[1:]
if not args or len(args) % 2:
    sys.exit(__doc__)
half = len(args) // 2
for src, out in zip(args[:half], args[half:]):
    draw(src, out)
