#!/usr/bin/python3
# Largest differences of a consolidation time series from Terzaghi's solution, computed as
# pore2field's consolidation stage does (lib/sim/oedometer.cpp compare_with_terzaghi, series of
# lib/sim/terzaghi.cpp), for a CSV of pore2field (<name>_consolidate.csv) or of
# benchmarks/reference/yade_oedometer.py:
#   /usr/bin/python3 benchmarks/reference/terzaghi_compare.py series.csv H load c_v s_final [min_T]
# H [m]: sample height at the load step; load [Pa]: the stress step; c_v [m^2/s] = K M / mu;
# s_final [m]: the settlement of the same load step run dry (U -> 1); min_T: pressures are
# compared from this time factor on (default 0.02: the servo is still applying the load before).
# Columns used: time, settlement, pressure_layer0..N-1 (layer l centred (l + 0.5) H / N above the
# bottom, drained top). Prints:
#   terzaghi settlement_error <max |s - U(t) s_final| / s_final> pressure_error
#   <max over records with T >= min_T and layers of |u_l - u(z_l, t)| / load> T_end <T> records <n>
import csv
import math
import sys


def n_terms(T):
    if T <= 0:
        return 2000
    return min(int(math.ceil(math.sqrt(37.0 / T) / math.pi)) + 2, 2000)


def pressure(z, T, H, load):
    """Excess pore pressure at height z above the impervious bottom, drained top at z = H."""
    u = 0.0
    for m in range(n_terms(T)):
        a = math.pi * (2 * m + 1) / 2
        u += 2 * load / a * math.sin(a * (H - z) / H) * math.exp(-a * a * T)
    return u


def degree(T):
    """Average degree of consolidation U(T)."""
    if T <= 0:
        return 0.0
    s = 0.0
    for m in range(n_terms(T)):
        a = math.pi * (2 * m + 1) / 2
        s += 2 / (a * a) * math.exp(-a * a * T)
    return 1.0 - s


def main():
    if len(sys.argv) < 6:
        sys.exit(__doc__ or 'usage: terzaghi_compare.py series.csv H load c_v s_final [min_T]')
    path = sys.argv[1]
    H, load, cv, s_final = (float(a) for a in sys.argv[2:6])
    min_T = float(sys.argv[6]) if len(sys.argv) > 6 else 0.02
    with open(path) as f:
        rows = list(csv.DictReader(f))
    layers = sorted((c for c in rows[0] if c.startswith('pressure_layer')), key=lambda c: int(c[14:]))
    n = len(layers)
    z = [(l + 0.5) * H / n for l in range(n)]
    e_s = e_p = 0.0
    T = 0.0
    for r in rows:
        t = float(r['time'])
        T = cv * t / (H * H)
        e_s = max(e_s, abs(float(r['settlement']) - degree(T) * s_final) / s_final)
        if T < min_T:
            continue
        for l, c in enumerate(layers):
            e_p = max(e_p, abs(float(r[c]) - pressure(z[l], T, H, load)) / load)
    print('terzaghi settlement_error %.6g pressure_error %.6g T_end %.4g records %d' % (e_s, e_p, T, len(rows)))


if __name__ == '__main__':
    main()
