#!/usr/bin/env python3
"""Write a tiny synthetic Map file (docs/FORMATS.md, "Map file") for testing apps/plot_map.py.

Usage:  /usr/bin/python3 tests/figures/make_synthetic_map.py OUT.h5 [--shape disk|circulo-line]
            [--no-events] [--no-families] [--fixed-strings] [--packing FILE]

The map is made up, not computed: a jamming line phi_J(gamma) of two parabolic families, family 0
upward on 0 <= gamma <= 0.4 and family 1 downward on 0.4 < gamma <= 1, with a jump change between
them (event 0) and a point change inside the jammed region at P ~ 1e-3 (event 1), and
P = c(gamma) (phi - phi_J(gamma)) above the line (linear springs: P grows linearly from jamming).
The packings stored as event states are real N = 6 jammed states written by this project's
`phigamma jam` (commands below) or, with --packing, the packing at /packing of FILE; they are not
the states of the made-up map, only something realistic to draw.
"""

import argparse
import sys

import h5py
import numpy as np

# phigamma jam --N 6 --R 2 --P 1e-7 --seed 3 --gamma 0.4   (phi = 0.86682, 16 contacts)
CIRCULO_JUMP = dict(
    L=4.276697062952723, gamma=0.4, phi=0.866824290327382,
    x=[3.0382168161422083, 4.0365766469121125, 2.612886890391351, 3.7501038012844763,
       0.04479920623020197, 1.3996505501509544],
    y=[0.617110552252973, 1.6750973711784751, 2.0696910658769103, 3.3130927310051796,
       -0.46555444254080003, 0.9989641888616065],
    theta=[2.0288474646821597, -1.9260697955401265, 3.1223184137088498, -3.0677486990316063,
           -1.8635099269003788, -0.9682423152206793])
# phigamma jam --N 6 --R 2 --P 1e-3 --seed 2 --gamma 0.7   (phi = 0.86381, 17 contacts)
CIRCULO_POINT = dict(
    L=4.284149620847418, gamma=0.7, phi=0.8638111185509658,
    x=[2.3623772842070134, 5.662534659279622, 4.404634531239577, 2.578660529965207,
       3.0632301840946408, 0.05838061164986063],
    y=[-0.228933451858305, 2.5638860221647684, 2.63752772740984, 1.473632346847002,
       3.5761088098350586, 0.8952736134503451],
    theta=[-3.162984802277789, 1.7938305053790886, -1.875780691438313, -2.3495923684746054,
           0.5200166900234512, 0.4053886438491563])
# phigamma jam --N 6 --R 1 --P 1e-7 --seed 1 --gamma 0.2   (phi = 0.80847, 11 contacts)
DISK = dict(
    L=2.9371041346051543, gamma=0.2, phi=0.8084704630397348,
    x=[2.180989022155305, 2.338066217140173, 1.7592628567407944, 0.3935868820544518,
       0.7666383311694178, 2.308760908479818],
    y=[3.2392948538074653, -0.36543393368503047, 2.332571731032755, 0.308877569361342,
       1.6582598507449924, 1.2657772115949963],
    theta=[0.0] * 6)

GAMMA_JUMP = 0.4


def phi_jamming(gamma, base):
    """Made-up jamming line: upward parabola (family 0), jump down to a downward one (family 1)."""
    gamma = np.asarray(gamma, float)
    up = base + 0.0738 * gamma ** 2
    down = base + 0.0075 - 0.05 * (gamma - 0.75) ** 2
    return np.where(gamma <= GAMMA_JUMP, up, down), np.where(gamma <= GAMMA_JUMP, 0, 1)


def stiffness(gamma):
    """c(gamma) in P = c (phi - phi_J): varies with gamma so contours are not copies of the line."""
    return 0.7 * (1.0 + 0.3 * np.sin(2 * np.pi * np.asarray(gamma, float)))


def packing_arrays(shape, packing_file):
    """Sizes, positions and box of the states to store: embedded, or from a packing file."""
    if packing_file:
        with h5py.File(packing_file, "r") as f:
            g = f["packing"]
            p = {k: g[k][()] for k in ("x", "y", "theta", "sigma", "half_length")}
            p.update({k: g.attrs[k] for k in ("L", "gamma", "aspect_ratio", "epsilon")})
            p["shape"] = g.attrs["shape"]
            p["shape"] = p["shape"].decode() if isinstance(p["shape"], bytes) else str(p["shape"])
            p["phi"] = g.attrs.get("phi", np.nan)
        return [p, p]
    states = [DISK, DISK] if shape == "disk" else [CIRCULO_JUMP, CIRCULO_POINT]
    R = 1.0 if shape == "disk" else 2.0
    sigma = np.array([1.0] * 3 + [1.4] * 3)
    out = []
    for s in states:
        p = {k: np.asarray(s[k], float) for k in ("x", "y", "theta")}
        p.update(L=s["L"], gamma=s["gamma"], phi=s["phi"], aspect_ratio=R, epsilon=1.0,
                 shape=shape, sigma=sigma, half_length=(R - 1) * sigma / 2)
        out.append(p)
    return out


def string_attr(obj, name, value, fixed):
    if fixed:
        obj.attrs.create(name, np.bytes_(value.encode()))
    else:
        obj.attrs[name] = value


def string_dataset(group, name, values, fixed):
    if fixed:
        width = max([len(v) for v in values] + [1])
        group.create_dataset(name, data=np.array([v.encode() for v in values], dtype=f"S{width}"))
    else:
        group.create_dataset(name, data=values, dtype=h5py.string_dtype())


