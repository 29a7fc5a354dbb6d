#!/usr/bin/python3
"""Plots a `thermodem run` output directory: reads RUN_DIR/timeseries.csv (and summary.json,
breaks.csv, history.csv and a checkpoint when present) and writes PNGs into RUN_DIR/plots/,
printing each path, for the stages the run has:
  dilatometry.png     alpha_M against T [K] per dilatometry stage: the secant (strain / (T - T_start))
                      and the tangent (row-to-row d eps / dT), the regression windows shaded with
                      their results (the value of summary.json's alpha_M_per_K among them), the
                      Hashin-Shtrikman (Levin) band;
  thermal_strain.png  mean strain, broken bonds and the crack surface per volume S_c [1/m] against T
                      per dilatometry stage, the Levin band
                      as strain, the first break and the damage fraction (broken / bonds) marked;
  tensile.png         nu_M, E_M (with the Hashin-Shtrikman band) and sigma_xx against eps_xx;
  schedule.png        per schedule stage (a thermal history through the stepper): strain and the
                      bonds broken in each leg against T (log axis), T and breaks against master time;
  breaks.png          the bond breaks at the bonds' midpoints, coloured by the temperature at which
                      they broke, with the inclusion elements, in 3D and in a central section.
and plots/plots.json: what was drawn (counts, bounds, regression values, first break, damage),
for a test to compare with summary.json and breaks.csv. Legends sit outside the axes.
Usage: /usr/bin/python3 tools/plot_run.py RUN_DIR
Exit 2: no RUN_DIR/timeseries.csv."""
import csv
import json
import math
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Patch  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from plot_history import celsius_axis, draw_legs  # noqa: E402

C0 = 273.15  # K at 0 °C
PPM = 1e6    # 1/K -> 10^-6 1/K, 1 -> µm/m
CMAP = "viridis"  # break temperatures: no grey in it, the inclusions' colour


def read_csv(path):
    """Returns {column name without unit: list of values} and the rows' count; '' -> nan."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.split(" [")[0].strip() for h in next(reader)]
        rows = [r for r in reader if r]
    cols = {h: [r[i] if i < len(r) else "" for r in rows] for i, h in enumerate(header)}
    return cols, len(rows)


def num(values):
    """Converts CSV strings to a float array, empty fields becoming nan."""
    return np.array([float(v) if v.strip() else math.nan for v in values])


def kind_of(stage_name):
    """The stage kind of a timeseries 'stage' value (dilatometry_relax is the dilatometry's)."""
    return "dilatometry" if stage_name.startswith("dilatometry") else stage_name


def split_stages(ts, summary):
    """[(k, kind, summary's stage record or {}, row indices)] for each stage in the timeseries.
    With summary.json's stages, a row belongs to the stage whose iteration span [start, end]
    holds it and whose kind it has (a stage's first row repeats the last row of the one before);
    without (a killed run), each run of rows of one kind is a stage."""
    names = ts["stage"]
    it = [int(v) for v in ts["iteration"]]
    recs = summary.get("stages", [])
    out = []
    if recs and all("iterations" in r for r in recs):
        ends = np.cumsum([r["iterations"] for r in recs])
        k, seen_end = 0, False
        rows = [[] for _ in recs]
        for i, (n, s) in enumerate(zip(it, names)):
            while k < len(recs) - 1 and (n > ends[k] or kind_of(s) != recs[k]["type"]
                                         or (n == ends[k] and seen_end)):
                k, seen_end = k + 1, False
            if kind_of(s) == recs[k]["type"]:
                rows[k].append(i)
                seen_end = seen_end or n == ends[k]
        return [(k, r["type"], r, np.array(rows[k])) for k, r in enumerate(recs) if rows[k]]
    cur = []
    for i, s in enumerate(names):
        if cur and (kind_of(s) != kind_of(names[cur[-1]]) or (s == "dilatometry" and names[cur[-1]] != s)):
            out.append((len(out), kind_of(names[cur[-1]]), {}, np.array(cur)))
            cur = []
        cur.append(i)
    if cur:
        out.append((len(out), kind_of(names[cur[-1]]), {}, np.array(cur)))
    return out


def legend_below(ax, ncol=1, extra=()):
    """The axes' legend under them, outside the data; `extra`: legend entries drawn nowhere else
    (artists not in the axes: savefig(bbox_inches="tight") measures what the axes hold)."""
    handles, labels = ax.get_legend_handles_labels()
    handles += list(extra)
    labels += [h.get_label() for h in extra]
    ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.16), fontsize=8, ncol=ncol, frameon=False)


