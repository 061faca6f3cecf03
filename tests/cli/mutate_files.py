#!/usr/bin/python3
"""Byte-mutation of input files: every mutant must end in a clear exit, never a crash.

    mutate_files.py --seed S --count N --file F --expect "0 2" -- CMD ... {} ...

Writes N copies of F, each with 1 to 8 random bytes replaced (or, one in eight, cut short at a
random length), runs CMD with {} replaced by the mutant's path, and fails when an exit code is
not among --expect (a signal shows as a negative code: a crash) or a run exceeds --timeout
seconds. Prints a tally of the exit codes and the mutants that failed (kept in --keep).
"""
import argparse
import os
import random
import shutil
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--count", type=int, required=True)
    ap.add_argument("--file", required=True)
    ap.add_argument("--expect", default="0 2")
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--keep", default="mutants_failed")
    ap.add_argument("cmd", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.cmd[1:] if a.cmd and a.cmd[0] == "--" else a.cmd
    expect = {int(c) for c in a.expect.split()}
    original = open(a.file, "rb").read()
    rng = random.Random(a.seed)
    tally, failed = {}, []
    work = tempfile.mkdtemp(prefix="mutants_")
    for i in range(a.count):
        data = bytearray(original)
        if rng.random() < 0.125:
            data = data[: rng.randrange(len(data))]
        else:
            for _ in range(rng.randint(1, 8)):
                data[rng.randrange(len(data))] = rng.randrange(256)
        # Each mutant keeps the original's name, in its own folder (a checkpoint's name matters).
        os.makedirs(os.path.join(work, str(i)))
        path = os.path.join(work, str(i), os.path.basename(a.file))
        with open(path, "wb") as f:
            f.write(data)
        argv = [path if c == "{}" else c for c in cmd]
        try:
            rc = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                timeout=a.timeout).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
        tally[rc] = tally.get(rc, 0) + 1
        if rc not in expect:
            os.makedirs(a.keep, exist_ok=True)
            shutil.copy(path, os.path.join(a.keep, f"mutant_{i}_{os.path.basename(a.file)}"))
            failed.append((i, rc))
        shutil.rmtree(os.path.join(work, str(i)))
    shutil.rmtree(work)
    print(f"{a.count} mutants of {a.file}: exit codes " +
          ", ".join(f"{k}: {v}" for k, v in sorted(tally.items(), key=str)))
    for i, rc in failed:
        print(f"  mutant {i}: exit {rc} (kept as {a.keep}/mutant_{i}_{os.path.basename(a.file)})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
