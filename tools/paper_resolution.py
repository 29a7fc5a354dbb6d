"""The resolution studies: E_M, alpha_M and the damage against the elements per inclusion, a line
per interface rule, and the single inclusion's pressure against Selsing's."""
import math

import matplotlib.pyplot as plt
import numpy as np

from paper_sweep import (ELEMENTS, FRACTION, GPA, PPM, RULE, RULE_LABELS, SIGMA_F, StudyError, is_undamaged,
                         legend_below, series_label)


def resolution_rows(sweep, figure):
    """The table.csv rows of one resolution folder as arrays: fraction, elements, elements per
    inclusion, undamaged?, done (the finished runs), interface rule, series label, E_M, alpha_M, the
    broken share, S_c and S_G (mean, sd; S_c, S_G nan in records older than them) and the four bounds."""
    t, n = sweep.table, sweep.n_groups
    # The fraction: the varied key, else the scenario's (a `set:` value) from the summary.
    frac = sweep.number("table", FRACTION if FRACTION in sweep.varied else "volume_fraction_target.mean", figure)
    c = sweep.conditions(figure)  # the scenario's glass and interface rule where the sweep does not vary them
    und = is_undamaged(t[SIGMA_F]) if SIGMA_F in sweep.varied else np.full(n, bool(np.all(np.isinf(c["sigma_f"]))))
    interface = np.array(t[RULE] if RULE in sweep.varied else [", ".join(c["interface"])] * n, dtype=object)
    other = [k for k in sweep.varied if k not in (ELEMENTS, FRACTION) and k.split(".")[-1] != "seed"]
    E, E_sd = sweep.stat("E_M_Pa", figure)
    a, a_sd = sweep.stat("alpha_M_fit_per_K.mean", figure)
    if (~und).any():  # the damaged runs' CTE: the regression over the damaged regime
        a_dam, a_dam_sd = sweep.stat("alpha_M_damaged_per_K.mean", figure)
        a, a_sd = np.where(und, a, a_dam), np.where(und, a_sd, a_dam_sd)
    dmg, dmg_sd = sweep.stat("damage", figure)
    Sc, Sc_sd = sweep.stat("crack_area_density_per_m", figure, optional=True)
    SG, SG_sd = sweep.stat("dissipated_crack_area_density_per_m", figure, optional=True)
    return dict(
        dmg=dmg, dmg_sd=dmg_sd, Sc=Sc, Sc_sd=Sc_sd, SG=SG, SG_sd=SG_sd, fraction=np.round(frac, 9),
        elements=sweep.stat("elements", figure)[0], epi=sweep.stat("elements_per_inclusion", figure)[0], und=und,
        done=sweep.number("table", "done", figure) > 0, runs=sweep.number("table", "done", figure), interface=interface,
        label=np.array([", ".join(series_label(k, t[k][j]) for k in other) for j in range(n)], dtype=object),
        E=E, E_sd=E_sd, a=a, a_sd=a_sd,
        **{k: sweep.number("table", k + ".mean", figure)
           for k in ("E_lower_Pa", "E_upper_Pa", "alpha_lower_per_K", "alpha_upper_per_K")})


