#!/usr/bin/env python3
"""Figure of a phigamma Map file: P on the (gamma, phi) plane, jamming line, events, packings.

Usage:  /usr/bin/python3 apps/plot_map.py MAP.h5 -o OUT_PREFIX [--events K1,K2,K3] [--title TEXT]
Writes OUT_PREFIX.png and OUT_PREFIX.pdf. Needs only matplotlib, numpy and h5py.

The layout follows Figs. 1-2 of the seed paper (Zhang et al., arXiv:2105.11648): shear strain
gamma on the horizontal axis, packing fraction phi on the vertical axis, P colour-coded on a log
scale, white where the packing is unjammed (P = 0). The jamming line phi_J(gamma) is drawn family
by family, upward families (d2phi/dgamma2 > 0) solid and downward families dotted; point and jump
changes (rows of /events) are marked, and up to three of them are shown as packing snapshots in
the sheared Lees-Edwards cell with contacts coloured by type (docs/MODEL.md section 3).

File layout: docs/FORMATS.md, sections "Packing file", "Family file" and "Map file". Bad input
prints one line "error: ..." on stderr and exits 1.
"""

import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import colors, patches, patheffects  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


class InputError(Exception):
    """A problem with the input file that the user has to fix."""


# ----------------------------------------------------------------------------------------------
# Reading (FORMATS.md)

def text(value):
    """An HDF5 string (variable- or fixed-length, str or bytes) as a Python str."""
    if isinstance(value, np.ndarray) and value.shape == ():
        value = value[()]
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8").rstrip("\0")
    return str(value)


def dataset(group, name):
    """group[name] as a numpy array; a missing or non-dataset object is an InputError."""
    obj = group.get(name)
    if not isinstance(obj, h5py.Dataset):
        where = f"{group.name.rstrip('/')}/{name}"
        raise InputError(f"missing dataset '{where}' in {group.file.filename}")
    return obj[()]


def attribute(group, name):
    if name not in group.attrs:
        raise InputError(f"missing attribute '{name}' on '{group.name}' in {group.file.filename}")
    return group.attrs[name]


def read_packing(group):
    """A packing group (FORMATS.md "Packing file") as a dict of plain numbers and arrays."""
    p = {"shape": text(attribute(group, "shape")), "L": float(attribute(group, "L")),
         "gamma": float(attribute(group, "gamma")), "N": int(attribute(group, "N"))}
    if p["shape"] not in ("disk", "circulo-line"):
        raise InputError(f"attribute 'shape' on '{group.name}' is '{p['shape']}', "
                         "expected 'disk' or 'circulo-line'")
    p["R"] = float(group.attrs.get("aspect_ratio", 1.0))
    p["phi"] = float(group.attrs["phi"]) if "phi" in group.attrs else float("nan")
    for name in ("x", "y", "sigma"):
        p[name] = np.asarray(dataset(group, name), dtype=float).ravel()
    n = p["x"].size
    for name in ("theta", "half_length"):  # zeros for disks (FORMATS.md); tolerate their absence
        p[name] = (np.asarray(dataset(group, name), dtype=float).ravel()
                   if name in group or p["shape"] == "circulo-line" else np.zeros(n))
    if any(p[k].size != n for k in ("y", "theta", "sigma", "half_length")) or n != p["N"]:
        raise InputError(f"packing '{group.name}': datasets x, y, theta, sigma, half_length "
                         f"must all have length N = {p['N']}")
    if p["shape"] == "disk":
        p["half_length"] = np.zeros(n)
    return p


