#!/usr/bin/python3
"""Speed against accuracy on the Terzaghi case: the coupled run's wall time against its
largest settlement and pore-pressure errors, one point per setting
(benchmarks/coupled/terzaghi_sweep.sh writes the CSV).

    /usr/bin/python3 scripts/plot_terzaghi_sweep.py benchmarks/results/terzaghi_sweep.csv docs/terzaghi_sweep.png
"""
import csv
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt

path, png = sys.argv[1], sys.argv[2]
rows = {}
for r in csv.DictReader(open(path)):
    if r['coupled_s']:
        rows[r['case']] = r  # the last run of each case
colours = {'default': 'k', 'coupling.remesh_displacement': '#4c72b0', 'coupling.remesh_interval': '#55a868',
           'coupling.solve_interval': '#c44e52', 'dem.time_step_safety': '#8172b2'}
fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharex=True)
for ax, key, title in ((axes[0], 'pressure_error', 'pore pressure (T >= 0.02), % of the load'),
                       (axes[1], 'settlement_error', 'settlement, % of the final settlement')):
    seen = set()
    for name, r in rows.items():
        c = colours.get(r['setting'], 'grey')
        label = r['setting'] if r['setting'] not in seen else None
        seen.add(r['setting'])
        x, y = float(r['coupled_s']), 100 * float(r[key])
        ax.plot(x, y, 'o', color=c, label=label)
        ax.annotate(r['value'] if r['value'] != '-' else 'default', (x, y), textcoords='offset points',
                    xytext=(4, 3), fontsize=7)
    ax.axhline(10, color='grey', ls=':', lw=1)
    ax.set_xlabel('coupled run wall time [s]')
    ax.set_ylabel('largest error [%]')
    ax.set_title(title, fontsize=9)
    ax.set_ylim(bottom=0)
axes[0].legend(fontsize=7)
fig.suptitle('Terzaghi consolidation (config/oedometer.yaml, 1000 beads, 0.5 Pa s): one setting changed per run',
             fontsize=9)
fig.tight_layout()
fig.savefig(png, dpi=120)
print(png)
