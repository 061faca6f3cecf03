#!/usr/bin/env bash
# Packing benchmark (docs/pack_benchmark.md): times `pore2field pack` (growth + lubrication) and
# the reference implementation (Yade, benchmarks/reference/yade_pack.py) on the paper's bi-disperse
# glass beads, and reproduces the paper's Fig. 4 (porosity against the fine mass ratio M).
#
#   benchmarks/pack/run.sh [STEP...]        STEP: densest time fig4 yade dt1 (default: densest time
#                                           yade fig4, in that order)
#
#   densest  N = $FIG4_N, M = 0.5, target 0.20 (unreachable): the densest porosity the packer
#            reaches; TARGET = densest + 0.01 (rounded to 3 decimals) unless $TARGET is set
#   time     N in $NS, M = 0.5, to TARGET          -> benchmarks/results/pack.csv
#   fig4     N = $FIG4_N, M = 0, 0.1, ..., 1, target 0.20 (full friction schedule)
#                                                  -> benchmarks/results/pack_fig4.csv
#   yade     Yade on N in $YADE_NS, M = 0.5, TARGET, beside the pore2field rows of `time`
#                                                  -> benchmarks/results/pack_yade.csv
#   dt1      supplementary: N in $DT1_NS, M = 0.5, TARGET, dem.time_step_safety 1.0 (case
#            time_safety1 in pack.csv)
#
# Environment: P2F (pore2field binary, default build-pack/apps/pore2field/pore2field), YADE
# (default yade), THREADS (2: pore2field dem.threads and yade -j), NS ("5000 20000 50000"),
# YADE_NS ("5000"), DT1_NS ("5000"), FIG4_N (5000), FIG4_MS ("0 0.1 ... 1"), TARGET, WORK (run folder,
# default build-pack/pack_runs), GROWTH_INTERVAL (5: pack.growth_interval; 1 = growth every step
# as Yade's TriaxialStressController, needed at N = 20 000, see docs/pack_benchmark.md), FIG4_THREADS
# (default $THREADS), WAIT_QUIET (1: before each timed run wait, up to 40 min, until
# no other DEM benchmark runs on the machine), SEED (1).
# Build first:
#   cmake -S . -B build-pack -G Ninja -DCMAKE_BUILD_TYPE=Release -DP2F_BUILD_BENCHMARKS=ON -DP2F_BUILD_TESTS=OFF
#   ninja -C build-pack pore2field bench_pack
set -euo pipefail
# OpenMP threads sleep instead of spinning while they wait: on a shared or oversubscribed
# machine spinning threads steal the cores the working ones need (measured 2.7x slower on 2
# threads under load); on a quiet one sleeping costs a few microseconds per parallel region.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$ROOT"
P2F=${P2F:-build-pack/apps/pore2field/pore2field}
YADE=${YADE:-yade}
PY=/usr/bin/python3
THREADS=${THREADS:-2}
NS=${NS:-"5000 20000 50000"}
YADE_NS=${YADE_NS:-"5000"}
DT1_NS=${DT1_NS:-"5000"}
FIG4_N=${FIG4_N:-5000}
FIG4_MS=${FIG4_MS:-"0 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1"}
WORK=${WORK:-build-pack/pack_runs}
WAIT_QUIET=${WAIT_QUIET:-1}
SEED=${SEED:-1}
GROWTH_INTERVAL=${GROWTH_INTERVAL:-5}
RES=${RES:-benchmarks/results}
TEMPLATE=benchmarks/pack/case.yaml.in
mkdir -p "$WORK" "$RES"
[ -x "$P2F" ] || { echo "run.sh: no pore2field at $P2F (build it first)" >&2; exit 1; }

# Wait until no other DEM benchmark runs (the machine has 2 cores; timings would be halved).
wait_quiet() {
  [ "$WAIT_QUIET" = 1 ] || return 0
  local t=0
  while pgrep -f 'bench_dem|liggghts|lmp|yade_dem' > /dev/null; do
    if [ $t -eq 0 ]; then echo "run.sh: waiting for other DEM benchmarks to finish ..." >&2; fi
    sleep 30; t=$((t + 30))
    if [ $t -ge 2400 ]; then echo "run.sh: still busy after 40 min; timing anyway" >&2; break; fi
  done
  return 0
}

now() { date +%s.%N; }

# While a timed run goes on, note whether another DEM benchmark ran beside it: such a run's status
# gets "+contended" (its time is not a clean measurement; rerun it).
monitor_start() {
  rm -f "$WORK/.contended"
  ( while true; do
      pgrep -f 'bench_dem|liggghts|lmp|yade_dem' > /dev/null && touch "$WORK/.contended"
      sleep 10
    done ) &
  MONITOR=$!
}
monitor_stop() {
  kill "$MONITOR" 2> /dev/null || true
  wait "$MONITOR" 2> /dev/null || true
  if [ -f "$WORK/.contended" ]; then STATUS="$STATUS+contended"; rm -f "$WORK/.contended"; fi
}

