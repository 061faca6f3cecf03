#!/usr/bin/python3
"""The paper's Fig. 7 for one `pore2field pack` result: porosity, contact friction, mean stress,
unbalanced force (log) and coordination number against the DEM step, the stages (growth,
lubrication, relaxation) marked.

    /usr/bin/python3 scripts/plot_pack_history.py PACKING.h5 OUT.png [YADE_HISTORY.csv]

YADE_HISTORY.csv (optional, from benchmarks/reference/yade_pack.py) is overlaid in grey.
"""
import csv
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

if len(sys.argv) < 3:
    sys.exit(__doc__)
path, png = sys.argv[1], sys.argv[2]
with h5py.File(path, "r") as f:
    h = {k: f["history"][k][:] for k in f["history"]}
    n = f["spheres/radius"].shape[0]
yade = None
if len(sys.argv) > 3:
    rows = list(csv.DictReader(open(sys.argv[3])))
    yade = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}

step = h["step"]
panels = [
    ("porosity", "porosity", False),
    ("friction", "friction tan(phi)", False),
    ("mean_stress", "mean wall stress [kPa]", False),
    ("unbalanced_force", "unbalanced force", True),
    ("coordination", "coordination number", False),
]
fig, axes = plt.subplots(len(panels), 1, figsize=(8, 11), sharex=True)
stage = h["stage"]
colors = {0: "tab:orange", 1: "tab:blue", 2: "tab:green"}
names = {0: "growth", 1: "lubrication", 2: "relaxation"}
for ax, (key, label, log) in zip(axes, panels):
    y = h[key] / (1e3 if key == "mean_stress" else 1.0)
    ax.plot(step, y, "k-", lw=1, label="pore2field")
    if yade is not None and key in yade:
        ax.plot(yade["step"], yade[key] / (1e3 if key == "mean_stress" else 1.0), "-", color="0.6", lw=1,
                label="Yade")
    for s in (0, 1, 2):
        idx = np.where(stage == s)[0]
        if idx.size:
            ax.axvspan(step[idx[0]], step[idx[-1]], color=colors[s], alpha=0.12,
                       label=names[s] if ax is axes[0] else None)
    if log:
        ax.set_yscale("log")
        ax.axhline(0.01, color="r", ls=":", lw=1)
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
axes[0].legend(fontsize=8, ncol=5, loc="upper right")
axes[-1].set_xlabel("DEM step")
axes[0].set_title(f"pore2field pack: {n} spheres ({path.split('/')[-1]}), paper's Fig. 7")
fig.tight_layout()
fig.savefig(png, dpi=120)
print("wrote", png)
