# Oedometric consolidation (Terzaghi) with the reference implementation (Yade's FlowEngine), the
# same case as `pore2field run config/oedometer.yaml`, for side-by-side timing and accuracy.
# Run with Debian's yade (not a dependency of pore2field):
#   yade -j1 -n -x benchmarks/reference/yade_oedometer.py packing.txt out_prefix \
#        [duration=0.05] [dt=7.5e-7] [record_interval=50] [mesh_update=displacement|default]
# packing.txt: the `x y z r` file of the case's pack stage (`pore2field pack` or the run's
# <name>_packing.txt, with its `# box` line). Writes
#   <out_prefix>_consolidate.csv   time,settlement,top_stress,bottom_stress,pressure_layer0..7
#                                  (the columns of pore2field's <name>_consolidate.csv)
#   <out_prefix>_settled.txt       the packing settled dry under 10 kPa (`x y z r`, `# box`
#                                  line = the wall positions), for the permeability (K) along z
#                                  with yade_perm.py and `pore2field perm`
# and prints `yade_oedo key value` lines: settling steps, height H, M (dry load step), final
# settlement, coupled steps, coupled wall time, steps/s, remeshes.
# Terzaghi errors: benchmarks/reference/terzaghi_compare.py on the CSV.
#
# Model, chosen to match pore2field's (docs/model.md section 1, docs/dem.md, docs/coupling.md):
#   FrictMat young=E=10 MPa, poisson=0.5 (= K_t/K_n in Ip2_FrictMat_FrictMat_FrictPhys),
#   frictionAngle=30 deg, density=2500 kg/m^3. Ip2_FrictMat_FrictMat_FrictPhys gives
#   K_n = 2 E1 R1 E2 R2 / (E1 R1 + E2 R2) = 2 E R_i R_j / (R_i + R_j) for one material: pore2field's
#   eq. 3 unchanged, so E is not adjusted. Walls: a second FrictMat (young=1e30, frictionAngle=0),
#   so that the sphere-wall K_n is 2 E R (Yade gives the box the sphere's radius) and the walls are
#   frictionless (pore2field's default walls);
#   Law2_ScGeom_FrictPhys_CundallStrack; NewtonIntegrator(damping=0.2) (pore2field's
#   dem.damping default, Cundall local damping), gravity off;
#   six boxes of zero thickness at the faces of the packing's box (utils.aabbWalls, ids 0..5);
#   top wall (z_max) servo-controlled by a PyRunner every step with pore2field's servo law
#   (lib/dem/walls.cpp): outward velocity = gain (F - sigma A) / (sum of the wall's contact K_n x
#   dt), gain 0.2, bounded by 1e-3 r_min per step; the other walls fixed;
#   settling as pore2field's stage: every 200 steps, stop when unbalancedForce() < 0.01 and the
#   top stress is within 1 % of its target;
#   dry time step 0.5 min_i sqrt(m_i / sum K_n) (pore2field's automatic dry step), coupled step
#   `dt` (default pore2field's coupled step, 7.5e-7 s: Yade has no drag-rate bound on dt);
#   M from the same +10 kPa step run dry (O.saveTmp / O.loadTmp around it);
#   FlowEngine: viscosity 0.5 Pa s, incompressible (fluidBulkModulus = 0), top face p = 0, other
#   faces impermeable, boundaryUseMaxMin = 0 (the walls' positions), clampKValues = False (no
#   conductance clamping, as pore2field), useSolver = 3 (Cholesky, CHOLMOD through Eigen),
#   multithread = False;
#   remeshing: with mesh_update=displacement (default) Yade's own triggers are switched off
#   (meshUpdateInterval = -1, defTolerance = -1) and the recorder sets updateTriangulation when a
#   sphere or a wall moved 0.05 r_min since the last mesh (pore2field's remesh_displacement),
#   checked every record_interval steps; with mesh_update=default Yade's defaults
#   (meshUpdateInterval = 1000, defTolerance = 0).
# With the environment variable TIMING=1 the coupled phase runs with O.timingEnabled and prints
# yade.timing.stats() (per-engine times; it slows the run a little: not for the wall time).
# Layer pressures: per record, cells assigned to 8 horizontal layers by their Voronoi (power)
# centre in the current box height, averaged weighted by the cell volume (getCellVolume at the
# cell's barycentre), frozen per mesh like pore2field's (lib/sim/oedometer.cpp).
import math
import os
import sys
import time

