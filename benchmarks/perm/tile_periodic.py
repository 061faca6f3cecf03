#!/usr/bin/python3
"""Writes a periodic packing (HDF5 or text) repeated k times along each axis, as `x y z r`
text: periodic (`# periodic x y z`, the same infinite medium in a cell k times larger) or, with
--walled, the same spheres in a walled box of that size (for the walled permeameter on the same
spheres).

    tile_periodic.py IN K OUT.txt [--walled]
"""
import sys

import h5py
import numpy as np


def read(path):
    if path.endswith('.h5'):
        with h5py.File(path, 'r') as f:
            return f['/box/lo'][()], f['/box/hi'][()], f['/spheres/position'][()], f['/spheres/radius'][()]
    lo = hi = None
    rows = []
    for line in open(path):
        w = line.split()
        if line.startswith('# box'):
            v = [float(x) for x in w[2:8]]
            lo, hi = np.array(v[:3]), np.array(v[3:])
        elif w and not line.startswith('#'):
            rows.append([float(x) for x in w[:4]])
    a = np.array(rows)
    return lo, hi, a[:, :3], a[:, 3]


def main(src, k, out, walled):
    lo, hi, x, r = read(src)
    edge = hi - lo
    x = lo + np.mod(x - lo, edge)  # wrapped into the cell
    parts = [x + edge * np.array([i, j, l]) for i in range(k) for j in range(k) for l in range(k)]
    xs = np.concatenate(parts)
    rs = np.tile(r, k ** 3)
    top = lo + k * edge
    with open(out, 'w') as f:
        f.write(f'# {k}^3 tiling of {src} ({"walled box" if walled else "periodic cell"})\n')
        f.write('# box ' + ' '.join(repr(float(v)) for v in list(lo) + list(top)) + '\n')
        if not walled:
            f.write('# periodic x y z\n')
        for p, rad in zip(xs, rs):
            f.write(f'{p[0]!r} {p[1]!r} {p[2]!r} {rad!r}\n')


if __name__ == '__main__':
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]), sys.argv[3], '--walled' in sys.argv[4:])
