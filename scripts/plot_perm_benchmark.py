#!/usr/bin/python3
"""Charts of benchmarks/perm/run.sh output: phase times and floor against N, peak memory,
PFV permeability against Kozeny-Carman and van der Hoef, and pore2field against Yade.

    /usr/bin/python3 scripts/plot_perm_benchmark.py [benchmarks/results] [docs/perm_benchmark.png]
"""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

results = sys.argv[1] if len(sys.argv) > 1 else "benchmarks/results"
png = sys.argv[2] if len(sys.argv) > 2 else "docs/perm_benchmark.png"
rows = list(csv.DictReader(open(os.path.join(results, "perm.csv"))))
yade_path = os.path.join(results, "perm_yade.csv")
yade = list(csv.DictReader(open(yade_path))) if os.path.exists(yade_path) else []

phases = ["triangulate_s", "geometry_s", "assemble_s", "analyse_s", "factorise_s", "solve_s", "fluxes_s"]
fig, ax = plt.subplots(2, 2, figsize=(12, 9))
for kind, marker in (("mono", "o"), ("bi", "s")):
    sel = sorted((r for r in rows if r["kind"] == kind), key=lambda r: int(r["n"]))
    if not sel:
        continue
    n = [int(r["n"]) for r in sel]
    ax[0, 0].plot(n, [float(r["perm_total_s"]) for r in sel], marker + "-", label=f"{kind}: end to end")
    ax[0, 0].plot(n, [float(r["floor_s"]) for r in sel], marker + "--", label=f"{kind}: floor (CGAL + solver)")
    for p in ("triangulate_s", "geometry_s", "factorise_s"):
        ax[0, 0].plot(n, [float(r[p]) for r in sel], marker + ":", alpha=0.6, label=f"{kind}: {p[:-2]}")
    ax[0, 1].plot(n, [float(r["peak_rss_mb"]) / 1e3 for r in sel], marker + "-", label=kind)
    ax[1, 0].plot(n, [float(r["K_over_KC"]) for r in sel], marker + "-", label=f"{kind}: K / Kozeny-Carman")
    ax[1, 0].plot(n, [float(r["K_over_vdH"]) for r in sel], marker + "--", label=f"{kind}: K / van der Hoef")
ax[0, 0].set(xscale="log", yscale="log", xlabel="spheres", ylabel="time [s]", title="perm: time per phase")
ax[0, 1].set(xscale="log", xlabel="spheres", ylabel="peak memory [GB]", title="perm: peak memory")
ax[1, 0].set(xscale="log", xlabel="spheres", ylabel="ratio", title="PFV K against correlations")
for kind, marker in (("mono", "o"), ("bi", "s")):
    sel = sorted((r for r in yade if r["kind"] == kind), key=lambda r: int(r["n"]))
    if sel:
        n = [int(r["n"]) for r in sel]
        ax[1, 1].plot(n, [float(r["yade_total_s"]) / float(r["p2f_total_s"]) for r in sel], marker + "-",
                      label=f"{kind}: speed-up (whole process)")
        ax[1, 1].plot(n, [100 * (float(r["K_p2f"]) / float(r["K_yade"]) - 1) for r in sel], marker + "--",
                      label=f"{kind}: K difference [%]")
ax[1, 1].set(xscale="log", xlabel="spheres", title="pore2field against Yade FlowEngine (clamp off)")
for a in ax.flat:
    a.grid(True, which="both", alpha=0.3)
    if a.get_legend_handles_labels()[0]:
        a.legend(fontsize=7)
fig.tight_layout()
fig.savefig(png, dpi=110)
print("wrote", png)