def read_map(path):
    """Everything the figure needs from a Map file, as plain numpy arrays and dicts."""
    if not os.path.isfile(path):
        raise InputError(f"cannot open '{path}': no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"cannot open '{path}' as HDF5: {e}") from None
    with f:
        m = {"phi": np.asarray(dataset(f, "grid/phi"), float).ravel(),
             "gamma": np.asarray(dataset(f, "grid/gamma"), float).ravel(),
             "P": np.asarray(dataset(f, "P"), float)}
        for k in ("phi", "gamma"):
            d = np.diff(m[k])
            if m[k].size == 0 or not np.all(np.isfinite(m[k])) or not (all(d > 0) or all(d < 0)):
                raise InputError(f"/grid/{k} must be a non-empty, strictly monotonic list")
        if m["P"].shape != (m["gamma"].size, m["phi"].size):
            raise InputError(f"/P has shape {m['P'].shape}, expected (n_gamma, n_phi) = "
                             f"({m['gamma'].size}, {m['phi'].size})")
        m["family"] = None
        if "family" in f:
            m["family"] = np.asarray(dataset(f, "family"))
            if m["family"].shape != m["P"].shape:
                raise InputError(f"/family has shape {m['family'].shape}, expected that of /P "
                                 f"{m['P'].shape}")
        for k, axis in (("gamma", 0), ("phi", 1)):  # make both grids increasing
            if m[k].size > 1 and m[k][1] < m[k][0]:
                m[k] = m[k][::-1]
                m["P"] = np.flip(m["P"], axis)
                if m["family"] is not None:
                    m["family"] = np.flip(m["family"], axis)
        m["line"] = None
        if "jamming_line" in f:
            g = f["jamming_line"]
            m["line"] = {k: np.asarray(dataset(g, k)).ravel() for k in ("gamma", "phi", "family")}
            if len({v.size for v in m["line"].values()}) != 1:
                raise InputError("/jamming_line: gamma, phi and family differ in length")
        m["families"] = {}
        if "families" in f:
            for key, g in f["families"].items():
                a = g.attrs
                fam = {k: text(a[k]) if k in a else "" for k in ("class", "signature", "path")}
                fam.update({k: a[k] if k in a else None
                            for k in ("curvature", "start_event", "end_event")})
                m["families"][int(key)] = fam
        m["events"] = []
        if "events" in f and set(f["events"].keys()) - {"states"}:
            g = f["events"]
            cols = {k: dataset(g, k) for k in ("kind", "change", "gamma", "phi", "P")}
            for k in ("gamma_after", "phi_after"):  # additions of family_io.hpp, optional
                if k in g:
                    cols[k] = dataset(g, k)
            n = len(cols["kind"])
            if any(len(v) != n for v in cols.values()):
                raise InputError("/events: datasets differ in length")
            for k in range(n):
                ev = {"index": k, "kind": text(cols["kind"][k]), "change": text(cols["change"][k])}
                for c in ("gamma", "phi", "P", "gamma_after", "phi_after"):
                    ev[c] = float(cols[c][k]) if c in cols else float("nan")
                state = f.get(f"events/states/{k}/before")
                ev["before"] = read_packing(state) if isinstance(state, h5py.Group) else None
                m["events"].append(ev)
    return m


# ----------------------------------------------------------------------------------------------
# Geometry of the Lees-Edwards cell and contacts (MODEL.md sections 2-3)

def cell_basis(L, gamma):
    """Columns a1 = (L, 0) and a2 = (gamma L, L): the image lattice of the sheared cell."""
    return np.array([[L, gamma * L], [0.0, L]])


def wrap_points(points, L, gamma):
    """Points (k x 2, or one point) mapped into the primary cell {f1 a1 + f2 a2 : 0 <= f < 1}."""
    B = cell_basis(L, gamma)
    f = np.linalg.solve(B, np.asarray(points, float).T)
    return (B @ (f - np.floor(f))).T


def wrap(p):
    """Centres of a packing wrapped into the primary cell."""
    return wrap_points(np.column_stack([p["x"], p["y"]]), p["L"], p["gamma"])


def image_shifts(L, gamma, reach):
    """Integer shifts (n1, n2) of all images that can come within `reach` of a point of the cell."""
    n2max = int(math.ceil(reach / L)) + 1
    n1max = int(math.ceil(reach * (1 + abs(gamma)) / L + abs(gamma) * n2max)) + 1
    return [(n1, n2) for n1 in range(-n1max, n1max + 1) for n2 in range(-n2max, n2max + 1)]


def contacts(p):
    """Contacts of a packing in the endpoint-sum model (MODEL.md section 3).

    Returns a list of (type, P, Q): P and Q are the two closest points of the contact (axis points
    of the two particles; centres for disks), in the frame of the wrapped centres, and type is
    "disk", "end-end", "end-middle" or "middle-middle".
    For circulo-lines every pair image (i, j, t) has four terms, each focus e of one particle
    against the segment of the other: s0 = (e - r) . u, s = clamp(s0, -l, l), distance
    |e - r - s u|, active when < sigma_ij. An active term is end-middle when |s0| < l (interior),
    end-end otherwise; the two coincident clamped terms of one end-end contact are merged, and two
    interior terms in opposite directions (j on i and i on j) form one middle-middle contact.
    """
    r = wrap(p)
    u = np.column_stack([np.cos(p["theta"]), np.sin(p["theta"])])
    sig, hl = p["sigma"], p["half_length"]
    B = cell_basis(p["L"], p["gamma"])
    rc = 2 * hl.max() + sig.max()
    disk = p["shape"] == "disk" or hl.max() == 0  # R = 1 uses the disk model (MODEL.md sec. 3)
    found = []
    for n1, n2 in image_shifts(p["L"], p["gamma"], rc):
        t = B @ np.array([n1, n2])
        # pairs i < j take every shift; a particle and its own image take one of t and -t
        self_ok = (n2, n1) > (0, 0)
        d = r[None, :, :] + t - r[:, None, :]
        reach = hl[:, None] + hl[None, :] + 0.5 * (sig[:, None] + sig[None, :])
        close = np.linalg.norm(d, axis=2) < reach
        for i, j in zip(*np.nonzero(close)):
            if i < j or (i == j and self_ok):
                found.extend(pair_contacts(r[i], u[i], hl[i], r[j] + t, u[j], hl[j],
                                           0.5 * (sig[i] + sig[j]), disk))
    return found


def pair_contacts(ri, ui, li, rj, uj, lj, sij, disk):
    """Contacts of one pair image: particle i at ri and the image of j at rj (see contacts())."""
    if disk:
        return [("disk", ri, rj)] if np.linalg.norm(rj - ri) < sij else []
    terms = []  # (direction, focus sign a, interior, end sign, focus point, closest point)
    for direction, (rs, us, ls), (rf, uf, lf) in ((0, (ri, ui, li), (rj, uj, lj)),
                                                  (1, (rj, uj, lj), (ri, ui, li))):
        for a in (1, -1):
            e = rf + a * lf * uf
            s0 = np.dot(e - rs, us)
            q = rs + np.clip(s0, -ls, ls) * us
            if np.linalg.norm(e - q) < sij:
                terms.append((direction, a, abs(s0) < ls, 1 if s0 > 0 else -1, e, q))
    out, used = [], set()
    for k, (dk, ak, interior, endk, e, q) in enumerate(terms):
        if interior or k in used:
            continue
        used.add(k)
        # coincident partner: the focus `endk` of the other particle clamped at end `ak` of this one
        for m, (dm, am, int_m, endm, _, _) in enumerate(terms):
            if m not in used and dm != dk and not int_m and am == endk and endm == ak:
                used.add(m)
                break
        out.append(("end-end", e, q))
    inner = [[t for t in terms if t[2] and t[0] == d] for d in (0, 1)]
    n_mm = min(len(inner[0]), len(inner[1]))
    for k in range(n_mm):
        out += [("middle-middle", inner[0][k][4], inner[0][k][5]),
                ("middle-middle", inner[1][k][4], inner[1][k][5])]
    for t in inner[0][n_mm:] + inner[1][n_mm:]:
        out.append(("end-middle", t[4], t[5]))
    return out


# ----------------------------------------------------------------------------------------------
# Drawing

CONTACT_COLOURS = {"end-end": "#d62728", "end-middle": "#1f77b4", "middle-middle": "#2ca02c",
                   "disk": "#222222"}
FAMILY_STYLES = {"upward": dict(ls="-", lw=1.8, color="k"),
                 "downward": dict(ls=(0, (1, 1.3)), lw=2.2, color="k"),
                 "undetermined": dict(ls="--", lw=1.2, color="0.35"),
                 "unassigned": dict(ls="-", lw=0.8, color="0.55")}
EVENT_MARKERS = {"jump": dict(marker="^", ms=7, mfc="#d62728", mec="k", mew=0.7),
                 "point": dict(marker="D", ms=5.5, mfc="#ffd92f", mec="k", mew=0.7)}
PARTICLE_FILL = ("#c6dbef", "#fdd0a2")  # small, large


def capsule(centre, theta, half_length, sigma, npts=24):
    """Outline of a circulo-line: 2 l x sigma rectangle, semicircular caps (a circle if l = 0)."""
    a = np.linspace(-np.pi / 2, np.pi / 2, npts)
    cap = 0.5 * sigma * np.column_stack([np.cos(a), np.sin(a)])
    body = np.vstack([cap + [half_length, 0], -cap - [half_length, 0]])
    c, s = np.cos(theta), np.sin(theta)
    return body @ np.array([[c, s], [-s, c]]) + centre


def visible_images(points, reach, L, gamma):
    """Lattice translations of `points` (k x 2) whose disk of radius `reach` may meet the cell."""
    B = cell_basis(L, gamma)
    f = np.linalg.solve(B, np.asarray(points, float).T).T
    m = np.array([reach * math.hypot(1, gamma) / L, reach / L])  # margins in cell coordinates
    out = []
    for n1, n2 in image_shifts(L, gamma, reach):
        g = f + [n1, n2]
        if np.all((g.max(axis=0) > -m) & (g.min(axis=0) < 1 + m)):
            out.append(B @ np.array([n1, n2]))
    return out


def draw_packing(ax, p, label=None):
    """The packing in its sheared periodic cell, with periodic images clipped to the cell."""
    L, gamma = p["L"], p["gamma"]
    corners = np.array([[0, 0], [L, 0], [L + gamma * L, L], [gamma * L, L]])
    clip = patches.Polygon(corners, closed=True, transform=ax.transData, fc="none", ec="none")
    ax.add_patch(clip)
    r = wrap(p)
    large = p["sigma"] > p["sigma"].min() + 1e-9
    thin = min(1.0, math.sqrt(12.0 / p["N"]))  # thinner lines for many particles per panel
    for i in range(p["N"]):
        reach = p["half_length"][i] + 0.5 * p["sigma"][i]
        outline = capsule(r[i], p["theta"][i], p["half_length"][i], p["sigma"][i])
        axis = r[i] + np.outer([-1, 1], p["half_length"][i] * np.array([np.cos(p["theta"][i]),
                                                                         np.sin(p["theta"][i])]))
        for t in visible_images(r[i:i + 1], reach, L, gamma):
            poly = patches.Polygon(outline + t, closed=True, fc=PARTICLE_FILL[int(large[i])],
                                   ec="0.25", lw=0.6 * thin, zorder=2)
            ax.add_patch(poly)
            poly.set_clip_path(clip)
            if p["half_length"][i] > 0 and p["N"] <= 16:  # the segment, for few particles
                ln, = ax.plot(*(axis + t).T, color="0.45", lw=0.5, zorder=2.5)
                ln.set_clip_path(clip)
    for kind, P, Q in contacts(p):
        shift = wrap_points(0.5 * (P + Q), L, gamma) - 0.5 * (P + Q)  # midpoint into the cell
        P, Q = P + shift, Q + shift
        for t in visible_images([0.5 * (P + Q)], 0.5 * np.linalg.norm(Q - P) + 0.1, L, gamma):
            ln, = ax.plot([P[0] + t[0], Q[0] + t[0]], [P[1] + t[1], Q[1] + t[1]],
                          color=CONTACT_COLOURS[kind], lw=1.6 * thin, solid_capstyle="round",
                          zorder=3)
            ln.set_clip_path(clip)
    if p["N"] <= 16:
        for i in range(p["N"]):
            ax.text(*r[i], str(i), fontsize=5.5, ha="center", va="center", color="0.1", zorder=4,
                    path_effects=[patheffects.withStroke(linewidth=1.5, foreground="white")])
    ax.add_patch(patches.Polygon(corners, closed=True, fc="none", ec="k", lw=0.9, zorder=5))
    pad = 0.04 * L
    ax.set_xlim(min(0, gamma * L) - pad, max(L, L + gamma * L) + pad)
    ax.set_ylim(-pad, L + pad)
    ax.set_aspect("equal")
    ax.set_axis_off()
    if label:
        ax.set_title(label, fontsize=7.5, pad=2)


def log_levels(vmin, vmax, max_levels=12):
    """Log-spaced contour levels (as log10 P): whole decades, or finer steps if few decades fit."""
    lo, hi = math.log10(vmin), math.log10(vmax)
    for step in (1.0, 0.5, 0.25, 0.1):
        lev = np.arange(math.ceil(lo / step) * step, hi + 1e-12, step)
        lev = lev[(lev > lo) & (lev < hi)]
        if len(lev) >= 3:
            break
    return lev[:: max(1, int(math.ceil(len(lev) / max_levels)))]


def family_runs(line):
    """Rows of /jamming_line split into runs of one family (and finite phi): (family, rows)."""
    runs, cur = [], []
    for k, (fam, phi) in enumerate(zip(line["family"], line["phi"])):
        if not np.isfinite(phi):
            fam = None
        if cur and fam != runs[-1][0]:
            cur = []
        if fam is None:
            continue
        if not cur:
            runs.append((int(fam), cur))
        cur.append(k)
    return runs


def family_class(m, fam):
    if fam < 0:
        return "unassigned"
    c = m["families"].get(fam, {}).get("class", "")
    return c if c in FAMILY_STYLES else "undetermined"


def cell_edges(v, half_width):
    """Edges of the grid cells centred on the (increasing) grid values v; half_width if only one."""
    if v.size == 1:
        return np.array([v[0] - half_width, v[0] + half_width])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])


