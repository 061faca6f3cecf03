#!/usr/bin/python3
"""Charts of the validation study (benchmarks/study/run.sh, docs/validation.md).

    /usr/bin/python3 scripts/plot_study.py RESULTS_DIR OUT_DIR

Reads the CSV files the study wrote in RESULTS_DIR (any may be missing: its chart is skipped)
and writes into OUT_DIR:
  validation_fig4.png    porosity against the fine mass ratio M (the paper's Fig. 4)
  validation_fig5.png    K and K* against M: PFV and the four estimates (Fig. 5)
  validation_fig9.png    K* against N, mean and standard deviation over seeds (Fig. 9)
  validation_speed.png   speed against accuracy: perm solvers and sizes, Terzaghi settings,
                         packing
  validation_fail.png    where methods fail: DEM time step, coupled step against viscosity,
                         ordered arrays against Zick & Homsy, strongly bimodal packings
Prints the name of each chart written.
"""
import csv
import math
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt
import numpy as np


def rows(results, name):
    path = os.path.join(results, name)
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def num(r, key, default=math.nan):
    try:
        v = float(r.get(key, default))
    except (TypeError, ValueError):
        return math.nan
    return v


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path + '.tmp.png', dpi=110)
    os.replace(path + '.tmp.png', path)
    plt.close(fig)
    print(path)


def fig4(results, out):
    r4 = [r for r in rows(results, 'fig4.csv') if r.get('status', '').split('+')[0] in ('ok', 'unreachable')]
    if not r4:
        return
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    M = [num(r, 'M') for r in r4]
    n = int(num(r4[0], 'N'))
    ax.plot(M, [num(r, 'growth_end') for r in r4], 'o-', color='tab:orange', label='end of growth (30 deg)')
    ax.plot(M, [num(r, 'phi10') for r in r4], 's-', color='tab:green', label='lubricated to 10 deg')
    ax.plot(M, [num(r, 'porosity') for r in r4], 'v-', color='tab:blue', label='frictionless limit')
    ax.axhspan(0.28, 0.415, color='grey', alpha=0.15, label="paper's measured range 0.28-0.415")
    ax.set_xlabel('fine mass ratio M')
    ax.set_ylabel('porosity')
    ax.set_title(f'Fig. 4: porosity against M, N = {n}')
    ax.legend(fontsize=8)
    save(fig, out, 'validation_fig4.png')


def fig5(results, out):
    r5 = sorted(rows(results, 'fig5.csv'), key=lambda r: num(r, 'M'))
    if not r5:
        return
    M = [num(r, 'M') for r in r5]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    series = [('', 'PFV (pore2field)', 'k', 'o-'), ('_Schlichter', 'Schlichter', 'tab:blue', 's--'),
              ('_Terzaghi_Peck', 'Terzaghi-Peck', 'tab:green', '^--'),
              ('_Kozeny_Carman', 'Kozeny-Carman', 'tab:red', 'v--'),
              ('_van_der_Hoef', 'van der Hoef (Sauter d)', 'tab:purple', 'd:')]
    for key, label, colour, style in series:
        axes[0].semilogy(M, [num(r, 'K' + key) for r in r5], style, color=colour, label=label)
        axes[1].semilogy(M, [num(r, ('Kstar' + key) if key else 'K_star') for r in r5], style, color=colour,
                         label=label)
    axes[0].set_ylabel('K [m$^2$] (scale of the paper\'s beads)')
    axes[1].set_ylabel('K* = K / D*$^2$')
    for a in axes:
        a.set_xlabel('fine mass ratio M')
        a.grid(True, which='both', alpha=0.3)
    axes[0].set_title('Fig. 5a: permeability')
    axes[1].set_title('Fig. 5b: normalised permeability')
    axes[1].legend(fontsize=8)
    save(fig, out, 'validation_fig5.png')


def size_series(r9):
    """Per N: mean and sample standard deviation of K* over seeds, and the seed count."""
    Ns = sorted({int(num(r, 'N')) for r in r9})
    mean, std, count = [], [], []
    for n in Ns:
        k = np.array([num(r, 'K_star') for r in r9 if int(num(r, 'N')) == n])
        mean.append(k.mean())
        std.append(k.std(ddof=1) if len(k) > 1 else 0.0)
        count.append(len(k))
    return Ns, mean, std, count