def save(fig, run, name, plots):
    """Writes fig to RUN_DIR/plots/name, prints the path, records it and closes the figure."""
    path = run / "plots" / name
    path.parent.mkdir(exist_ok=True)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    plots["files"].append(name)
    print(path)


def bounds(summary, lo, hi):
    """(lower, upper) from summary.json (the scenario's `reference`), or None."""
    return (summary[lo], summary[hi]) if lo in summary and hi in summary else None


def first_break(stage, ts, rows, breaks):
    """The temperature [K] of the stage's first bond break: summary.json's first_break_T_K, else
    the first row of breaks.csv within the stage's iterations; None if none broke."""
    if stage.get("first_break_T_K") and stage.get("broken_bonds", 0) > 0:
        return stage["first_break_T_K"]
    if breaks:
        it = num(ts["iteration"])[rows]
        inside = [T for n, T in zip(breaks["iteration"], breaks["T"]) if it[0] < n <= it[-1]]
        if inside:
            return inside[0]
    return None


def sliding_slope(x, y, n):
    """Least-squares slopes dy/dx over windows of n consecutive points (those with distinct x),
    at the windows' mean x, and the windows' median width in x."""
    if len(x) < n:
        return np.array([]), np.array([]), 0.0
    xs, slopes, widths = [], [], []
    for a in range(len(x) - n + 1):
        wx, wy = x[a:a + n], y[a:a + n]
        if np.ptp(wx) == 0 or not np.all(np.isfinite(wy)):
            continue
        xs.append(wx.mean())
        slopes.append(np.polyfit(wx, wy, 1)[0])
        widths.append(np.ptp(wx))
    return np.array(xs), np.array(slopes), float(np.median(widths)) if widths else 0.0