def draw_map(ax, cax, m, decades=6.0):
    """P(gamma, phi) on a log colour scale with contours, the jamming line and the events.

    The colour scale spans at most `decades` below the largest P, so that a few cells just above
    the jamming line with P -> 0 do not wash out the scale; smaller P get the lowest colour.
    """
    gamma, phi, P = m["gamma"], m["phi"], m["P"]
    ax.set_facecolor("white")
    Pt = P.T  # rows phi, columns gamma: gamma horizontal as in the paper
    positive = np.isfinite(Pt) & (Pt > 0)
    ge, pe = cell_edges(gamma, 0.5), cell_edges(phi, 0.005)
    handles = []
    if positive.any():
        vmax = 10 ** math.ceil(math.log10(Pt[positive].max()) - 1e-9)
        vmin = max(Pt[positive].min(), vmax * 10 ** -decades)
        vmin = 10 ** math.floor(math.log10(vmin) + 1e-9)
        if vmax <= vmin:
            vmin = vmax / 10
        norm = colors.LogNorm(vmin=vmin, vmax=vmax)
        cmap = plt.get_cmap("viridis_r").copy()
        mesh = ax.pcolormesh(ge, pe, np.ma.masked_where(~positive, np.clip(Pt, vmin, None)),
                             cmap=cmap, norm=norm, shading="flat", rasterized=True, zorder=0)
        cbar = ax.figure.colorbar(mesh, cax=cax,
                                  extend="min" if Pt[positive].min() < vmin else "neither")
        cbar.set_label(r"pressure $P$  [$\varepsilon/\sigma_s^2$]")
        cbar.ax.tick_params(direction="in", which="both")
        if gamma.size > 1 and phi.size > 1 and positive.sum() > 3:
            lev = log_levels(vmin, vmax)
            if len(lev):
                logP = np.log10(np.where(positive, Pt, 1.0))
                # P jumps between families (jump changes): contour each family's cells on its own
                # so that no contour is drawn along a discontinuity.
                fam = m["family"].T if m["family"] is not None else np.zeros(Pt.shape, int)
                for f in np.unique(fam[positive]):
                    region = positive & (fam == f)
                    # Only the levels this family's cells reach (matplotlib warns on none).
                    inside = lev[(lev > logP[region].min()) & (lev < logP[region].max())]
                    if region.sum() > 3 and len(inside):
                        ax.contour(gamma, phi, np.ma.masked_where(~region, logP), levels=inside,
                                   colors="0.1", linewidths=0.55, linestyles="solid", alpha=0.7,
                                   zorder=1)
                cbar.add_lines(10.0 ** lev, colors=["k"] * len(lev), linewidths=0.6)
    else:
        cax.set_axis_off()
        ax.text(0.5, 0.5, "no jammed states (P = 0 everywhere)", transform=ax.transAxes,
                ha="center", va="center", color="0.4")
    missing = ~np.isfinite(Pt)
    if missing.any():
        ax.pcolormesh(ge, pe, np.ma.masked_where(~missing, np.ones_like(Pt)), shading="flat",
                      cmap=colors.ListedColormap(["0.8"]), rasterized=True, zorder=0)
        handles.append(patches.Patch(fc="0.8", label="no data"))
    if m["line"] is not None:
        line, seen = m["line"], []
        runs = family_runs(line)
        for k, (fam, rows) in enumerate(runs):
            cls = family_class(m, fam)
            # a point change on the line leaves phi_J continuous: join the run to the next one
            if k + 1 < len(runs) and runs[k + 1][1][0] == rows[-1] + 1:
                nxt = m["families"].get(runs[k + 1][0], {}).get("start_event")
                if nxt is not None and 0 <= nxt < len(m["events"]) \
                        and m["events"][int(nxt)]["change"] == "point":
                    rows = rows + [runs[k + 1][1][0]]
            ax.plot(line["gamma"][rows], line["phi"][rows], marker="." if len(rows) == 1 else None,
                    zorder=4, **FAMILY_STYLES[cls])
            if cls not in seen:
                seen.append(cls)
        names = {"upward": r"upward family ($\phi_J''>0$)",
                 "downward": r"downward family ($\phi_J''<0$)",
                 "undetermined": "family of undetermined class",
                 "unassigned": r"jamming line $\phi_J(\gamma)$ (no family)"}
        for cls in ("upward", "downward", "undetermined", "unassigned"):
            if cls in seen:
                handles.append(Line2D([], [], label=names[cls], **FAMILY_STYLES[cls]))
    changes = set()
    big = []  # (gamma, phi) of the big event markers, which the legend should not hide
    # Map files store packings only for the events of the jamming line: those get the big markers;
    # the many events of the compression columns are drawn as small dots (same colours).
    line_only = any(ev["before"] is not None for ev in m["events"])
    for ev in m["events"]:
        style = EVENT_MARKERS.get(ev["change"])
        if style is None or not (np.isfinite(ev["gamma"]) and np.isfinite(ev["phi"])):
            continue
        if line_only and ev["before"] is None:
            ax.plot(ev["gamma"], ev["phi"], ".", ms=1.5, color=style.get("mfc", style.get("color", "k")),
                    alpha=0.6, zorder=3)
            continue
        changes.add(ev["change"])
        big.append((ev["gamma"], ev["phi"]))
        after = (ev["gamma_after"], ev["phi_after"])
        if ev["change"] == "jump" and np.all(np.isfinite(after)):  # arrow to the state after
            ax.annotate("", xy=after, xytext=(ev["gamma"], ev["phi"]),
                        arrowprops=dict(arrowstyle="-|>", color="#d62728", lw=0.9, shrinkA=3,
                                        shrinkB=2, mutation_scale=7), zorder=5)
        ax.plot(ev["gamma"], ev["phi"], ls="none", zorder=6, **style)
    for ch, name in (("jump", "jump change"), ("point", "point change")):
        if ch in changes:
            handles.append(Line2D([], [], ls="none", label=name, **EVENT_MARKERS[ch]))
    ax.set_xlabel(r"shear strain $\gamma$")
    ax.set_ylabel(r"packing fraction $\phi$")
    ax.set_xlim(ge.min(), ge.max())
    ax.set_ylim(pe.min(), pe.max())
    ax.tick_params(direction="in", top=True, right=True)
    if handles:
        ax.legend(handles=handles, loc=emptiest_corner(P, big, ge, pe), fontsize=7, frameon=True,
                  framealpha=0.9, edgecolor="0.7", handlelength=2.4, borderaxespad=0.4)


