# Reference implementation of the packing procedure: growth of radii under high friction in a box
# of fixed walls, then friction decrease ("lubrication") while growth keeps the mean stress, until
# the target porosity; then the friction is restored and the packing relaxes. Run with Debian's
# Yade (not a dependency of pore2field), side by side with `pore2field pack`
# (benchmarks/pack/run.sh, docs/pack_benchmark.md):
#
#   yade [-j THREADS] -n -x benchmarks/reference/yade_pack.py N M TARGET [SCHEDULE] [HISTORY.csv] [SEED]
#
#   N        number of spheres
#   M        fine mass ratio of the bi-disperse PSD (fine 0.50-0.63 mm, coarse 2.80-3.15 mm)
#   TARGET   porosity to reach
#   SCHEDULE p2f (default): tan(phi) x 0.95 every 300 steps, each decrease waiting (up to four
#            intervals) for the unbalanced force to drop below 0.02, exactly pore2field's
#            pack.friction_factor / pack.lubrication_interval schedule;
#            tutorial: the friction angle x 0.95 every 500 steps without waiting (the classic
#            Yade triaxial-tutorial loop)
#   HISTORY  optional CSV file: step,porosity,friction,mean_stress,unbalanced_force,coordination,stage
#
# Everything uses Yade's own tools and the same model as pore2field's defaults:
#   loose cloud: pack.SpherePack.makeCloud with the PSD as a mass-cumulative sieve curve
#     (distributeMass=True, num=N), in a cube whose size gives porosity 0.7 (pore2field's
#     cloud.porosity);
#   FrictMat young=1e7 Pa, poisson=0.5 (= K_t/K_n in Ip2_FrictMat_FrictMat_FrictPhys:
#     K_n = 2 E R_i R_j / (R_i + R_j)), frictionAngle 30 deg, density 2500 kg/m^3;
#   walls: six boxes of zero thickness (utils.aabbWalls), their own FrictMat with young = 1e30 (the
#     box-sphere stiffness is then 2 E R, as pore2field's) and frictionAngle 0 (frictionless, as
#     pore2field's walls);
#   Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator(damping=0.2), no gravity;
#   GlobalStiffnessTimeStepper(timestepSafetyCoefficient=0.8) (Yade's usual choice; pore2field
#     uses 0.5 of the same critical-step estimate);
#   TriaxialStressController(internalCompaction=True, stressMask=7, goal = -10 kPa on the three
#     axes, maxMultiplier = 1 + 2 sigma/E, finalMaxMultiplier = 1 + 0.2 sigma/E): the growth law
#     that pore2field copies;
#   growth ends when the mean stress is within 5 % of the goal and unbalancedForce() < 0.01 (as
#     pore2field); the friction decrease uses utils.setContactFriction (every dynamic body's
#     material and every existing contact); it stops once the porosity (triax.porosity, walls'
#     box) is <= TARGET + 0.001 (pore2field's porosity_tolerance / 2), or when tan(phi) < 0.01 (then
#     frictionless: TARGET unreachable); the friction is restored to 30 deg and the packing
#     relaxes, growth still on, until the stress is within 1 % and unbalancedForce() < 0.01.
# State checks run in a PyRunner every 50 steps (pore2field checks every 50 steps too).
#
# Prints one line at the end:
#   yade_pack N M TARGET porosity_reached steps seconds
# where seconds is the wall time from the start of the script (cloud generation included) to the
# end of the relaxation, and, before it, a summary of the stages.
import math
import sys
import time

from yade import *
from yade import pack, utils
from yade.utils import aabbWalls, unbalancedForce, setContactFriction, avgNumInteractions

t_start = time.time()
N = int(sys.argv[1]) if len(sys.argv) > 1 else 5000
M = float(sys.argv[2]) if len(sys.argv) > 2 else 0.5
target = float(sys.argv[3]) if len(sys.argv) > 3 else 0.38
schedule = sys.argv[4] if len(sys.argv) > 4 else 'p2f'
history_path = sys.argv[5] if len(sys.argv) > 5 and sys.argv[5] not in ('', '-') else None
seed = int(sys.argv[6]) if len(sys.argv) > 6 else 1
if schedule not in ('p2f', 'tutorial'):
    sys.exit('yade_pack: SCHEDULE must be p2f or tutorial, not ' + schedule)

young = 1e7
goal = 1e4                # mean stress held by growth [Pa]
phi0 = math.radians(30.0)  # initial (high) friction, restored at the end
max_unb = 0.01
tolerance = 0.002
cloud_porosity = 0.7
check_period = 50

# --- loose cloud: Yade's makeCloud, PSD by mass --------------------------------------------
d_fine = (0.50e-3, 0.63e-3)
d_coarse = (2.80e-3, 3.15e-3)
if M >= 1.0:
    psd_sizes, psd_cumm = [d_fine[0], d_fine[1]], [0.0, 1.0]
elif M <= 0.0:
    psd_sizes, psd_cumm = [d_coarse[0], d_coarse[1]], [0.0, 1.0]
else:
    psd_sizes, psd_cumm = [d_fine[0], d_fine[1], d_coarse[0], d_coarse[1]], [0.0, M, M, 1.0]
probe = pack.SpherePack()
probe.makeCloud((0, 0, 0), (1, 1, 1), psdSizes=psd_sizes, psdCumm=psd_cumm, num=N,
                distributeMass=True, seed=seed)
