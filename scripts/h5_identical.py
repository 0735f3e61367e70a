#!/usr/bin/python3
"""Compares two HDF5 files bit for bit: every dataset (shape, type and bytes) and, with
--attributes, every attribute. Prints each difference and exits 1 if there is one.

    /usr/bin/python3 scripts/h5_identical.py A.h5 B.h5 [--attributes] [--ignore NAME]...

Datasets or attributes present in only one file are differences too, except names given
with --ignore (matched against the full path, e.g. /summary@status or /timeseries@density).
Used for the architecture issue's "run.h5 bit-identical before and after" check.
"""
import argparse
import hashlib
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def fingerprint(value):
    """(type, shape, what must be equal): for numbers a digest of the bytes, so that a
    file's datasets are not all held at once; otherwise the values, compared with ==."""
    x = np.asarray(value)
    if x.dtype.kind in "fiub":
        return x.dtype, x.shape, hashlib.sha256(x.tobytes()).digest()
    return x.dtype, x.shape, x


def items(path, with_attributes):
    """{name: (kind, fingerprint)}: '/group/dataset', and with attributes '/group@key'."""
    out = {}
    for name, value, attrs in gouge.walk(path):
        if value is not None:
            out[name] = ("dataset", fingerprint(value))
        if with_attributes:
            for key, attribute in attrs.items():
                out[name + "@" + key] = ("attribute", fingerprint(attribute))  # the root's: '/@key'
    return out


def same(a, b):
    if a[0] != b[0] or a[1] != b[1]:
        return False
    if a[0].kind in "fiub":
        return a[2] == b[2]
    return bool(np.all(a[2] == b[2]))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--attributes", action="store_true", help="compare attributes too")
    p.add_argument("--ignore", action="append", default=[], help="a path to leave out (repeatable)")
    args = p.parse_args()
    try:
        ia, ib = items(args.a, args.attributes), items(args.b, args.attributes)
    except gouge.FormatError as e:
        sys.exit(f"h5_identical.py: {e}")
    differences = 0
    for name in sorted(set(ia) | set(ib)):
        if name in args.ignore:
            continue
        if name not in ia or name not in ib:
            print(f"only in {args.a if name in ia else args.b}: {name}")
            differences += 1
        elif not same(ia[name][1], ib[name][1]):
            print(f"differs: {name}")
            differences += 1
    datasets = sum(1 for v in ia.values() if v[0] == "dataset")
    print(f"{datasets} datasets compared, {differences} differences")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