from yade import *
from yade import utils
from yade.utils import aabbWalls, sphere

path = sys.argv[1]
prefix = sys.argv[2]
duration = float(sys.argv[3]) if len(sys.argv) > 3 else 0.05
dt_coupled = float(sys.argv[4]) if len(sys.argv) > 4 else 7.5e-7
record_interval = int(sys.argv[5]) if len(sys.argv) > 5 else 50
mesh_update = sys.argv[6] if len(sys.argv) > 6 else 'displacement'

E, RHO, PHI, ALPHA, DAMPING = 10e6, 2500.0, math.radians(30), 0.5, 0.2
SIGMA0, LOAD, MU, LAYERS = 10e3, 10e3, 0.5, 8
GAIN, REMESH_DISP = 0.2, 0.05

spheres, box = [], None
for line in open(path):
    words = line.split()
    if not words:
        continue
    if words[0].startswith('#'):
        rest = line.lstrip()[1:].split()
        if len(rest) == 7 and rest[0] == 'box':
            box = [float(w) for w in rest[1:]]
        continue
    x, y, z, r = (float(w) for w in words[:4])
    spheres.append(((x, y, z), r))
lo, hi = Vector3(*box[:3]), Vector3(*box[3:])
n = len(spheres)
r_min = min(r for _, r in spheres)


def out(key, value):
    print('yade_oedo %s %s' % (key, value))
    sys.stdout.flush()


mat = O.materials.append(FrictMat(young=E, poisson=ALPHA, frictionAngle=PHI, density=RHO, label='glass'))
wall_mat = O.materials.append(FrictMat(young=1e30, poisson=ALPHA, frictionAngle=0, density=RHO, label='wall'))
walls = aabbWalls([lo, hi], thickness=0, oversizeFactor=1.0, material=wall_mat)
wall_ids = O.bodies.append(walls)          # 0..5: x-, x+, y-, y+, z-, z+
for w in walls:
    w.state.blockedDOFs = 'xyzXYZ'
    w.state.vel = Vector3(0, 0, 0)
sphere_ids = O.bodies.append([sphere(c, r, material=mat) for c, r in spheres])
TOP, BOTTOM = wall_ids[5], wall_ids[4]
AREA = (hi[0] - lo[0]) * (hi[1] - lo[1])   # the lateral walls are fixed

# Servo state (module globals: they survive O.saveTmp / O.loadTmp, the engines do not).
target = SIGMA0
servo_seconds = 0.0
record_seconds = 0.0


def wall_stiffness(wid):
    k = 0.0
    for i in O.interactions.withBody(wid):
        if i.isReal:
            k += i.phys.kn
    return k


def top_force():
    # outward (+z) force of the spheres and the fluid on z_max; sync=True: FlowEngine adds its
    # forces after the container was synchronised, and f() without sync misses them
    return O.forces.f(TOP, True)[2]


def servo():
    """pore2field's servo (lib/dem/walls.cpp): outward velocity for the next step."""
    global servo_seconds
    t = time.perf_counter()
    dt = O.dt
    vmax = 1e-3 * r_min / dt
    error = top_force() - target * AREA    # > 0: too much load, move out
    k = wall_stiffness(TOP)
    speed = GAIN * error / (k * dt) if k > 0 else (vmax if error > 0 else -vmax)
    speed = max(-vmax, min(vmax, speed))
    O.bodies[TOP].state.vel = Vector3(0, 0, speed)
    servo_seconds += time.perf_counter() - t


