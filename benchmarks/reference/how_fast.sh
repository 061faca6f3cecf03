#!/usr/bin/env bash
# The README's "How fast" table, rerun by its rules: pore2field and the reference implementation
# (Debian's yade, not a dependency) on the same input, the same thread count on both sides,
# ROUNDS interleaved rounds (the order alternates each round), each run's whole-process time
# (/usr/bin/time) beside the time inside the engine, and the machine's load. Summary, table and
# plot: benchmarks/reference/how_fast_summary.py.
#
#   benchmarks/reference/how_fast.sh [ROW...]      ROW: perm pack terzaghi (default: all three)
#
# perm      `pore2field perm --axis z` against yade_perm.py (FlowEngine, one direction) on dense
#           packings of the paper's mixture (bench_perm bi N), 1 thread each (OMP, OpenBLAS 1,
#           yade -j1). Engine: pore2field's phases but reading; Yade's O.run(1) (triangulation,
#           matrix, factorisation, solve), not its Python start-up nor its scene building.
# pack      `pore2field pack` (benchmarks/pack/case.yaml.in: N = PACK_N, M = 0.5, target 0.308)
#           against yade_pack.py, the same growth and friction schedule, at dem.threads T and
#           yade -jT for T in PACK_THREADS. Engine: the packer's own time / Yade's loop.
# terzaghi  config/oedometer.yaml from one packing file (settle, dry step, 50 ms coupled)
#           against yade_oedometer.py at pore2field's coupled dt, coupling.threads T (DEM 1)
#           and yade -jT for T in TERZAGHI_THREADS. Engine: the coupled phase of each.
#
# Environment: ROUNDS (3), OUT (benchmarks/results), P2F (build/apps/pore2field/pore2field),
# BENCH (build/benchmarks/perm/bench_perm), PERM_NS ("5000 50000 200000": bench_perm's dense
# packings, made once into $OUT/packings/bi_N.txt), PERM_FILES (more `x y z r` packings with
# their `# box` line, e.g. the study's build/study_runs/fig9_20000_s1.txt), PACK_N (5000),
# PACK_THREADS ("1 2"), TERZAGHI_THREADS ("1 2"), WORK (/tmp/p2f_how_fast).
# Appends to $OUT/how_fast.csv: date,row,case,code,threads,round,process_s,engine_s,result,load
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
p2f=$(realpath "${P2F:-$root/build/apps/pore2field/pore2field}")
bench=$(realpath "${BENCH:-$root/build/benchmarks/perm/bench_perm}")
out=${OUT:-$root/benchmarks/results}
work=${WORK:-/tmp/p2f_how_fast}
rounds=${ROUNDS:-3}
rows=("$@")
[ ${#rows[@]} -gt 0 ] || rows=(perm pack terzaghi)
command -v yade > /dev/null || { echo "how_fast.sh: yade is not installed (apt-get install yade)" >&2; exit 1; }
mkdir -p "$work" "$out/packings"
csv=$out/how_fast.csv
[ -s "$csv" ] || echo "date,row,case,code,threads,round,process_s,engine_s,result,load" > "$csv"
day=$(date +%F)
load() { cut -d' ' -f1 /proc/loadavg; }
# timed <time file> <command...>: the whole process's wall seconds into the file
timed() { local f=$1; shift; /usr/bin/time -f "%e" -o "$f" "$@"; }
row() { echo "$day,$*,$(load)" | tee -a "$csv"; }

perm_p2f() {  # <packing file> <round>
  local txt=$1 name
  name=$(basename "$1" .txt)
  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 timed "$work/t" "$p2f" -q perm "$txt" --axis z --json > "$work/perm.json"
  /usr/bin/python3 - "$work/perm.json" "$(cat "$work/t")" "$name" "$2" > "$work/line" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
engine = sum(v for k, v in j['times'].items() if k != 'read')
print(f"perm,{sys.argv[3]},pore2field,1,{sys.argv[4]},{sys.argv[2]},{engine:.4f},{j['axes'][0]['K']:.10e}")
PY
  row "$(cat "$work/line")"
}
perm_yade() {  # <packing file> <round>
  local txt=$1 line name
  name=$(basename "$1" .txt)
  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 timed "$work/t" yade -j1 -n -x "$root/benchmarks/reference/yade_perm.py" \
    "$txt" z 0 > "$work/yade.out" 2>&1
  line=$(grep '^yade_perm' "$work/yade.out") || { tail -20 "$work/yade.out" >&2; exit 1; }
  read -r _ _ k _ _ secs <<< "$line"
  row "perm,$name,yade,1,$2,$(cat "$work/t"),$secs,$k"
}
run_perm() {
  local files=() f
  for n in ${PERM_NS-5000 50000 200000}; do
    f=$out/packings/bi_$n.txt
    [ -s "$f" ] || "$bench" bi "$n" 1 auto "$f" > /dev/null
    files+=("$f")
  done
  for f in ${PERM_FILES:-}; do files+=("$f"); done
  for f in "${files[@]}"; do
    for r in $(seq 1 "$rounds"); do
      if [ $((r % 2)) = 1 ]; then perm_p2f "$f" "$r"; perm_yade "$f" "$r"; else perm_yade "$f" "$r"; perm_p2f "$f" "$r"; fi
    done
  done
}

pack_p2f() {  # <threads> <round>
  local n=${PACK_N:-5000} d=$work/pack_p2f
  mkdir -p "$d"
  sed -e "s|@N@|$n|; s|@M@|0.5|; s|@TARGET@|0.308|; s|@THREADS@|$1|; s|@SEED@|1|; s|@SAFETY@|0.5|" \
      -e "s|@OUTDIR@|$d|; s|@NAME@|p|" "$root/benchmarks/pack/case.yaml.in" > "$d/case.yaml"
  OMP_NUM_THREADS=$1 timed "$work/t" "$p2f" pack "$d/case.yaml" -o "$d/p.h5" > "$d/out" 2>&1 \
    || { tail -20 "$d/out" >&2; exit 1; }
  local secs por
  secs=$(sed -n 's/^  packing time *\([0-9.]*\) s.*/\1/p' "$d/out")
  por=$(sed -n 's/^  porosity *\([0-9.]*\)$/\1/p' "$d/out" | head -1)
  row "pack,bi_${n}_M0.5_n0.308,pore2field,$1,$2,$(cat "$work/t"),$secs,$por"
}
pack_yade() {  # <threads> <round>
  local n=${PACK_N:-5000} line
  timed "$work/t" yade -j"$1" -n -x "$root/benchmarks/reference/yade_pack.py" "$n" 0.5 0.308 p2f - 1 \
    > "$work/yade_pack.out" 2>&1 || { tail -20 "$work/yade_pack.out" >&2; exit 1; }
  line=$(grep '^yade_pack [0-9]' "$work/yade_pack.out") || { tail -20 "$work/yade_pack.out" >&2; exit 1; }
  read -r _ _ _ _ por _ secs <<< "$line"
  row "pack,bi_${n}_M0.5_n0.308,yade,$1,$2,$(cat "$work/t"),$secs,$por"
}
run_pack() {
  for t in ${PACK_THREADS:-1 2}; do
    for r in $(seq 1 "$rounds"); do
      if [ $((r % 2)) = 1 ]; then pack_p2f "$t" "$r"; pack_yade "$t" "$r"; else pack_yade "$t" "$r"; pack_p2f "$t" "$r"; fi
    done
  done
}

oedo_config() {  # <threads> <output dir>: the case loading the packing file, one DEM thread
  sed -e "s|^    kind: pack$|    kind: load\n    packing: $work/oedo_pack/pack.h5|" -e "s|^  directory: p2f_out$|  directory: $2|" \
      -e "s|^  threads: 2 .*|  threads: $1|" "$root/config/oedometer.yaml"
  printf 'dem:\n  threads: 1\n'
}
terzaghi_p2f() {  # <threads> <round>
  local d=$work/oedo_p2f_$1
  mkdir -p "$d"
  oedo_config "$1" "$d" > "$d/case.yaml"
  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 timed "$work/t" "$p2f" run "$d/case.yaml" > "$d/out" 2>&1 \
    || { tail -20 "$d/out" >&2; exit 1; }
  local secs settle
  secs=$(sed -n 's/^  coupled run *[0-9]* coupled steps in \([0-9.]*\) s.*/\1/p' "$d/out")
  settle=$(sed -n 's/^  settlement *\([0-9.e-]*\) m at.*/\1/p' "$d/out" | tail -1)
  dt=$(sed -n 's/^  coupled run .*), dt \([0-9.e-]*\) s,.*/\1/p' "$d/out")
  [ "$2" = 0 ] || row "terzaghi,oedometer_1000,pore2field,$1,$2,$(cat "$work/t"),$secs,$settle"
}
terzaghi_yade() {  # <threads> <round>
  local line
  timed "$work/t" yade -j"$1" -n -x "$root/benchmarks/reference/yade_oedometer.py" "$work/oedo_pack/pack.txt" \
    "$work/yade_oedo" 0.05 "$dt" 50 > "$work/yade_oedo.out" 2>&1 || { tail -20 "$work/yade_oedo.out" >&2; exit 1; }
  line=$(grep '^yade_oedo coupled' "$work/yade_oedo.out") || { tail -20 "$work/yade_oedo.out" >&2; exit 1; }
  local secs settle
  secs=$(sed -n 's/.* wall_s \([0-9.]*\) .*/\1/p' <<< "$line")
  settle=$(sed -n 's/^yade_oedo final settlement \([0-9.e-]*\) .*/\1/p' "$work/yade_oedo.out")
  row "terzaghi,oedometer_1000,yade,$1,$2,$(cat "$work/t"),$secs,${settle:-nan}"
}
run_terzaghi() {
  if [ ! -s "$work/oedo_pack/pack.txt" ]; then
    mkdir -p "$work/oedo_pack"
    sed -e 's|^  write_text: false|  write_text: true|' "$root/config/oedometer.yaml" > "$work/oedo_pack/case.yaml"
    "$p2f" -q pack "$work/oedo_pack/case.yaml" -o "$work/oedo_pack/pack.h5" > /dev/null
  fi
  dt=""
  for t in ${TERZAGHI_THREADS:-1 2}; do
    # pore2field first in the first round: its automatic coupled dt is the one Yade runs at.
    [ -n "$dt" ] || terzaghi_p2f "$t" 0
    for r in $(seq 1 "$rounds"); do
      if [ $((r % 2)) = 1 ]; then terzaghi_p2f "$t" "$r"; terzaghi_yade "$t" "$r"; else terzaghi_yade "$t" "$r"; terzaghi_p2f "$t" "$r"; fi
    done
  done
}

for r in "${rows[@]}"; do
  case $r in
    perm) run_perm ;;
    pack) run_pack ;;
    terzaghi) run_terzaghi ;;
    *) echo "how_fast.sh: unknown row '$r' (perm, pack, terzaghi)" >&2; exit 2 ;;
  esac
done
