#!/usr/bin/env bash
# cli_cases.sh <case> <pore2field binary> <source dir>
# Each case exits 0 on success; `expect` prints what differed.
set -uo pipefail
case_name=$1
bin=$2
src=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

fail() { echo "FAIL [$case_name]: $*"; exit 1; }

# run_p2f <expected exit code> <args...>: runs the binary, keeps stdout+stderr in $out.
run_p2f() {
  local want=$1; shift
  out=$("$bin" "$@" 2>&1); local rc=$?
  [ "$rc" -eq "$want" ] || fail "pore2field $* exited $rc, expected $want; output:
$out"
}
# contains <text>: $out must contain text (fixed string).
contains() { grep -qF -- "$1" <<<"$out" || fail "output lacks '$1'; output:
$out"; }

# A small scenario so the end-to-end cases take a fraction of a second.
small_case() {
  cat > small.yaml <<YAML
psd:
  kind: bidisperse
  fine_mass_ratio: 0.3
cloud:
  n: 300
  seed: 4
pack:
  target_porosity: 0.45   # growth at 30 deg ends at 0.459, lubrication goes on from there
  porosity_tolerance: 0.01  # a stand-in: 300 spheres compact in steps (see config_example)
output:
  directory: out
  name: small
YAML
}

case "$case_name" in
  version)
    run_p2f 0 --version
    contains "pore2field"; contains "commit"; contains "compiler"; contains "HDF5"; contains "yaml-cpp" ;;
  help)
    run_p2f 0 --help
    for c in run pack perm validate info; do contains "$c"; done ;;
  no_subcommand)
    run_p2f 2 ;;
  bad_option)
    run_p2f 2 perm --no-such-option x ;;
  missing_file)
    run_p2f 2 run does_not_exist.yaml
    contains "does_not_exist.yaml" ;;
  validate_example)
    run_p2f 0 validate "$src/config/permeameter.yaml"
    run_p2f 0 validate --resolved "$src/config/permeameter.yaml"
    contains "fine_mass_ratio"; contains "porosity" ;;
  validate_unknown_key)
    printf 'psd:\n  kind: monodisperse\n  diamter: 1 mm\n' > bad.yaml
    run_p2f 2 validate bad.yaml
    contains "bad.yaml:3:3"; contains "diamter"; contains "diameter" ;;
  validate_bad_unit)
    printf 'psd:\n  kind: monodisperse\n  diameter: 3 kg\n' > bad.yaml
    run_p2f 2 validate bad.yaml
    contains "bad.yaml:3:"; contains "psd.diameter"; contains "3 kg"; contains "length" ;;
  validate_negative)
    printf 'cloud:\n  n: 0\n' > bad.yaml
    run_p2f 2 validate bad.yaml
    contains "bad.yaml:2:6: cloud.n = 0 (must be >= 1)" ;;
  validate_malformed)
    printf 'psd:\n  kind: [monodisperse\n' > bad.yaml
    run_p2f 2 validate bad.yaml
    contains "bad.yaml:" ;;
  run_writes_outputs)
    small_case
    run_p2f 0 run small.yaml
    for f in out/small.h5 out/small.xdmf out/small_packing.h5 out/small_packing.xdmf \
             out/small_packing.txt out/small.log; do
      [ -s "$f" ] || fail "missing output $f"
    done
    grep -q "pore2field run" out/small.log || fail "log file lacks the run line"
    ls -a out | grep -q 'tmp' && fail "temporary file left behind: $(ls -a out)"
    contains "porosity" ;;
  run_coupled_with_amg)
    # hypre's MPI start-up (singleton Open MPI forks a daemon that inherits open files) once
    # kept the results file locked, and the run failed when it reopened it.
    small_case
    cat >> small.yaml <<YAML
linear_solver: {kind: amg_cg, relative_tolerance: 1e-8}
flow: {viscosity: 0.01 Pa*s}
stages:
  pack: {kind: pack}
  flow: {kind: flow, pressure: {z_min: 100 Pa, z_max: 0 Pa}, duration: 0.2 ms}
