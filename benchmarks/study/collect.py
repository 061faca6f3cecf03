#!/usr/bin/python3
"""Turns the run folder of benchmarks/study/run.sh into the study's CSV files.

    collect.py fig4 WORK OUT N "M..."
    collect.py fig9 WORK OUT "N:seeds ..." TARGET SEED0

Each row is read from the files a step left in WORK: NAME.h5 (packing, with /history),
NAME.seconds and NAME.status (the packer's wall time and outcome), NAME.perm.json
(`pore2field perm --axis all --json`). A run that left no file gives a row with status
'missing', so a partial study still plots what it has.
"""
import csv
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'pack'))
import pack_stats  # noqa: E402

NAN = float('nan')
ESTIMATES = ('Schlichter', 'Terzaghi-Peck', 'Kozeny-Carman', 'van der Hoef')


def read_text(path, default=''):
    try:
        with open(path) as f:
            return f.read().strip()
    except OSError:
        return default


def read_json(work, name, err_name):
    """(the JSON a run wrote, None) or (None, 'failed: ' + the end of its error output)."""
    try:
        with open(os.path.join(work, name)) as f:
            return json.load(f), None
    except (OSError, ValueError):
        return None, 'failed: ' + read_text(os.path.join(work, err_name))[-200:].replace('\n', ' ')


def pauses(work):
    """[(start, end)] epoch seconds during which the study's processes were stopped (SIGSTOP) to
    give the machine to a timed benchmark: WORK/pauses.log, lines '<epoch> stop|cont ...'."""
    out, since = [], None
    for line in read_text(os.path.join(work, 'pauses.log')).splitlines():
        t, what = line.split()[:2]
        if what == 'stop':
            since = float(t)
        elif what == 'cont' and since is not None:
            out.append((since, float(t)))
            since = None
    return out


def pack_row(work, name):
    h5 = os.path.join(work, name + '.h5')
    seconds = os.path.join(work, name + '.seconds')
    raw = float(read_text(seconds, 'nan'))
    # A packing's wall time less the pauses it sat through (its end is when .seconds was written).
    paused = 0.0
    if os.path.exists(seconds) and not math.isnan(raw):
        end = os.path.getmtime(seconds)
        paused = sum(max(0.0, min(b, end) - max(a, end - raw)) for a, b in pauses(work))
    row = {'status': read_text(os.path.join(work, name + '.status'), 'missing'),
           'pack_s': raw - paused, 'paused_s': paused}
    if os.path.exists(h5) and not row['status'].startswith('failed'):
        s = pack_stats.stats(h5)
        row.update(porosity=s['porosity'], growth_end=s['growth_end'], phi10=s['phi10'],
                   steps=s['steps'], friction_stop=s['friction_stop'], n_coarse=s['n_coarse'],
                   box_over_dc=s['box_over_dc'])
    return row


# The study's bidisperse classes (benchmarks/pack/case.yaml.in), uniform in diameter by count.
FINE, COARSE = (0.50e-3, 0.63e-3), (2.80e-3, 3.15e-3)


def psd_errors(h5, m_target):
    """|M - target| and the Kolmogorov-Smirnov distance between the sample's mass-cumulative
    curve and the target's (uniform-by-count diameters in each class give a mass CDF
    (d^4 - a^4) / (b^4 - a^4) within it)."""
    import h5py
    import numpy as np
    with h5py.File(h5, 'r') as f:
        d = np.sort(2 * f['spheres/radius'][:])
    mass = d**3
    cum = np.cumsum(mass) / mass.sum()
    fine = d < 1.5e-3
    m = mass[fine].sum() / mass.sum()

    def target(x):
        a, b = FINE if x < 1.5e-3 else COARSE
        inner = (min(max(x, a), b)**4 - a**4) / (b**4 - a**4)
        return m_target * inner if x < 1.5e-3 else m_target + (1 - m_target) * inner

    t = np.array([target(x) for x in d])
    below = np.concatenate([[0.0], cum[:-1]])
    ks = float(max(np.max(np.abs(cum - t)), np.max(np.abs(below - t))))
    return abs(m - m_target), ks


def perm_row(work, name):
    """perm_fields of NAME.perm.json, {} when the run left none (or a broken one)."""
    j, failure = read_json(work, name + '.perm.json', name + '.perm.err')
    return {} if failure else perm_fields(j)


