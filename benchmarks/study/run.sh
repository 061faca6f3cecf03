#!/usr/bin/env bash
# The validation study of docs/validation.md: the paper's figures, speed against accuracy, and
# where methods fail. One command reruns it; --quick runs every step on small inputs (the test
# suite runs that, tests/study/CMakeLists.txt) and writes the same CSV columns.
#
#   benchmarks/study/run.sh [--quick] [STEP...]
#
# Steps (default: all, in this order):
#   fig4      packings for M = 0, 0.1, ..., 1 at N = $FIG4_N, full friction schedule (target 0.20,
#             unreachable: the frictionless limit) -> fig4.csv (porosity at growth end, at 10 deg,
#             frictionless), then PFV permeability of each (3 axes) -> fig5.csv
#   fig9      M = 0.5 packings at porosity $FIG9_TARGET for each "N:seeds" of $FIG9_RUNS, PFV
#             permeability of each (3 axes) -> fig9.csv
#   fig9p     the same in periodic cells (cloud.periodic: [0, 1, 2]; perm gives the full tensor)
#             for each "N:seeds" of $FIG9P_RUNS -> fig9_periodic.csv
#   pack      the lubrication schedule (friction factor per step) against packing time and
#             accuracy -> pack_schedule.csv
#   perm      speed against accuracy of `perm`: CHOLMOD and AMG-CG at several tolerances on the
#             packings of fig9 and $PERM_EXTRA -> perm_accuracy.csv
#   lattices  simple, body-centred and face-centred cubic arrays against Zick & Homsy (1982)
#             -> lattices.csv
#   dem_dt    DEM time step swept to divergence -> dem_dt.csv
#   coupled   Terzaghi consolidation: error and time against the time step, solve interval,
#             remesh tolerance, compressibility, viscous forces, solver and viscosity
#             -> terzaghi.csv; the coupled step against viscosity -> viscosity.csv
#   hidden    strongly bimodal packings (size ratio 5 to 20): hidden spheres, K, what the user
#             sees -> hidden.csv
#   plots     scripts/plot_study.py -> PNG charts in $DOCS
#
# Environment: P2F (default build/apps/pore2field/pore2field), THREADS (dem.threads, default 1:
# the study is a set of independent runs), OUT (results, default benchmarks/results/study, or
# $WORK/results with --quick), WORK (run folder, default build/study_runs), DOCS (charts, default
# docs, or $OUT with --quick), FIG4_N, FIG4_MS, FIG9_RUNS, FIG9P_RUNS, FIG9_TARGET, PERM_EXTRA (text or HDF5
# packings), SEED0 (first seed, 1).
set -euo pipefail
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$ROOT"
PY=/usr/bin/python3
QUICK=0
if [ "${1:-}" = --quick ]; then QUICK=1; shift; fi
P2F=$(realpath "${P2F:-build/apps/pore2field/pore2field}")
THREADS=${THREADS:-1}
SEED0=${SEED0:-1}
if [ $QUICK = 1 ]; then
  WORK=${WORK:-build/study_quick}
  OUT=${OUT:-$WORK/results}
  DOCS=${DOCS:-$OUT}
  FIG4_N=${FIG4_N:-300}
  FIG4_MS=${FIG4_MS:-"0 0.5 1"}
  FIG9_RUNS=${FIG9_RUNS:-"300:2 600:1"}
  FIG9_TARGET=${FIG9_TARGET:-0.36}
  FIG9P_RUNS=${FIG9P_RUNS:-"2000:1"}
  HIDDEN_FINES=${HIDDEN_FINES:-1500}
else
  WORK=${WORK:-build/study_runs}
  OUT=${OUT:-benchmarks/results/study}
  DOCS=${DOCS:-docs}
  FIG4_N=${FIG4_N:-5000}
  FIG4_MS=${FIG4_MS:-"0 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1"}
  FIG9_RUNS=${FIG9_RUNS:-"5000:20 10000:20 20000:20 50000:20 100000:1 200000:1"}  # the paper's: ~7 h of one core
  FIG9_TARGET=${FIG9_TARGET:-0.315}
  # Periodic cells (not in the default steps: `run.sh fig9p`). Below ~2 000 spheres of this
  # mixture the cell is less than twice a coarse diameter and a coarse sphere would touch its
  # own image: the DEM refuses it.
  FIG9P_RUNS=${FIG9P_RUNS:-"2000:5 5000:5 10000:3 20000:2"}
