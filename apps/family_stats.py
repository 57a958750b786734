#!/usr/bin/env python3
"""Family statistics of issue 4, informative item 6, from family files (FORMATS "Family file").

Usage: family_stats.py 'SHEAR_GLOB' 'COMPRESSION_GLOB'
  SHEAR_GLOB        family files of fixed-pressure shear paths (phigamma family --follow gamma)
  COMPRESSION_GLOB  family files of compressions (phigamma family --follow phi --to-pressure ...)
Prints the upward / downward counts of the shear families, and for compression families with a
G = G0 + eta P fit over >= 3 samples and a curvature class: the fraction with eta > 0 and the
fraction with sign(eta) = -sign(d2phi/dgamma2), overall and for low-pressure families (P_min < 1e-5).
"""
import glob
import sys

import h5py
import numpy as np


def families(path):
    out = []
    with h5py.File(path, "r") as f:
        for k in f["families"]:
            g = f["families"][k]
            a = g.attrs
            cls = a["class"]
            out.append(dict(cls=cls.decode() if isinstance(cls, bytes) else str(cls),
                            curv=float(a["curvature"]), eta=float(a["eta"]),
                            n=len(g["samples"]["P"]), P_min=float(a["P_min"])))
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit("error: usage: family_stats.py 'SHEAR_GLOB' 'COMPRESSION_GLOB'")
    shear_files, comp_files = sorted(glob.glob(sys.argv[1])), sorted(glob.glob(sys.argv[2]))
    if not shear_files and not comp_files:
        sys.exit("error: no family files match")
    shear = [x for p in shear_files for x in families(p)]
    comp = [x for p in comp_files for x in families(p)]
    up = sum(x["cls"] == "upward" for x in shear)
    down = sum(x["cls"] == "downward" for x in shear)
    print(f"shear: {len(shear)} families from {len(shear_files)} paths: {up} upward, {down} downward, "
          f"{len(shear) - up - down} undetermined")
    fit = [x for x in comp if np.isfinite(x["eta"]) and x["n"] >= 3 and np.isfinite(x["curv"])]
    for name, sel in (("all", fit), ("P_min < 1e-5", [x for x in fit if x["P_min"] < 1e-5])):
        pos = sum(x["eta"] > 0 for x in sel)
        agree = sum(np.sign(x["eta"]) == -np.sign(x["curv"]) for x in sel)
        n = max(1, len(sel))
        print(f"compression ({name}): {len(sel)} fitted families of {len(comp)} from {len(comp_files)} paths: "
              f"eta > 0 in {pos} ({pos / n:.2f}), sign(eta) = -sign(curvature) in {agree} ({agree / n:.2f})")


if __name__ == "__main__":
    main()