def perm_fields(j):
    """The study's columns of one `perm --axis all --json` output (K: mean over the axes)."""
    ks = [a['K'] for a in j['axes']]
    kstars = [a['K_star'] for a in j['axes']]
    mean = sum(ks) / len(ks)
    row = {'perm_porosity': j['porosity'], 'd_star': j['d_star'], 'd10': j['d10'],
           'sauter': j['sauter_diameter'], 'K': mean, 'K_star': sum(kstars) / len(kstars),
           'K_axis_spread': (max(ks) - min(ks)) / mean,
           'mass_balance': max(a['mass_balance'] for a in j['axes']),
           'n_hidden': j['n_hidden_spheres'], 'n_pores': j['n_pores'], 'n_cells': j['n_cells'],
           'perm_s': sum(j['times'].values())}
    for e in ESTIMATES:
        key = e.replace(' ', '_').replace('-', '_')
        row['K_' + key] = j['estimates'][e]['K']
        row['Kstar_' + key] = j['estimates'][e]['K_star']
    return row


def write(path, rows):
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    tmp = path + '.tmp'
    with open(tmp, 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=keys, restval='nan')
        w.writeheader()
        for r in rows:
            w.writerow({k: (f'{v:.6g}' if isinstance(v, float) else v) for k, v in r.items()})
    os.replace(tmp, path)
    print(f'collect: {len(rows)} rows -> {path}')


def fig4(work, out, n, ms):
    rows4, rows5 = [], []
    for m in ms.split():
        name = f'fig4_{n}_{m}'
        p = pack_row(work, name)
        rows4.append({'N': int(n), 'M': float(m), **p})
        q = perm_row(work, name)
        if q:
            rows5.append({'N': int(n), 'M': float(m), 'porosity': p.get('porosity', NAN), **q})
    write(os.path.join(out, 'fig4.csv'), rows4)
    write(os.path.join(out, 'fig5.csv'), rows5)


def fig9(work, out, runs, target, seed0, prefix='fig9', csv_name='fig9.csv'):
    rows = []
    for run in runs.split():
        n, count = (int(x) for x in run.split(':'))
        for s in range(int(seed0), int(seed0) + count):
            name = f'{prefix}_{n}_s{s}'
            row = {'N': n, 'seed': s, 'target': float(target), **pack_row(work, name), **perm_row(work, name)}
            if prefix == 'fig9p':
                row.update(tensor_row(work, name))
            h5 = os.path.join(work, name + '.h5')
            if os.path.exists(h5) and not row['status'].startswith('failed'):
                row['M_error'], row['psd_ks'] = psd_errors(h5, 0.5)
            rows.append(row)
    write(os.path.join(out, csv_name), rows)


def tensor_row(work, name):
    """The periodic tensor of `perm --json`: diagonal, largest off-diagonal, asymmetry."""
    path = os.path.join(work, name + '.perm.json')
    if not os.path.exists(path):
        return {}
    t = json.load(open(path)).get('tensor')
    if not t:
        return {}
    K = t['K']
    off = max(abs(K[a][b]) for a in range(3) for b in range(3) if a != b)
    return {'Kxx': K[0][0], 'Kyy': K[1][1], 'Kzz': K[2][2], 'K_offdiag_max': off, 'asymmetry': t['asymmetry'],
            'eig_min': t['eigenvalues'][0], 'eig_max': t['eigenvalues'][2]}


def fig9p(work, out, runs, target, seed0):
    fig9(work, out, runs, target, seed0, 'fig9p', 'fig9_periodic.csv')


# Zick & Homsy (1982, J. Fluid Mech. 115, Table 2): simple cubic arrays, solid fraction c and the
# dimensionless drag K = F / (6 pi mu a U) (U the mean, i.e. Darcy, velocity). A force balance on
# a unit volume, n_s F = dp/L with n_s = c / (4/3 pi a^3), gives K_perm = 2 a^2 / (9 c K).
# The table: data/zick_homsy_1982_sc.csv.
def read_zick_homsy():
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'data', 'zick_homsy_1982_sc.csv')
    with open(path) as f:
        rows = [line.strip() for line in f if line.strip() and not line.startswith('#')]
    assert rows[0] == 'c,K_d', f'{path}: header {rows[0]!r}'
    return {float(c): float(k) for c, k in (r.split(',') for r in rows[1:])}


ZICK_HOMSY_SC = read_zick_homsy()