fi
PERM_EXTRA=${PERM_EXTRA:-}
STEPS=${*:-fig4 fig9 pack perm lattices dem_dt coupled hidden plots}
[ -x "$P2F" ] || { echo "study: no pore2field at $P2F (build it first: ninja -C build pore2field)" >&2; exit 1; }
mkdir -p "$WORK" "$OUT" "$DOCS"
WORK=$(realpath "$WORK"); OUT=$(realpath "$OUT")
STUDY=benchmarks/study
now() { date +%s.%N; }
elapsed() { awk -v a="$(now)" -v b="$1" 'BEGIN { printf "%.3f\n", a - b }'; }

# pack NAME N M TARGET SEED [SED]: $WORK/NAME.h5 from benchmarks/pack/case.yaml.in (SED edits
# it); the wall time goes to NAME.seconds, the outcome to NAME.status
pack() {
  local name=$1 n=$2 m=$3 target=$4 seed=$5 edit=${6:-} t0 rc=0
  if [ -f "$WORK/$name.h5" ] && [ -f "$WORK/$name.seconds" ]; then return 0; fi
  sed -e "s|@N@|$n|; s|@M@|$m|; s|@TARGET@|$target|; s|@THREADS@|$THREADS|; s|@SEED@|$seed|; s|@SAFETY@|0.5|" \
      -e "s|@OUTDIR@|$WORK|; s|@NAME@|$name|" -e "${edit:-s/^//}" benchmarks/pack/case.yaml.in > "$WORK/$name.yaml"
  t0=$(now)
  "$P2F" -q pack "$WORK/$name.yaml" -o "$WORK/$name.h5" > "$WORK/$name.out" 2>&1 || rc=$?
  local retried=""
  if [ $rc -ne 0 ] && grep -q "growth stage: dem: overlap" "$WORK/$name.out"; then
    # The early growth (2 sigma / E per update, every 5 steps) can crush a fine sphere between
    # coarse ones. The packer now goes back and halves the rate itself ("growth back-offs" in
    # its report, status "+growth_backoffs_K"); packings made before it did were rerun at half
    # the rate here (status "+growth_interval_10"; docs/validation.md).
    mv "$WORK/$name.out" "$WORK/$name.first.out"
    sed -i 's/growth_interval: 5/growth_interval: 10/' "$WORK/$name.yaml"
    rc=0
    "$P2F" -q pack "$WORK/$name.yaml" -o "$WORK/$name.h5" > "$WORK/$name.out" 2>&1 || rc=$?
    retried="+growth_interval_10"
  fi
  elapsed "$t0" > "$WORK/$name.seconds"
  local status=ok
  if [ $rc -ne 0 ]; then
    if grep -q unreachable "$WORK/$name.out"; then status=unreachable; else status=failed; fi
  fi
  local backoffs
  backoffs=$(sed -n 's/^ *growth back-offs *\([0-9]*\).*/\1/p' "$WORK/$name.out")
  [ -n "$backoffs" ] && retried="$retried+growth_backoffs_$backoffs"
  echo "$status$retried" > "$WORK/$name.status"
  echo "study: pack $name (N=$n M=$m target=$target seed=$seed): $status in $(cat "$WORK/$name.seconds") s" >&2
}

# perm NAME [ARGS...]: $WORK/NAME.perm.json (3 axes unless ARGS say otherwise)
perm() {
  local name=$1; shift
  [ -f "$WORK/$name.h5" ] || return 0
  "$P2F" -q perm "$WORK/$name.h5" --axis all --json "$@" > "$WORK/$name.perm.json.tmp"
  mv "$WORK/$name.perm.json.tmp" "$WORK/$name.perm.json"
}

step_fig4() {
  local m name
  for m in $FIG4_MS; do
    name="fig4_${FIG4_N}_$m"
    pack "$name" "$FIG4_N" "$m" 0.20 "$SEED0"
    [ -f "$WORK/$name.perm.json" ] || perm "$name"
  done
  $PY $STUDY/collect.py fig4 "$WORK" "$OUT" "$FIG4_N" "$FIG4_MS"
}