def dry_time_step():
    ksum = {}
    for i in O.interactions:
        if not i.isReal:
            continue
        for b in (i.id1, i.id2):
            ksum[b] = ksum.get(b, 0.0) + i.phys.kn
    dt = 0.5 * utils.PWaveTimeStep()
    for b in sphere_ids:
        if ksum.get(b, 0.0) > 0:
            dt = min(dt, 0.5 * math.sqrt(O.bodies[b].state.mass / ksum[b]))
    return dt


O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()], verletDist=0.2 * r_min),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_FrictPhys()],
                    [Law2_ScGeom_FrictPhys_CundallStrack()]),
    FlowEngine(dead=1, label='flow'),
    PyRunner(iterPeriod=1, command='servo()', label='servo_runner'),
    PyRunner(iterPeriod=1, command='recorder()', dead=True, label='record_runner'),  # period set below
    NewtonIntegrator(damping=DAMPING, gravity=(0, 0, 0)),
]
O.dt = 1e-9
O.run(1, True)                             # contacts exist: the dry step can be estimated
O.dt = dry_time_step()
out('setup', 'n %d r_min %.6g box %s dry_dt %.4g coupled_dt %.4g duration %g threads %d mesh_update %s'
    % (n, r_min, box, O.dt, dt_coupled, duration, O.numThreads, mesh_update))


def settle(max_steps=500000, check=200):
    start = O.iter
    while O.iter - start < max_steps:
        O.run(check, True)
        if utils.unbalancedForce() < 0.01 and abs(top_force() / AREA - target) < 0.01 * target:
            return O.iter - start
    sys.exit('yade_oedometer: no equilibrium after %d steps' % max_steps)


# 1. Dry settling under 10 kPa on the top wall.
t = time.time()
steps = settle()
z_top0 = O.bodies[TOP].state.pos[2]
H = z_top0 - O.bodies[BOTTOM].state.pos[2]
out('settled', 'steps %d wall_s %.2f top_stress %.6g H %.10g unbalanced %.3g'
    % (steps, time.time() - t, top_force() / AREA, H, utils.unbalancedForce()))
with open(prefix + '_settled.txt', 'w') as f:
    f.write('# yade_oedometer.py: %s settled dry under %g Pa, x y z r [m]\n' % (path, SIGMA0))
    f.write('# box %.17g %.17g %.17g %.17g %.17g %.17g\n' % (lo[0], lo[1], O.bodies[BOTTOM].state.pos[2],
                                                            hi[0], hi[1], z_top0))
    for b in sphere_ids:
        p = O.bodies[b].state.pos
        f.write('%.17g %.17g %.17g %.17g\n' % (p[0], p[1], p[2], O.bodies[b].shape.radius))

# 2. M from the same load step, dry.
O.saveTmp('settled')
target = SIGMA0 + LOAD
t = time.time()
steps = settle()
s_final = z_top0 - O.bodies[TOP].state.pos[2]
M = LOAD * H / s_final
out('dry_step', 'steps %d wall_s %.2f settlement %.10g M %.10g' % (steps, time.time() - t, s_final, M))
O.loadTmp('settled')
target = SIGMA0

# 3. Coupled consolidation: +10 kPa on the top wall, fluid drained through it.
flow = [e for e in O.engines if isinstance(e, FlowEngine)][0]
record_runner = [e for e in O.engines if isinstance(e, PyRunner)][1]
flow.viscosity = MU
flow.fluidBulkModulus = 0.0
flow.permeabilityFactor = 1.0
flow.clampKValues = False
flow.useSolver = 3
flow.multithread = False
flow.boundaryUseMaxMin = [0, 0, 0, 0, 0, 0]
flow.wallIds = list(wall_ids)
flow.bndCondIsPressure = [0, 0, 0, 0, 0, 1]
flow.bndCondValue = [0.0] * 6
if mesh_update == 'displacement':
    flow.meshUpdateInterval = -1
    flow.defTolerance = -1