def lattices(work, out, cells_list):
    rows = []
    for name in sorted(f[:-len('.perm.json')] for f in os.listdir(work)
                       if f.startswith('lattice_') and f.endswith('.perm.json')):
        _, kind, c, cells = name.split('_')
        if cells not in cells_list.split():
            continue
        c = float(c)
        a = float(read_text(os.path.join(work, name + '.radius'), 'nan'))
        row = {'kind': kind, 'c': c, 'cells': int(cells), 'a': a}
        j, failure = read_json(work, name + '.perm.json', name + '.perm.err')
        if failure:
            rows.append({**row, 'status': failure})
            continue
        q = perm_fields(j)
        row.update(status='ok', porosity=q['perm_porosity'], K=q['K'], K_star=q['K_star'],
                   K_over_a2=q['K'] / a**2, K_axis_spread=q['K_axis_spread'],
                   mass_balance=q['mass_balance'], n_pores=q['n_pores'], n_cells=q['n_cells'],
                   merged=q['n_cells'] - q['n_pores'],
                   K_vdH=q['K_van_der_Hoef'], K_KC=q['K_Kozeny_Carman'])
        if kind == 'sc' and c in ZICK_HOMSY_SC:
            row['K_zick_homsy'] = 2 * a**2 / (9 * c * ZICK_HOMSY_SC[c])
            row['K_over_zick_homsy'] = q['K'] / row['K_zick_homsy']
        rows.append(row)
    # The walls perturb a layer of pores: K approaches the infinite array's as 1 / cells. The
    # two largest samples of each array extrapolate it (Richardson in 1 / cells).
    for kind, c in {(r['kind'], r['c']) for r in rows if r.get('status') == 'ok'}:
        rr = sorted((r for r in rows if r['kind'] == kind and r['c'] == c and r.get('status') == 'ok'),
                    key=lambda r: r['cells'])
        if len(rr) < 2:
            continue
        (h1, k1), (h2, k2) = [(1 / r['cells'], r['K_over_a2']) for r in rr[-2:]]
        inf = k2 - (k2 - k1) / (h2 - h1) * h2
        rr[-1]['K_inf_over_a2'] = inf
        if 'K_zick_homsy' in rr[-1]:
            rr[-1]['K_inf_over_zick_homsy'] = inf * rr[-1]['a']**2 / rr[-1]['K_zick_homsy']
    write(os.path.join(out, 'lattices.csv'), rows)


def settle_dt(work, name):
    """Mean time step of a settle run: its last frame's time over its steps."""
    import h5py
    with h5py.File(os.path.join(work, name + '_out', name + '.h5'), 'r') as f:
        frames = sorted(f['frames'])
        t = float(f['frames'][frames[-1]].attrs['time'])
    m = SETTLED.search(read_text(os.path.join(work, name + '.log')))
    print(f'{t / int(m.group(1)):.6g}')


SETTLED = re.compile(r'settled\s+(\d+) steps, unbalanced force ([\d.e+-]+), porosity ([\d.]+); wall stresses '
                     r'x ([\d.e+-]+) / ([\d.e+-]+), y ([\d.e+-]+) / ([\d.e+-]+), z ([\d.e+-]+) / ([\d.e+-]+) Pa')


def dem_dt(work, out, ratios, dt0):
    rows = []
    for f in ratios.split():
        name = f'dem_dt_{f}'
        text = read_text(os.path.join(work, name + '.log'))
        row = {'ratio': float(f), 'time_step': float(f) * float(dt0) / 0.5,
               'seconds': float(read_text(os.path.join(work, name + '.seconds'), 'nan'))}
        m = SETTLED.search(text)
        unstable = re.search(r'\[error\] stage settle: (dem: unstable at step (\d+).*)', text)
        warned = 'likely unstable' in text
        if unstable:
            row.update(status='diverged', steps=int(unstable.group(2)), message=unstable.group(1).strip())
        elif m:
            row.update(status='settled' if 'stage settle: ok' in text else 'not settled',
                       steps=int(m.group(1)), unbalanced=float(m.group(2)), porosity=float(m.group(3)),
                       sigma_x=float(m.group(4)), sigma_z=float(m.group(9)))
        else:
            err = [line for line in text.splitlines() if '[error]' in line]
            row.update(status='failed', message=(err[-1] if err else text[-300:]).strip())
        row['warned'] = int(warned)
        rows.append(row)
    ref = next((r for r in rows if 'porosity' in r), None)
    for r in rows:
        if ref and 'porosity' in r:
            r['porosity_change'] = r['porosity'] - ref['porosity']
    write(os.path.join(out, 'dem_dt.csv'), rows)


