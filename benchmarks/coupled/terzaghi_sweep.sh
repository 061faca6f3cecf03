#!/usr/bin/env bash
# Speed against accuracy of the coupled scheme on the Terzaghi case (config/oedometer.yaml):
# each run changes one setting from the defaults (remesh tolerance, a fixed remesh interval,
# the solve interval, the time-step safety factor) and records the coupled run's wall time and
# its largest settlement and pore-pressure errors against Terzaghi's solution.
#   benchmarks/coupled/terzaghi_sweep.sh            (21 cases, about 25 minutes of one core)
# Environment: P2F (the binary, default $BUILD/apps/pore2field/pore2field), BUILD (default
#   build), OUT (default benchmarks/results), CASES (a subset of the
#   names below), THREADS (dem.threads, default 1: the Yade comparison runs on one core),
#   CONFIG (the base scenario, default config/oedometer.yaml; the study's quick mode gives a
#   smaller one).
#   Appends to $OUT/terzaghi_sweep.csv; plot: scripts/plot_terzaghi_sweep.py.
set -euo pipefail
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${P2F:-${BUILD:-$root/build}/apps/pore2field/pore2field}
out=${OUT:-$root/benchmarks/results}
csv=$out/terzaghi_sweep.csv
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -s "$csv" ] || echo "case,setting,value,coupled_s,steps,dt,remeshes,solves,settlement_error,pressure_error,mass_balance,K,M" > "$csv"
# name | setting | value | sed expression on the coupling section | dem.time_step_safety
cases=(
  "default|default|-||0.5"
  "remesh_0.02|coupling.remesh_displacement|0.02|s/^  remesh_displacement:.*/  remesh_displacement: 0.02/|0.5"
  "remesh_0.2|coupling.remesh_displacement|0.2|s/^  remesh_displacement:.*/  remesh_displacement: 0.2/|0.5"
  "remesh_1|coupling.remesh_displacement|1|s/^  remesh_displacement:.*/  remesh_displacement: 1.0/|0.5"
  "remesh_every_500|coupling.remesh_interval|500|s/^  remesh_displacement:.*/  remesh_displacement: 100\n  remesh_interval: 500/|0.5"
  "solve_2|coupling.solve_interval|2|s/^  remesh_displacement:.*/&\n  solve_interval: 2/|0.5"
  "solve_5|coupling.solve_interval|5|s/^  remesh_displacement:.*/&\n  solve_interval: 5/|0.5"
  "safety_0.25|dem.time_step_safety|0.25||0.25"
  "safety_0.7|dem.time_step_safety|0.7||0.7"
  "safety_0.8|dem.time_step_safety|0.8||0.8"
  "safety_0.9|dem.time_step_safety|0.9||0.9"
  "safety_1|dem.time_step_safety|1||1.0"
  "solve_1|coupling.solve_interval|1|s/^  remesh_displacement:.*/&\\n  solve_interval: 1/|0.5"
  "bulk_2.2GPa|coupling.bulk_modulus|2.2e9|s/^  bulk_modulus:.*/  bulk_modulus: 2.2 GPa/|0.5"
  "bulk_10MPa|coupling.bulk_modulus|1e7|s/^  bulk_modulus:.*/  bulk_modulus: 10 MPa/|0.5"
  "no_viscous_forces|coupling.viscous_forces|false|s/^  remesh_displacement:.*/&\\n  viscous_forces: false/|0.5"
  "no_wall_correction|flow.wall_radius_correction|false|s/^  viscosity:.*/&\\n  wall_radius_correction: false/|0.5"
  "amg_1e-6|linear_solver.kind|amg_cg 1e-6|s/^coupling:/linear_solver:\\n  kind: amg_cg\\n  relative_tolerance: 1e-6\\n\\ncoupling:/|0.5"
  "amg_1e-10|linear_solver.kind|amg_cg 1e-10|s/^coupling:/linear_solver:\\n  kind: amg_cg\\n  relative_tolerance: 1e-10\\n\\ncoupling:/|0.5"
  "viscosity_0.05|flow.viscosity|0.05|s/^  viscosity:.*/  viscosity: 0.05 Pa*s/|0.5"
  "viscosity_5|flow.viscosity|5|s/^  viscosity:.*/  viscosity: 5 Pa*s/|0.5"
)
for c in "${cases[@]}"; do
  IFS='|' read -r name setting value expr safety <<<"$c"
  if [ -n "${CASES:-}" ] && ! grep -qw "$name" <<<"$CASES"; then continue; fi
  yaml=$work/$name.yaml
  sed -e "${expr:-s/^//}" -e "s|^\(  directory:\).*|\1 $work/out_$name|" \
      -e "s/^flow:/dem:\n  threads: ${THREADS:-1}\n  time_step_safety: $safety\n\nflow:/" "${CONFIG:-$root/config/oedometer.yaml}" > "$yaml"
  echo "== $name" >&2
  log=$work/$name.log
  if ! "$bin" -q run "$yaml" > "$log" 2>&1; then
    echo "$name failed:" >&2; tail -5 "$log" >&2
    echo "$name,$setting,$value,,,,,,,,,," >> "$csv"
    continue
  fi
  /usr/bin/python3 - "$log" "$name" "$setting" "$value" >> "$csv" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
run = re.search(r'coupled run\s+(\d+) coupled steps in ([\d.]+) s .*?(\d+) remeshes\), dt ([\d.e+-]+) s.*?(\d+) solves', text)
err = re.search(r'settlement ([\d.]+) %, pore pressure ([\d.]+) %', text)
mb = re.search(r'worst mass balance\s+([\d.e+-]+)', text)
k = re.search(r'permeability \(z\)\s+K = ([\d.e+-]+) m\^2', text)
m = re.search(r'oedometric modulus\s+M = ([\d.e+-]+) Pa', text)
if not (run and err and mb and k and m):
    sys.exit('cannot parse the report of ' + sys.argv[1] + ':\n' + text)
steps, seconds, remeshes, dt, solves = run.groups()
print(','.join([sys.argv[2], sys.argv[3], sys.argv[4], seconds, steps, dt, remeshes, solves,
                str(float(err.group(1)) / 100), str(float(err.group(2)) / 100), mb.group(1), k.group(1),
                m.group(1)]))
PY
  tail -1 "$csv" >&2
done