def fig9(results, out):
    r9 = [r for r in rows(results, 'fig9.csv') if not math.isnan(num(r, 'K_star'))]
    if not r9:
        return
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for r in r9:
        ax.plot(num(r, 'N'), num(r, 'K_star'), '.', color='0.6')
    Ns, mean, std, count = size_series(r9)
    ax.errorbar(Ns, mean, yerr=std, fmt='o-', color='k', capsize=4, label='walled box: mean +- std over seeds')
    for n, m, c in zip(Ns, mean, count):
        ax.annotate(f'{c}', (n, m), textcoords='offset points', xytext=(6, 6), fontsize=8)
    # The periodic cells (run.sh fig9p), when the study has them.
    rp = [r for r in rows(results, 'fig9_periodic.csv') if not math.isnan(num(r, 'K_star'))]
    if rp:
        for r in rp:
            ax.plot(num(r, 'N'), num(r, 'K_star'), '.', color='tab:cyan')
        Np, mp, sp, cp = size_series(rp)
        ax.errorbar(Np, mp, yerr=sp, fmt='s--', color='tab:blue', capsize=4, label='periodic cell: mean +- std')
        for n, m, c in zip(Np, mp, cp):
            ax.annotate(f'{c}', (n, m), textcoords='offset points', xytext=(6, -12), fontsize=8, color='tab:blue')
    ax.set_xscale('log')
    ax.set_xlabel('number of spheres N')
    ax.set_ylabel('K* (mean of x, y, z)')
    ax.set_title(f'Fig. 9: size effect, M = 0.5, porosity {num(r9[0], "target"):.3f}')
    ax.legend(fontsize=8)
    save(fig, out, 'validation_fig9.png')


def speed(results, out):
    perm = [r for r in rows(results, 'perm_accuracy.csv') if r.get('status') == 'ok']
    terz = [r for r in rows(results, 'terzaghi.csv') if r.get('coupled_s')]
    r9 = [r for r in rows(results, 'fig9.csv') if not math.isnan(num(r, 'porosity'))]
    if not (perm or terz or r9):
        return
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    ax = axes[0]
    for base in sorted({r['packing'] for r in perm}, key=lambda b: num(next(r for r in perm if r['packing'] == b), 'n_spheres')):
        rr = [r for r in perm if r['packing'] == base and r['solver'] == 'amg_cg']
        n = int(num(rr[0], 'n_spheres')) if rr else 0
        line, = ax.loglog([num(r, 'solve_s') for r in rr], [max(num(r, 'K_error'), 1e-16) for r in rr], 'o-',
                          label=f"AMG-CG, {'monodisperse' if base.startswith('mono') else 'M = 0.5'}, N = {n}")
        for r in rr:
            ax.annotate(f"{num(r, 'tolerance'):.0e}", (num(r, 'solve_s'), max(num(r, 'K_error'), 1e-16)), fontsize=6)
        ch = [r for r in perm if r['packing'] == base and r['solver'] == 'cholmod']
        if ch:
            ax.axvline(num(ch[0], 'solve_s'), color=line.get_color(), ls=':', lw=1)
    if r9:
        Ns = sorted({int(num(r, 'N')) for r in r9 if not math.isnan(num(r, 'K_star'))})
        if len(Ns) > 1:
            ref = np.mean([num(r, 'K_star') for r in r9 if int(num(r, 'N')) == Ns[-1]])
            for n in Ns[:-1]:
                k = np.mean([num(r, 'K_star') for r in r9 if int(num(r, 'N')) == n])
                t = np.mean([num(r, 'perm_s') for r in r9 if int(num(r, 'N')) == n])
                ax.loglog(t, abs(k - ref) / ref, 'k*', ms=9)
                ax.annotate(f'size N={n}', (t, abs(k - ref) / ref), fontsize=7)
    ax.set_xlabel('solver time (setup + solve) [s]; dotted: CHOLMOD')
    ax.set_ylabel('relative K error (solver: vs CHOLMOD; *: K* vs largest N)')
    ax.set_title('(a) permeability')
    ax.legend(fontsize=7)
    ax = axes[1]
    for r in terz:
        e = max(num(r, 'settlement_error'), num(r, 'pressure_error'))
        ax.plot(num(r, 'coupled_s'), e, 'o', color='k' if r['case'] == 'default' else 'tab:blue')
        ax.annotate(r['case'], (num(r, 'coupled_s'), e), fontsize=6)
    ax.set_xlabel('coupled run wall time [s] (1 thread)')
    ax.set_ylabel('largest Terzaghi error (settlement or pressure / load)')
    ax.set_title('(b) coupled: Terzaghi consolidation')
    ax = axes[2]
    if r9:
        t = [num(r, 'pack_s') for r in r9]
        ax.loglog(t, [max(abs(num(r, 'porosity') - num(r, 'target')), 1e-6) for r in r9], 'o', label='|porosity - target|')
        ax.loglog(t, [max(num(r, 'M_error'), 1e-6) for r in r9], 's', label='|M - M target| (PSD)')
        ax.loglog(t, [max(num(r, 'psd_ks'), 1e-6) for r in r9], '^', label='PSD: Kolmogorov-Smirnov distance (mass)')
    sched = [r for r in rows(results, 'pack_schedule.csv') if not math.isnan(num(r, 'porosity'))]
    if sched:
        ax.loglog([num(r, 'pack_s') for r in sched], [max(num(r, 'porosity_error'), 1e-6) for r in sched], 'kD',
                  label='|porosity - target|, friction x 0.8-0.98 per step')
        for r in sched:
            ax.annotate(f"x{num(r, 'friction_factor'):g}", (num(r, 'pack_s'), max(num(r, 'porosity_error'), 1e-6)),
                        fontsize=7)
    if r9 or sched:
        ax.legend(fontsize=7)
    ax.set_xlabel('packing wall time [s] (1 thread)')
    ax.set_ylabel('error')
    ax.set_title('(c) packing (M = 0.5)')
    save(fig, out, 'validation_speed.png')


