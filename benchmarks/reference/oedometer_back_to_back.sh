#!/usr/bin/env bash
# The Terzaghi case (config/oedometer.yaml) in Yade and pore2field, back to back, alternating
# the order each round, both from the same packing file and at the same fixed dt.
#
#   benchmarks/reference/oedometer_back_to_back.sh <rounds> <pore2field> [<older pore2field>]
#
# Needs the packing of the case in HDF5 and text (once, with any build):
#   pore2field pack <config/oedometer.yaml with output.write_text: true> -o /tmp/oedo_pack/pack.h5
#   (write_text also writes pack.txt, the copy Yade reads)
# PACK (default /tmp/oedo_pack/pack) names it, OUT (default /tmp/p2f_b2b) the outputs, DT the
# step of both codes (default 9.73e-7 s, pore2field's automatic coupled step on 797043e's
# packing; on another packing set it to the dt of pore2field's `coupled run` line: 1.03e-6 s on
# 99421f0's).
# ONE_THREAD=1 adds a run of <pore2field> with coupling.threads: 1 (label "one") to each round.
# Prints one line per run; the Terzaghi errors of Yade's runs: terzaghi_compare.py (see
# benchmarks/results/oedometer_yade.md).
set -euo pipefail
rounds=$1 new=$2 old=${3:-}
root=$(cd "$(dirname "$0")/../.." && pwd)
pack=${PACK:-/tmp/oedo_pack/pack} out=${OUT:-/tmp/p2f_b2b} dt=${DT:-9.73e-7}
# No OMP_WAIT_POLICY=passive: coupling.threads 2 hands work to the other thread at every step,
# and a sleeping thread costs the wake-up each time (0.29 against 0.24 ms per step).
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
mkdir -p "$out"
config() {  # <output dir>: the case loading the packing file, one DEM thread
  sed -e "s|^    kind: pack$|    kind: load\n    packing: $pack.h5|" -e "s|^  directory: p2f_out$|  directory: $1|" \
      "$root/config/oedometer.yaml"
  printf 'dem:\n  threads: 1\n'
}
config "$out/new" > "$out/new.yaml"
config "$out/one" | sed 's|^  threads: 2 .*|  threads: 1|' > "$out/one.yaml"
[ -n "$old" ] && config "$out/old" > "$out/old.yaml"
load() { cut -d' ' -f1 /proc/loadavg; }
yade_run() {
  yade -j1 -n -x "$root/benchmarks/reference/yade_oedometer.py" "$pack.txt" "$out/yade$1" 0.05 "$dt" 50 > "$out/yade$1.log" 2>&1
  echo "round $1 yade: $(grep 'yade_oedo coupled' "$out/yade$1.log") (load $(load))"
}
p2f_run() {  # <round> <label> <binary>
  "$3" run "$out/$2.yaml" > "$out/$2$1.log" 2>&1
  echo "round $1 $2: $(grep -E 'coupled run|Terzaghi  ' "$out/$2$1.log" | tr -s ' ' | tr '\n' ' ')(load $(load))"
}
for r in $(seq 1 "$rounds"); do
  if [ $((r % 2)) = 1 ]; then yade_run "$r"; fi
  p2f_run "$r" new "$new"
  [ -n "${ONE_THREAD:-}" ] && p2f_run "$r" one "$new"
  [ -n "$old" ] && p2f_run "$r" old "$old"
  if [ $((r % 2)) = 0 ]; then yade_run "$r"; fi
done
