#!/usr/bin/env python3
"""Mean P_end of the lowest-pressure families over many map files (issue 5, item 3).

Usage: /usr/bin/python3 apps/p_end_ratio.py 'DISK_MAPS_GLOB' 'CIRCULO_MAPS_GLOB'

P_end of a map column (/columns/P_end) is the pressure at which the family on the jamming line ends
under compression at that strain (NaN if it survives to the top of the grid); each map's mean over
its complete columns is one sample, and the ratio of the two seed means is printed.
"""
import glob
import sys

import h5py
import numpy as np


def seed_means(pattern):
    means, surviving = [], 0
    for path in sorted(glob.glob(pattern)):
        with h5py.File(path, "r") as f:
            p_end = f["columns/P_end"][:]
            complete = np.array([len(m) == 0 for m in f["columns/message"][:]])
        finite = np.isfinite(p_end) & complete
        surviving += int(np.sum(~np.isfinite(p_end) & complete))
        if finite.any():
            means.append(p_end[finite].mean())
    return np.array(means), surviving


def main():
    if len(sys.argv) != 3:
        print("error: usage: p_end_ratio.py 'DISK_MAPS_GLOB' 'CIRCULO_MAPS_GLOB'", file=sys.stderr)
        return 1
    stats = []
    for label, pattern in zip(("disks", "circulo-lines"), sys.argv[1:]):
        m, surviving = seed_means(pattern)
        if len(m) == 0:
            print(f"error: no usable map files match '{pattern}'", file=sys.stderr)
            return 1
        stats.append(m.mean())
        print(f"{label}: {len(m)} maps, <P_end> = {m.mean():.4e} +- {m.std(ddof=1) / np.sqrt(len(m)) if len(m) > 1 else 0:.1e}"
              f" (columns whose family survives to phi_max, left out: {surviving})")
    print(f"ratio disks / circulo-lines = {stats[0] / stats[1]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