def pack(work, out, n, factors, target):
    rows = []
    for f in factors.split():
        name = f'pack_{n}_f{f}'
        row = {'N': int(n), 'friction_factor': float(f), 'target': float(target), **pack_row(work, name)}
        h5 = os.path.join(work, name + '.h5')
        if os.path.exists(h5) and not row['status'].startswith('failed'):
            row['porosity_error'] = abs(row['porosity'] - float(target))
            row['M_error'], row['psd_ks'] = psd_errors(h5, 0.5)
        rows.append(row)
    write(os.path.join(out, 'pack_schedule.csv'), rows)


def perm(work, out):
    """perm_<packing>_<cholmod|tolerance>.json: K error of AMG-CG against CHOLMOD on the same mesh."""
    runs = {}
    for f in os.listdir(work):
        m = re.fullmatch(r'perm_(.+)_(cholmod|[0-9.e+-]+)\.json', f)
        if m:
            runs.setdefault(m.group(1), {})[m.group(2)] = f[:-len('.json')]
    rows = []
    for base, solvers in sorted(runs.items()):
        ref = None
        for key in ['cholmod'] + sorted((k for k in solvers if k != 'cholmod'), key=float, reverse=True):
            if key not in solvers:
                continue
            name = solvers[key]
            row = {'packing': base, 'solver': 'cholmod' if key == 'cholmod' else 'amg_cg',
                   'tolerance': NAN if key == 'cholmod' else float(key),
                   'process_s': float(read_text(os.path.join(work, name + '.seconds'), 'nan'))}
            j, failure = read_json(work, name + '.json', name + '.err')
            if failure:
                rows.append({**row, 'status': failure})
                continue
            a = j['axes'][0]
            t = j['times']
            row.update(status='ok', n_spheres=j['n_spheres'], n_pores=j['n_pores'], K=a['K'], K_star=a['K_star'],
                       mass_balance=a['mass_balance'], iterations=a['iterations'],
                       relative_residual=a['relative_residual'],
                       solve_s=t.get('analyse', 0) + t.get('factorise', 0) + t.get('solve', 0),
                       mesh_s=t.get('triangulate', 0) + t.get('geometry', 0),
                       peak_mb=j['peak_memory_bytes'] / 1e6)
            if key == 'cholmod':
                ref = a['K']
            row['K_error'] = abs(a['K'] - ref) / ref if ref else NAN
            rows.append(row)
    write(os.path.join(out, 'perm_accuracy.csv'), rows)


COUPLED = re.compile(r'coupled run\s+(\d+) coupled steps in ([\d.]+) s \(volume rates ([\d.e+-]+), solve ([\d.e+-]+), '
                     r'forces ([\d.e+-]+), remesh ([\d.e+-]+) s\), dt ([\d.e+-]+) s, drag rate ([\d.e+-]+) 1/s, (\d+) '
                     r'solves \(every (\d+) steps\)')


def viscosity(work, out, viscosities, dt0):
    rows = []
    names = [(float(mu), f'viscosity_{mu}', 0) for mu in viscosities.split()]
    last = viscosities.split()[-1]
    names.append((float(last), f'viscosity_fixed_{last}', float(dt0)))
    names.append((float(last), f'viscosity_safety1_{last}', -1.0))  # -1: automatic at safety 1
    for mu, name, fixed in names:
        if not os.path.exists(os.path.join(work, name + '.log')):
            continue
        text = read_text(os.path.join(work, name + '.log'))
        row = {'viscosity': mu, 'fixed_time_step': max(fixed, 0.0), 'time_step_safety': 1.0 if fixed < 0 else 0.5,
               'dry_time_step': float(dt0),
               'process_s': float(read_text(os.path.join(work, name + '.seconds'), 'nan'))}
        m = COUPLED.search(text)
        if m:
            steps, secs = int(m.group(1)), float(m.group(2))
            row.update(status='ok', steps=steps, coupled_s=secs, ms_per_step=1e3 * secs / max(steps, 1),
                       time_step=float(m.group(7)), dt_over_dry=float(m.group(7)) / float(dt0),
                       drag_rate=float(m.group(8)), solves=int(m.group(9)), solve_interval=int(m.group(10)))
            flow = re.search(r'inflow\s+x \S+ / \S+, y \S+ / \S+, z (\S+) / (\S+) m\^3/s', text)
            if flow:
                row.update(inflow_z_min=float(flow.group(1)), inflow_z_max=float(flow.group(2)))
        else:
            err = [line for line in text.splitlines() if '[error]' in line]
            row.update(status='refused' if any('exceeds the coupled stable step' in e for e in err) else 'failed',
                       message=(err[-1] if err else text[-300:]).strip())
        rows.append(row)
    write(os.path.join(out, 'viscosity.csv'), rows)