def emptiest_corner(P, markers=(), ge=None, pe=None):
    """Legend position: the corner of the map (45 % of gamma x 30 % of phi) that hides the fewest
    event markers, then the one with most unjammed (white) cells, lower corners first on ties
    (the unjammed region lies below the jamming line)."""
    ng, nphi = P.shape
    bg, bp = max(1, int(0.45 * ng)), max(1, int(0.3 * nphi))

    def empty(block):
        return np.mean(~(np.isfinite(block) & (block > 0)))

    def hidden(right, top):
        if ge is None or pe is None:
            return 0
        n = 0
        for g, f in markers:
            x = (g - ge.min()) / (ge.max() - ge.min())
            y = (f - pe.min()) / (pe.max() - pe.min())
            n += (x >= 0.55 if right else x <= 0.45) and (y >= 0.7 if top else y <= 0.3)
        return n
    corners = {"lower left": (-hidden(False, False), empty(P[:bg, :bp])),
               "lower right": (-hidden(True, False), empty(P[-bg:, :bp])),
               "upper left": (-hidden(False, True), empty(P[:bg, -bp:])),
               "upper right": (-hidden(True, True), empty(P[-bg:, -bp:]))}
    return max(corners, key=corners.get)


def choose_events(m, requested):
    """Events shown as snapshots: the requested rows, else first jump, first point, then others."""
    with_state = [ev for ev in m["events"] if ev["before"] is not None]
    if requested is not None:
        by_index = {ev["index"]: ev for ev in with_state}
        missing = [k for k in requested if k not in by_index]
        if missing:
            raise InputError(f"--events: no /events/states/<k>/before for k = {missing}")
        return [by_index[k] for k in requested][:3]
    chosen = []
    for change in ("jump", "point"):
        first = next((ev for ev in with_state if ev["change"] == change), None)
        if first is not None:
            chosen.append(first)
    chosen += [ev for ev in with_state if ev not in chosen]
    return sorted(chosen[:3], key=lambda ev: ev["index"])


