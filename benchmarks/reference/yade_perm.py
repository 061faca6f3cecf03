# Permeability of an `x y z r` packing with the reference implementation (Yade's FlowEngine),
# for side-by-side comparison with `pore2field perm`. Run with Debian's yade (not a dependency
# of pore2field):
#   yade -n -x benchmarks/reference/yade_perm.py packing.txt [axis: x|y|z] [clamp: 0|1]
# Prints one line: `yade_perm N K[m^2] Q_in Q_out seconds`.
import sys, time
from yade import *
from yade.utils import sphere, aabbWalls

path = sys.argv[1]
axis = {'x': 0, 'y': 1, 'z': 2}[sys.argv[2] if len(sys.argv) > 2 else 'z']
clamp = len(sys.argv) > 3 and sys.argv[3] == '1'

spheres, box = [], None
for line in open(path):
    words = line.split()
    if not words:
        continue
    if words[0] == '#':
        if len(words) == 8 and words[1] == 'box':
            box = [float(w) for w in words[2:]]
        continue
    if line.lstrip().startswith('#'):
        continue
    x, y, z, r = (float(w) for w in words[:4])
    spheres.append(((x, y, z), r))
lo, hi = Vector3(*box[:3]), Vector3(*box[3:])

walls = aabbWalls([lo, hi], thickness=0, oversizeFactor=1.0)
wall_ids = O.bodies.append(walls)          # ids 0..5: x-, x+, y-, y+, z-, z+
for c, r in spheres:
    O.bodies.append(sphere(c, r, fixed=True))

flow = FlowEngine(dead=1)
flow.viscosity = 1e-3
flow.permeabilityFactor = 1.0
flow.boundaryUseMaxMin = [0, 0, 0, 0, 0, 0]
# (Yade returns copies of these lists: assign them whole.)
is_pressure, value = [0] * 6, [0.0] * 6
is_pressure[2 * axis] = is_pressure[2 * axis + 1] = 1
value[2 * axis] = 1.0
flow.bndCondIsPressure = is_pressure
flow.bndCondValue = value
flow.clampKValues = clamp
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                             [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
             flow, NewtonIntegrator()]
O.dt = 1e-7
start = time.time()
flow.dead = 0
O.run(1, True)
seconds = time.time() - start
q_in = flow.getBoundaryFlux(wall_ids[2 * axis])
q_out = flow.getBoundaryFlux(wall_ids[2 * axis + 1])
size = hi - lo
length = size[axis]
section = size[0] * size[1] * size[2] / length
K = flow.viscosity * abs(q_in) * length / (section * 1.0)
print('yade_perm %d %.10e %.10e %.10e %.3f' % (len(spheres), K, q_in, q_out, seconds))
