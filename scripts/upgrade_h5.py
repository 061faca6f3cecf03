#!/usr/bin/python3
"""Rewrites pore2field HDF5 files written before 2026-12 in the format read today.

    /usr/bin/python3 scripts/upgrade_h5.py FILE.h5 [FILE.h5 ...]

Older files hold variable-length strings (the `units` attributes, the metadata), which pore2field
no longer reads: their bytes live in the file's global heap, which has no checksum, and HDF5 1.10
crashes on a damaged heap entry instead of reporting it. This script copies every group, dataset
and attribute into a new file with
  - fixed-length UTF-8 strings,
  - the HDF5 1.10 file format (checksums on all metadata),
  - non-empty arrays in chunks with the Fletcher-32 checksum,
and replaces the file atomically (the old one is kept as FILE.h5.bak). Values are copied bit for
bit. A file that needs no change is left alone. Exit 0 when every file was upgraded or already
current, 1 otherwise.
"""
import os
import sys

import h5py
import numpy as np


def fixed(value):
    """A Python or variable-length string as a fixed-length UTF-8 numpy bytes value."""
    if isinstance(value, bytes):
        data = value
    else:
        data = str(value).encode("utf-8")
    return np.array(data if data else b"\0", dtype=h5py.string_dtype("utf-8", max(len(data), 1)))


def is_variable_string(dtype):
    info = h5py.check_string_dtype(dtype)
    return info is not None and info.length is None


def copy_attributes(src, dst):
    for name, value in src.attrs.items():
        if is_variable_string(src.attrs.get_id(name).dtype):
            dst.attrs[name] = fixed(value)
        else:
            dst.attrs.create(name, value, dtype=src.attrs.get_id(name).dtype)


def copy_dataset(name, src, dst_group):
    if is_variable_string(src.dtype):
        dst = dst_group.create_dataset(name, data=fixed(src.asstr()[()]))
    elif src.shape and src.size > 0:
        rows = max(1, (4 << 20) // max(1, (src.size // src.shape[0]) * src.dtype.itemsize))
        chunks = (min(src.shape[0], rows),) + tuple(src.shape[1:])
        dst = dst_group.create_dataset(name, data=src[()], dtype=src.dtype, chunks=chunks,
                                       fletcher32=True)
    else:
        dst = dst_group.create_dataset(name, data=src[()], dtype=src.dtype)
    copy_attributes(src, dst)


def copy_group(src, dst):
    copy_attributes(src, dst)
    for name, item in src.items():
        if isinstance(item, h5py.Group):
            copy_group(item, dst.create_group(name))
        elif isinstance(item, h5py.Dataset):
            copy_dataset(name, item, dst)


def needs_upgrade(f):
    found = []

    def visit(obj):
        if any(is_variable_string(obj.attrs.get_id(a).dtype) for a in obj.attrs):
            found.append(obj.name)
        if isinstance(obj, h5py.Dataset) and is_variable_string(obj.dtype):
            found.append(obj.name)

    visit(f)
    f.visititems(lambda _name, obj: visit(obj))
    return bool(found)


def upgrade(path):
    with h5py.File(path, "r") as src:
        if not needs_upgrade(src):
            print(f"{path}: already current")
            return
        tmp = f"{path}.upgrade.{os.getpid()}"
        with h5py.File(tmp, "w", libver=("v110", "v110")) as dst:
            copy_group(src, dst)
    os.replace(path, path + ".bak")
    os.replace(tmp, path)
    print(f"{path}: upgraded (the old file is {path}.bak)")


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    status = 0
    for path in argv[1:]:
        try:
            upgrade(path)
        except (OSError, KeyError, ValueError) as e:
            print(f"{path}: {e}", file=sys.stderr)
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