def plot_resolution(sweeps, writer):
    """E_M and alpha_M against the elements per inclusion (the sample's elements where the samples
    have no inclusion), a row per inclusion fraction, a line per interface rule and state (and any
    other varied key), with the bounds of the row's fraction as a band. One folder, or several (say
    one per resolution, with other seed counts), drawn together."""
    figure = "the resolution study"
    parts = [resolution_rows(s, figure) for s in sweeps]
    d = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    done = d["done"]
    rows = sorted(set(d["fraction"][done]))
    names = list(dict.fromkeys(d["label"][done]))
    damaged = bool((~d["und"] & done).any())  # a third column: the broken-bond fraction
    fig, axes = plt.subplots(len(rows), 3 if damaged else 2, figsize=(16 if damaged else 11, 3.8 * len(rows)),
                             squeeze=False)
    markers = "osD^v<>"
    x_names = set()
    for row, f in enumerate(rows):
        ax_E, ax_a = axes[row][:2]
        in_row = done & (d["fraction"] == f)
        use_epi = bool(np.all(d["epi"][in_row] > 0))
        x = d["epi"] if use_epi else d["elements"]
        x_names.add("elements per inclusion (the summary's)" if use_epi else "sample elements")
        for s, name in enumerate(names):
            sel = in_row & (d["label"] == name)
            if not sel.any():
                continue
            order = np.argsort(x[sel])
            style = dict(color=f"C{s}", marker=markers[s % len(markers)], capsize=3, lw=1.3, label=name,
                         ls="-" if d["und"][sel].all() else "--")
            ax_E.errorbar(x[sel][order], d["E"][sel][order] * GPA, yerr=d["E_sd"][sel][order] * GPA, **style)
            ax_a.errorbar(x[sel][order], d["a"][sel][order] * PPM, yerr=d["a_sd"][sel][order] * PPM, **style)
            if damaged and not d["und"][sel].all():
                axes[row][2].errorbar(x[sel][order], d["dmg"][sel][order] * 100, yerr=d["dmg_sd"][sel][order] * 100,
                                      **style)
        j = np.flatnonzero(in_row)[0]
        for ax, lo, hi, scale, lab in ((ax_E, "E_lower_Pa", "E_upper_Pa", GPA, "Hashin–Shtrikman bounds"),
                                       (ax_a, "alpha_lower_per_K", "alpha_upper_per_K", PPM,
                                        "Levin bounds (HS moduli)")):
            if not math.isnan(d[lo][j]):
                ax.axhspan(d[lo][j] * scale, d[hi][j] * scale, color="0.75", alpha=0.5, lw=0, label=lab, zorder=0)
            ax.set_xlabel("elements per inclusion [1]" if use_epi else "sample elements [1]")
            if x[in_row].max() > 3 * x[in_row].min():
                ax.set_xscale("log")
            ax.grid(alpha=0.3, which="both")
        ax_E.set_ylabel("E_M [GPa]")
        ax_a.set_ylabel("α_M [10⁻⁶ 1/K]")
        ax_E.set_title(f"{f * 100:.0f} % inclusions: Young's modulus", fontsize=10)
        ax_a.set_title(f"{f * 100:.0f} % inclusions: thermal expansion coefficient", fontsize=10)
        if damaged:
            ax_d = axes[row][2]
            ax_d.set_xlabel("elements per inclusion [1]" if use_epi else "sample elements [1]")
            if x[in_row].max() > 3 * x[in_row].min():
                ax_d.set_xscale("log")
            ax_d.set_ylabel("broken bonds / bonds [%]")
            ax_d.set_title(f"{f * 100:.0f} % inclusions: damage (damaged runs)", fontsize=10)
            ax_d.grid(alpha=0.3, which="both")
    fig.suptitle("Resolution study: the interface rule against the sample's resolution (mean ± sd over seeds)")
    fig.tight_layout()
    legend_below(fig, axes, ncol=3)
    fig.text(0.5, -0.12, "α_M: the regression over 450 → 20 °C (undamaged runs), over 300 → 20 °C (damaged "
             f"runs); x: {' or '.join(sorted(x_names))}; from {', '.join(str(s.dir) for s in sweeps)}",
             ha="center", va="top", fontsize=8, wrap=True)
    writer.save(fig, "resolution.png", sweeps[0])


DAMAGED_QUANTITIES = (("E", GPA, "E_M [GPa]", "damaged Young's modulus"),
                      ("a", PPM, "α_M 300 → 20 °C [10⁻⁶ 1/K]", "damaged thermal expansion"),
                      ("dmg", 100, "broken bonds / bonds [%]", "broken share"),
                      ("Sc", 1, "S_c [1/m]", "crack surface per volume"),
                      ("SG", 1, "S_G [1/m]", "crack surface by the energy dissipated"))
NEWER = {"Sc": "S_c", "SG": "S_G"}  # the quantities records can predate, by their names
CALIBRATED = "calibrated per resolution"  # the glass of a series whose sigma_f_mu is calibrated at each size
DODGE = 1.05  # the calibrated series drawn at 1.05 x its elements, off the fixed glass's points


def sigma_text(conditions):
    """The breakable glass's sigma_f_mu of Sweep.conditions() in MPa: '31.06', '30.10 / 34.36'."""
    return " / ".join(f"{v * 1e-6:.2f}" for v in conditions["sigma_f"] if not np.isinf(v))


def glass_keys(folders, figure):
    """{folder: (failure rule, glass)} of the folders with breakable glass: glass is CALIBRATED where
    the folder's every breakable run has its glass calibrated at its resolution (Sweep.conditions'
    calibrated: the matrix's material file, not overridden, has a `calibration:` block for the run's
    elements and failure rule) and no folder of that rule runs the same sigma_f_mu at another
    resolution (res10k's glass.yaml, calibrated at 10,000 elements, is the fixed glass that res33k and
    res100k run too); else the sigma_f_mu text ('31.06', '30.10 / 34.36'): one fixed-glass series."""
    found = {}
    for sweep in folders:
        c = sweep.conditions(figure)
        if sigma_text(c):
            found[sweep] = (sweep.failure_rule(figure), sigma_text(c), c["calibrated"] == [True], tuple(c["elements"]))
    sizes = {}
    for rule, text, _, elements in found.values():
        sizes.setdefault((rule, text), set()).update(elements)
    return {sweep: (rule, CALIBRATED if here and len(sizes[(rule, text)]) == 1 else text)
            for sweep, (rule, text, here, _) in found.items()}