YAML
    # Under the sanitizers: Open MPI's allocations live to exit, as in the unit tests
    # (tests/sanitizer_options.cpp); the same suppressions, full stacks to match them, and no
    # hwloc GPU plugins. Harmless for a build without sanitizers.
    ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=0" \
    LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$src/tests/lsan.supp:print_suppressions=0" \
    HWLOC_PLUGINS_BLACKLIST=hwloc_opencl,hwloc_gl run_p2f 0 run small.yaml
    contains "worst mass balance"
    [ -s out/small.h5 ] || fail "missing output out/small.h5" ;;
  run_keeps_existing_result_on_failure)
    small_case
    run_p2f 0 run small.yaml
    cp out/small.h5 before.h5
    # Same output names, but a cloud too dense to place: the run fails, the result survives.
    sed -i 's/kind: bidisperse/kind: monodisperse/; s/  seed: 4/  seed: 4\n  porosity: 0.52/' small.yaml
    run_p2f 1 run small.yaml
    contains "too low for random placement"
    cmp -s before.h5 out/small.h5 || fail "the existing result was modified by a failed run" ;;
  pack_writes_packing)
    small_case
    run_p2f 0 pack small.yaml -o p.h5
    [ -s p.h5 ] && [ -s p.xdmf ] || fail "pack did not write p.h5 and p.xdmf"
    contains "growth factor"; contains "unbalanced force"; contains "target porosity"
    run_p2f 0 info p.h5
    contains "history/"; contains "unbalanced_force" ;;
  pack_unreachable_porosity)
    small_case
    sed -i 's/target_porosity: 0.45 /target_porosity: 0.2 /' small.yaml
    run_p2f 1 pack small.yaml -o p.h5
    contains "the target porosity 0.2 is unreachable"
    [ -s p.h5 ] || fail "the densest packing reached was not written" ;;
  pack_backs_off_crushed_sphere)
    # The paper's mixture at 50 kPa (sigma / E = 5e-3): by step 80 a fine sphere is crushed
    # between two coarse ones. Growth goes back at half the rate, and the report and the log say so.
    sed -e 's|@N@|2000|; s|@M@|0.5|; s|@TARGET@|0.335|; s|@THREADS@|1|; s|@SEED@|1|; s|@SAFETY@|0.5|' \
        -e 's|@OUTDIR@|.|; s|@NAME@|p|; s|target_stress: 10 kPa|target_stress: 50 kPa|' \
        "$src/benchmarks/pack/case.yaml.in" > crush.yaml
    run_p2f 0 pack crush.yaml -o p.h5
    contains "growth back-offs"; contains "growth goes back to step"
    [ -s p.h5 ] || fail "no packing written"
    # At 400 kPa four halvings are not enough: the run fails and says what was tried.
    sed -i 's|target_stress: 50 kPa|target_stress: 400 kPa|' crush.yaml
    run_p2f 1 pack crush.yaml -o q.h5
    contains "after 4 back-offs"; contains "pack.target_stress" ;;
  pack_unstable_time_step)
    # Ten times the critical step: the run stops as unstable with a message, exit 1, and the
    # state reached is kept beside the requested file, never in it.
    small_case
    printf 'dem:\n  time_step: 2e-5 s\n' >> small.yaml
    run_p2f 1 pack small.yaml -o p.h5
    contains "unstable"; contains "critical"
    [ -s p_failed.h5 ] || fail "no p_failed.h5 with the diverged state"
    [ -e p.h5 ] && fail "p.h5 written for a diverged run"
    true ;;
  config_example)
    # One file of config/ (the 4th argument) runs, shortened to a few hundred spheres: validate,
    # pack, and run when it has stages. (A periodic cell of the paper's mixture needs ~2 000 to
    # be over twice a coarse diameter, one of equal beads 500. Small samples jam looser than
    # the full ones, so the target is one a little below where growth at 30 deg ends for each:
    # 400 equal beads between walls 0.475-0.479, 500 in a periodic cell 0.429, 400 of the
    # paper's mixture between walls 0.378, 2 000 in a periodic cell 0.316; the tolerance is
    # 0.02, for samples this small compact in steps of a few 1e-3 whose place moves with the
    # build's round-off: the sanitizer build's 400 beads fell from 0.4728 to 0.4665 past 0.47.)
    # Coupled and seepage stages run 1 ms of simulated time, shear stages to a strain of 0.01.
    f=$4
    n=400 target=0.47
    grep -q 'kind: bidisperse' "$f" && target=0.37
    if grep -q '^  periodic: \[' "$f"; then
      n=500 target=0.42; grep -q 'kind: bidisperse' "$f" && n=2000 target=0.31
    fi
    sed -e "s/^\(  n:\) *[0-9]*/\1 $n/" -e 's/^\(  directory:\).*/\1 out/' \
        -e "s/^\(  target_porosity:\) *[0-9.]*/\1 $target\n  porosity_tolerance: 0.02/" \
        -e 's/^\(    duration:\).*/\1 1 ms/' \
        -e 's/^\(    strain:\).*/\1 0.01/' "$f" > short.yaml
    run_p2f 0 validate short.yaml
    run_p2f 0 pack short.yaml -o "p_$(basename "$f" .yaml).h5"
    if grep -q '^stages:' short.yaml; then
      run_p2f 0 run short.yaml
      contains "stage"; contains "wall time"
    fi
    ls out/*.h5 out/*.xdmf > /dev/null ;;
  config_comment_commands)
    # Every command quoted in the example configurations' comments ("#   pore2field ..." and
    # "#   /usr/bin/python3 scripts/..."), run as written from a folder holding config/ and
    # scripts/: full size, so only in the Release suite (about a minute).
    ln -s "$src/config" config
    ln -s "$src/scripts" scripts
    n=0
    for f in "$src"/config/*.yaml; do
      while IFS= read -r cmd; do
        cmd=${cmd%%  #*}  # a trailing comment
        n=$((n + 1))
        case "$cmd" in
          "pore2field "*) set -- ${cmd#pore2field }; run_p2f 0 "$@" ;;
          "/usr/bin/python3 "*) out=$(eval "$cmd" 2>&1) || fail "'$cmd' (from $(basename "$f")) failed: $out" ;;
          *) fail "$(basename "$f") quotes a command this test cannot run: '$cmd'" ;;
        esac
      done < <(sed -n 's/^#   \(.*\)$/\1/p' "$f" | sed 's/ *$//')
    done
    [ "$n" -ge 8 ] || fail "only $n commands found in the configurations' comments"
    [ -s history.png ] && [ -s bidisperse.h5 ] && [ -s p2f_out/oedometer_consolidate.csv ] \
      || fail "the quoted commands did not write what the comments say: $(ls . p2f_out)" ;;
  run_restart_continues)
    # A coupled run checkpointed mid-stage and restarted from the file alone (its stored
    # configuration) ends with the same time series, to the last digit printed.
    sed -e 's/^\(  n:\) *[0-9]*/\1 400/' -e 's/^\(  directory:\).*/\1 out/' \
        -e 's/^\(  target_porosity:\) *[0-9.]*/\1 0.47/' -e 's/^\(    duration:\).*/\1 1 ms/' \
        -e 's/^output:/output:\n  checkpoint_interval: 300/' "$src"/config/injection.yaml > inj.yaml
    run_p2f 0 run inj.yaml
    contains "stage point: ok"
    [ -s out/injection_checkpoint.h5 ] || fail "no checkpoint written: $(ls out)"
    run_p2f 0 info out/injection_checkpoint.h5
    contains "checkpoint"
    run_p2f 0 run --restart out/injection_checkpoint.h5   # written in the last stage (point)
    contains "stage point: ok"; contains "restarted"
    grep -q "stage inject" <<<"$out" && fail "a restart repeated the earlier stages: $out"
    cmp out/injection_point.csv out/injection_restart_point.csv \
      || fail "the restarted time series differs from the uninterrupted one"
    run_p2f 2 run
    contains "--restart"
    run_p2f 2 run --restart out/injection_packing.h5
    contains "injection_packing.h5"; contains "pore2field-checkpoint" ;;
  mutated_files_refused)
    # Random byte changes (1-8 bytes, or the file cut short) of every kind of file pore2field
    # reads: each mutant ends in exit 0 (the change missed what is read) or a clear error (2),
    # never a crash; a restart may also end in a run-time error (1) when the damaged state runs.
    # The HDF5 files carry checksums on their metadata and data, so a damaged byte there is an
    # error; variable-length strings (whose heap has no checksum) are neither written nor read.
    small_case
    run_p2f 0 pack small.yaml
    sed -e 's/^\(  n:\) *[0-9]*/\1 300/' -e 's/^\(  directory:\).*/\1 out/' \
        -e 's/^\(  target_porosity:\) *[0-9.]*/\1 0.47/' -e 's/^\(    duration:\).*/\1 1 ms/' \
        -e 's/^output:/output:\n  checkpoint_interval: 300/' "$src"/config/injection.yaml > inj.yaml
    run_p2f 0 run inj.yaml
    # Under AddressSanitizer, HDF5 1.10's own leaks on the error paths of damaged files would
    # abort the refusals: tests/lsan.supp suppresses those (libhdf5 frames only) and says why.
    export LSAN_OPTIONS="suppressions=$src/tests/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
    mutate() { /usr/bin/python3 "$src/tests/cli/mutate_files.py" --timeout 120 "$@" || fail "a mutant crashed (above)"; }
    mutate --seed 1 --count 200 --file out/small_packing.h5 -- "$bin" perm {}
    mutate --seed 2 --count 100 --file out/small_packing.h5 -- "$bin" info {}
    mutate --seed 3 --count 100 --file out/injection.h5 -- "$bin" info {}
    mutate --seed 4 --count 100 --expect "0 1 2" --file out/injection_checkpoint.h5 -- "$bin" run --restart {}
    mutate --seed 5 --count 100 --file out/small_packing.txt -- "$bin" perm {}
    mutate --seed 6 --count 100 --file small.yaml -- "$bin" validate {}
    mutate --seed 7 --count 100 --file inj.yaml -- "$bin" validate --resolved {} ;;
  upgrade_old_hdf5)
    # A packing as pore2field wrote it before 2026-12 (variable-length strings: what h5py writes
    # for a Python str) is refused with the way out; scripts/upgrade_h5.py rewrites it and the
    # permeability is then bit for bit that of the current file.
    small_case
    run_p2f 0 pack small.yaml
    run_p2f 0 perm out/small_packing.h5 --json
    grep '"K"' <<<"$out" > k_current.txt
    cp out/small_packing.h5 old.h5
    /usr/bin/python3 - old.h5 <<'PY' || fail "could not write the old-style file"
