#!/usr/bin/env python3
"""Figures of a phigamma ensemble file: <G(P)> with its fits, the G_f / G_r split, p_up(P),
the families' G(P), the distribution of eta and the Delta G - Delta U scatter of network changes.

Usage:  /usr/bin/python3 apps/plot_ensemble.py ENSEMBLE.h5 -o OUT_PREFIX [--title TEXT]
        [--families K]
Writes OUT_PREFIX.png and OUT_PREFIX.pdf. Needs only matplotlib, numpy and h5py.

The panels follow Sec. III C-E of the seed paper (Zhang et al., arXiv:2105.11648):
(a) <G>/<G0> vs P with the fits <G> = G0 + b P^chi / (1 + c P^(chi - beta)) and the c = 0 form,
    error bars the standard error over seeds (Fig. 8); (b) <G_f> and <G_r>, the family and
    rearrangement parts of <G> (Fig. 9), with their medians dotted; (c) p_up(P), the fraction of seeds whose family at P has
    G increasing with P (eta > 0), and the fraction whose family is upward curved (Fig. 10);
    (d) G vs P along the first K families of the lowest pressures (eta > 0 solid, < 0 dashed)
    (Fig. 4); (e) the distribution of eta and eta' over all families (Fig. 5);
    (f) Delta G vs Delta U of the network changes, point and jump changes apart (Fig. 7).
File layout: README.md, "Ensemble file". Bad input prints one line "error: ..." and exits 1.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_map import InputError, attribute, dataset, save, text  # noqa: E402
import h5py  # noqa: E402
import numpy as np  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def fit_curve(group, P):
    """The fitted form on P, or None if the fit is not valid."""
    a = group.attrs
    if not int(a.get("valid", 0)):
        return None
    G0, b, chi = float(a["G0"]), float(a["b"]), float(a["chi"])
    if int(a["crossover"]):
        c, beta = float(a["c"]), float(a["beta"])
        return G0 + b * P**chi / (1 + c * P**(chi - beta))
    return G0 + b * P**chi


def read_families(f, limit):
    """(P, G, eta) of the samples of the lowest-pressure families of each seed, up to `limit`."""
    out = []
    seeds = f["seeds"]
    for s in dataset(seeds, "order"):
        seed = seeds[str(int(s))]
        fams = seed.get("families")
        if fams is None:
            continue
        kinds = [text(k) for k in dataset(seed["events"], "kind")] if "events" in seed else []
        for fid in sorted(fams, key=int):
            g = fams[fid]
            smp = g["samples"]
            P, G = np.asarray(dataset(smp, "P")), np.asarray(dataset(smp, "G"))
            end = int(g.attrs.get("end_event", -1))
            if 0 <= end < len(kinds) and kinds[end] == "instability":
                P, G = P[:-1], G[:-1]  # the fold state: G diverges there (lambda_min -> 0)
            if P.size >= 2 and np.isfinite(float(g.attrs.get("eta", np.nan))):
                out.append((float(np.min(P)), P, G, float(g.attrs["eta"])))
    out.sort(key=lambda t: t[0])
    return out[:limit]


def make_figure(path, n_families, title):
    with h5py.File(path, "r") as f:
        st = f.get("statistics")
        if not isinstance(st, h5py.Group):
            raise InputError(f"'{path}' has no /statistics group: not an ensemble file")
        P = np.asarray(dataset(st, "P"))
        G, G_err = np.asarray(dataset(st, "G")), np.asarray(dataset(st, "G_err"))
        G_f, G_r = np.asarray(dataset(st, "G_f")), np.asarray(dataset(st, "G_r"))
        st_median = {k: np.asarray(st[k]) for k in ("G_f_median", "G_r_median") if k in st}
        p_up, p_curv = np.asarray(dataset(st, "p_up")), np.asarray(dataset(st, "p_upward_curvature"))
        G0 = float(attribute(st, "G0"))
        fits = [(fit_curve(st["fit"], P), "full form"), (fit_curve(st["fit_c0"], P), "c = 0")]
        fam = st["families"]
        eta = np.asarray(dataset(fam, "eta"))
        eta_na = np.asarray(dataset(fam, "eta_nonaffine"))
        ev = st["events"]
        eP, dU, dG = (np.asarray(dataset(ev, k)) for k in ("P", "dU", "dG"))
        point = np.asarray(dataset(ev, "point")).astype(bool)
        lo, hi = float(attribute(st, "window_lo")), float(attribute(st, "window_hi"))
        jump_fraction = float(attribute(st, "jump_fraction"))
        families = read_families(f, n_families)
        cfg = text(f["config"].attrs["json"])
    scale = G0 if np.isfinite(G0) and G0 > 0 else 1.0
    fig, ax = plt.subplots(2, 3, figsize=(15, 9))
    a = ax[0, 0]
    ok = np.isfinite(G) & (G > 0)
    a.errorbar(P[ok], G[ok] / scale, yerr=G_err[ok] / scale, fmt="o", ms=4, label="<G>")
    for curve, label in fits:
        if curve is not None:
            a.plot(P, curve / scale, "-", label=f"fit, {label}")
    a.set_xscale("log")
    a.set_yscale("log")
    a.set_xlabel("P")
    a.set_ylabel("<G> / <G0>" if scale != 1.0 else "<G>")
    a.legend(fontsize=8)
    a.set_title("(a) mean shear modulus")
    a = ax[0, 1]
    a.plot(P, G, "o-", ms=3, label="<G>")
    a.plot(P, G_f, "s-", ms=3, label="<G_f> (families)")
    a.plot(P, G_r, "^-", ms=3, label="<G_r> (rearrangements)")
    if "G_f_median" in st_median:
        a.plot(P, st_median["G_f_median"], "s:", ms=2, color="C1", label="median G_f")
        a.plot(P, st_median["G_r_median"], "^:", ms=2, color="C2", label="median G_r")
    a.set_xscale("log")
    a.set_xlabel("P")
    a.set_ylabel("modulus")
    a.legend(fontsize=8)
    a.set_title("(b) G = G_f + G_r")
    a = ax[0, 2]
    a.plot(P, p_up, "o-", ms=3, label="p_up (eta > 0)")
    a.plot(P, p_curv, "s--", ms=3, label="upward curved")
    a.set_xscale("log")
    a.set_ylim(-0.02, 1.02)
    a.set_xlabel("P")
    a.set_ylabel("fraction of seeds")
    a.legend(fontsize=8)
    a.set_title("(c) p_up(P)")
    a = ax[1, 0]
    for _, fp, fg, e in families:
        order = np.argsort(fp)
        a.plot(fp[order], fg[order], "-" if e > 0 else "--", lw=0.8, color="C0" if e > 0 else "C3")
    a.set_xscale("log")
    if families:
        allG = np.concatenate([t[2] for t in families])
        allG = allG[np.isfinite(allG)]
        if allG.size:
            lo_G, hi_G = np.percentile(allG, [2, 98])
            pad = 0.1 * (hi_G - lo_G) + 1e-12
            a.set_ylim(lo_G - pad, hi_G + pad)
    a.set_xlabel("P")
    a.set_ylabel("G (2-98 % range shown)")
    n_pos = sum(1 for t in families if t[3] > 0)
    a.set_title(f"(d) {len(families)} lowest-P families: {n_pos} with eta > 0")
    a = ax[1, 1]
    for x, label in ((eta, "eta"), (eta_na, "eta'")):
        x = x[np.isfinite(x)]
        if x.size:
            v = np.sign(x) * np.log10(1 + np.abs(x))
            a.hist(v, bins=40, histtype="step", label=f"{label}: {np.mean(x > 0):.0%} > 0 of {x.size}")
    a.set_xlabel("sign(eta) log10(1 + |eta|)")
    a.set_ylabel("families")
    a.legend(fontsize=8)
    a.set_title("(e) distribution of eta")
    a = ax[1, 2]
    w = (eP > lo) & (eP < hi)
    if not np.any(w):
        w = np.ones_like(point)
        where = "all P"
    else:
        where = f"{lo:g} < P < {hi:g}"
    for sel, label, c in ((w & point, "point", "C0"), (w & ~point, "jump", "C3")):
        a.scatter(np.abs(dU[sel]) + 1e-30, dG[sel], s=8, c=c, label=f"{label} ({np.sum(sel)})")
    a.set_xscale("log")
    a.set_yscale("symlog", linthresh=1e-6)
    a.set_xlabel("|Delta U| (1e-30 added)")
    a.set_ylabel("Delta G")
    a.legend(fontsize=8)
    a.set_title(f"(f) changes, {where}: {jump_fraction:.3f} jumps", fontsize=10)
    fig.suptitle(title or cfg, fontsize=9)
    fig.tight_layout()
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("ensemble", help="ensemble file (HDF5, from phigamma ensemble)")
    ap.add_argument("-o", "--output", required=True, help="output prefix: writes PREFIX.png and PREFIX.pdf")
    ap.add_argument("--families", type=int, default=60, help="families drawn in panel (d)")
    ap.add_argument("--title", help="figure title")
    args = ap.parse_args(argv)
    try:
        if not os.path.exists(args.ensemble):
            raise InputError(f"no such file '{args.ensemble}'")
        out_dir = os.path.dirname(os.path.abspath(args.output))
        if not os.path.isdir(out_dir):
            raise InputError(f"output directory '{out_dir}' does not exist")
        fig = make_figure(args.ensemble, args.families, args.title)
        save(fig, args.output, dpi=150)
    except InputError as e:
        print(f"error: {e}".splitlines()[0], file=sys.stderr)
        return 1
    except Exception as e:  # malformed content: still one line
        print(f"error: {args.ensemble}: {type(e).__name__}: {e}".splitlines()[0], file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
