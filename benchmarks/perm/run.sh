#!/usr/bin/env bash
# Permeability benchmark: packings of 5 000 to 200 000 spheres (dense monodisperse and
# bi-disperse with the paper's size ratio ~5), one process per case so the peak memory is the
# case's own; optionally the reference implementation (Yade FlowEngine, clamp off) on the same
# packings.
#   benchmarks/perm/run.sh [sizes...]        default: 5000 20000 50000 100000 200000
# Environment: BUILD (default build), OUT (default benchmarks/results), KINDS ("mono bi"),
#   YADE=1 to run Yade beside (needs Debian's yade), SOLVER (auto|cholmod|amg).
# Writes $OUT/perm.csv, $OUT/perm_yade.csv and $OUT/packings/<kind>_<n>.txt.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$root/build}
out=${OUT:-$root/benchmarks/results}
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(5000 20000 50000 100000 200000)
mkdir -p "$out/packings"
bench=$build/benchmarks/perm/bench_perm
[ -x "$bench" ] || { echo "build with -DP2F_BUILD_BENCHMARKS=ON first ($bench missing)"; exit 1; }
csv=$out/perm.csv
[ -s "$csv" ] || P2F_BENCH_HEADER=1 "$bench" mono 200 1 "${SOLVER:-auto}" | head -1 > "$csv"
for kind in ${KINDS:-mono bi}; do
  for n in "${sizes[@]}"; do
    txt=$out/packings/${kind}_${n}.txt
    echo "== $kind $n" >&2
    "$bench" "$kind" "$n" 1 "${SOLVER:-auto}" "$txt" | tee -a "$csv"
    if [ "${YADE:-0}" = 1 ]; then
      ycsv=$out/perm_yade.csv
      [ -s "$ycsv" ] || echo "kind,n,K_yade,yade_flow_s,yade_total_s,K_p2f,p2f_total_s" > "$ycsv"
      t0=$(date +%s.%N)
      line=$(yade -n -x "$root/benchmarks/reference/yade_perm.py" "$txt" z 0 2>/dev/null | grep '^yade_perm')
      t1=$(date +%s.%N)
      t2=$(date +%s.%N)
      k_p2f=$("$build/apps/pore2field/pore2field" -q perm "$txt" --json | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["axes"][0]["K"])')
      t3=$(date +%s.%N)
      read -r _ _ k_yade _ _ yade_s <<<"$line"
      dt() { /usr/bin/python3 -c "print(f'{$2 - $1:.3f}')"; }
      echo "$kind,$n,$k_yade,$yade_s,$(dt "$t0" "$t1"),$k_p2f,$(dt "$t2" "$t3")" | tee -a "$ycsv"
    fi
  done
done
