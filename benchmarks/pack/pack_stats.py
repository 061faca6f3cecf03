#!/usr/bin/python3
"""Numbers of one `pore2field pack` result for benchmarks/pack/run.sh (docs/pack_benchmark.md).

    pack_stats.py PACKING.h5

Prints one line of key=value pairs:
  porosity     porosity of the final state (last /history row: before the homothetic scaling
               back to the PSD, which does not change it)
  steps        DEM steps of the whole procedure
  growth_end   porosity when growth ended (stress goal met, unbalanced force < limit) at the
               material's friction (30 deg by default)
  phi10        settled porosity at the friction step tan(phi) = 0.577 x 0.95^k nearest below
               tan(10 deg) (last history row with that friction), nan when not reached
  friction_stop tan(phi) of the last lubrication step
  n_coarse     spheres with diameter > 1.5 mm; box_over_dc = box edge / largest diameter
"""
import math
import sys

import h5py
import numpy as np


def stats(path):
    with h5py.File(path, 'r') as f:
        h = {k: f['history'][k][:] for k in f['history']}
        r = f['spheres/radius'][:]
        lo, hi = f['box/lo'][:], f['box/hi'][:]
    stage = h['stage']
    fric = h['friction']
    por = h['porosity']
    out = {
        'porosity': float(por[-1]),
        'steps': int(h['step'][-1]),
        'growth_end': float(por[stage == 0][-1]) if np.any(stage == 0) else math.nan,
        'phi10': math.nan,
        'friction_stop': math.nan,
        'n_coarse': int(np.sum(2 * r > 1.5e-3)),
        'box_over_dc': float(np.min(hi - lo) / (2 * r.max())),
    }
    lub = stage == 1
    if np.any(lub):
        out['friction_stop'] = float(fric[lub][-1])
        below = fric[lub][fric[lub] <= math.tan(math.radians(10.0)) + 1e-12]
        if below.size:
            f10 = below.max()
            rows = np.where(lub & (np.abs(fric - f10) < 1e-12))[0]
            out['phi10'] = float(por[rows[-1]])
    return out


if __name__ == '__main__':
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    s = stats(sys.argv[1])
    print(' '.join(f'{k}={v:.6g}' if isinstance(v, float) else f'{k}={v}' for k, v in s.items()))