def sci(x):
    """x as mathtext a x 10^b (two significant digits)."""
    if not np.isfinite(x) or x == 0:
        return f"{x:g}"
    b = int(math.floor(math.log10(abs(x))))
    a = x / 10 ** b
    return rf"$10^{{{b}}}$" if abs(a - 1) < 0.05 else rf"${a:.1f}\times10^{{{b}}}$"


def make_figure(m, requested=None, title=None):
    """The map (a) with its colorbar and, in a column on the right, snapshots (b)-(d) of events."""
    shown = choose_events(m, requested)
    plt.rcParams.update({"font.size": 8, "axes.labelsize": 9, "mathtext.fontset": "dejavusans",
                         "axes.linewidth": 0.8})
    top = 0.93 if title else 0.96
    if shown:
        fig = plt.figure(figsize=(7.2, 4.7))
        ax = fig.add_axes([0.085, 0.105, 0.555, top - 0.105])
        cax = fig.add_axes([0.65, 0.105, 0.016, top - 0.105])
    else:
        fig = plt.figure(figsize=(5.0, 4.0))
        ax = fig.add_axes([0.12, 0.11, 0.72, top - 0.11])
        cax = fig.add_axes([0.855, 0.11, 0.025, top - 0.11])
    draw_map(ax, cax, m)
    letters = "bcd"
    slot = (top - 0.1) / 3  # height of one snapshot slot, title included; legend below them
    for k, ev in enumerate(shown):
        sub = fig.add_axes([0.745, top - (k + 1) * slot + 0.005, 0.25, slot - 0.07])
        name = {"jump": "jump change", "point": "point change"}.get(ev["change"], ev["change"])
        state = ev["before"]  # its own gamma: the cell is drawn with it
        draw_packing(sub, state, f"({letters[k]}) before {name}\n"
                                 rf"$\gamma$ = {state['gamma']:.3f}, $P$ = {sci(ev['P'])}")
        if np.isfinite(ev["gamma"]) and np.isfinite(ev["phi"]):
            x0, x1 = ax.get_xlim()
            right = (ev["gamma"] - x0) > 0.88 * (x1 - x0)  # keep the letter inside the axes
            ax.annotate(f"({letters[k]})", (ev["gamma"], ev["phi"]), xytext=(-5 if right else 5, 4),
                        textcoords="offset points", ha="right" if right else "left",
                        fontsize=8, fontweight="bold", zorder=7)
    if shown:
        ax.set_title("(a)", loc="left", fontsize=9, fontweight="bold", pad=3)
        kinds = {kind for ev in shown for kind, _, _ in contacts(ev["before"])}
        names = {"disk": "contact"}
        leg = [Line2D([], [], color=CONTACT_COLOURS[k], lw=1.8, label=names.get(k, k))
               for k in ("end-end", "end-middle", "middle-middle", "disk") if k in kinds]
        leg += [patches.Patch(fc=PARTICLE_FILL[0], ec="0.25", lw=0.6, label="small"),
                patches.Patch(fc=PARTICLE_FILL[1], ec="0.25", lw=0.6, label="large")]
        fig.legend(handles=leg, loc="lower center", bbox_to_anchor=(0.87, 0.0),
                   ncol=2, fontsize=6.5, frameon=False, handlelength=1.6, columnspacing=1.0)
    if title:
        fig.suptitle(title, fontsize=9)
    return fig


