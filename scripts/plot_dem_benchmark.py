#!/usr/bin/python3
"""Bar chart of the DEM throughput benchmark (benchmarks/dem/run.sh).

    /usr/bin/python3 scripts/plot_dem_benchmark.py [benchmarks/results/dem.csv] [docs/dem_benchmark.png]

One panel per packing kind (monodisperse, bi-disperse); groups of bars per sphere count and
thread count (1 and 2 threads / MPI ranks), one bar per code; particle-steps per second on a
logarithmic axis, the value written above each bar. Needs Debian's python3-matplotlib and
python3-numpy.
"""
import csv
import os
import re
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, 'benchmarks', 'results', 'dem.csv')
dst = sys.argv[2] if len(sys.argv) > 2 else os.path.join(root, 'docs', 'dem_benchmark.png')

rows = list(csv.DictReader(open(src)))
# A run that started on a busy machine ("idle N% before the run" with N < 90) is not drawn: its
# number says more about the load than about the code.
idle = lambda r: int(re.search(r'idle (\d+)%', r.get('notes', '')).group(1)) if re.search(r'idle (\d+)%', r.get('notes', '')) else 100
rows = [r for r in rows if idle(r) >= 90]
codes = [c for c in ('p2f', 'liggghts', 'yade') if any(r['code'] == c for r in rows)]
labels = {'p2f': 'pore2field', 'liggghts': 'LIGGGHTS 3.8.0 (MPI ranks)', 'yade': 'Yade 2023.02a'}
colours = {'p2f': '#1f77b4', 'liggghts': '#ff7f0e', 'yade': '#2ca02c'}
kinds = [k for k in ('mono', 'bi') if any(r['kind'] == k for r in rows)]
titles = {'mono': 'monodisperse (d = 1 mm)', 'bi': 'bi-disperse (size ratio ~5; M = 0.3 at 20 000, 0.5 at 100 000)'}
rate = {(r['code'], r['kind'], int(r['n']), int(r['threads'])): float(r['particle_steps_per_s']) for r in rows}

fig, axes = plt.subplots(1, len(kinds), figsize=(6.5 * len(kinds), 4.8), squeeze=False)
for ax, kind in zip(axes[0], kinds):
    groups = sorted({(int(r['n']), int(r['threads'])) for r in rows if r['kind'] == kind})
    x = np.arange(len(groups))
    width = 0.8 / len(codes)
    for j, code in enumerate(codes):
        vals = [rate.get((code, kind, n, t), np.nan) for n, t in groups]
        pos = x + (j - (len(codes) - 1) / 2) * width
        ax.bar(pos, vals, width, label=labels[code], color=colours[code])
        for p, v in zip(pos, vals):
            if np.isfinite(v):
                ax.text(p, v * 1.08, '%.2g' % v, ha='center', va='bottom', fontsize=7, rotation=90)
    ax.set_xticks(x)
    ax.set_xticklabels(['%dk\n%d thr' % (n // 1000, t) for n, t in groups])
    ax.set_yscale('log')
    ax.set_ylim(top=ax.get_ylim()[1] * 4)
    ax.set_ylabel('particle-steps per second')
    ax.set_title(titles.get(kind, kind))
    ax.grid(axis='y', which='both', alpha=0.3)
    ax.legend(fontsize=8, loc='upper right')
fig.suptitle('DEM throughput on dense static packings (linear spring + tangential history, 2-vCPU VM, best of 2+ runs)',
             fontsize=10)
fig.tight_layout()
fig.savefig(dst, dpi=120)
print('wrote', dst)