solid = sum(4.0 / 3.0 * math.pi * r ** 3 for _, r in probe)
L = (solid / (1.0 - cloud_porosity)) ** (1.0 / 3.0)
lo, hi = Vector3(0, 0, 0), Vector3(L, L, L)

O.materials.append(FrictMat(young=young, poisson=0.5, frictionAngle=phi0, density=2500, label='spheres'))
O.materials.append(FrictMat(young=1e30, poisson=0.5, frictionAngle=0.0, density=0, label='walls'))
O.bodies.append(aabbWalls([lo, hi], thickness=0, material='walls'))  # ids 0..5 as triax expects
sp = pack.SpherePack()
n_made = sp.makeCloud(lo, hi, psdSizes=psd_sizes, psdCumm=psd_cumm, num=N, distributeMass=True, seed=seed)
sp.toSimulation(material='spheres')
n_spheres = len(O.bodies) - 6
v_fine = sum(r ** 3 for _, r in sp if 2 * r < 1.5e-3)
v_all = sum(r ** 3 for _, r in sp)
print('yade_pack: cloud of %d spheres (asked %d), box %.6g m, fine mass ratio %.4f' %
      (n_spheres, N, L, v_fine / v_all))

triax = TriaxialStressController(
    internalCompaction=True,
    maxMultiplier=1.0 + 2.0 * goal / young,
    finalMaxMultiplier=1.0 + 0.2 * goal / young,
    thickness=0,
    stressMask=7,
    goal1=-goal, goal2=-goal, goal3=-goal,
)
newton = NewtonIntegrator(damping=0.2)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
        [Ip2_FrictMat_FrictMat_FrictPhys()],
        [Law2_ScGeom_FrictPhys_CundallStrack()],
    ),
    GlobalStiffnessTimeStepper(active=1, timeStepUpdateInterval=100, timestepSafetyCoefficient=0.8),
    triax,
    newton,
    PyRunner(command='check()', iterPeriod=check_period, label='checker'),
]

# --- state machine, run every check_period steps ------------------------------------------------
state = {'stage': 0, 'mu': math.tan(phi0), 'since': 0, 'growth_done': None, 'target_reached': None,
         'friction_at_target': None, 'exhausted': False}
history = []


def stress_error():
    return abs(abs(triax.meanStress) - goal) / goal


def check():
    it = O.iter
    unb = unbalancedForce()
    por = triax.porosity
    if history_path is not None and it % 100 == 0:
        history.append((it, por, state['mu'], abs(triax.meanStress), unb, avgNumInteractions(), state['stage']))
    s = state['stage']
    if s == 0:
        if stress_error() < 0.05 and unb < max_unb:
            state['growth_done'] = (it, por, time.time() - t_start)
            state['since'] = it
            print('yade_pack: growth done at step %d: porosity %.4f' % (it, por))
            if por <= target + 0.5 * tolerance:
                state['stage'] = 2
                state['friction_at_target'] = state['mu']
                state['target_reached'] = (it, por, time.time() - t_start)
            else:
                state['stage'] = 1
    elif s == 1:
        interval = 300 if schedule == 'p2f' else 500
        waited = it - state['since']
        if waited < interval:
            return
        if schedule == 'p2f' and not (unb < 2.0 * max_unb or waited >= 4 * interval):
            return
        state['since'] = it
        if por <= target + 0.5 * tolerance:
            state['stage'] = 2
            state['friction_at_target'] = state['mu']
            state['target_reached'] = (it, por, time.time() - t_start)
            print('yade_pack: porosity %.4f reached at step %d with friction %.4g; relaxing' % (por, it, state['mu']))
            state['mu'] = math.tan(phi0)
        elif state['mu'] < 1e-2:
            state['mu'] = 0.0
            state['exhausted'] = True
            state['stage'] = 2
            state['friction_at_target'] = 0.0
            state['target_reached'] = (it, por, time.time() - t_start)
            print('yade_pack: frictionless at step %d, porosity %.4f; relaxing' % (it, por))
        elif schedule == 'p2f':
            state['mu'] *= 0.95
        else:
            state['mu'] = math.tan(0.95 * math.atan(state['mu']))
        setContactFriction(math.atan(state['mu']))
    else:
        if stress_error() < 0.01 and unb < max_unb:
            O.pause()


O.dt = 0.5 * PWaveTimeStep()  # first guess; GlobalStiffnessTimeStepper takes over
O.run()
O.wait()
seconds = time.time() - t_start
por = triax.porosity
steps = O.iter
if history_path is not None:
    with open(history_path, 'w') as f:
        f.write('step,porosity,friction,mean_stress,unbalanced_force,coordination,stage\n')
        for row in history:
            f.write('%d,%.6f,%.6g,%.6g,%.6g,%.4f,%d\n' % row)
g = state['growth_done']
t = state['target_reached']
print('yade_pack: growth to step %d (porosity %.4f, %.1f s); friction stop at step %d (porosity %.4f, '
      'tan(phi) %.4g, %.1f s); relaxed at step %d: porosity %.4f, mean stress %.5g Pa, unbalanced force %.3g, '
      'Z %.3f, dt %.3g s, %.3g particle-steps/s%s' %
      (g[0], g[1], g[2], t[0], t[1], state['friction_at_target'], t[2], steps, por, abs(triax.meanStress),
       unbalancedForce(), avgNumInteractions(), O.dt, n_spheres * steps / seconds,
       ' (target unreachable: frictionless)' if state['exhausted'] else ''))
print('yade_pack %d %g %g %.6f %d %.3f' % (n_spheres, M, target, por, steps, seconds))
sys.stdout.flush()
