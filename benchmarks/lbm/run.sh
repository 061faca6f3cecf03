#!/usr/bin/env bash
# PFV against the lattice-Boltzmann ground truth on the same packings (docs/validation.md,
# section "PFV against ground truth"): packs each case, measures K along z with PFV and with
# the LBM at each resolution, appends one CSV row per solve to benchmarks/results/lbm_truth.csv.
# Finished rows are reused (delete the CSV to redo). Times are whole-process wall times.
#   benchmarks/lbm/run.sh [--np P] [--cases "m0.3_n1000 ..."] [--resolutions "4 5 7 10"]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${P2F_BIN:-$root/build/apps/pore2field/pore2field}
np=2
cases="mono_n400 m0.3_n400 m0.6_n400 m0.3_n1000"
resolutions="4 5 7"
while [ $# -gt 0 ]; do
  case $1 in
    --np) np=$2; shift 2 ;;
    --cases) cases=$2; shift 2 ;;
    --resolutions) resolutions=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
export OMP_WAIT_POLICY=passive OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$root/benchmarks/results/lbm_truth
mkdir -p "$work"
csv=$root/benchmarks/results/lbm_truth.csv
[ -s "$csv" ] || echo "case,n_spheres,fine_mass_ratio,porosity,model,resolution,lattice_nodes,lattice_porosity,K,K_star,kozeny_carman_K,van_der_hoef_K,iterations,converged,mass_balance,solve_s,process_s,ranks" > "$csv"

pack_case() {  # <case>: writes $work/<case>_packing.h5
  local c=$1 m n kind
  n=${c##*_n}
  if [ "${c%%_*}" = mono ]; then kind=monodisperse; m=0; else kind=bidisperse; m=${c%%_*}; m=${m#m}; fi
  [ -s "$work/${c}_packing.h5" ] && return
  if [ $kind = monodisperse ]; then
    psd="  kind: monodisperse
  diameter: 1 mm"
  else
    psd="  kind: bidisperse
  fine_mass_ratio: $m
  fine_diameter_min: 0.50 mm
  fine_diameter_max: 0.63 mm
  coarse_diameter_min: 2.80 mm
  coarse_diameter_max: 3.15 mm"
  fi
  cat > "$work/$c.yaml" <<YAML
psd:
$psd
cloud:
  n: $n
  porosity: 0.7
  aspect: [1, 1, 1]
  seed: 1
material:
  density: 2500 kg/m^3
  young_modulus: 10 MPa
  stiffness_ratio: 0.5
  friction_angle: 30 deg
pack:
  target_porosity: 0.37
  target_stress: 10 kPa
output:
  directory: $work
  name: $c
YAML
  "$bin" -q pack "$work/$c.yaml" > "$work/$c.pack.log" 2>&1 || echo "pack $c: target not reached, using the result" >&2
}

row() {  # <case> <model> <resolution> <json> <process_s>
  /usr/bin/python3 - "$@" >> "$csv" <<'PY'
import json, sys
c, model, res, path, proc = sys.argv[1:6]
d = json.load(open(path)); a = d['axes'][0]; e = d['estimates']
m = c.split('_')[0]; m = 0.0 if m == 'mono' else float(m[1:])
lat = d.get('lattice', {})
nodes = lat.get('nodes', [0, 0, 0])
solve = a['seconds'] if 'seconds' in a else sum(v for k, v in d['times'].items() if k != 'read')
print(f"{c},{d['n_spheres']},{m},{d['porosity']:.6f},{model},{res},{nodes[0]*nodes[1]*nodes[2]},{lat.get('porosity', 0):.6f},"
      f"{a['K']:.8e},{a['K_star']:.6g},{e['Kozeny-Carman']['K']:.6e},{e['van der Hoef']['K']:.6e},{a.get('iterations', 0)},"
      f"{int(a.get('converged', True))},{a['mass_balance']:.3e},{solve:.3f},{proc},{a.get('ranks', 1)}")
PY
}

for c in $cases; do
  pack_case "$c"
  p="$work/${c}_packing.h5"
  if ! grep -q "^$c,.*,pfv,0," "$csv"; then
    t0=$(date +%s.%N); "$bin" perm "$p" --json > "$work/$c.pfv.json"; t1=$(date +%s.%N)
    row "$c" pfv 0 "$work/$c.pfv.json" "$(echo "$t1 - $t0" | bc)"
  fi
  # Monodisperse: the smallest sphere is every sphere, so finer lattices are affordable.
  rs=$resolutions; [ "${c%%_*}" = mono ] && rs=${MONO_RESOLUTIONS:-"6 9 12"}
  for R in $rs; do
    grep -q "^$c,.*,lbm,$R," "$csv" && continue
    t0=$(date +%s.%N)
    mpirun --oversubscribe -np "$np" "$bin" -q perm "$p" --model lbm --resolution "$R" --json > "$work/$c.lbm$R.json"
    t1=$(date +%s.%N)
    row "$c" lbm "$R" "$work/$c.lbm$R.json" "$(echo "$t1 - $t0" | bc)"
    echo "$c R=$R done ($(echo "$t1 - $t0" | bc) s)"
  done
done
