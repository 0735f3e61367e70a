#!/usr/bin/python3
"""Compares two HDF5 files bit for bit: every dataset (shape, type and bytes) and, with
--attributes, every attribute. Prints each difference and exits 1 if there is one.

    /usr/bin/python3 scripts/h5_identical.py A.h5 B.h5 [--attributes] [--ignore NAME]...

Datasets or attributes present in only one file are differences too, except names given
with --ignore (matched against the full path, e.g. /summary@status or /timeseries@density).
Used for the architecture issue's "run.h5 bit-identical before and after" check.
"""
import argparse
import sys

import h5py
import numpy as np


def items(f, with_attributes):
    out = {}

    def visit(name, obj):
        path = "/" + name
        if isinstance(obj, h5py.Dataset):
            out[path] = ("dataset", obj)
        if with_attributes:
            for key in obj.attrs:
                out[path + "@" + key] = ("attribute", obj.attrs[key])

    if with_attributes:
        for key in f.attrs:
            out["/@" + key] = ("attribute", f.attrs[key])
    f.visititems(visit)
    return out


def same(a, b):
    if isinstance(a, h5py.Dataset):
        if a.shape != b.shape or a.dtype != b.dtype:
            return False
        x, y = a[()], b[()]
    else:
        x, y = a, b
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype != y.dtype or x.shape != y.shape:
        return False
    if x.dtype.kind in "fiub":
        return x.tobytes() == y.tobytes()
    return bool(np.all(x == y))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--attributes", action="store_true", help="compare attributes too")
    p.add_argument("--ignore", action="append", default=[], help="a path to leave out (repeatable)")
    args = p.parse_args()
    with h5py.File(args.a, "r") as fa, h5py.File(args.b, "r") as fb:
        ia, ib = items(fa, args.attributes), items(fb, args.attributes)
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