def save(fig, prefix, dpi=300):
    """Write PREFIX.png (at `dpi`) and PREFIX.pdf through temporary names, so no truncated file is left."""
    for ext, kw in (("png", {"dpi": dpi}), ("pdf", {})):
        final = f"{prefix}.{ext}"
        tmp = f"{final}.tmp{os.getpid()}"
        try:
            fig.savefig(tmp, format=ext, **kw)
            os.replace(tmp, final)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("map", help="Map file (HDF5, docs/FORMATS.md)")
    ap.add_argument("-o", "--output", required=True,
                    help="output prefix: writes PREFIX.png and PREFIX.pdf")
    ap.add_argument("--events", help="comma-separated /events rows to show as snapshots (<= 3)")
    ap.add_argument("--title", help="figure title")
    args = ap.parse_args(argv)
    try:
        requested = None
        if args.events:
            try:
                requested = [int(k) for k in args.events.split(",") if k.strip()]
            except ValueError:
                raise InputError(f"--events '{args.events}': expected integers like 0,3") from None
        m = read_map(args.map)
        fig = make_figure(m, requested, args.title)
        out_dir = os.path.dirname(os.path.abspath(args.output))
        if not os.path.isdir(out_dir):
            raise InputError(f"output directory '{out_dir}' does not exist")
        save(fig, args.output)
    except InputError as e:
        print(f"error: {e}".splitlines()[0], file=sys.stderr)
        return 1
    except Exception as e:  # malformed content the checks above did not foresee: still one line
        print(f"error: {args.map}: {type(e).__name__}: {e}".splitlines()[0], file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