def plot_dilatometry(run, ts, summary, stages, plots):
    """alpha_M against T per dilatometry stage (paper Fig. 9), regressions and Levin band."""
    dil = [s for s in stages if s[1] == "dilatometry"]
    if not dil:
        return
    band = bounds(summary, "alpha_lower_per_K", "alpha_upper_per_K")
    headline = summary.get("alpha_M_per_K", {}).get("mean")
    T = num(ts["T"])
    eps = (num(ts["eps_xx"]) + num(ts["eps_yy"]) + num(ts["eps_zz"])) / 3
    fig, axes = plt.subplots(len(dil), 1, figsize=(8, 5.2 * len(dil)), squeeze=False)
    for ax, (k, _, st, rows) in zip(axes[:, 0], dil):
        rec = {"stage": k, "T_axis": "K", "fits": []}
        ramp = np.array([i for i in rows if ts["stage"][i] == "dilatometry"])
        secant = np.mean([num(ts["alpha_M" + c]) for c in "xyz"], axis=0)  # nan in the stage's first row
        ax.plot(T[ramp], secant[ramp] * PPM, "C0-", lw=1.5, label="secant α_M = ε/(T − T_start), mean of x, y, z")
        Tc, tangent, width = sliding_slope(T[ramp], eps[ramp], 9)
        if len(Tc):
            ax.plot(Tc, tangent * PPM, "C7-", lw=0.9, alpha=0.9,
                    label=f"tangent dε/dT: least-squares slope over {width:.0f} K windows")
        if band:
            ax.axhspan(band[0] * PPM, band[1] * PPM, color="C2", alpha=0.18, lw=0,
                       label=f"Hashin–Shtrikman (Levin) bounds [{band[0]:.4e}, {band[1]:.4e}] 1/K")
            rec["bounds_per_K"] = list(band)
        for n, f in enumerate(st.get("fits", [])):
            v, c = f["alpha_M_per_K"]["mean"], f"C{n + 3}"
            lo, hi = sorted((f["from_K"], f["to_K"]))
            tag = " (summary's headline α_M)" if headline is not None and v == headline else ""
            label = f"{f['key']}: regression {f['from_K']:.2f} → {f['to_K']:.2f} K = {v:.4e} 1/K{tag}"
            ax.axvspan(lo, hi, color=c, alpha=0.08, lw=0)
            ax.hlines(v * PPM, lo, hi, colors=c, lw=2.2, label=label)
            rec["fits"].append({"key": f["key"], "alpha_per_K": v, "from_K": f["from_K"], "to_K": f["to_K"],
                                "label": label})
        if "alpha_M_per_K" in st:
            v = st["alpha_M_per_K"]["mean"]
            tag = " (summary's headline α_M)" if headline is not None and v == headline else ""
            label = f"stage secant {st['T_start_K']:.2f} → {st['T_end_K']:.2f} K, relaxed = {v:.4e} 1/K{tag}"
            ax.plot([st["T_end_K"]], [v * PPM], "kD", ms=6, label=label)
            rec["secant_per_K"] = v
            rec["secant_label"] = label
        ax.set_xlabel("temperature T [K]")
        ax.set_ylabel("α_M [10⁻⁶ 1/K]")
        finite = np.concatenate([secant[ramp][np.isfinite(secant[ramp])], [band[0], band[1]] if band else []])
        if len(finite):
            lo, hi = np.min(finite) * PPM, np.max(finite) * PPM
            ax.set_ylim(lo - 0.3 * (hi - lo) - 0.2, hi + 0.3 * (hi - lo) + 0.2)  # the tangent's spikes clipped
        celsius_axis(ax)
        ax.grid(alpha=0.3)
        ax.set_title(f"{summary.get('name', run.name)}: virtual dilatometry, stage {k + 1}")
        legend_below(ax)
        plots["dilatometry"].append(rec)
    fig.tight_layout()
    save(fig, run, "dilatometry.png", plots)