def fail(results, out):
    dem = rows(results, 'dem_dt.csv')
    vis = [r for r in rows(results, 'viscosity.csv') if r.get('status') == 'ok' and num(r, 'fixed_time_step') == 0
           and num(r, 'time_step_safety', 0.5) == 0.5]
    lat = [r for r in rows(results, 'lattices.csv') if r.get('status') == 'ok']
    hid = [r for r in rows(results, 'hidden.csv') if r.get('status') == 'ok']
    if not (dem or vis or lat or hid):
        return
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))
    ax = axes[0][0]
    if dem:
        for status, marker, colour in (('settled', 'o', 'tab:green'), ('not settled', 's', 'tab:orange'),
                                       ('diverged', 'X', 'tab:red')):
            rr = [r for r in dem if r.get('status') == status]
            ax.semilogy([num(r, 'ratio') for r in rr], [max(num(r, 'steps'), 1) for r in rr], marker, color=colour,
                        ms=8, label=status)
        ax.axvspan(1.4, 2.4, color='grey', alpha=0.15, label='linear stability limit 1.4-2.4 x')
        ax.set_xlabel('dem.time_step / critical estimate')
        ax.set_ylabel('steps to settle (diverged: step stopped)')
        ax.legend(fontsize=7)
    ax.set_title('(a) DEM time step to divergence')
    ax = axes[0][1]
    if vis:
        mu = [num(r, 'viscosity') for r in vis]
        ax.loglog(mu, [num(r, 'dt_over_dry') for r in vis], 'o-', label='coupled step / dry step')
        ax.loglog(mu, [num(r, 'solve_interval') / 20 for r in vis], 's--', label='solve interval / 20')
        ax.set_xlabel('viscosity [Pa s]')
        ax.legend(fontsize=7)
    ax.set_title('(b) coupled step against viscosity')
    ax = axes[1][0]
    if lat:
        for cells in sorted({int(num(r, 'cells')) for r in lat}):
            rr = sorted([r for r in lat if r['kind'] == 'sc' and int(num(r, 'cells')) == cells], key=lambda r: num(r, 'c'))
            ax.semilogy([num(r, 'c') for r in rr], [num(r, 'K_over_zick_homsy') for r in rr], 'o-',
                        label=f'sc, {cells}$^3$ cells: K / Zick-Homsy')
        inf = sorted([r for r in lat if r['kind'] == 'sc' and not math.isnan(num(r, 'K_inf_over_zick_homsy'))],
                     key=lambda r: num(r, 'c'))
        ax.semilogy([num(r, 'c') for r in inf], [num(r, 'K_inf_over_zick_homsy') for r in inf], 'k*--',
                    label='sc, extrapolated to the infinite array')
        for kind, marker in (('bcc', '^'), ('fcc', 'v')):
            rr = sorted([r for r in lat if r['kind'] == kind and int(num(r, 'cells')) == max(int(num(x, 'cells')) for x in lat)],
                        key=lambda r: num(r, 'c'))
            ax.semilogy([num(r, 'c') for r in rr], [num(r, 'K') / num(r, 'K_vdH') for r in rr], marker + ':',
                        label=f'{kind}: K / van der Hoef (random-array fit)')
        ax.axhline(1, color='k', lw=0.8)
        ax.set_xlabel('solid fraction c')
        ax.set_ylabel('PFV K / reference')
        ax.legend(fontsize=7)
    ax.set_title('(c) ordered arrays (degenerate triangulations)')
    ax = axes[1][1]
    if hid:
        free = sorted([r for r in hid if r['mode'] == 'free'], key=lambda r: num(r, 'ratio'))
        ax.plot([num(r, 'ratio') for r in free], [num(r, 'K_over_coarse') for r in free], 'o-',
                label='loose fines: K / K(coarse alone)')
        for r in hid:
            if r['mode'] in ('embedded', 'buried'):
                ax.plot(num(r, 'ratio'), num(r, 'K_over_coarse'), 's', label=f"{r['mode']} fines ({r['n_hidden']} hidden)")
        ax.axhline(1, color='k', lw=0.8)
        ax.set_xlabel('coarse / fine diameter ratio')
        ax.set_ylabel('K / K(coarse alone); Stokes flow requires <= 1')
        ax.legend(fontsize=7)
    ax.set_title('(d) strongly bimodal packings')
    save(fig, out, 'validation_fail.png')


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    results, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    for chart in (fig4, fig5, fig9, speed, fail):
        chart(results, out)


if __name__ == '__main__':
    main()