def damaged_points(sweeps, completing, figure):
    """The damaged series-interface rows of `sweeps` by series: {(failure rule, glass): {"name": legend
    label, "sigma": {elements: sigma_f_mu text}, "points": {(fraction, elements): {quantity: (mean, sd,
    seeds, dT)}}}}, glass as glass_keys() gives it; a quantity taken from the first folder that has a
    value. `completing` folders (fig14_15_16's, the same 10,000-element runs as res10k's) only fill in
    quantities that a point of `sweeps` lacks (S_c, which the res* records predate), at the point's
    dT. Also the folders that gave a value."""
    keys = glass_keys(list(sweeps) + list(completing), figure)
    series, used = {}, []
    for sweep in list(sweeps) + list(completing):
        if sweep not in keys:
            if sweep in sweeps and not sweep.conditions(figure)["sigma_f"]:
                raise StudyError(f"{sweep.dir}: no finished run yet (results.csv: no status 'done'; needed for "
                                 f"{figure})")
            if sweep in sweeps and RULE not in sweep.varied:
                raise StudyError(f"{sweep.dir}: unbreakable glass (sigma_f_mu = inf) in every run: not a damaged "
                                 f"resolution study (needed for {figure})")
            continue
        key = keys[sweep]
        if sweep in completing and key not in series:
            continue
        d, c = resolution_rows(sweep, figure), sweep.conditions(figure)
        entry = series.setdefault(key, {"sigma": {}, "points": {}})
        dT = " / ".join(f"{v:g}" for v in c["dT"])
        for j in np.flatnonzero(d["done"] & ~d["und"] & (d["interface"] == "series")):
            at = (d["fraction"][j], int(round(d["elements"][j])))
            if sweep in completing and (at not in entry["points"] or
                                        any(v[3] != dT for v in entry["points"][at].values())):
                continue
            point = entry["points"].setdefault(at, {})
            entry["sigma"].setdefault(at[1], sigma_text(c))
            for q, _, _, _ in DAMAGED_QUANTITIES:
                if q not in point and not np.isnan(d[q][j]):
                    point[q] = (d[q][j], d[q + "_sd"][j], int(d["runs"][j]), dT)
                    used += [] if sweep in used else [sweep]
    for (rule, glass), entry in series.items():
        sigma = " / ".join(entry["sigma"][n] for n in sorted(entry["sigma"]))
        entry["name"] = RULE_LABELS.get(rule, rule) + (f", σ_fµ {CALIBRATED} ({sigma} MPa)" if glass == CALIBRATED
                                                       else f", σ_fµ {glass} MPa")
    return series, used