remeshes = [0]
flow.blockHook = 'remeshes[0] += 1'
flow.dead = 0
O.dt = dt_coupled
target = SIGMA0 + LOAD

rows = []
it0, t0 = O.iter, O.time
mesh_positions = {}
mesh_cache = {'ncells': -1, 'due': it0}


def positions():
    return {b.id: Vector3(b.state.pos) for b in O.bodies}


def layer_cache():
    """Per mesh: (cell id, Voronoi centre z, volume) of every finite cell."""
    cells = []
    for c in range(flow.nCells()):
        cells.append((c, flow.getCellCenter(c)[2], flow.getCellVolume(flow.getCellBarycenter(c))))
    mesh_cache['cells'] = cells
    mesh_cache['ncells'] = flow.nCells()


def recorder():
    global record_seconds, mesh_positions
    tic = time.perf_counter()
    if O.iter >= mesh_cache['due'] or flow.nCells() != mesh_cache['ncells']:
        layer_cache()
        mesh_cache['due'] = 1 << 62
    z_lo = O.bodies[BOTTOM].state.pos[2]
    height = O.bodies[TOP].state.pos[2] - z_lo
    s, w = [0.0] * LAYERS, [0.0] * LAYERS
    for c, zc, v in mesh_cache['cells']:
        l = min(LAYERS - 1, max(0, int((zc - z_lo) / height * LAYERS)))
        s[l] += v * flow.getCellPressure(c)
        w[l] += v
    rows.append([O.time - t0, z_top0 - O.bodies[TOP].state.pos[2], top_force() / AREA,
                 -O.forces.f(BOTTOM, True)[2] / AREA] + [s[l] / w[l] if w[l] > 0 else 0.0 for l in range(LAYERS)])
    if mesh_update == 'displacement':
        now = positions()
        if not mesh_positions:
            mesh_positions = now
        elif max((now[b] - mesh_positions[b]).norm() for b in now) > REMESH_DISP * r_min:
            flow.updateTriangulation = True
            mesh_positions = now
            mesh_cache['due'] = O.iter + 2  # the new mesh is used from the next-but-one step
    record_seconds += time.perf_counter() - tic


# The recorder runs every record_interval steps from the first coupled step on (iterLast: the
# PeriodicEngine fires when iter - iterLast >= iterPeriod).
record_runner.iterPeriod = record_interval
record_runner.iterLast = O.iter - record_interval
record_runner.dead = False
steps = int(round(duration / dt_coupled))
servo_seconds = 0.0
if os.environ.get('TIMING') == '1':
    O.timingEnabled = True
start = time.time()
O.run(steps, True)
wall = time.time() - start
if O.timingEnabled:
    from yade import timing
    timing.stats()
recorder()                                 # the final record (pore2field records after the last step)
out('coupled', 'steps %d dt %.4g simulated_s %.6g wall_s %.3f steps_per_s %.2f ms_per_step %.4f '
    'servo_python_s %.2f recorder_python_s %.2f remeshes %d ncells %d'
    % (steps, O.dt, steps * O.dt, wall, steps / wall, 1e3 * wall / steps, servo_seconds, record_seconds,
       remeshes[0], flow.nCells()))
out('final', 'settlement %.6g top_stress %.6g bottom_stress %.6g'
    % (rows[-1][1], rows[-1][2], rows[-1][3]))
cols = ['time', 'settlement', 'top_stress', 'bottom_stress'] + ['pressure_layer%d' % l for l in range(LAYERS)]
with open(prefix + '_consolidate.csv', 'w') as f:
    f.write(','.join(cols) + '\n')
    for r in rows:
        f.write(','.join('%.10g' % v for v in r) + '\n')
out('csv', prefix + '_consolidate.csv')
sys.exit(0)
