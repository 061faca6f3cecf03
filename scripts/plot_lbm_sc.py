#!/usr/bin/python3
"""LBM on simple cubic arrays against Zick & Homsy: K_LBM / K_exact against nodes per cell.
   /usr/bin/python3 scripts/plot_lbm_sc.py benchmarks/results/lbm_sc.csv docs/lbm_sc.png"""
import csv, sys, collections
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
by = collections.defaultdict(lambda: collections.defaultdict(list))
for r in rows:
    by[float(r["c"])][int(r["n"])].append(float(r["ratio"]))
fig, ax = plt.subplots(figsize=(6.4, 4.2))
for c in sorted(by):
    ns = sorted(by[c])
    mean = [sum(by[c][n]) / len(by[c][n]) for n in ns]
    lo = [min(by[c][n]) for n in ns]
    hi = [max(by[c][n]) for n in ns]
    line, = ax.plot(ns, mean, "o-", label=f"c = {c:g}")
    ax.fill_between(ns, lo, hi, color=line.get_color(), alpha=0.12)
ax.axhspan(0.98, 1.02, color="0.85", zorder=0, label="exact +-2 %")
ax.axhline(1.0, color="k", lw=0.8)
ax.set_xlabel("lattice nodes per cell edge")
ax.set_ylabel("K_LBM / K_Zick&Homsy")
ax.set_title("LBM (TRT, bounce-back) on sc arrays: mean and range over 4 sphere positions", fontsize=9)
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