def plot_resolution_damaged(sweeps, writer, completing=()):
    """The damaged state against the sample's elements, a line per failure rule and glass (a fixed
    sigma_f_mu, or the glass calibrated per resolution: glass_keys()): E_M, alpha_M (300 -> 20 C), the
    broken share, S_c and S_G, a row per inclusion fraction, mean ± sd over the seeds (the calibrated
    glass's series dashed, at DODGE x its elements), each point's seed count written beside it; the
    caption gives each point's cooling rate.
    sweeps: resolution folders (their damaged series-interface runs) and damage-resolution folders."""
    figure = "the damaged resolution study"
    series, used = damaged_points(sweeps, completing, figure)
    elements = [n for entry in series.values() for _, n in entry["points"]]
    rows = sorted({f for entry in series.values() for f, _ in entry["points"]})
    fig, axes = plt.subplots(len(rows), len(DAMAGED_QUANTITIES), figsize=(25, 3.9 * len(rows)), squeeze=False)
    caption = []
    for s, ((_, glass), entry) in enumerate(series.items()):
        name, points = entry["name"], entry["points"]
        style = dict(color=f"C{[3, 4, 2, 5][s % 4]}", marker="sDo^"[s % 4], capsize=3, lw=1.3, label=name,
                     ls="--" if glass == CALIBRATED else "-")
        for row, f in enumerate(rows):
            for col, (q, scale, _, _) in enumerate(DAMAGED_QUANTITIES):
                xs = sorted(n for (g, n), p in points.items() if g == f and q in p)
                if not xs:
                    continue
                m, sd, seeds, _ = (np.array(v) for v in zip(*(points[(f, n)][q] for n in xs)))
                ax = axes[row][col]
                xs = [n * (DODGE if glass == CALIBRATED else 1) for n in xs]
                ax.errorbar(xs, m.astype(float) * scale, yerr=sd.astype(float) * scale, **style)
                for x, y, k in zip(xs, m.astype(float) * scale, seeds):
                    ax.annotate(f"{k}", (x, y), xytext=(5, 4), textcoords="offset points", fontsize=7,
                                color=style["color"])
        per_n = {}
        for (f, n), p in points.items():
            for q, (_, _, seeds, dT) in p.items():
                per_n.setdefault(n, set()).add((seeds, dT))
        missing = [f"no {what} at {', '.join(f'{n:,}' for n in ns)} elements (records older than {what})"
                   for q, what in NEWER.items() if (ns := sorted({n for (f, n), p in points.items() if q not in p}))]
        caption.append(f"{name}: " + "; ".join(
            f"{n:,} elements: " + ", ".join(f"{k} seed{'s' if k != 1 else ''} at {dT} K/iteration"
                                           for k, dT in sorted(per_n[n])) for n in sorted(per_n))
            + "".join(f"; {m}" for m in missing))
    for row, f in enumerate(rows):
        for col, (_, _, ylabel, title) in enumerate(DAMAGED_QUANTITIES):
            ax = axes[row][col]
            ax.set_xscale("log")
            ax.set_xlim(min(elements) / 1.3, max(elements) * 1.3)
            ax.set_xlabel("sample elements [1]")
            ax.set_ylabel(ylabel)
            ax.set_title(f"{f * 100:.0f} % inclusions: {title}", fontsize=10)
            ax.grid(alpha=0.3, which="both")
    fig.suptitle("Damaged two-phase samples against the resolution, by failure rule and glass (series interface "
                 "bonds; mean ± sd over the seeds, the number beside a point its seeds)")
    fig.tight_layout()
    legend_below(fig, axes, ncol=3)
    caption.append("S_c: crack_area_density_per_m (the broken bonds' facets); S_G: dissipated_crack_area_density_per_m "
                   "(the crack counted by the fracture energy dissipated)"
                   + (f"; the glass {CALIBRATED} drawn at {DODGE:g} × its elements" if any(
                       glass == CALIBRATED for _, glass in series) else "")
                   + ". From " + ", ".join(str(s.dir) for s in used))
    fig.text(0.5, -0.06, "\n".join(caption), ha="center", va="top", fontsize=8, wrap=True)
    writer.save(fig, "resolution_damaged.png", sweeps[0])


def plot_selsing(sweep, writer):
    """The single inclusion's pressure against Selsing's (paper eq. 2-3) with the resolution: the
    mean hydrostatic stress of the inclusion's elements (all of them, and the core: those without an
    interface bond) over -p, against the elements per inclusion, a line per interface rule, the
    10 % tolerance of the validation test as a band."""
    figure = "the Selsing resolution study"
    done = np.array(sweep.column("results", "status", figure)) == "done"
    epi = sweep.number("results", "elements_per_inclusion", figure)
    p = sweep.number("results", "selsing_pressure_Pa", figure)
    rules = np.array(sweep.column("results", RULE, figure))
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    ax.axhspan(0.9, 1.1, color="0.75", alpha=0.5, lw=0, label="Selsing ± 10 % (the validation test)", zorder=0)
    ax.axhline(1.0, color="0.4", lw=0.8)
    for s, rule in enumerate(dict.fromkeys(rules[done])):
        sel = done & (rules == rule)
        order = np.argsort(epi[sel])
        for key, ls, what in (("inclusion_hydrostatic_stress_Pa", "-", "all its elements"),
                              ("inclusion_core_hydrostatic_stress_Pa", ":", "its core")):
            sigma = sweep.number("results", key, figure, optional=True)[sel]
            # no value (nan) where the inclusion has no core element (every one on the rim)
            ratio = -sigma / p[sel]
            ax.plot(epi[sel][order], ratio[order], ls=ls, marker="os"[s % 2], color=f"C{s}",
                    label=f"interface rule {rule}: {what}")
    ax.set_xscale("log")
    ax.set_xlabel("elements per inclusion [1]")
    ax.set_ylabel("−σ_h(inclusion) / p_Selsing [1]")
    ax.set_title("One alumina inclusion in glass cooled by 430 K: pressure against Selsing's", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    legend_below(fig, ax, ncol=2)
    writer.save(fig, "selsing_resolution.png", sweep)