import sys, h5py
def old_style(obj):
    for k in list(obj.attrs):
        v = obj.attrs[k]
        if isinstance(v, bytes):
            del obj.attrs[k]
            obj.attrs[k] = v.decode()  # a Python str: a variable-length string
with h5py.File(sys.argv[1], "r+") as f:
    old_style(f)
    f.visititems(lambda name, obj: old_style(obj))
PY
    run_p2f 2 perm old.h5
    contains "old.h5"; contains "variable-length string"; contains "scripts/upgrade_h5.py"
    /usr/bin/python3 "$src/scripts/upgrade_h5.py" old.h5 > up.txt || fail "upgrade failed: $(cat up.txt)"
    grep -qF "old.h5: upgraded" up.txt || fail "upgrade said: $(cat up.txt)"
    [ -s old.h5.bak ] || fail "the upgrade kept no copy of the old file"
    run_p2f 0 perm old.h5 --json
    grep '"K"' <<<"$out" | cmp - k_current.txt || fail "K after the upgrade differs: $out"
    /usr/bin/python3 "$src/scripts/upgrade_h5.py" old.h5 > up.txt
    grep -qF "old.h5: already current" up.txt || fail "a second upgrade said: $(cat up.txt)" ;;
  readme_commands)
    # Every command of the README's command list runs as written, on small inputs standing in
    # for its placeholder files (case.yaml, pack.yaml, packing.h5, x_checkpoint.h5, file.h5).
    sed -e 's/^\(  n:\) *[0-9]*/\1 60/' -e 's/^\(  porosity:\) *[0-9.]*/\1 0.8/' \
        -e 's/^\(  target_porosity:\) *[0-9.]*/\1 0.51\n  porosity_tolerance: 0.01/' -e 's/^\(    duration:\).*/\1 0.2 ms/' \
        -e 's/^\(  name:\).*/\1 x/' -e 's/^\(  directory:\).*/\1 ./' \
        -e 's/^output:/output:\n  checkpoint_interval: 100/' "$src"/config/injection.yaml > case.yaml
    small_case; mv small.yaml pack.yaml
    printf 'psd:\n  kind: monodisperse\n  diameter: 1 mm\ncloud:\n  n: 12\n  porosity: 0.85\n  seed: 1\n'\
