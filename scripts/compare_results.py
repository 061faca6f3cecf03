#!/usr/bin/python3
"""Compares two trees of pore2field outputs written by two builds (scripts/same_results).

Text packings (.txt) and time series (.csv) byte for byte; HDF5 files dataset by dataset, bit
for bit, with their attributes (the provenance a build stamps aside: commit, dates, host,
build strings, wall-clock times); `perm --json` (.json) number by number, exactly, except
times, memory and build descriptions. What the new build adds (a dataset, a JSON member, a
setting in the resolved configuration that the old one did not have) is listed as ADDED, not as
a difference: a new feature's outputs, the old results unchanged. Checkpoints are compared through what a restart from them
writes, not as files (their layout may change with the code). Prints every difference, exit 1
when there is one."""
import json
import sys
from pathlib import Path

import h5py
import numpy as np

# Keys and names whose values depend on the build or the clock, not on the results.
VOLATILE = ("command_line", "time_s", "seconds", "memory", "peak", "rss", "commit", "date", "created", "host",
            "version", "compiler", "build", "provenance", "wall", "mlups", "elapsed", "threads_used")
# perm --json members that hold the phase times and the packing's path.
JSON_VOLATILE = ("times", "file")
SKIP_FILES = ("_checkpoint.h5", ".out", "bench.csv", ".log", ".xdmf")


def volatile(name):
    n = name.lower()
    return any(v in n for v in VOLATILE)


def compare_json(a, b, path, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if volatile(k) or k in JSON_VOLATILE:
                continue
            if k not in a:
                ADDED.append(f"{path}.{k}")
                continue
            if k not in b:
                out.append(f"{path}.{k}: only in old")
                continue
            compare_json(a[k], b[k], f"{path}.{k}", out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} vs {len(b)} items")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json(x, y, f"{path}[{i}]", out)
    elif a != b and not (a != a and b != b):  # equal NaNs are equal
        out.append(f"{path}: {a!r} vs {b!r}")


def as_text(v):
    """A string attribute or dataset value as str, whether HDF5 stored it with a fixed length
    (h5py gives bytes; what pore2field writes since 2026-12) or a variable one (str; before)."""
    return v.decode() if isinstance(v, (bytes, np.bytes_)) else v


def attrs_of(obj):
    return {k: as_text(obj.attrs[k]) for k in obj.attrs if not volatile(k)}


def same_value(x, y):
    x, y = np.asarray(x), np.asarray(y)
    if x.shape != y.shape or x.dtype != y.dtype:
        return False
    if x.dtype.kind in "fc":
        return x.tobytes() == y.tobytes()
    return bool(np.array_equal(x, y))


ADDED = []


def settings_added(x, y, where):
    """True when the new resolved configuration is the old one with lines added (new settings
    at their defaults); the added lines go to ADDED. The comments after a value (its unit, the
    allowed names) are documentation, not settings: they are left out of the comparison."""
    text = lambda v: [line.split("  # ")[0].rstrip() for line in (v.decode() if isinstance(v, bytes) else str(v)).splitlines()]
    old, new = text(x), text(y)
    it = iter(new)
    if not all(any(line == n for n in it) for line in old):  # old is a subsequence of new
        return False
    extra = [n.strip() for n in new if n not in old]
    ADDED.append(f"{where}: {', '.join(extra)}")
    return True


def compare_h5(fa, fb, rel, out):
    with h5py.File(fa, "r") as a, h5py.File(fb, "r") as b:
        names_a, names_b = [], []
        a.visit(names_a.append)
        b.visit(names_b.append)
        for n in sorted(set(names_a) - set(names_b)):
            out.append(f"{rel}:/{n}: only in old")
        for n in sorted(set(names_b) - set(names_a)):
            ADDED.append(f"{rel}:/{n}")
        objs = [("", a, b)] + [(n, a[n], b[n]) for n in sorted(set(names_a) & set(names_b))]
        for n, x, y in objs:
            if volatile(n):
                continue
            ax, ay = attrs_of(x), attrs_of(y)
            for k in sorted(set(ax) | set(ay)):
                if k not in ax or k not in ay or not same_value(ax[k], ay[k]):
                    out.append(f"{rel}:/{n}@{k}: {ax.get(k)!r} vs {ay.get(k)!r}")
            if isinstance(x, h5py.Dataset) and isinstance(y, h5py.Dataset):
                if n.endswith("resolved_config") and settings_added(x[()], y[()], f"{rel}:/{n}"):
                    continue
                if not same_value(as_text(x[()]), as_text(y[()])):
                    out.append(f"{rel}:/{n}: data differ (shape {x.shape} vs {y.shape})")


def main(old, new):
    old, new = Path(old), Path(new)
    diffs, compared = [], 0
    files_a = {p.relative_to(old) for p in old.rglob("*") if p.is_file()}
    files_b = {p.relative_to(new) for p in new.rglob("*") if p.is_file()}
    for rel in sorted(files_a ^ files_b, key=str):
        if not str(rel).endswith(SKIP_FILES):
            diffs.append(f"{rel}: only in {'old' if rel in files_a else 'new'}")
    for rel in sorted(files_a & files_b, key=str):
        s = str(rel)
        if s.endswith(SKIP_FILES):
            continue
        pa, pb = old / rel, new / rel
        compared += 1
        if s.endswith((".txt", ".csv")):
            if pa.read_bytes() != pb.read_bytes():
                diffs.append(f"{rel}: bytes differ")
        elif s.endswith(".h5"):
            compare_h5(pa, pb, rel, diffs)
        elif s.endswith(".json"):
            compare_json(json.loads(pa.read_text()), json.loads(pb.read_text()), s, diffs)
        else:
            compared -= 1
    for d in ADDED:
        print("ADDED", d)
    for d in diffs:
        print("DIFF", d)
    print(f"{compared} files compared, {len(diffs)} differences")
    if compared == 0:
        print("nothing compared")
        return 1
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
