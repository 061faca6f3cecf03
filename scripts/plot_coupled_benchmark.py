#!/usr/bin/python3
"""Cost of a coupled DEM-PFV step per sphere, split by phase, against the dry DEM step
(benchmarks/coupled/run.sh writes the CSV).

    /usr/bin/python3 scripts/plot_coupled_benchmark.py benchmarks/results/coupled.csv docs/coupled_benchmark.png [threads]
"""
import csv
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt

path, png = sys.argv[1], sys.argv[2]
threads = sys.argv[3] if len(sys.argv) > 3 else '1'
rows = [r for r in csv.DictReader(open(path)) if r['threads'] == threads]
# Last run of each (n, every-step or automatic) case.
cases = {}
for r in rows:
    cases[(int(r['n']), r['solve_interval'] == '1')] = r
sizes = sorted({n for n, _ in cases})
phases = [('dem_ms', 'DEM', '#4c72b0'), ('volume_rates_ms', 'pore volume rates', '#55a868'),
          ('solve_ms', 'pressure solve', '#c44e52'), ('forces_ms', 'fluid forces', '#8172b2')]
fig, ax = plt.subplots(figsize=(8, 4.5))
width = 0.38
labels_done = set()
for i, n in enumerate(sizes):
    for j, every in enumerate((True, False)):
        r = cases.get((n, every))
        if r is None:
            continue
        x = i + (j - 0.5) * width
        bottom = 0.0
        for key, label, colour in phases:
            v = 1e3 * float(r[key]) / n  # microseconds per sphere
            ax.bar(x, v, width * 0.95, bottom=bottom, color=colour,
                   label=label if label not in labels_done else None)
            labels_done.add(label)
            bottom += v
        ax.text(x, bottom, '{}\n{:.2g} x'.format('k = 1' if every else 'k = {}'.format(r['solve_interval']),
                                                 float(r['ratio'])), ha='center', va='bottom', fontsize=8)
        dry = 1e3 * float(r['dry_ms']) / n
        ax.plot([x - width / 2, x + width / 2], [dry, dry], 'k-', lw=2,
                label='dry DEM step' if 'dry' not in labels_done else None)
        labels_done.add('dry')
ax.set_xticks(range(len(sizes)))
ax.set_xticklabels(['{:,} spheres\n{:,} cells'.format(n, int(cases[(n, True)]['cells']) if (n, True) in cases else 0)
                    for n in sizes])
ax.set_ylabel('wall time per step and sphere [µs]')
ax.set_title('Coupled step (water, CHOLMOD, {} thread{}): solved every step (k = 1) and every k steps (automatic)'
             .format(threads, '' if threads == '1' else 's'), fontsize=9)
ax.legend(fontsize=8, loc='upper left')
ax.set_ylim(0, ax.get_ylim()[1] * 1.15)
fig.tight_layout()
fig.savefig(png, dpi=120)
print(png)