def plot_thermal_strain(run, ts, summary, stages, breaks, plots):
    """Mean thermal strain and broken bonds against T per dilatometry stage (paper Fig. 16),
    the first break and the damage fraction marked."""
    dil = [s for s in stages if s[1] == "dilatometry"]
    if not dil:
        return
    band = bounds(summary, "alpha_lower_per_K", "alpha_upper_per_K")
    T = num(ts["T"])
    eps = (num(ts["eps_xx"]) + num(ts["eps_yy"]) + num(ts["eps_zz"])) / 3
    broken = num(ts["broken_bonds"])
    nbonds = summary.get("bonds")
    fig, axes = plt.subplots(len(dil), 1, figsize=(8, 5.2 * len(dil)), squeeze=False)
    for ax, (k, _, st, rows) in zip(axes[:, 0], dil):
        rec = {"stage": k, "T_axis": "K"}
        ax.plot(T[rows], eps[rows] * PPM, "C0.-", ms=3, lw=1, label="mean strain (ε_xx+ε_yy+ε_zz)/3")
        if band:
            T0 = T[rows][0]
            Ts = np.array([np.min(T[rows]), np.max(T[rows])])
            ax.fill_between(Ts, band[0] * (Ts - T0) * PPM, band[1] * (Ts - T0) * PPM, color="C2", alpha=0.2, lw=0,
                            label=f"undamaged: Levin bounds [{band[0]:.4e}, {band[1]:.4e}] 1/K × (T − {T0:.2f} K)")
        ax.set_xlabel("temperature T [K]")
        ax.set_ylabel("mean strain [µm/m]", color="C0")
        ax.grid(alpha=0.3)
        celsius_axis(ax)
        bx = ax.twinx()
        bx.plot(T[rows], broken[rows], "C3-", lw=1.4, label="broken bonds (run total)")
        bx.set_ylabel("broken bonds [1]", color="C3")
        end = int(broken[rows][-1])
        rec["broken_end"] = end
        if nbonds:
            d = end / nbonds
            bx.secondary_yaxis(1.14, functions=(lambda b: b / nbonds, lambda f: f * nbonds)).set_ylabel(
                "damage, broken / bonds [1]", color="C3")
            bx.plot([T[rows][-1]], [end], "C3o", ms=7,
                    label=f"end of stage: {end} of {nbonds} bonds broken, damage {d:.4f}")
            rec["bonds"], rec["damage_end"] = nbonds, d
        fb = first_break(st, ts, rows, breaks)
        if fb is not None:
            ax.axvline(fb, color="C3", ls="--", lw=1, label=f"first break at T = {fb:.2f} K ({fb - C0:.2f} °C)")
            rec["first_break_T_K"] = fb
        else:
            ax.plot([], [], " ", label="no bond broke in the stage")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = bx.get_legend_handles_labels()
        if "crack_area_density" in ts:  # S_c on an axis of its own, further right than damage's
            sc = num(ts["crack_area_density"])[rows]
            cx = ax.twinx()
            cx.spines["right"].set_position(("axes", 1.30))
            cx.plot(T[rows], sc, "C4-", lw=1.1, label=f"crack surface per volume S_c, {sc[-1]:.4g} 1/m at the end")
            cx.set_ylabel("crack surface per volume S_c [1/m]", color="C4")
            rec["crack_area_density_end_per_m"] = float(sc[-1])
            h3, l3 = cx.get_legend_handles_labels()
            h2, l2 = h2 + h3, l2 + l3
        ax.legend(h1 + h2, l1 + l2, loc="upper center", bbox_to_anchor=(0.5, -0.16), fontsize=8, frameon=False)
        ax.set_title(f"{summary.get('name', run.name)}: thermal strain and damage, stage {k + 1}")
        plots["thermal_strain"].append(rec)
    fig.tight_layout()
    save(fig, run, "thermal_strain.png", plots)