def hidden(work, out, coarse_name):
    coarse = perm_row(work, coarse_name)
    rows = []
    for spec in ('5_free', '10_free', '20_free', '10_embedded', '10_buried'):
        name = f'hidden_{spec}'
        ratio, mode = spec.split('_')
        row = {'ratio': float(ratio), 'mode': mode}
        info = read_text(os.path.join(work, name + '.info'))
        m = re.search(r'fines=(\d+)', info)
        row['n_fine'] = int(m.group(1)) if m else 0
        j, failure = read_json(work, name + '.perm.json', name + '.perm.err')
        if failure:
            rows.append({**row, 'status': failure})
            continue
        a = j['axes'][0]
        g = j['geometry']
        row.update(status='ok', n_spheres=j['n_spheres'], n_hidden=j['n_hidden_spheres'], porosity=j['porosity'],
                   d_star=j['d_star'], K=a['K'], K_star=a['K_star'], mass_balance=a['mass_balance'],
                   isolated_cells=a['isolated_cells'], n_cells=j['n_cells'], blocked_throats=g['blocked_throats'],
                   short_circuits=g['short_circuits'], negative_void_cells=g['negative_void_cells'],
                   perm_s=sum(j['times'].values()),
                   K_over_coarse=a['K'] / coarse['K'] if coarse else NAN,
                   K_over_vdH=a['K'] / j['estimates']['van der Hoef']['K'])
        rows.append(row)
    if coarse:
        rows.insert(0, {'ratio': NAN, 'mode': 'coarse only', 'n_fine': 0, 'status': 'ok',
                        'porosity': coarse['perm_porosity'], 'd_star': coarse['d_star'], 'K': coarse['K'],
                        'K_star': coarse['K_star'], 'n_hidden': coarse['n_hidden'], 'K_over_coarse': 1.0})
    write(os.path.join(out, 'hidden.csv'), rows)


def fig9_table(out):
    """Prints docs/validation.md's Fig. 9 table (markdown) from OUT/fig9.csv: per N the number of
    packings, mean K* (mean of 3 axes), its standard deviation over the seeds, the spread of
    K* over the axes, the porosity range, mean packing and perm times, and the statuses."""
    import statistics
    rows = list(csv.DictReader(open(os.path.join(out, 'fig9.csv'))))
    print('| N | samples | K* mean | std | std / mean | K* spread over axes | porosity | '
          'packing time [s] (1 thread) | perm time [s] | status |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    for n in sorted({int(r['N']) for r in rows}):
        ok = [r for r in rows if int(r['N']) == n and r['status'].startswith('ok') and r.get('K_star')]
        k = [float(r['K_star']) for r in ok]
        if not k:
            continue
        std = statistics.stdev(k) if len(k) > 1 else None
        por = [float(r['porosity']) for r in ok]
        status = ' / '.join(sorted({r['status'] for r in ok}))
        print(f"| {n} | {len(k)} | {statistics.mean(k):.4f} | "
              f"{f'{std:.5f}' if std is not None else '-'} | "
              f"{f'{100 * std / statistics.mean(k):.2f} %' if std is not None else '-'} | "
              f"{100 * statistics.mean(float(r['K_axis_spread']) for r in ok):.1f} % | "
              f"{min(por):.4f}-{max(por):.4f} | {statistics.mean(float(r['pack_s']) for r in ok):.0f} | "
              f"{statistics.mean(float(r['perm_s']) for r in ok):.1f} | {status} |")


if __name__ == '__main__':
    kind, args = sys.argv[1], sys.argv[2:]
    {'fig4': fig4, 'fig9': fig9, 'fig9p': fig9p, 'pack': pack, 'perm': perm, 'lattices': lattices, 'dem_dt': dem_dt, 'settle_dt': settle_dt, 'viscosity': viscosity, 'hidden': hidden, 'fig9-table': fig9_table}[kind](*args)
    sys.exit(0)
