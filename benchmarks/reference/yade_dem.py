# DEM throughput of the reference implementation (Yade) on a pore2field `x y z r` packing, for
# side-by-side comparison with pore2field's DEM benchmark (particle-steps per second on a dense
# static packing). Run with Debian's yade (not a dependency of pore2field):
#   yade [-j THREADS] -n -x benchmarks/reference/yade_dem.py packing.txt [steps] [warmup] [dt] [young]
# steps defaults to 1000, warmup (steps run before timing, so that the collider has built its
# lists and the interactions exist) to 50, dt to 1e-7 s (benchmarks/dem/run.sh passes
# pore2field's automatic time step), young to $E or 1e7 Pa (pore2field's default).
#
# Model, chosen to match pore2field's linear spring law:
#   FrictMat young=E (default 1e7 Pa), poisson=0.5 (= K_t/K_n in Ip2_FrictMat_FrictMat_FrictPhys),
#   frictionAngle=30 deg, density=2500 kg/m^3;
#   Ip2_FrictMat_FrictMat_FrictPhys: K_n = 2 E R_i R_j / (R_i + R_j), K_t = 0.5 K_n;
#   walls: a second FrictMat with young=1e30 and frictionAngle=0, so that the box-sphere
#   stiffness 2 E_w E R / (E_w + E) (Yade gives the box the sphere's radius) is pore2field's
#   2 E R and the walls are frictionless as pore2field's default walls;
#   Law2_ScGeom_FrictPhys_CundallStrack (linear spring, Coulomb slider, tangential history);
#   six fixed boxes of zero thickness at the faces of the packing's box (utils.aabbWalls);
#   NewtonIntegrator(damping=0.2) (Cundall's non-viscous damping), no gravity;
#   InsertionSortCollider(verletDist=0.2 * min radius: pore2field's dem.verlet_margin);
#   O.dt fixed (printed beside 0.5 * PWaveTimeStep for reference).
# Prints the contact statistics after the warm-up and at the end, then one line:
#   yade_dem <n> <steps> <threads> <loop_seconds> <particle_steps_per_second>
# where loop_seconds is the wall time of O.run(steps, True) only.
import math
import os
import sys
import time

from yade import *
from yade import utils
from yade.utils import aabbWalls, sphere

path = sys.argv[1]
steps = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
warmup = int(sys.argv[3]) if len(sys.argv) > 3 else 50
dt = float(sys.argv[4]) if len(sys.argv) > 4 else 1e-7
young = float(sys.argv[5]) if len(sys.argv) > 5 else float(os.environ.get('E', '1e7'))

spheres, box = [], None
for line in open(path):
    words = line.split()
    if not words:
        continue
    if words[0].startswith('#'):
        # '# box xmin ymin zmin xmax ymax zmax' (pore2field writes it as the second line)
        rest = line.lstrip()[1:].split()
        if len(rest) == 7 and rest[0] == 'box':
            box = [float(w) for w in rest[1:]]
        continue
    x, y, z, r = (float(w) for w in words[:4])
    spheres.append(((x, y, z), r))
if not spheres:
    sys.exit('yade_dem: no sphere in ' + path)
if box is None:  # same fallback as pore2field: the bounding box of the spheres
    box = [min(c[d] - r for c, r in spheres) for d in range(3)] + \
          [max(c[d] + r for c, r in spheres) for d in range(3)]
lo, hi = Vector3(*box[:3]), Vector3(*box[3:])
n = len(spheres)
r_mean = sum(r for _, r in spheres) / n
r_min = min(r for _, r in spheres)

mat = O.materials.append(FrictMat(young=young, poisson=0.5, frictionAngle=math.radians(30),
                                  density=2500, label='glass'))
wall_mat = O.materials.append(FrictMat(young=1e30, poisson=0.5, frictionAngle=0,
                                       density=2500, label='wall'))
walls = aabbWalls([lo, hi], thickness=0, oversizeFactor=1.0, material=wall_mat)
wall_ids = O.bodies.append(walls)
for w in walls:
    w.state.blockedDOFs = 'xyzXYZ'
sphere_ids = O.bodies.append([sphere(c, r, material=mat) for c, r in spheres])

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()], verletDist=0.2 * r_min),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_FrictPhys()],
                    [Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.2, gravity=(0, 0, 0)),
]
O.dt = dt
first = set(wall_ids)


def contacts(label):
    ss = sw = 0
    for i in O.interactions:
        if not i.isReal:
            continue
        if i.id1 in first or i.id2 in first:
            sw += 1
        else:
            ss += 1
    print('yade_dem_contacts %s: sphere-sphere %d wall %d Z(sphere-sphere) %.4f '
          'Z(with walls) %.4f interactions(incl. virtual) %d'
          % (label, ss, sw, 2.0 * ss / n, (2.0 * ss + sw) / n, len(O.interactions)))
    sys.stdout.flush()


print('yade_dem_setup n %d r_mean %.6g r_min %.6g r_max %.6g box %s dt %.3g '
      '0.5*PWaveTimeStep(spheres) %.3g verletDist %.4g young %.3g threads %d'
      % (n, r_mean, r_min, max(r for _, r in spheres), box, O.dt,
         0.5 * r_min * math.sqrt(2500 / young), 0.2 * r_min, young, O.numThreads))
O.run(warmup, True)
contacts('after %d warm-up steps' % warmup)
start = time.time()
O.run(steps, True)
seconds = time.time() - start
contacts('after %d more steps' % steps)
print('yade_dem_collider realRuns %d' % O.engines[1].numAction)
print('yade_dem %d %d %d %.3f %.6g' % (n, steps, O.numThreads, seconds, n * steps / seconds))
sys.stdout.flush()
sys.exit(0)
