"""Compare two HDF5 files: every group, dataset and attribute (NaN equal to NaN), except the root
attributes that name the run (date, command_line, git_hash). Exit 0 if they are the same, 1 with
the differences listed otherwise. Usage: compare_h5.py A.h5 B.h5"""
import sys

import h5py
import numpy as np

RUN_ATTRIBUTES = {"date", "command_line", "git_hash"}


def same(x, y):
    x, y = np.asarray(x), np.asarray(y)
    if x.shape != y.shape or x.dtype.kind != y.dtype.kind:
        return False
    if x.dtype.kind == "f":
        return np.array_equal(x, y, equal_nan=True)
    return np.array_equal(x, y)


def differences(a, b):
    out = []

    def attributes(name, x, y):
        for k in set(x.attrs) | set(y.attrs):
            if name == "/" and k in RUN_ATTRIBUTES:
                continue
            if k not in x.attrs or k not in y.attrs or not same(x.attrs[k], y.attrs[k]):
                out.append(f"{name} attribute {k}")

    attributes("/", a, b)
    names = set()
    a.visit(names.add)
    b.visit(names.add)
    for name in sorted(names):
        if name not in a or name not in b:
            out.append(f"{name}: only in {'the first' if name in a else 'the second'} file")
            continue
        x, y = a[name], b[name]
        if isinstance(x, h5py.Dataset) != isinstance(y, h5py.Dataset):
            out.append(f"{name}: dataset in one file, group in the other")
            continue
        attributes(name, x, y)
        if isinstance(x, h5py.Dataset) and not same(x[()], y[()]):
            out.append(f"{name}: values differ")
    return out


def main():
    with h5py.File(sys.argv[1], "r") as a, h5py.File(sys.argv[2], "r") as b:
        diff = differences(a, b)
    for d in diff[:20]:
        print(d)
    if diff:
        print(f"{len(diff)} differences")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