def write_packing(group, p, fixed):
    """A packing group in the layout of FORMATS.md, "Packing file"."""
    group.attrs["N"] = np.int64(len(p["x"]))
    string_attr(group, "shape", p["shape"], fixed)
    for k in ("aspect_ratio", "L", "gamma", "epsilon", "phi"):
        group.attrs[k] = np.float64(p[k])
    for k in ("x", "y", "theta", "sigma", "half_length"):
        group.create_dataset(k, data=np.asarray(p[k], float))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("output")
    ap.add_argument("--shape", choices=("circulo-line", "disk"), default="circulo-line")
    ap.add_argument("--no-events", action="store_true", help="write an empty /events")
    ap.add_argument("--no-families", action="store_true",
                    help="no /families; jamming line families all -1")
    ap.add_argument("--fixed-strings", action="store_true", help="fixed-length string attributes")
    ap.add_argument("--packing", help="take the event states from /packing of this file")
    a = ap.parse_args(argv)
    states = packing_arrays(a.shape, a.packing)
    shape = states[0]["shape"]
    base = 0.80 if shape == "disk" else 0.855
    gamma = np.linspace(0.0, 1.0, 101)
    phi = np.linspace(base - 0.004, base + 0.026, 121)
    phi_J, family_J = phi_jamming(gamma, base)
    excess = phi[None, :] - phi_J[:, None]
    P = np.where(excess > 0, stiffness(gamma)[:, None] * excess, 0.0)  # n_gamma x n_phi
    family = np.where(excess > 0, family_J[:, None], -1).astype(np.int64)
    if a.no_families:
        family_J = np.full_like(family_J, -1)
    fixed = a.fixed_strings

    with h5py.File(a.output, "w") as f:
        f.attrs["program"] = "tests/figures/make_synthetic_map.py (synthetic test data)"
        f.attrs["command_line"] = " ".join(sys.argv)
        f.create_dataset("grid/phi", data=phi)
        f.create_dataset("grid/gamma", data=gamma)
        f.create_dataset("P", data=P)
        f.create_dataset("family", data=family)

        line = f.create_group("jamming_line")
        line.create_dataset("gamma", data=gamma)
        line.create_dataset("phi", data=phi_J)
        line.create_dataset("family", data=family_J.astype(np.int64))
        s = states[0]
        n = len(s["x"])
        for k in ("x", "y", "theta"):
            line.create_dataset(k, data=np.tile(np.asarray(s[k], float), (gamma.size, 1)))
        line.create_dataset("L", data=np.full(gamma.size, float(s["L"])))
        line.create_dataset("sigma", data=np.asarray(s["sigma"], float))
        line.create_dataset("half_length", data=np.asarray(s["half_length"], float))
        line.attrs["N"] = np.int64(n)
        string_attr(line, "shape", shape, fixed)
        line.attrs["aspect_ratio"] = np.float64(s["aspect_ratio"])
        line.attrs["epsilon"] = np.float64(s["epsilon"])

        # events: 0 = jump change at the end of family 0, 1 = point change inside the jammed region
        g_ev = np.array([GAMMA_JUMP, 0.7])
        P_ev = np.array([1e-7, 1e-3])
        phi_ev = phi_jamming(g_ev, base)[0] + P_ev / stiffness(g_ev)
        phi_after = phi_jamming(g_ev + [1e-9, 0.0], base)[0] + P_ev / stiffness(g_ev)
        ev = f.create_group("events")
        rows = 0 if a.no_events else 2
        string_dataset(ev, "kind", ["instability", "contact_close"][:rows], fixed)
        string_dataset(ev, "change", ["jump", "point"][:rows], fixed)
        for k, v in (("gamma", g_ev), ("phi", phi_ev), ("P", P_ev), ("dU", [-2e-8, 0.0]),
                     ("dSigma", [-3e-6, 0.0]), ("dG", [-0.01, 0.002]),
                     ("dphi", phi_after - phi_ev), ("gamma_after", g_ev),
                     ("phi_after", phi_after)):
            ev.create_dataset(k, data=np.asarray(v, float)[:rows])
        for k in range(rows):
            write_packing(ev.create_group(f"states/{k}/before"), states[k], fixed)
            write_packing(ev.create_group(f"states/{k}/after"), states[k], fixed)

        fams = f.create_group("families")
        if not a.no_families:
            for fid, (cls, curv, lo, hi, start, end) in enumerate(
                    (("upward", 2 * 0.0738, 0.0, GAMMA_JUMP, -1, 0),
                     ("downward", -2 * 0.05, GAMMA_JUMP + 0.01, 1.0, 0, -1))):
                g = fams.create_group(str(fid))
                string_attr(g, "signature", f"synthetic-network-{fid}", fixed)
                string_attr(g, "class", cls, fixed)
                g.attrs["curvature"] = np.float64(curv)
                string_attr(g, "path", "pressure", fixed)
                g.attrs["start_event"] = np.int64(start if not a.no_events else -1)
                g.attrs["end_event"] = np.int64(end if not a.no_events else -1)
                gs = np.linspace(lo, hi, 9)
                ps = phi_jamming(gs, base)[0] + 1e-7 / stiffness(gs)
                smp = g.create_group("samples")
                for k, v in (("gamma", gs), ("phi", ps), ("P", np.full(9, 1e-7)),
                             ("U", np.full(9, 1e-13)), ("Sigma", 1e-8 * np.ones(9)),
                             ("G", np.full(9, 0.05)), ("G_affine", np.full(9, 0.2)),
                             ("G_nonaffine", np.full(9, 0.15)), ("G1", np.full(9, 0.05)),
                             ("G2", np.zeros(9)), ("G3", np.zeros(9))):
                    smp.create_dataset(k, data=np.asarray(v, float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