def plot_tensile(run, ts, summary, stages, plots):
    """nu_M, E_M (with the Hashin-Shtrikman band) and sigma_xx against eps_xx (paper Fig. 10)."""
    ten = [s for s in stages if s[1] == "tensile"]
    if not ten:
        return
    eps = num(ts["eps_xx"]) * PPM
    nu, E, sig = num(ts["nu_M"]), num(ts["E_M"]) * 1e-9, num(ts["sigma_xx"]) * 1e-6
    band = bounds(summary, "E_lower_Pa", "E_upper_Pa")
    fig, (an, ae, asg) = plt.subplots(1, 3, figsize=(14, 4.6))
    rec = {"stages": [k for k, *_ in ten]}
    for n, (k, _, st, rows) in enumerate(ten):
        c, tag = f"C{n}", f" (stage {k + 1})" if len(ten) > 1 else ""
        mk = ".-" if len(rows) < 80 else "-"
        an.plot(eps[rows], nu[rows], mk, color=c, ms=3, lw=1, label="secant ν_M" + tag)
        ae.plot(eps[rows], E[rows], mk, color=c, ms=3, lw=1, label="secant E_M = σ_xx/ε_xx" + tag)
        asg.plot(eps[rows], sig[rows], mk, color=c, ms=3, lw=1, label="σ_xx" + tag)
        if "nu_M" in st:
            an.axhline(st["nu_M"], color=c, ls="-.", lw=0.9, label=f"result ν_M = {st['nu_M']:.4f}" + tag)
        if "E_M_Pa" in st:
            ae.axhline(st["E_M_Pa"] * 1e-9, color=c, ls="-.", lw=0.9,
                       label=f"result E_M = {st['E_M_Pa'] / 1e9:.2f} GPa" + tag)
            if "E_M_fit_Pa" in st:
                ae.axhline(st["E_M_fit_Pa"] * 1e-9, color=c, ls=":", lw=0.9,
                           label=f"least-squares slope {st['E_M_fit_Pa'] / 1e9:.2f} GPa" + tag)
        if "sigma_f_M_Pa" in st:
            sf = st["sigma_f_M_Pa"] / 1e6
            asg.axhline(sf, color="C3", ls="--", lw=1, label=f"σ_f,M = {sf:.2f} MPa" + tag)
            if "strain_at_peak" in st:
                asg.plot(st["strain_at_peak"] * PPM, sf, "C3x", ms=8)
    if "E_M_Pa" in summary:
        rec["E_M_Pa"] = summary["E_M_Pa"]
    top = np.nanmax(E[np.concatenate([r for *_, r in ten])]) if len(ten) else 0
    if band:
        ae.axhspan(band[0] * 1e-9, band[1] * 1e-9, color="C2", alpha=0.2, lw=0,
                   label=f"Hashin–Shtrikman bounds [{band[0] / 1e9:.2f}, {band[1] / 1e9:.2f}] GPa")
        rec["bounds_Pa"] = list(band)
        top = max(band[1] * 1e-9 * 1.15, min(top, 2 * band[1] * 1e-9))
    else:
        rec["bounds_Pa"] = None
        ae.plot([], [], " ", label="no Hashin–Shtrikman bounds (the scenario has no `reference`)")
    if np.isfinite(top) and top > 0:
        ae.set_ylim(0, top * 1.05)  # the first rows' secant (a few nm of strain) may lie above
    for ax, yl, sub in ((an, "ν_M [1]", "(a) Poisson's ratio"), (ae, "E_M [GPa]", "(b) Young's modulus"),
                        (asg, "σ_xx [MPa]", "(c) stress")):
        ax.set_xlabel("ε_xx [µm/m]")
        ax.set_ylabel(yl)
        ax.set_title(sub, fontsize=10)
        ax.grid(alpha=0.3)
        legend_below(ax)
    fig.suptitle(f"{summary.get('name', run.name)}: virtual tensile test")
    fig.tight_layout()
    plots["tensile"] = rec
    save(fig, run, "tensile.png", plots)


def read_history(run):
    """history.csv's columns as float arrays (units stripped), or None."""
    if not (run / "history.csv").is_file():
        return None
    h, n = read_csv(run / "history.csv")
    return {c: num(v) for c, v in h.items()} if n else None


def plot_schedule(run, ts, summary, stages, plots):
    """Per schedule stage: strain and per-leg breaks against T, T and breaks against master time
    (history.csv's records of the stage; without it, the timeseries rows, against iteration)."""
    sch = [s for s in stages if s[1] == "schedule"]
    if not sch:
        return
    hist = read_history(run)
    fig, axes = plt.subplots(3, len(sch), figsize=(8 * len(sch), 11), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 2, 2]})
    for col, (k, _, st, rows) in enumerate(sch):
        ax, bx, tx = axes[:, col]
        if hist is not None and np.any(hist["stage"] == k):
            sel = hist["stage"] == k
            T, t = hist["T"][sel], hist["master time"][sel]
            eps = (hist["eps_xx"][sel] + hist["eps_yy"][sel] + hist["eps_zz"][sel]) / 3
            broken = hist["broken_bonds"][sel]
            legs = draw_legs(ax, bx, T, eps, broken, t, tx)
            source = "history.csv"
        else:
            T = num(ts["T"])[rows]
            eps = ((num(ts["eps_xx"]) + num(ts["eps_yy"]) + num(ts["eps_zz"])) / 3)[rows]
            broken = num(ts["broken_bonds"])[rows]
            legs = draw_legs(ax, bx, T, eps, broken, num(ts["iteration"])[rows], tx)
            tx.set_xlabel("iteration [1]")
            source = "timeseries.csv"
        nb = summary.get("bonds")
        dmg = f", damage {int(broken[-1]) / nb:.4f}" if nb else ""
        ax.set_title(f"{summary.get('name', run.name)}: schedule, stage {k + 1}: {len(legs)} legs, "
                     f"{int(broken[-1])} bonds broken{dmg}", fontsize=10)
        plots["schedule"].append({"stage": k, "source": source, "legs": legs, "broken_end": int(broken[-1]),
                                  "T_axis": "K"})
    fig.tight_layout()
    save(fig, run, "schedule.png", plots)