'pack:\n  target_porosity: 0.549\n  porosity_tolerance: 0.01\noutput:\n  directory: .\n  name: tiny\n' > tiny.yaml
    run_p2f 0 pack tiny.yaml -o packing.h5
    cp packing.h5 file.h5
    awk '/^## The program/{f=1} f&&/^```/{n++; if(n==2) exit; next} f&&n==1' "$src/README.md" \
      | grep -E '^(pore2field|mpirun) ' | sed -E 's/ {2,}.*//' > commands.txt
    n=$(wc -l < commands.txt)
    [ "$n" -ge 10 ] || fail "only $n commands found in the README's command list: $(cat commands.txt)"
    lbm=0; "$bin" --version | grep -q "Palabos [0-9]" && lbm=1
    while read -r line; do
      read -ra words <<<"$line"
      for i in "${!words[@]}"; do [ "${words[$i]}" = pore2field ] && words[$i]=$bin; done
      if grep -q -- "--model lbm" <<<"$line" && [ $lbm = 0 ]; then
        # Built without Palabos: the command says which package it needs.
        [ "${words[0]}" = mpirun ] && continue
        run_p2f 2 "${words[@]:1}"; contains "libplb-dev"; continue
      fi
      [ "${words[0]}" = mpirun ] &&
        words=(env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe "${words[@]:1}")
      out=$("${words[@]}" 2>&1) || fail "README command failed: $line
$out"
    done < commands.txt ;;
  info_describes_packing)
    small_case
    run_p2f 0 pack small.yaml -o p.h5
    run_p2f 0 info p.h5
    contains "kind:       packing (format pore2field-packing"; contains "spheres:    300"
    contains "command:"; contains "pack small.yaml -o p.h5" ;;
  info_rejects_text_file)
    printf '0 0 0 1\n' > s.txt
    run_p2f 2 info s.txt
    contains "s.txt" ;;
  perm_reads_text_packing)
    printf '# box 0 0 0 4 4 4\n1 1 1 0.5\n3 3 3 0.5 extra columns\n1 3 2 0.6\n' > s.txt
    run_p2f 0 perm s.txt --axis all --dp "10 kPa" --viscosity "1 mPa*s"
    contains "spheres"; contains "axis x:"; contains "axis z:"; contains "mass balance"
    contains "Kozeny-Carman"; contains "peak memory"
    contains "box                        [0, 0, 0] .. [4, 4, 4] m"
    # Without a box line the box is the spheres' bounding box: said in a warning and the report.
    printf '1 1 1 0.5\n3 3 3 0.5\n1 3 2 0.6\n' > nobox.txt
    run_p2f 0 perm nobox.txt
    contains "nobox.txt: no '# box xmin ymin zmin xmax ymax zmax' line"
    contains "m (inferred: the spheres' bounding box)" ;;
  perm_warns_outside_model_range)
    # A loose simple cubic array (porosity 0.89) and one of two sizes 12 x apart.
    awk 'BEGIN { print "# box 0 0 0 3 3 3"; for (i = 0; i < 3; ++i) for (j = 0; j < 3; ++j) for (k = 0; k < 3; ++k)
                 printf "%g %g %g 0.3\n", i + 0.5, j + 0.5, k + 0.5 }' > loose.txt
    run_p2f 0 perm loose.txt
    contains "porosity 0.887 is above the model's range"
    grep -q "size ratio" <<<"$out" && fail "a one-size packing warned about its size ratio"
    awk 'NR <= 2 { print; next } NR == 3 { print $1, $2, $3, 0.025; next } { print }' loose.txt > mixed.txt
    run_p2f 0 perm mixed.txt
    contains "size ratio 12:"
    small_case
    run_p2f 0 pack small.yaml -o p.h5
    run_p2f 0 perm p.h5
    grep -q "model's range\|size ratio" <<<"$out" && fail "a dense packing of the paper's beads warned: $out"
    true ;;
  shear_periodic_cell)
    # Simple shear of a periodic cell (Lees-Edwards) at a constant normal stress on the gradient
    # faces: the time series shows the sample resisting the shear with a friction-like stress
    # ratio, the servo holding sigma_zz, the offset following the strain; the packing keeps the
    # sheared cell (text and HDF5), a later run takes it and perm gives its tensor;
    # a restart from the mid-stage checkpoint ends with the same time series.
    cat > per.yaml <<YAML
psd:
  kind: monodisperse
  diameter: 1 mm
cloud:
  n: 500
  seed: 3
  periodic: [0, 1, 2]
dem:
  gravity: [0, 0, 0]
pack:
  target_porosity: 0.40
output:
  directory: out
  name: per
YAML
    run_p2f 0 pack per.yaml -o per.h5
    cat > shear.yaml <<YAML
dem:
  gravity: [0, 0, 0]
stages:
  load:
    kind: load
    packing: per.h5
  shear:
    kind: shear
    shear: {flow: x, gradient: z, rate: 10 1/s}
    strain: 0.1
    record_interval: 100
    walls:
      z_max: {mode: stress, target_stress: 20 kPa}
output:
  directory: out
  name: sheared
  checkpoint_interval: 1500
YAML
    run_p2f 0 run shear.yaml
    contains "stage shear: ok"; contains "d v_x / d z = 10 1/s"
    /usr/bin/python3 - out/sheared_shear.csv <<'PY' || fail "the shear time series is not the expected one"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
