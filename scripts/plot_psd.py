#!/usr/bin/python3
"""Plot the granule size distribution over time from an hsgsim pbm.h5.

usage: plot_psd.py PBM_H5 OUT_PNG
Writes the mass density distribution over ln(d) of the whole vessel at several output
times, and d10/d50/d90 against time.
"""
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main(src, dst):
    with h5py.File(src, "r") as f:
        t = f["time"][()]
        n = f["number"][()]  # T x K x Ns x Nl
        V = f["compartments/volume"][()]
        xs = f["grid/solid_mass_pivots"][()]
        yl = f["grid/liquid_mass_pivots"][()]
        d50 = f["summary/d50"][()]
        d10 = f["summary/d10"][()]
        d90 = f["summary/d90"][()]
        d = f["grid/diameter"][()].ravel()
    mass = xs[:, None] + yl[None, :]
    order = np.argsort(d)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    picks = np.unique(np.linspace(0, len(t) - 1, 6).astype(int))
    for i in picks:
        m = (np.tensordot(V, n[i], axes=(0, 0)) * mass).ravel()[order]
        dd = d[order]
        # mass per log-diameter bin
        bins = np.logspace(np.log10(dd[dd > 0].min()), np.log10(dd.max()), 25)
        h, e = np.histogram(dd, bins=bins, weights=m)
        tot = h.sum()
        if tot > 0:
            a1.plot(np.sqrt(e[1:] * e[:-1]) * 1e3, h / tot / np.diff(np.log(e)), label=f"t = {t[i]:.0f} s")
    a1.set_xscale("log")
    a1.set_xlabel("granule diameter d [mm]")
    a1.set_ylabel("mass density  dM/(M dln d)  [-]")
    a1.legend(fontsize=8)
    a1.set_title("size distribution (vessel)")
    a2.plot(t, d10 * 1e3, label="d10")
    a2.plot(t, d50 * 1e3, label="d50")
    a2.plot(t, d90 * 1e3, label="d90")
    a2.set_xlabel("time t [s]")
    a2.set_ylabel("mass-based percentile [mm]")
    a2.set_yscale("log")
    a2.legend()
    a2.set_title("growth")
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