def find_checkpoint(run):
    """RUN_DIR/checkpoints/final.h5, else the newest checkpoint there, or None."""
    d = run / "checkpoints"
    if (d / "final.h5").is_file():
        return d / "final.h5"
    cands = sorted(d.glob("*.h5"), key=lambda p: p.stat().st_mtime, reverse=True) if d.is_dir() else []
    return cands[0] if cands else None


def read_sample(path, bond_ids):
    """From a checkpoint (h5py): element positions, radii and phases, and the ends i, j of the
    bonds bond_ids; None when h5py or the file cannot give them."""
    try:
        import h5py
        with h5py.File(path, "r") as f:
            el, b = f["elements"], f["bonds"]
            pos = np.stack([el["position_" + c][()] for c in "xyz"], axis=1)
            i, j = b["i"][()], b["j"][()]
            return {"pos": pos, "radius": el["radius"][()], "phase": el["phase"][()],
                    "i": i[bond_ids], "j": j[bond_ids]}
    except (ImportError, OSError, KeyError, IndexError):
        return None


def read_breaks(run):
    """breaks.csv as arrays, or None."""
    path = run / "breaks.csv"
    if not path.is_file():
        return None
    b, n = read_csv(path)
    out = {c: num(v) for c, v in b.items()}
    out["n"] = n
    return out


