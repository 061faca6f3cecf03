#!/usr/bin/python3
"""Doubles an `x y z r` packing along x by a translated copy (the 200 000-sphere packing of the
coupled benchmark from the 100 000 one of benchmarks/dem: packing 200 000 spheres by DEM would
take about an hour on 2 cores). The seam is where the two copies' x walls were: the spheres that
touched them now touch each other's images, so the tiled packing is as dense and as stable as
the original, with one plane of looser contacts: the copy is shifted by the box length plus 1 %
of the largest radius, so that the spheres that overlapped the walls (by ~1e-3 of their radius
under 10 kPa) do not overlap their images (which would push the seam apart at the first steps).

    /usr/bin/python3 benchmarks/coupled/tile_packing.py in.txt out.txt
"""
import sys

src, dst = sys.argv[1], sys.argv[2]
box = None
spheres = []
for line in open(src):
    w = line.split()
    if not w:
        continue
    if w[0] == '#':
        if len(w) == 8 and w[1] == 'box':
            box = [float(x) for x in w[2:]]
        continue
    spheres.append(tuple(float(x) for x in w[:4]))
if box is None:
    sys.exit(f"{src}: no '# box lox loy loz hix hiy hiz' line")
length = box[3] - box[0] + 0.01 * max(r for _, _, _, r in spheres)
with open(dst, 'w') as out:
    out.write('# pore2field packing: one sphere per line, x y z r [m]\n')
    out.write('# box {!r} {!r} {!r} {!r} {!r} {!r}\n'.format(box[0], box[1], box[2], box[0] + 2 * length, box[4], box[5]))
    for shift in (0.0, length):
        for x, y, z, r in spheres:
            out.write('{!r} {!r} {!r} {!r}\n'.format(x + shift, y, z, r))
print(f"{dst}: {2 * len(spheres)} spheres, box x {box[0]}..{box[0] + 2 * length}")