# run_p2f NAME N M TARGET [SAFETY]: packs, leaves $WORK/NAME.{yaml,h5,txt,out}; sets SECONDS_P2F, STATUS
run_p2f() {
  local name=$1 n=$2 m=$3 target=$4 safety=${5:-0.5}
  sed -e "s|@N@|$n|; s|@M@|$m|; s|@TARGET@|$target|; s|@THREADS@|$THREADS|; s|@SEED@|$SEED|; s|@SAFETY@|$safety|" \
      -e "s|@OUTDIR@|$WORK|; s|@NAME@|$name|; s|growth_interval: 5|growth_interval: $GROWTH_INTERVAL|" \
      "$TEMPLATE" > "$WORK/$name.yaml"
  wait_quiet
  local t0 rc=0
  monitor_start
  t0=$(now)
  "$P2F" -q pack "$WORK/$name.yaml" -o "$WORK/$name.h5" > "$WORK/$name.out" 2>&1 || rc=$?
  SECONDS_P2F=$(echo "$(now) - $t0" | bc -l)
  if [ $rc -eq 0 ]; then STATUS=ok
  elif grep -q unreachable "$WORK/$name.out"; then STATUS=unreachable
  else STATUS=failed; fi
  monitor_stop
  echo "pore2field $name: N=$n M=$m target=$target -> $STATUS in $(printf %.1f "$SECONDS_P2F") s:" \
       "$(stats "$WORK/$name.h5")" >&2
}

stats() { [ -f "$1" ] && $PY benchmarks/pack/pack_stats.py "$1" || echo "porosity=nan steps=0"; }
field() { sed -n "s/.*\b$2=\([^ ]*\).*/\1/p" <<< "$1"; }

densest_target() {
  if [ -n "${TARGET:-}" ]; then echo "$TARGET"; return; fi
  local f="$WORK/densest_${FIG4_N}_0.5.h5"
  [ -f "$f" ] || { echo "run.sh: run the 'densest' step first (or set TARGET)" >&2; exit 1; }
  $PY -c "import sys; sys.path.insert(0, 'benchmarks/pack'); import pack_stats as s; \
print(f'{round(s.stats(\"$f\")[\"porosity\"] + 0.01, 3):.3f}')"
}

PACK_CSV=$RES/pack.csv
header_pack() { [ -f "$PACK_CSV" ] || echo "case,N,M,target,porosity,steps,seconds,particle_steps_per_s,status" > "$PACK_CSV"; }
# row_pack CASE N M TARGET NAME: appends (replacing an older row of the same case, N, M, target)
row_pack() {
  local s p st
  s=$(stats "$WORK/$5.h5"); p=$(field "$s" porosity); st=$(field "$s" steps)
  header_pack
  grep -v "^$1,$2,$3,$4," "$PACK_CSV" > "$PACK_CSV.tmp" || true
  mv "$PACK_CSV.tmp" "$PACK_CSV"
  printf '%s,%s,%s,%s,%.4f,%s,%.2f,%.4g,%s\n' "$1" "$2" "$3" "$4" "$p" "$st" "$SECONDS_P2F" \
    "$(echo "$2 * $st / $SECONDS_P2F" | bc -l)" "$STATUS" >> "$PACK_CSV"
}

step_densest() {
  local name="densest_${FIG4_N}_0.5"
  run_p2f "$name" "$FIG4_N" 0.5 0.20
  row_pack densest "$FIG4_N" 0.5 0.20 "$name"
  echo "run.sh: densest porosity at N=$FIG4_N, M=0.5: $(field "$(stats "$WORK/$name.h5")" porosity);" \
       "timing target $(densest_target)" >&2
}

step_time() {
  local target n name
  target=$(densest_target)
  for n in $NS; do
    name="time_${n}_0.5"
    run_p2f "$name" "$n" 0.5 "$target"
    row_pack time "$n" 0.5 "$target" "$name"
  done
}

# Supplementary: pore2field with dem.time_step_safety = 1.0 (its time step is then close to
# Yade's GlobalStiffnessTimeStepper step; the default 0.5 is about 2.4 x smaller than Yade's).
step_dt1() {
  local target n name
  target=$(densest_target)
  for n in $DT1_NS; do
    name="time_safety1_${n}_0.5"
    run_p2f "$name" "$n" 0.5 "$target" 1.0
    row_pack time_safety1 "$n" 0.5 "$target" "$name"
  done
}