def plot_breaks(run, summary, breaks, plots):
    """The bond breaks at the bonds' midpoints, coloured by the temperature of the break, with the
    inclusion elements: a 3D view and the section through the sample's centre."""
    if breaks is None or breaks["n"] == 0:
        return
    n = breaks["n"]
    elem = breaks["element"].astype(int)
    at = np.stack([breaks[c] for c in "xyz"], axis=1)  # the triggering element's centre at the break
    ck = find_checkpoint(run)
    sample = read_sample(ck, breaks["bond"].astype(int)) if ck else None
    if sample is not None:
        # The bond's midpoint at the break: the element's centre then plus half the bond vector
        # now (from element to its partner, in the checkpoint); the bond vector changes by the
        # strain since the break (<1e-2), a fraction of a micrometre on a bond.
        other = np.where(sample["i"] == elem, sample["j"], sample["i"])
        mid = at + 0.5 * (sample["pos"][other] - sample["pos"][elem])
        where = "bond midpoints"
        incl = sample["phase"] != 0
    else:
        mid, where, incl = at, "breaking elements' centres (no checkpoint to find the bonds' other ends)", None
    mm = mid * 1e3
    T = breaks["T"]
    fig = plt.figure(figsize=(15, 6.6))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.set_box_aspect((1, 1, 1))
    drawn_incl = 0
    if incl is not None and incl.any():
        p = sample["pos"][incl] * 1e3
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=6, c="0.55", alpha=0.25, depthshade=False,
                   label=f"inclusion elements ({int(incl.sum())})")
        drawn_incl = int(incl.sum())
    s = ax.scatter(mm[:, 0], mm[:, 1], mm[:, 2], c=T, cmap=CMAP, s=max(2, min(20, 4000 / n)),
                   depthshade=False, label=f"bond breaks ({n})")
    for setter, c in zip((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel), "xyz"):
        setter(f"{c} [mm]")
    ax.set_title(f"{n} bond breaks at the {where.split(' (')[0]}", fontsize=10)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.02), fontsize=8, frameon=False)
    # Section: the slab |z - z_c| < h through the centre, h one mean element diameter.
    bx = fig.add_subplot(1, 2, 2)
    fig.subplots_adjust(wspace=0.35)
    if sample is not None:
        zc = 0.5 * (sample["pos"][:, 2].min() + sample["pos"][:, 2].max())
        h = 2 * float(np.mean(sample["radius"]))
        in_slab = np.abs(mid[:, 2] - zc) < h
        el_slab = np.abs(sample["pos"][:, 2] - zc) < sample["radius"]
        for e in np.nonzero(el_slab & incl)[0]:
            r = math.sqrt(max(sample["radius"][e] ** 2 - (sample["pos"][e, 2] - zc) ** 2, 0.0))
            bx.add_patch(Circle(sample["pos"][e, :2] * 1e3, r * 1e3, fc="0.75", ec="0.5", lw=0.4))
        extra = [Patch(fc="0.75", ec="0.5", label="inclusion elements cut by z = z_c")]
        bx.scatter(mm[in_slab, 0], mm[in_slab, 1], c=T[in_slab], cmap=CMAP, vmin=T.min(), vmax=T.max(),
                   s=10, label=f"bond breaks with |z − z_c| < {h * 1e3:.3f} mm ({int(in_slab.sum())})")
        lo, hi = sample["pos"].min(axis=0) * 1e3, sample["pos"].max(axis=0) * 1e3
        bx.set_xlim(lo[0], hi[0])
        bx.set_ylim(lo[1], hi[1])
        bx.set_title(f"section through the centre, z_c = {zc * 1e3:.3f} mm: {int(in_slab.sum())} breaks", fontsize=10)
        plots["breaks_section"] = {"z_c_m": zc, "half_width_m": h, "points": int(in_slab.sum())}
    else:
        extra = []
        bx.scatter(mm[:, 0], mm[:, 1], c=T, cmap=CMAP, s=6, label=f"bond breaks ({n}), projected on z")
        bx.set_title("projection on the x-y plane", fontsize=10)
    bx.set_aspect("equal")
    bx.set_xlabel("x [mm]")
    bx.set_ylabel("y [mm]")
    legend_below(bx, extra=extra)
    fig.colorbar(s, ax=[ax, bx], shrink=0.75, pad=0.02, label="temperature at the break T [K]")
    fig.suptitle(f"{summary.get('name', run.name)}: {n} bond breaks (breaks.csv), at the {where}")
    plots["breaks"] = {"points": int(len(mm)), "title_count": n, "position": where, "checkpoint": str(ck) if ck else None,
                       "inclusion_elements_drawn": drawn_incl, "T_min_K": float(T.min()), "T_max_K": float(T.max()),
                       "midpoints_m": None if sample is None else [float(v) for v in mid.mean(axis=0)]}
    save(fig, run, "breaks.png", plots)


def main(argv):
    """Reads RUN_DIR and writes every plot its stages allow, then plots/plots.json."""
    if len(argv) != 2:
        print("usage: plot_run.py RUN_DIR", file=sys.stderr)
        sys.exit(2)
    run = pathlib.Path(argv[1])
    if not (run / "timeseries.csv").is_file():
        print(f"plot_run.py: {run / 'timeseries.csv'} not found", file=sys.stderr)
        sys.exit(2)
    ts, _ = read_csv(run / "timeseries.csv")
    summary = json.loads((run / "summary.json").read_text()) if (run / "summary.json").is_file() else {}
    stages = split_stages(ts, summary)
    breaks = read_breaks(run)
    plots = {"run": str(run), "files": [], "dilatometry": [], "thermal_strain": [], "schedule": [],
             "stages": [{"stage": k, "type": kind, "rows": int(len(r))} for k, kind, _, r in stages]}
    plot_dilatometry(run, ts, summary, stages, plots)
    plot_thermal_strain(run, ts, summary, stages, breaks, plots)
    plot_tensile(run, ts, summary, stages, plots)
    plot_schedule(run, ts, summary, stages, plots)
    plot_breaks(run, summary, breaks, plots)
    (run / "plots").mkdir(exist_ok=True)
    path = run / "plots" / "plots.json"
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(plots, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, path)
    print(path)


if __name__ == "__main__":
    main(sys.argv)
