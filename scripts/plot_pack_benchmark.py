#!/usr/bin/python3
"""Charts of benchmarks/pack/run.sh output (docs/pack_benchmark.md):
docs/pack_fig4.png, the paper's Fig. 4 (porosity against the fine mass ratio M), and
docs/pack_time.png (wall time of the packing procedure against N, pore2field and Yade).

    /usr/bin/python3 scripts/plot_pack_benchmark.py [benchmarks/results] [docs]
"""
import csv
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

results = sys.argv[1] if len(sys.argv) > 1 else "benchmarks/results"
out = sys.argv[2] if len(sys.argv) > 2 else "docs"


def read(name):
    path = os.path.join(results, name)
    return list(csv.DictReader(open(path))) if os.path.exists(path) else []


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


# --- Fig. 4: porosity against M ------------------------------------------------------------------
fig4 = sorted(read("pack_fig4.csv"), key=lambda r: num(r["M"]))
if fig4:
    fig, ax = plt.subplots(figsize=(7.5, 5))
    ax.axhspan(0.28, 0.415, color="tab:gray", alpha=0.18,
               label="paper: measured porosities 0.28 - 0.415")
    ax.axvline(0.3, color="tab:gray", ls=":", lw=1.2)
    ax.annotate("paper: minimum near M = 0.3", xy=(0.3, 0.285), xytext=(0.45, 0.257),
                fontsize=9, color="0.3")
    m = [num(r["M"]) for r in fig4]
    n = fig4[0]["N"]
    for key, style, label in (
        ("porosity_growth_end", "o--", "end of growth, friction 30 deg"),
        ("porosity_phi10", "s-.", "friction lowered to tan(phi) = 0.177 (10 deg)"),
        ("porosity", "D-", "frictionless limit (densest reached)"),
    ):
        ax.plot(m, [num(r[key]) for r in fig4], style, label=label)
    # frictionless limit at another N (wall-effect check): pack_fig4_<N>.csv and the `densest` rows
    extra = {}
    for name in sorted(os.listdir(results)):
        if name.startswith("pack_fig4_") and name.endswith(".csv"):
            for r in read(name):
                extra.setdefault(r["N"], []).append((num(r["M"]), num(r["porosity"])))
    for r in read("pack.csv"):
        if r["case"] == "densest" and r["N"] != n:
            extra.setdefault(r["N"], []).append((num(r["M"]), num(r["porosity"])))
    for nn, pts in sorted(extra.items()):
        pts = sorted(set(pts))
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "D", mfc="none", ms=8,
                label=f"frictionless limit, N = {nn}")
    ax.set(xlabel="fine mass ratio M = m_fine / (m_fine + m_coarse)", ylabel="porosity",
           title=f"pore2field pack, N = {n}: porosity against M (paper's Fig. 4)",
           xlim=(-0.03, 1.03), ylim=(0.25, 0.5))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper center")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pack_fig4.png"), dpi=130)
    print("wrote", os.path.join(out, "pack_fig4.png"))

# --- wall time against N ----------------------------------------------------------------------
pack = [r for r in read("pack.csv") if r["case"] == "time"]
yade = [r for r in read("pack_yade.csv") if r["code"] == "yade"]
if pack:
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
    for rows, style, label in ((pack, "o-", "pore2field"), (yade, "s-", "Yade 2023.02a")):
        rows = sorted(rows, key=lambda r: int(r["N"]))
        if not rows:
            continue
        nn = [int(r["N"]) for r in rows]
        ax[0].plot(nn, [num(r["seconds"]) for r in rows], style, label=label)
        ax[1].plot(nn, [num(r["particle_steps_per_s"]) for r in rows], style, label=label)
        for r in rows:
            ax[0].annotate(f'{num(r["seconds"]):.0f} s', (int(r["N"]), num(r["seconds"])),
                           textcoords="offset points", xytext=(5, -12), fontsize=8)
    t = pack[0]["target"]
    ax[0].set(xscale="log", yscale="log", xlabel="spheres N", ylabel="wall time [s]",
              title=f"packing to porosity {t} (M = 0.5), 2 threads")
    ax[1].set(xscale="log", xlabel="spheres N", ylabel="particle-steps / s",
              title="DEM throughput during packing")
    for a in ax:
        a.grid(alpha=0.3, which="both")
        a.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pack_time.png"), dpi=130)
    print("wrote", os.path.join(out, "pack_time.png"))