f = lambda k, r: float(r[k])
late = rows[len(rows) // 2:]
assert f('shear_strain', rows[-1]) >= 0.1, rows[-1]
ratio = sum(f('stress_ratio', r) for r in late) / len(late)
szz = sum(f('sigma_zz', r) for r in late) / len(late)
# Frictional spheres (tan 0.5 rad = 0.55 at the contacts) resist the shear at a macroscopic ratio
# of a few tenths; a sign or image error gives a ratio near 0 or negative.
assert 0.2 < ratio < 0.8, ratio
assert abs(szz / 2e4 - 1) < 0.05, szz    # the servo on z_max holds the normal stress
for r in rows:                            # the offset is the strain times the gradient edge, reduced
    off = f('shear_strain', r) * f('edge_z', r) % f('edge_x', r)
    off = off - f('edge_x', r) if off >= f('edge_x', r) / 2 else off
    assert abs(off - f('shear_offset', r)) < 1e-3 * f('edge_x', r), r
PY
    grep -q "^# shear x z " out/sheared_packing.txt || fail "the text packing lacks its shear line"
    # The result frames carry the cell matrix, the image counters and the unwrapped centres
    # (position + H image, H the cell matrix with the offset not reduced: here it never passed
    # L_x / 2, so the stored one), and the XDMF shows them to ParaView.
    /usr/bin/python3 - out/sheared.h5 out/sheared_packing.h5 <<'PY' || fail "the frames lack the periodic cell"
import sys, h5py, numpy as np
r, p = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
last = r['frames'][sorted(r['frames'])[-1]]
H = last['cell_matrix'][()]
assert np.array_equal(H, p['box/cell_matrix'][()]), (H, p['box/cell_matrix'][()])
x, im, u = (last['particles/' + k][()] for k in ('position', 'image', 'unwrapped_position'))
assert np.abs(im).max() > 0, 'no sphere crossed a face'
assert np.allclose(u, x + im @ H.T, rtol=0, atol=1e-12), np.abs(u - x - im @ H.T).max()
PY
    grep -q 'Name="unwrapped_position"' out/sheared.xdmf || fail "the XDMF lacks the unwrapped positions"
    # The sheared sample's permeability tensor (the mesh by translates with sliding images):
    # symmetric to round-off, and no longer diagonal in the shear plane.
    run_p2f 0 perm out/sheared_packing.h5 --tensor --json
    /usr/bin/python3 -c "
import json, sys
d = json.loads(sys.argv[1]); t = d['tensor']
assert d['periodic'] and t['full'] and t['asymmetry'] < 1e-10 and min(t['eigenvalues']) > 0, t
assert all(a['mass_balance'] < 1e-10 for a in d['axes']), d['axes']
assert abs(t['K'][0][2]) > 1e-3 * t['K'][0][0], t
" "$out" || fail "perm --tensor on the sheared packing is not the expected JSON: $out"
    run_p2f 0 run --restart out/sheared_checkpoint.h5
    contains "restarted"
    cmp out/sheared_shear.csv out/sheared_restart_shear.csv || fail "the restarted shear differs from the uninterrupted one"
    printf 'dem:\n  gravity: [0, 0, 0]\nstages:\n  load:\n    kind: load\n    packing: out/sheared_packing.txt\n  more:\n    kind: shear\n    shear: {flow: x, gradient: z, rate: 10 1/s}\n    strain: 0.01\noutput:\n  directory: out\n  name: more\n' > more.yaml
    run_p2f 0 run more.yaml
    contains "stage more: ok"
    printf 'dem:\n  gravity: [0, 0, 0]\nstages:\n  load:\n    kind: load\n    packing: out/sheared_packing.txt\n  turn:\n    kind: shear\n    shear: {flow: y, gradient: z, rate: 10 1/s}\n    strain: 0.01\noutput:\n  directory: out\n' > turn.yaml
    run_p2f 2 run turn.yaml
    contains "cannot change its shear plane" ;;
  seepage_periodic_cell)
    # Seepage through a periodic cell under a mean gradient, the cell servoed to 20 kPa: every
    # solve's fluid forces sum to -G V (1e-10), the grains' mean velocity stays 0 (the sum is
    # taken off in proportion to mass), the flow goes down the gradient; a restart from the
    # mid-stage checkpoint ends with the same time series; with a shear the sample is sheared
    # under the flow and its tensor gains K_xz; a walled packing is refused by name.
    cat > per.yaml <<YAML
psd:
  kind: monodisperse
  diameter: 1 mm
cloud:
  n: 500
  seed: 3
  periodic: [0, 1, 2]
dem:
  gravity: [0, 0, 0]
pack:
  target_porosity: 0.40
output:
  directory: out
  name: per
YAML
    run_p2f 0 pack per.yaml -o per.h5
    # (Undamped: the local damping acts per sphere and would not keep the mean velocity.)
    cat > seep.yaml <<YAML
dem:
  gravity: [0, 0, 0]
  damping: 0
stages:
  load:
    kind: load
    packing: per.h5
  seep:
    kind: seepage
    mean_gradient: [0, 0, -2e5 Pa/m]
    duration: 2 ms
    solve_interval: 200
    record_interval: 100
    walls:
      x_max: {mode: stress, target_stress: 20 kPa}
      y_max: {mode: stress, target_stress: 20 kPa}
      z_max: {mode: stress, target_stress: 20 kPa}
output:
  directory: out
  name: seep
  checkpoint_interval: 500
YAML
    run_p2f 0 run seep.yaml
    contains "stage seep: ok"
    /usr/bin/python3 - out/seep_seep.csv <<'PY' || fail "the seepage time series is not the expected one"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
f = lambda k, r: float(r[k])
assert len(rows) > 5, len(rows)
for r in rows:
    assert f('force_balance', r) < 1e-10, r['force_balance']
    assert abs(f('force_z', r) / f('driving_z', r) - 1) < 1e-10, r
    assert f('darcy_z', r) > 0 and abs(f('darcy_x', r)) < 0.1 * f('darcy_z', r), r
    assert max(abs(f('grain_velocity_' + a, r)) for a in 'xyz') < 1e-12, r
PY
    run_p2f 0 run --restart out/seep_checkpoint.h5
    contains "restarted"
    cmp out/seep_seep.csv out/seep_restart_seep.csv || fail "the restarted seepage differs from the uninterrupted one"
    sed -e 's/^    solve_interval: 200/    solve_interval: 200\n    shear: {flow: x, gradient: z, rate: 20 1\/s}/' \
        -e 's/^  name: seep/  name: sheared/' seep.yaml > sheared.yaml
    run_p2f 0 run sheared.yaml
    contains "sheared d v_x / d z"
    /usr/bin/python3 - out/sheared_seep.csv <<'PY' || fail "the sheared seepage is not the expected one"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last = rows[-1]
assert float(last['shear_strain']) > 0.03, last['shear_strain']
assert all(float(r['force_balance']) < 1e-10 for r in rows)
assert abs(float(last['K_xz'])) > 1e-4 * float(last['K_xx']), last
PY
    printf 'stages:\n  load:\n    kind: load\n    packing: out/seep_packing.h5\n  bad:\n    kind: seepage\n    duration: 1 ms\n    mean_gradient: [0, 0, 1]\noutput:\n  directory: out\n' > walled.yaml
    /usr/bin/python3 -c "