step_fig9p() {
  local run n count s name
  for run in $FIG9P_RUNS; do
    n=${run%%:*}; count=${run##*:}
    for s in $(seq "$SEED0" $((SEED0 + count - 1))); do
      name="fig9p_${n}_s$s"
      pack "$name" "$n" 0.5 "$FIG9_TARGET" "$s" 's/^  seed: .*/&\n  periodic: [0, 1, 2]/'
      [ -f "$WORK/$name.perm.json" ] || perm "$name"
    done
  done
  $PY $STUDY/collect.py fig9p "$WORK" "$OUT" "$FIG9P_RUNS" "$FIG9_TARGET" "$SEED0"
}

step_fig9() {
  local run n count s name
  for run in $FIG9_RUNS; do
    n=${run%%:*}; count=${run##*:}
    for s in $(seq "$SEED0" $((SEED0 + count - 1))); do
      name="fig9_${n}_s$s"
      pack "$name" "$n" 0.5 "$FIG9_TARGET" "$s"
      [ -f "$WORK/$name.perm.json" ] || perm "$name"
    done
  done
  $PY $STUDY/collect.py fig9 "$WORK" "$OUT" "$FIG9_RUNS" "$FIG9_TARGET" "$SEED0"
}

# Ordered arrays: simple cubic at Zick & Homsy's (1982, Table 2) solid fractions, on 3 to 8 unit
# cells per edge (wall convergence); body- and face-centred cubic up to just below touching.
step_lattices() {
  local spec kind c cells name cells_list
  cells_list=${LATTICE_CELLS:-"3 4 6 8"}
  [ $QUICK = 1 ] && cells_list=${LATTICE_CELLS:-"3 4"}
  for cells in $cells_list; do
    for spec in sc:0.027 sc:0.064 sc:0.125 sc:0.216 sc:0.343 sc:0.45 sc:0.5236 \
                bcc:0.3 bcc:0.5 bcc:0.68 fcc:0.3 fcc:0.5 fcc:0.74; do
      kind=${spec%%:*}; c=${spec##*:}
      name="lattice_${kind}_${c}_$cells"
      $PY $STUDY/lattice.py "$kind" "$c" "$cells" "$WORK/$name.txt" > "$WORK/$name.radius"
      "$P2F" -q perm "$WORK/$name.txt" --axis all --json > "$WORK/$name.perm.json" 2> "$WORK/$name.perm.err"
    done
  done
  $PY $STUDY/collect.py lattices "$WORK" "$OUT" "$cells_list"
}

# DEM time step swept past divergence: the first fig9 packing (M = 0.5) settled under a 2 x
# stress step on its top wall with dem.time_step fixed at f x the critical estimate (measured
# by an automatic run: dt = time_step_safety 0.5 x critical).
first_fig9() { local run=${FIG9_RUNS%% *}; echo "$WORK/fig9_${run%%:*}_s$SEED0.h5"; }
settle_case() {  # settle_case NAME PACKING TIME_STEP
  cat > "$WORK/$1.yaml" <<YAML
material: {density: 2500, young_modulus: 1e7 Pa, stiffness_ratio: 0.5, friction_angle: 30 deg}
dem: {threads: $THREADS, time_step: $3, damping: 0.2}
stages:
  load: {kind: load, packing: $2}
  settle:
    kind: settle
    walls: {z_max: {mode: stress, target_stress: 20 kPa}}
    max_steps: ${DEM_DT_MAX_STEPS:-40000}
output: {directory: $WORK/$1_out, name: $1, write_text: false}
YAML
  local t0 rc=0
  t0=$(now)
  "$P2F" run "$WORK/$1.yaml" > "$WORK/$1.log" 2>&1 || rc=$?
  elapsed "$t0" > "$WORK/$1.seconds"
}
step_dem_dt() {
  local packing f dt0 ratios
  packing=${DEM_PACKING:-$(first_fig9)}
  [ -f "$packing" ] || { echo "study: dem_dt needs $packing (run fig9 first or set DEM_PACKING)" >&2; return 1; }
  settle_case dem_dt_auto "$packing" 0
  dt0=$($PY $STUDY/collect.py settle_dt "$WORK" dem_dt_auto)
  ratios=${DEM_DT_RATIOS:-"0.1 0.25 0.5 0.75 1 1.25 1.5 1.75 2 2.5 3 4"}
  for f in $ratios; do
    settle_case "dem_dt_$f" "$packing" "$(awk -v f="$f" -v d="$dt0" 'BEGIN { printf "%.6g", f * d / 0.5 }')"
  done
  $PY $STUDY/collect.py dem_dt "$WORK" "$OUT" "$ratios" "$dt0"
}

# perm's solvers against each other: CHOLMOD (direct: the reference) and AMG-CG stopped at
# relative residuals $PERM_TOLS, along z, on the first seed of every fig9 size and $PERM_EXTRA.
step_perm() {
  local run n files f base tol t0
  files=""
  for run in $FIG9_RUNS; do
    n=${run%%:*}; f="$WORK/fig9_${n}_s$SEED0.h5"
    [ -f "$f" ] && files="$files $f"
  done
  files="$files $PERM_EXTRA"
  for f in $files; do
    base=$(basename "${f%.*}")
    for tol in cholmod ${PERM_TOLS:-1e-4 1e-6 1e-8 1e-10 1e-13}; do
      [ -f "$WORK/perm_${base}_$tol.json" ] && continue
      t0=$(now)
      if [ "$tol" = cholmod ]; then
        "$P2F" -q perm "$f" --json --solver cholmod > "$WORK/perm_${base}_$tol.tmp" 2> "$WORK/perm_${base}_$tol.err" || true
      else
        "$P2F" -q perm "$f" --json --solver amg --tolerance "$tol" > "$WORK/perm_${base}_$tol.tmp" 2> "$WORK/perm_${base}_$tol.err" || true
      fi
      elapsed "$t0" > "$WORK/perm_${base}_$tol.seconds"
      mv "$WORK/perm_${base}_$tol.tmp" "$WORK/perm_${base}_$tol.json"
    done
  done
  $PY $STUDY/collect.py perm "$WORK" "$OUT"
}

# Coupled: (1) the Terzaghi case of config/oedometer.yaml, one setting changed per run
# (benchmarks/coupled/terzaghi_sweep.sh: time step, solve interval, remesh, compressibility,
# viscous forces, wall correction, solver, viscosity) -> terzaghi.csv; (2) the first fig9
# packing under a 1 kPa pressure drop along z at viscosities $VISCOSITIES for $FLOW_STEPS dry
# steps of simulated time (the step the coupling takes, the drag rate, the cost), and one run
# with dem.time_step fixed at the dry automatic step at the largest viscosity (refused when
# above the coupled stable step), one at time_step_safety 1 -> viscosity.csv
flow_case() {  # flow_case NAME PACKING VISCOSITY DURATION TIME_STEP [TIME_STEP_SAFETY]
  cat > "$WORK/$1.yaml" <<YAML
material: {density: 2500, young_modulus: 1e7 Pa, stiffness_ratio: 0.5, friction_angle: 30 deg}
dem: {threads: $THREADS, time_step: $5, time_step_safety: ${6:-0.5}, damping: 0.2}
flow: {viscosity: $3 Pa*s}
stages:
  load: {kind: load, packing: $2}
  flow:
    kind: flow
    walls: {z_max: {mode: stress, target_stress: 10 kPa}}
    pressure: {z_min: 1 kPa, z_max: 0 Pa}
    duration: $4
    record_interval: 1000
output: {directory: $WORK/$1_out, name: $1, write_text: false}
YAML
  local t0
  t0=$(now)
  "$P2F" run "$WORK/$1.yaml" > "$WORK/$1.log" 2>&1 || true
  elapsed "$t0" > "$WORK/$1.seconds"
}
step_coupled() {
  local cases packing dt0 duration mu last
  if [ $QUICK = 1 ]; then
    sed -e 's/^  n: 1000/  n: 200/' -e 's/^    duration: 50 ms/    duration: 4 ms/' -e 's/^  target_porosity: 0.42/  target_porosity: 0.46/' config/oedometer.yaml > "$WORK/oedometer_quick.yaml"
    cases=${TERZAGHI_CASES:-"default bulk_10MPa no_viscous_forces amg_1e-6"}
    rm -f "$OUT/terzaghi.csv"
    P2F="$P2F" CONFIG="$WORK/oedometer_quick.yaml" CASES="$cases" OUT="$OUT" THREADS=$THREADS bash benchmarks/coupled/terzaghi_sweep.sh
    mv "$OUT/terzaghi_sweep.csv" "$OUT/terzaghi.csv"
  elif [ "${TERZAGHI_CASES:-all}" != none ]; then
    [ "${TERZAGHI_CASES:-all}" = all ] || export CASES=$TERZAGHI_CASES
    P2F="$P2F" OUT="$WORK" THREADS=$THREADS bash benchmarks/coupled/terzaghi_sweep.sh
    cp "$WORK/terzaghi_sweep.csv" "$OUT/terzaghi.csv"
  fi
  packing=${DEM_PACKING:-$(first_fig9)}
  [ -f "$WORK/dem_dt_auto.log" ] || settle_case dem_dt_auto "$packing" 0
  dt0=$($PY $STUDY/collect.py settle_dt "$WORK" dem_dt_auto)
  duration=$(awk -v d="$dt0" -v n="${FLOW_STEPS:-200}" 'BEGIN { printf "%.6g", d * n }')
  [ $QUICK = 1 ] && VISCOSITIES=${VISCOSITIES:-"1e-3 1e-2 1"}
  VISCOSITIES=${VISCOSITIES:-"1e-3 1e-2 0.1 1 10"}
  for mu in $VISCOSITIES; do
    flow_case "viscosity_$mu" "$packing" "$mu" "$duration" 0
    last=$mu
  done
  flow_case "viscosity_fixed_$last" "$packing" "$last" "$duration" "$dt0"
  # At the largest viscosity, the automatic step at the full coupled stable step (safety 1):
  # stable if the drag-rate estimate is not optimistic.
  flow_case "viscosity_safety1_$last" "$packing" "$last" "$duration" 0 1
  $PY $STUDY/collect.py viscosity "$WORK" "$OUT" "$VISCOSITIES" "$dt0"
}

# Strongly bimodal: $HIDDEN_FINES fines in the coarse-only fig4 packing (M = 0): loose in the
# pores at diameter ratios 5, 10, 20; deeply overlapping and buried at ratio 10 (bimodal.py).
step_hidden() {
  local coarse spec ratio mode name
  coarse="$WORK/fig4_${FIG4_N}_0.h5"
  [ -f "$coarse" ] || { echo "study: hidden needs $coarse (run fig4 first)" >&2; return 1; }
  for spec in 5:free 10:free 20:free 10:embedded 10:buried; do
    ratio=${spec%%:*}; mode=${spec##*:}
    name="hidden_${ratio}_$mode"
    $PY $STUDY/bimodal.py "$coarse" "$ratio" "${HIDDEN_FINES:-20000}" "$mode" "$WORK/$name.txt" > "$WORK/$name.info"
    "$P2F" -q perm "$WORK/$name.txt" --json > "$WORK/$name.perm.json" 2> "$WORK/$name.perm.err" || true
  done
  $PY $STUDY/collect.py hidden "$WORK" "$OUT" "fig4_${FIG4_N}_0"
}

# Packing: the lubrication schedule against time and accuracy, N = $PACK_N (first fig9 size), M = 0.5,
# target $FIG9_TARGET: tan(phi) x $PACK_FACTORS every 300 steps -> pack_schedule.csv
step_pack() {
  local run n f name
  run=${FIG9_RUNS%% *}; n=${PACK_N:-${run%%:*}}
  [ $QUICK = 1 ] && n=${PACK_N:-600}
  for f in ${PACK_FACTORS:-0.8 0.9 0.95 0.98}; do
    name="pack_${n}_f$f"
    pack "$name" "$n" 0.5 "$FIG9_TARGET" "$SEED0" "s/friction_factor: 0.95/friction_factor: $f/"
  done
  $PY $STUDY/collect.py pack "$WORK" "$OUT" "$n" "${PACK_FACTORS:-0.8 0.9 0.95 0.98}" "$FIG9_TARGET"
}

step_plots() {
  $PY scripts/plot_study.py "$OUT" "$DOCS"
  local h="$WORK/fig4_${FIG4_N}_0.7.h5"
  [ -f "$h" ] || h="$WORK/fig4_${FIG4_N}_$(echo "$FIG4_MS" | awk '{ print $NF }').h5"
  [ -f "$h" ] && $PY scripts/plot_pack_history.py "$h" "$DOCS/validation_fig7.png" && echo "$DOCS/validation_fig7.png"
  if [ $QUICK = 1 ]; then $PY $STUDY/check.py "$OUT" "$DOCS"; fi
}

for step in $STEPS; do
  case $step in
    fig4|fig9|fig9p|pack|perm|lattices|dem_dt|coupled|hidden|plots) "step_$step" ;;
    *) echo "study: unknown step '$step'" >&2; exit 2 ;;
  esac
done