step_fig4() {
  local csv=$RES/pack_fig4.csv m name s
  echo "N,M,target,porosity_growth_end,porosity_phi10,porosity,friction_stop,n_coarse,box_over_dc,steps,seconds,status" > "$csv"
  for m in $FIG4_MS; do
    name="fig4_${FIG4_N}_$m"
    if [ "$m" = 0.5 ] && [ -f "$WORK/densest_${FIG4_N}_0.5.h5" ] && grep -q "^densest,$FIG4_N,0.5,0.20," "$PACK_CSV"; then
      # the `densest` step is this very run
      name="densest_${FIG4_N}_0.5"
      SECONDS_P2F=$(grep "^densest,$FIG4_N,0.5,0.20," "$PACK_CSV" | cut -d, -f7)
      STATUS=$(grep "^densest,$FIG4_N,0.5,0.20," "$PACK_CSV" | cut -d, -f9)
    else
      THREADS=${FIG4_THREADS:-$THREADS} run_p2f "$name" "$FIG4_N" "$m" 0.20
    fi
    s=$(stats "$WORK/$name.h5")
    printf '%s,%s,0.20,%.4f,%.4f,%.4f,%.4g,%s,%.3f,%s,%.2f,%s\n' "$FIG4_N" "$m" \
      "$(field "$s" growth_end)" "$(field "$s" phi10)" "$(field "$s" porosity)" "$(field "$s" friction_stop)" \
      "$(field "$s" n_coarse)" "$(field "$s" box_over_dc)" "$(field "$s" steps)" "$SECONDS_P2F" "$STATUS" >> "$csv"
  done
}

step_yade() {
  local csv=$RES/pack_yade.csv target n line t0 secs rc row
  target=$(densest_target)
  [ -f "$csv" ] || echo "code,N,M,target,porosity,steps,seconds,particle_steps_per_s,status,threads" > "$csv"
  for n in $YADE_NS; do
    wait_quiet
    monitor_start
    t0=$(now); rc=0
    "$YADE" -j"$THREADS" -n -x benchmarks/reference/yade_pack.py "$n" 0.5 "$target" p2f \
      "$WORK/yade_${n}_0.5_history.csv" "$SEED" > "$WORK/yade_${n}_0.5.out" 2>&1 || rc=$?
    secs=$(echo "$(now) - $t0" | bc -l)
    STATUS=""; monitor_stop; contended=$STATUS
    line=$(grep '^yade_pack [0-9]' "$WORK/yade_${n}_0.5.out" || true)
    grep -v "^yade,$n,0.5,$target," "$csv" > "$csv.tmp" || true; mv "$csv.tmp" "$csv"
    if [ -z "$line" ] || [ $rc -ne 0 ]; then
      echo "yade,$n,0.5,$target,nan,0,$secs,nan,failed$contended,$THREADS" >> "$csv"; continue
    fi
    read -r _ nn _ _ por steps _ <<< "$line"
    st=ok; grep -q 'target unreachable' "$WORK/yade_${n}_0.5.out" && st=unreachable
    st=$st$contended
    printf 'yade,%s,0.5,%s,%.4f,%s,%.2f,%.4g,%s,%s\n' "$nn" "$target" "$por" "$steps" "$secs" \
      "$(echo "$nn * $steps / $secs" | bc -l)" "$st" "$THREADS" >> "$csv"
    echo "yade N=$n: $line (process $(printf %.1f "$secs") s)" >&2
    # the pore2field row of the same case, from pack.csv
    row=$(grep "^time,$n,0.5,$target," "$PACK_CSV" || true)
    if [ -n "$row" ]; then
      grep -v "^pore2field,$n,0.5,$target," "$csv" > "$csv.tmp" || true; mv "$csv.tmp" "$csv"
      echo "pore2field,$(cut -d, -f2- <<< "$row"),$THREADS" >> "$csv"
    fi
  done
  sort -t, -k2,2n -k1,1r "$csv" -o "$csv.tmp" && { head -1 "$csv.tmp" | grep -q '^code' || true; }
  { echo "code,N,M,target,porosity,steps,seconds,particle_steps_per_s,status,threads"; grep -v '^code' "$csv.tmp"; } > "$csv"
  rm -f "$csv.tmp"
}

steps=("$@")
[ ${#steps[@]} -eq 0 ] && steps=(densest time yade fig4)
for s in "${steps[@]}"; do
  case $s in
    densest) step_densest ;;
    time) step_time ;;
    fig4) step_fig4 ;;
    yade) step_yade ;;
    dt1) step_dt1 ;;
    *) echo "run.sh: unknown step $s (densest, time, fig4, yade, dt1)" >&2; exit 2 ;;
  esac
done