import h5py; f = h5py.File('out/seep_packing.h5', 'r+'); f['box/periodic'][...] = [1, 1, 0]"
    run_p2f 2 run walled.yaml
    contains "periodic along x, y and z" ;;
  killed_runs_keep_outputs)
    # kill -9 of run, pack and perm at several moments (during stepping, checkpoints, frames and
    # the final writes): every file under its final name stays complete and readable (the old
    # one or a whole new one; the time series and text packing are deterministic, so byte for
    # byte the old ones), the temporaries a killed writer leaves are removed with a warning by
    # the next write, and a restart from whatever checkpoint survived ends with the
    # uninterrupted time series.
    cat > per.yaml <<YAML
psd:
  kind: monodisperse
  diameter: 1 mm
cloud:
  n: 500
  seed: 3
  periodic: [0, 1, 2]
dem:
  gravity: [0, 0, 0]
pack:
  target_porosity: 0.40
output:
  directory: out
  name: per
YAML
    run_p2f 0 pack per.yaml -o per.h5
    cat > shear.yaml <<YAML
dem:
  gravity: [0, 0, 0]
stages:
  load:
    kind: load
    packing: per.h5
  shear:
    kind: shear
    shear: {flow: x, gradient: z, rate: 10 1/s}
    strain: 0.3
    record_interval: 100
    output_interval: 300
output:
  directory: out
  name: sheared
  checkpoint_interval: 300
