#!/usr/bin/python3
"""Checks the study's results against what must hold whatever the input size (the test suite
runs it on `benchmarks/study/run.sh --quick`, tests/study/CMakeLists.txt).

    check.py RESULTS_DIR [CHART_DIR]

Each check states its tolerance and why. Exits 1 naming every failed check.
"""
import csv
import math
import os
import sys

failures = []


def check(ok, what):
    print(('ok   ' if ok else 'FAIL ') + what)
    if not ok:
        failures.append(what)


def check_each(selection, ok, what):
    """`ok(row)` for every row of `selection`; an empty selection fails (a check over no rows
    proves nothing), and the failed rows are named."""
    selection = list(selection)
    bad = [r for r in selection if not ok(r)]
    detail = ' (no rows selected)' if not selection else (
        f' ({len(bad)} of {len(selection)} rows fail, first: ' +
        (', '.join(f'{k}={v}' for k, v in list(bad[0].items())[:6]) if isinstance(bad[0], dict)
         else str(bad[0])) + ')' if bad else '')
    check(bool(selection) and not bad, what + detail)


def rows(results, name):
    path = os.path.join(results, name)
    check(os.path.exists(path), f'{name} written')
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def num(r, key):
    try:
        return float(r.get(key, 'nan'))
    except (TypeError, ValueError):
        return math.nan


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    res = sys.argv[1]

    r4 = rows(res, 'fig4.csv')
    check(len(r4) >= 2, 'fig4: at least 2 packings')
    check_each(r4, lambda r: r['status'].split('+')[0] in ('ok', 'unreachable'),
               'fig4: every packing finished (target 0.20 is unreachable: the frictionless limit is kept)')
    # Lubrication only compacts: the frictionless porosity is below the end-of-growth one.
    check_each(r4, lambda r: num(r, 'porosity') < num(r, 'growth_end'), 'fig4: frictionless limit < end of growth')
    r5 = rows(res, 'fig5.csv')
    # The solve's imbalance is the sum of the solver's residuals: 1e-9 covers AMG-CG at 1e-13.
    check(len(r5) == len(r4), 'fig5: one row per packing of fig4')
    check_each(r5, lambda r: num(r, 'mass_balance') < 1e-9 and num(r, 'K') > 0,
               'fig5: K > 0 and mass balance < 1e-9 for every M')
    # Kozeny-Carman, K = n^3 / (5 S_v^2 (1 - n)^2) with S_v = 6 / d_Sauter (docs/model.md
    # section 5); 1e-5 covers the CSV's 6 significant digits.
    def kc(r):
        n, sv = num(r, 'perm_porosity'), 6 / num(r, 'sauter')
        return n**3 / (5 * sv**2 * (1 - n)**2)
    check_each(r5, lambda r: abs(num(r, 'K_Kozeny_Carman') / kc(r) - 1) < 1e-5,
               'fig5: Kozeny-Carman estimate = n^3 / (5 S_v^2 (1 - n)^2)')
    r9 = rows(res, 'fig9.csv')
    check(len(r9) >= 2, 'fig9: at least 2 packings')
    check_each(r9, lambda r: num(r, 'K_star') > 0, 'fig9: K* for every packing')
    # The drawn PSD meets the fine mass ratio to one sphere's mass in a few hundred (a coarse
    # sphere is 125-200 fines): 0.05 at the quick size.
    check_each(r9, lambda r: num(r, 'M_error') < 0.05, 'fig9: fine mass ratio within 0.05 of 0.5')

    perm_all = rows(res, 'perm_accuracy.csv')
    check_each(perm_all, lambda r: r.get('status') == 'ok', 'perm: every solve succeeded')
    perm = [r for r in perm_all if r.get('status') == 'ok']
    amg = {(r['packing'], num(r, 'tolerance')): r for r in perm if r['solver'] == 'amg_cg'}
    # CG stopped at a relative residual 1e-13 matches the direct solve to ~cond x 1e-13.
    check_each([r for (p, t), r in amg.items() if t == 1e-13], lambda r: num(r, 'K_error') < 1e-9,
               'perm: AMG-CG at 1e-13 gives CHOLMOD\'s K to 1e-9')
    check_each([p for (p, t) in amg if t == 1e-4 and (p, 1e-10) in amg],
               lambda p: num(amg[(p, 1e-4)], 'K_error') > num(amg[(p, 1e-10)], 'K_error'),
               'perm: a looser tolerance gives a larger K error')

    lat_all = rows(res, 'lattices.csv')
    check_each(lat_all, lambda r: r.get('status') == 'ok', 'lattices: every array solved')
    lat = [r for r in lat_all if r.get('status') == 'ok']
    sc = {(num(r, 'c'), int(num(r, 'cells'))): r for r in lat if r['kind'] == 'sc'}
    # Co-spherical cells merge: every cube of 8 sphere centres (and every half or quarter cube
    # against the walls) is one pore, (cells + 1)^3 of them.
    check_each(sc.values(), lambda r: int(num(r, 'n_pores')) == (int(num(r, 'cells')) + 1)**3,
               'lattices: simple cubic cells merge into (cells + 1)^3 pores')
    touching = [r for (c, cells), r in sc.items() if c == 0.5236]
    # Measured 0.80 (3^3 cells) to 0.89 (8^3): PFV's throat model underestimates the touching
    # array by 10-20 %; [0.7, 1.0] fails if the merging or the wall treatment breaks.
    check_each(touching, lambda r: 0.7 <= num(r, 'K_over_zick_homsy') <= 1.0,
               'lattices: touching simple cubic array within 30 % below Zick & Homsy')
    check_each(lat, lambda r: num(r, 'mass_balance') < 1e-10, 'lattices: mass balance < 1e-10')

    dem = rows(res, 'dem_dt.csv')
    safe = [r for r in dem if num(r, 'ratio') <= 1.0]
    check_each(safe, lambda r: r['status'] == 'settled', 'dem_dt: every step up to the critical estimate settles')
    # A settled packing does not depend on the step: porosity within 2e-3 of the finest.
    check_each(safe, lambda r: abs(num(r, 'porosity_change')) < 2e-3, 'dem_dt: settled porosity independent of the step')
    big = [r for r in dem if num(r, 'ratio') >= 4.0]
    check_each(big, lambda r: r['status'] == 'diverged' and 'unstable at step' in r.get('message', ''),
               'dem_dt: 4 x the critical step is stopped as unstable, with the message')

    vis = rows(res, 'viscosity.csv')
    auto = sorted([r for r in vis if num(r, 'fixed_time_step') == 0 and num(r, 'time_step_safety') == 0.5
                   and r['status'] == 'ok'], key=lambda r: num(r, 'viscosity'))
    full = [r for r in vis if num(r, 'time_step_safety') == 1.0]
    half = {num(r, 'viscosity'): r for r in vis if num(r, 'fixed_time_step') == 0 and num(r, 'time_step_safety') == 0.5}
    # Stable and the same flow: the outflow through the drained face after the same simulated
    # time within 10 % of the run at half the step (a transient: doubling the step changed it by
    # 1.4 % at 5 000 spheres and 4 % at 300; a diverging run is off by orders of magnitude).
    check_each(full, lambda r: r['status'] == 'ok' and abs(num(r, 'inflow_z_max') / num(half[num(r, 'viscosity')], 'inflow_z_max') - 1) < 0.10,
               'viscosity: at the full coupled stable step (safety 1) the run is stable and gives the same outflow')
    # The drag rate is linear in 1 / conductance, i.e. in mu; 5 % covers the power iteration's
    # estimate on meshes remeshed at slightly different steps.
    rate = [num(r, 'drag_rate') / num(r, 'viscosity') for r in auto]
    check(len(auto) >= 2 and max(rate) < 1.05 * min(rate), 'viscosity: the drag rate is proportional to the viscosity')
    each = [r for r in auto if int(num(r, 'solve_interval')) == 1]  # fixed k: the step follows the drag alone
    check(len(each) >= 2 and all(num(a, 'time_step') >= num(b, 'time_step') for a, b in zip(each, each[1:])),
          'viscosity: solved every step, the coupled step shrinks as the viscosity grows')
    fixed = [r for r in vis if num(r, 'fixed_time_step') > 0]
    check_each(fixed, lambda r: r['status'] == 'refused', 'viscosity: a fixed step above the coupled stable step is refused')

    terz = [r for r in rows(res, 'terzaghi.csv') if r.get('coupled_s')]
    check(any(r['case'] == 'default' for r in terz), 'terzaghi: the default case ran')
    # Incompressible or compressible, every direct solve conserves mass to round-off; AMG-CG to
    # its relative tolerance.
    def mass_bound(r):
        return float(r['value'].split()[-1]) if r['case'].startswith('amg') else 1e-9
    check_each(terz, lambda r: num(r, 'mass_balance') < mass_bound(r),
               'terzaghi: mass balance < 1e-9 (direct) or < the AMG tolerance in every case')
    default = [r for r in terz if r['case'] == 'default']
    # The bound on settlement (10 %), 15 % on the early pressures. Measured 1.4-1.8 %
    # (settlement) and 8-10 % (pressure) on the packings of the x86-64 baseline build, 6.9 % and
    # 11.3 % on the 200-sphere packing a native build's pack stage ends in (a trajectory apart
    # at round-off); either binary gives the same errors on either packing: the sample sets
    # them, not the method.
    check_each(default, lambda r: num(r, 'settlement_error') < 0.10 and num(r, 'pressure_error') < 0.15,
               'terzaghi: default within 10 % (settlement) and 15 % (pressure) of Terzaghi')

    hid = rows(res, 'hidden.csv')
    free = [r for r in hid if r.get('mode') == 'free']
    # A sphere overlapping nothing has its own centre in its power cell: never hidden.
    check_each(free, lambda r: r['status'] == 'ok' and int(num(r, 'n_hidden')) == 0, 'hidden: loose fines are never hidden')
    deep = [r for r in hid if r.get('mode') in ('embedded', 'buried')]
    check_each(deep, lambda r: r['status'] == 'ok',
               'hidden: deeply overlapping fines still give a permeability (no singular system)')

    if len(sys.argv) == 3:
        for png in ('validation_fig4.png', 'validation_fig5.png', 'validation_fig9.png', 'validation_speed.png',
                    'validation_fail.png'):
            path = os.path.join(sys.argv[2], png)
            check(os.path.exists(path) and os.path.getsize(path) > 10000, f'chart {png} written')

    if failures:
        print(f'{len(failures)} check(s) failed')
        sys.exit(1)
    print('all checks passed')


if __name__ == '__main__':
    main()
