#!/usr/bin/python3
"""Charts benchmarks/perm/periodic.sh's CSV: the periodic tensor's time (fastest run per case)
and the walled permeameter's (one axis, three axes) against N, with their ratios.

    plot_perm_periodic.py perm_periodic.csv out.png
"""
import csv
import sys
from collections import defaultdict

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def main(path, png):
    best = defaultdict(lambda: float('inf'))
    n_of = {}
    for r in csv.DictReader(open(path)):
        key = (r['case'], r['mode'])
        best[key] = min(best[key], float(r['perm_s']))
        n_of[r['case']] = int(r['n'])
    cases = sorted(n_of, key=lambda c: n_of[c])
    n = [n_of[c] for c in cases]
    tensor = [best[(c, 'periodic_tensor')] for c in cases]
    axis = [best[(c, 'walled_axis')] for c in cases]
    three = [best[(c, 'walled_all_axes')] for c in cases]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.loglog(n, tensor, 'o-', label='periodic: full tensor (3 solves)')
    a.loglog(n, axis, 's--', label='walled: one axis')
    a.loglog(n, three, '^:', label='walled: three axes')
    a.set_xlabel('spheres N')
    a.set_ylabel('perm time, fastest run [s]')
    a.legend()
    a.grid(True, which='both', alpha=0.3)
    b.semilogx(n, [t / w for t, w in zip(tensor, axis)], 'o-', label='/ one walled axis')
    b.semilogx(n, [t / w for t, w in zip(tensor, three)], '^:', label='/ three walled axes')
    b.axhline(1.3, color='r', ls=':', label='target 1.3')
    b.set_xlabel('spheres N')
    b.set_ylabel('periodic tensor time / walled')
    b.legend()
    b.grid(True, which='both', alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    for c, k, t, w, w3 in zip(cases, n, tensor, axis, three):
        print(f'{c}: N = {k}, tensor {t:.3f} s, walled one axis {w:.3f} s (x{t / w:.2f}), three axes {w3:.3f} s '
              f'(x{t / w3:.2f})')


if __name__ == '__main__':
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