YAML
    run_p2f 0 run shear.yaml
    cp out/sheared_shear.csv whole.csv; cp out/sheared_packing.txt whole.txt; cp per.h5 per_whole.h5
    # Each kill lands a while after the run has opened its results file (its temporary
    # appears), at a different point of the stepping, checkpoints and frames; one that comes after
    # the run's end kills nothing. A kill during the run leaves the temporary, which the next
    # run's write removes: count them before that.
    landed=0
    for delay in 0.6 0.45 0.3 0.2 0.1 0.05 0; do
      "$bin" -q run shear.yaml > /dev/null 2>&1 & pid=$!
      for _ in $(seq 100); do ls -a out | grep -q '\.tmp-' && break; sleep 0.05; done
      sleep "$delay"; kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null || true
      ls -a out | grep -q '\.tmp-' && landed=$((landed + 1))
      for f in out/*.h5; do
        "$bin" info "$f" > /dev/null 2>&1 || fail "after kill -9 at ${delay} s, $f is not readable"
      done
      cmp -s out/sheared_shear.csv whole.csv || fail "after kill -9 at ${delay} s the time series is not whole"
      cmp -s out/sheared_packing.txt whole.txt || fail "after kill -9 at ${delay} s the text packing is not whole"
    done
    [ "$landed" -ge 4 ] || fail "only $landed of 7 kills landed during a run: the test checks too little"
    ls -a out | grep -q '\.tmp-' || fail "the last kill left no temporary for the next run to remove"
    run_p2f 0 run --restart out/sheared_checkpoint.h5
    cmp out/sheared_restart_shear.csv whole.csv || fail "the restart after the kills differs from the uninterrupted run"
    run_p2f 0 run shear.yaml
    contains "removed"; contains "no longer runs"
    ls -a out | grep -q '\.tmp-' && fail "temporaries of killed runs left after a complete run: $(ls -a out)"
    # pack and perm killed before they finish leave the previous file as it was.
    for delay in 0.1 0.3; do
      "$bin" -q pack per.yaml -o per.h5 > /dev/null 2>&1 & pid=$!
      sleep "$delay"; kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null || true
      cmp -s per.h5 per_whole.h5 || { "$bin" info per.h5 > /dev/null 2>&1 || fail "a killed pack broke per.h5"; }
      "$bin" -q perm out/sheared_packing.h5 --tensor -o perm.h5 > /dev/null 2>&1 & pid=$!
      sleep "$delay"; kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null || true
      [ ! -e perm.h5 ] || "$bin" info perm.h5 > /dev/null 2>&1 || fail "a killed perm left a broken perm.h5"
    done
    true ;;
  full_disk_and_unwritable_folder)
    # A write past the file-size limit (as a full disk does) and a folder the user cannot write
    # to: a clear error naming the file and the system's reason, exit 1 or 2, the previous output
    # untouched, no temporary left.
    small_case
    run_p2f 0 pack small.yaml -o p.h5
    cp p.h5 p_before.h5
    out=$( (ulimit -f 20; "$bin" -q pack small.yaml -o p.h5) 2>&1 ); rc=$?
    [ "$rc" -eq 1 ] || fail "pack past the file-size limit exited $rc (expected 1): $out"
    contains "cannot write 'p.h5'"; contains "File too large"
    cmp -s p.h5 p_before.h5 || fail "a failed write changed p.h5"
    ls -a | grep -q '\.tmp-' && fail "a failed write left a temporary: $(ls -a)"
    # (As root the permission bits do not stop writes: the folder's test runs as user nobody.)
    mkdir locked && chmod 555 locked
    as_user=()
    if [ "$(id -u)" = 0 ]; then chmod 755 "$work"; as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups); fi
    out=$("${as_user[@]}" "$bin" -q pack small.yaml -o locked/p.h5 2>&1); rc=$?
    [ "$rc" -eq 1 ] || [ "$rc" -eq 2 ] || fail "pack into an unwritable folder exited $rc: $out"
    contains "locked"; contains "Permission denied"
    [ -z "$(ls -A locked)" ] || fail "files written into the unwritable folder: $(ls -A locked)"
    true ;;
  pack_periodic_then_tensor)
    # A periodic cell packed without walls, then its full tensor: one factorisation, three
    # solves, symmetric and positive definite, mass balance per direction; the DEM stages
    # refuse a periodic packing by name.
    cat > per.yaml <<YAML
psd:
  kind: monodisperse
  diameter: 1 mm
cloud:
  n: 500
  seed: 3
  periodic: [0, 1, 2]
dem:
  gravity: [0, 0, 0]
pack:
  target_porosity: 0.40
output:
  directory: out
  name: per
YAML
    run_p2f 0 pack per.yaml -o per.h5
    contains "porosity"
    run_p2f 0 perm per.h5 --tensor --json -o perm.h5
    /usr/bin/python3 -c "
import json, sys
d = json.loads(sys.argv[1]); t = d['tensor']
assert d['periodic'] and t['full'] and t['asymmetry'] < 1e-10 and min(t['eigenvalues']) > 0, t
assert len(d['axes']) == 3 and all(a['mass_balance'] < 1e-10 for a in d['axes']), d['axes']
assert all(abs(d['axes'][a]['K'] / t['K'][a][a] - 1) < 1e-15 for a in range(3)), d
" "$out" || fail "perm --tensor on a periodic packing is not the expected JSON: $out"
    [ -s perm.h5 ] && [ -s perm.xdmf ] || fail "perm -o did not write perm.h5 and perm.xdmf"
    run_p2f 0 perm per.h5 --tensor
    contains "periodic along x, y, z"; contains "principal directions"; contains "eigenvalues"
    # The cell servoed to an isotropic stress by a settle stage (each axis follows its max
    # face's control; the edges end slightly unequal, a non-cubic cell meshed by translates),
    # the packing written periodic, its tensor measured again.
    cat > settle.yaml <<YAML
dem:
  gravity: [0, 0, 0]
stages:
  load:
    kind: load
    packing: per.h5
  squeeze:
    kind: settle
    walls:
      x_max: {mode: stress, target_stress: 20 kPa}
      y_max: {mode: stress, target_stress: 20 kPa}
      z_max: {mode: stress, target_stress: 20 kPa}
  measure:
    kind: permeameter
output:
  directory: out
  name: squeezed
YAML
    run_p2f 0 run settle.yaml
    contains "stage squeeze: ok"; contains "periodic along x, y, z"
    printf 'stages:\n  load:\n    kind: load\n    packing: per.h5\n  wet:\n    kind: consolidation\n    duration: 1 ms\noutput:\n  directory: out\n' > cons.yaml
    run_p2f 2 run cons.yaml
    contains "stages.wet: the packing is periodic" ;;
  perm_json_and_output)
    small_case
    run_p2f 0 pack small.yaml -o p.h5
    run_p2f 0 perm p.h5 --json -o perm.h5
    /usr/bin/python3 -c "import json,sys; d=json.loads(sys.argv[1]); assert d['axes'][0]['K'] > 0, d; assert d['axes'][0]['mass_balance'] < 1e-10, d; assert d['geometry']['blocked_throats'] >= 0 and d['geometry']['merged_throats'] == d['n_cells'] - d['n_pores'], d" "$out" \
      || fail "perm --json output is not the expected JSON: $out"
    [ -s perm.h5 ] && [ -s perm.xdmf ] || fail "perm -o did not write perm.h5 and perm.xdmf"
    [ -s perm.log ] || fail "perm -o did not write its log beside the output"
    run_p2f 0 info perm.h5
    contains "pressure_z"; contains "flux_z"; contains "conductance" ;;
  perm_rejects_bad_options)
    printf '# box 0 0 0 4 4 4\n1 1 1 0.5\n' > s.txt
    run_p2f 2 perm s.txt --viscosity "3 kg"
    contains "--viscosity"; contains "3 kg"
    run_p2f 2 perm s.txt --axis w
    contains "--axis"
    run_p2f 2 perm s.txt --solver lu
    contains "--solver"
    # One rule for quantities on the command line and in YAML: a plain number is SI, and an
    # error names the option, the scenario key, the value and the rule.
    run_p2f 2 perm s.txt --viscosity -1
    contains "--viscosity: flow.viscosity = -1 (must be > 0)"
    run_p2f 2 perm s.txt --dp "2 m"
    contains "--dp: permeameter.pressure_drop = 2 m (expected a pressure"
    run_p2f 0 perm s.txt --viscosity 2e-3 --dp 10 --json
    /usr/bin/python3 -c "import json,sys; a=json.loads(sys.argv[1])['axes'][0]; b=json.loads(sys.argv[2])['axes'][0]; assert a['Q_in'] > 0 and abs(a['Q_in'] / b['Q_in'] - 1) < 1e-12, (a, b)" \
      "$("$bin" -q perm s.txt --viscosity 2e-3 --dp 10 --json)" \
      "$("$bin" -q perm s.txt --viscosity "2 mPa*s" --dp "10 Pa" --json)" \
      || fail "a plain SI number and the same quantity with units gave different flows" ;;
  perm_lbm_json_and_fields)
    # One sphere in a unit box: the sc unit cell between slip walls (docs/lbm.md).
    printf '# box 0 0 0 1 1 1\n0.5 0.5 0.5 0.3\n' > sc.txt
    run_p2f 0 perm sc.txt --model lbm --resolution 6 --json -o lbm.h5
    /usr/bin/python3 -c "import json,sys; d=json.loads(sys.argv[1]); a=d['axes'][0]; assert d['model']=='lbm' and a['K']>0 and a['converged'] and a['mass_balance']<1e-4 and d['lattice']['nodes']==[10,10,10], d" "$out" \
      || fail "perm --model lbm --json output is not the expected JSON: $out"
    [ -s lbm.h5 ] && [ -s lbm.xdmf ] || fail "perm --model lbm -o did not write lbm.h5 and lbm.xdmf"
    /usr/bin/python3 -c "
import h5py, numpy as np
f = h5py.File('lbm.h5', 'r')
v = f['velocity_z'][...]; p = f['pressure_z'][...]; s = f['solid'][...]
assert v.shape == (10, 10, 10, 3) and p.shape == (10, 10, 10), (v.shape, p.shape)
assert np.all(v[s == 1] == 0) and v[..., 2][s == 0].mean() > 0
assert abs(p[0][s[0] == 0].mean() - 1.0) < 0.1 and abs(p[-1][s[-1] == 0].mean()) < 0.1, (p[0].mean(), p[-1].mean())
" || fail "lbm.h5 does not hold the expected fields"
    grep -q 3DCoRectMesh lbm.xdmf || fail "lbm.xdmf is not a regular-grid XDMF" ;;
  perm_lbm_walls)
    printf '# box 0 0 0 1 1 1\n0.5 0.5 0.5 0.3\n' > sc.txt
    run_p2f 0 perm sc.txt --model lbm --resolution 6 --json
    slip=$(/usr/bin/python3 -c "import json,sys; print(json.loads(sys.argv[1])['axes'][0]['K'])" "$out")
    run_p2f 0 perm sc.txt --model lbm --resolution 6 --walls no-slip --json
    noslip=$(/usr/bin/python3 -c "import json,sys; print(json.loads(sys.argv[1])['axes'][0]['K'])" "$out")
    /usr/bin/python3 -c "import sys; assert float(sys.argv[2]) < 0.8 * float(sys.argv[1]), sys.argv" "$slip" "$noslip" \
      || fail "no-slip walls did not lower K: slip $slip, no-slip $noslip"
    run_p2f 2 perm sc.txt --model lbm --walls sticky
    contains "--walls"; contains "sticky"
    run_p2f 2 perm sc.txt --walls no-slip
    contains "no-slip walls exist in --model lbm"
    run_p2f 2 perm sc.txt --model lbm --resolution 1
    contains "--resolution"
    run_p2f 2 perm sc.txt --model lb
    contains "must be pfv or lbm" ;;
  perm_lbm_mpi_same_K)
    # The lattice split over 2 MPI processes gives the same K (summation order only).
    command -v mpirun > /dev/null || fail "mpirun is missing (Debian package openmpi-bin)"
    printf '# box 0 0 0 1 1 2\n0.5 0.5 0.5 0.3\n0.5 0.5 1.5 0.35\n' > two.txt
    run_p2f 0 perm two.txt --model lbm --resolution 10 --lbm-tolerance 1e-9 --json
    one="$out"
    out=$(OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 "$bin" perm two.txt \
          --model lbm --resolution 10 --lbm-tolerance 1e-9 --json 2>&1) || fail "mpirun -np 2 failed: $out"
    json2=$(sed -n '/^{/,/^}/p' <<<"$out")
    /usr/bin/python3 -c "
import json, sys
a = json.loads(sys.argv[1]); b = json.loads(sys.argv[2])
ka, kb = a['axes'][0]['K'], b['axes'][0]['K']
assert b['axes'][0]['ranks'] == 2, b
assert abs(ka - kb) <= 1e-9 * abs(ka), (ka, kb)
" "$one" "$json2" || fail "K with 2 MPI processes differs from 1: $one / $out" ;;
  perm_lbm_names_missing_palabos)
    printf '# box 0 0 0 1 1 1\n0.5 0.5 0.5 0.3\n' > sc.txt
    run_p2f 2 perm sc.txt --model lbm
    contains "libplb-dev" ;;
  perm_rejects_malformed_text)
    printf '# box 0 0 0 4 4 4\n1 1 1 0.5\n3 3 x 0.5\n' > s.txt
    run_p2f 2 perm s.txt
    contains "s.txt:3:5" ;;
  perm_degenerate_packings)
    # The hand-made degenerate packings of data/degenerate: each file's '# expect:' line says
    # exit 0 (every axis: K finite and > 0, mass balance below 1e-9, the unit tests' bound; and
    # the counts it names) or exit 2 with the message's text (file, line:column, key, value, rule).
    n=0
    for f in "$src"/data/degenerate/*.txt; do
      name=$(basename "$f"); n=$((n + 1))
      expect=$(sed -n 's/^# expect: //p' "$f")
      [ -n "$expect" ] || fail "$name has no '# expect:' line"
      if [ "${expect%% *}" = 0 ]; then
        out=$("$bin" -q perm "$f" --axis all --json 2> "$work/stderr") || fail "$name: exit $?: $(cat "$work/stderr")"
        /usr/bin/python3 - "$out" "$expect" <<'PY' || fail "$name: $out"
import json, math, sys
d = json.loads(sys.argv[1])
assert len(d['axes']) == 3, d['axes']
for a in d['axes']:
    assert math.isfinite(a['K']) and a['K'] > 0, a
    assert a['mass_balance'] < 1e-9, a
for rule in sys.argv[2].split()[1:]:
    if '>=' in rule:
        k, v = rule.split('>=')
        assert all(a[k] >= int(v) for a in d['axes']), (rule, d['axes'])
    else:
        k, v = rule.split('=')
        assert d[k] == int(v), (rule, d[k])
PY
      else
        run_p2f 2 perm "$f"
        contains "$name${expect#2 }"
      fi
    done
    [ "$n" -ge 17 ] || fail "found $n degenerate packings in $src/data/degenerate, expected 17" ;;
  progress_bar_on_terminal)
    small_case
    # `script` gives the program a terminal: the bar (with rate and ETA) is drawn there.
    out=$(script -qec "$bin run small.yaml" /dev/null 2>&1) || fail "run under a terminal failed: $out"
    contains "loose cloud ["; contains "spheres/s"; contains "ETA" ;;
  progress_lines_without_terminal)
    small_case
    run_p2f 0 run small.yaml
    contains "loose cloud: done" ;;
  quiet_hides_progress)
    small_case
    run_p2f 0 -q run small.yaml
    grep -q "\[info\]" <<<"$out" && fail "-q still prints info lines: $out"
    true ;;
  *) fail "unknown case" ;;
esac
echo "ok [$case_name]"
