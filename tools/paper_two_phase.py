"""Figures 14-16 of André et al. (2017): the two-phase samples against the inclusion fraction,
undamaged and damaged, and the damaged runs' strain and broken bonds against T."""
import sys

import matplotlib.pyplot as plt
import numpy as np

from paper_sweep import (FRACTION, GPA, PPM, RULE_LABELS, SIGMA_F, StudyError, band, conditions_text, is_undamaged,
                         legend_below, mean_sd, num, read_csv, seeds_text)
from plot_run import C0


def against_fraction(ax, sweep, rows, key, scale, label, style, figure):
    """Mean +/- sd of `key` over the seeds against the inclusion fraction [%], rows of table.csv,
    and each run of results.csv as a small point; the legend says how many seeds each mean has."""
    x = sweep.number("table", FRACTION, figure)[rows] * 100
    mean, sd = sweep.stat(key, figure)
    order = np.argsort(x)
    seeds = seeds_text(sweep.number("table", "done", figure)[rows])
    ax.errorbar(x[order], mean[rows][order] * scale, yerr=sd[rows][order] * scale, capsize=3,
                label=f"{label} (mean ± sd over {seeds})", **style)
    runs_sigma = is_undamaged(sweep.column("results", SIGMA_F, figure))
    want = is_undamaged(sweep.column("table", SIGMA_F, figure))[rows][0] if rows.any() else True
    pick = (runs_sigma == want) & (np.array(sweep.column("results", "status", figure)) == "done")
    ax.plot(sweep.number("results", FRACTION, figure)[pick] * 100,
            sweep.number("results", key, figure)[pick] * scale, ls="none", marker=".", ms=3,
            color=style.get("color"), alpha=0.5)


def bounds_vs_fraction(ax_E, ax_a, sweep, figure):
    x = sweep.number("table", FRACTION, figure) * 100
    ok = ~np.isnan(sweep.number("table", "E_lower_Pa.mean", figure))
    band(ax_E, x[ok], sweep.number("table", "E_lower_Pa.mean", figure)[ok] * GPA,
         sweep.number("table", "E_upper_Pa.mean", figure)[ok] * GPA, "Hashin–Shtrikman bounds")
    band(ax_a, x[ok], sweep.number("table", "alpha_lower_per_K.mean", figure)[ok] * PPM,
         sweep.number("table", "alpha_upper_per_K.mean", figure)[ok] * PPM, "Levin bounds (HS moduli)")


def fraction_axes(title):
    fig, (ax_E, ax_a) = plt.subplots(1, 2, figsize=(11, 4.3))
    for ax, name in ((ax_E, "E_M [GPa]"), (ax_a, "α_M [10⁻⁶ 1/K]")):
        ax.set_xlabel("inclusion volume fraction [%]")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    ax_E.set_title("(a) Young's modulus", fontsize=10)
    ax_a.set_title("(b) thermal expansion coefficient", fontsize=10)
    fig.suptitle(title)
    return fig, ax_E, ax_a


UNDAMAGED = dict(color="C0", marker="o", ms=5, lw=1.3)
RULE_STYLES = {"paper": dict(color="C3", marker="s", ms=5, lw=1.3),  # the damaged runs, by failure rule
               "softening": dict(color="C4", marker="D", ms=5, lw=1.3)}
# What the rate study measured of the sweep's rate (docs/paper-reproduction.md, "The damaged state
# against the loading rate" and "The softening rule against the rate"; 30 %, seed 1, records
# docs/paper/data/damage_rate_10k and damage_rate_softening_10k): at 10,000 elements and 0.05 K per
# iteration the damaged E_M is 8.4 % (the paper's rule: 47.21 against 51.55 GPa) and 3.2 % (softening:
# 72.37 against 74.75 GPa) under its value at 1/8 of that rate. Said under Figure 15 when it is that rate.
SWEEP_RATE = dict(elements=[10000], dT=[0.05], note=(
    "At this rate and resolution the damaged E_M lies under its value at ⅛ of the rate (30 %, seed 1;\n"
    "docs/paper-reproduction.md, the rate study): about 8 % under the paper's rule, about 3 % under the softening rule."))


def rule_style(sweep, figure):
    return RULE_STYLES.get(sweep.failure_rule(figure), dict(color="C5", marker="^", ms=5, lw=1.3))


def rule_name(sweep, figure):
    return RULE_LABELS.get(sweep.failure_rule(figure), sweep.failure_rule(figure))


def plot_two_phase(sweeps, writer, fraction=0.45):
    """Figures 14-16 from the two-phase folders, one per failure rule (fig14_15_16.yaml's, with the
    undamaged runs, and fig15_16_softening.yaml's damaged runs): Figure 14 from the undamaged runs,
    Figures 15-16 with every folder's damaged runs beside each other."""
    figure = "Figures 14-16"
    states = [(s, is_undamaged(s.column("table", SIGMA_F, figure)), s.number("table", "done", figure) > 0)
              for s in sweeps]
    undamaged = [(s, u & d) for s, u, d in states if (u & d).any()]
    damaged = [(s, ~u & d) for s, u, d in states if (~u & d).any()]
    # Figure 14: both phases unbreakable; the CTE of the whole cooling.
    for sweep, rows in undamaged[:1]:
        fig, ax_E, ax_a = fraction_axes("Figure 14: undamaged two-phase samples against the bounds")
        bounds_vs_fraction(ax_E, ax_a, sweep, "Figure 14")
        against_fraction(ax_E, sweep, rows, "E_M_Pa", GPA, "E_M", UNDAMAGED, "Figure 14")
        against_fraction(ax_a, sweep, rows, "alpha_M_fit_per_K.mean", PPM,
                         "α_M (fit 450 → 20 °C)", UNDAMAGED, "Figure 14")
        legend_below(fig, (ax_E, ax_a))
        writer.save(fig, "fig14_undamaged.png", sweep)
    if not damaged:
        return
    # Figure 15: breakable glass, its damaged E_M and the CTE of the damaged regime (300 -> 20 C).
    figure = "Figure 15"
    fig, ax_E, ax_a = fraction_axes("Figure 15: damaged against undamaged two-phase samples")
    bounds_vs_fraction(ax_E, ax_a, max(sweeps, key=lambda s: s.n_groups), figure)
    for sweep, rows in undamaged[:1]:
        against_fraction(ax_E, sweep, rows, "E_M_Pa", GPA, "undamaged E_M", UNDAMAGED, figure)
        against_fraction(ax_a, sweep, rows, "alpha_M_fit_per_K.mean", PPM,
                         "undamaged α_M (450 → 20 °C)", UNDAMAGED, figure)
    lines, rates = [], []
    for sweep, rows in damaged:
        name, style = rule_name(sweep, figure), rule_style(sweep, figure)
        against_fraction(ax_E, sweep, rows, "E_M_Pa", GPA, f"damaged E_M, {name}", style, figure)
        against_fraction(ax_a, sweep, rows, "alpha_M_damaged_per_K.mean", PPM,
                         f"damaged α_M (300 → 20 °C), {name}", style, figure)
        c = sweep.conditions(figure)
        rates.append(c["dT"] == SWEEP_RATE["dT"] and c["elements"] == SWEEP_RATE["elements"])
        lines.append(f"{conditions_text(sweep, figure)}, {', '.join(f'{n:,}' for n in c['elements'])} elements "
                     f"({sweep.dir})")
    if all(rates):
        lines.append(SWEEP_RATE["note"])
    legend_below(fig, (ax_E, ax_a))
    fig.text(0.5, -0.14 - 0.03 * len(damaged), "\n".join(lines), ha="center", va="top", fontsize=8)
    writer.save(fig, "fig15_damaged.png", damaged[0][0])
    plot_fig16([s for s, _ in damaged], writer, fraction)


def fit_range(summary_cols, i, key):
    """(from_K, to_K) of the dilatometry fit named key in results.csv row i, or None."""
    for n in range(16):
        k = f"stages.0.fits.{n}.key"
        if k not in summary_cols:
            return None
        if summary_cols[k][i] == key:
            return (float(summary_cols[f"stages.0.fits.{n}.from_K"][i]),
                    float(summary_cols[f"stages.0.fits.{n}.to_K"][i]))
    return None


def fig16_runs(sweep, fraction, figure):
    """results.csv rows of the finished damaged runs at `fraction`."""
    r = sweep.results
    frac = sweep.number("results", FRACTION, figure)
    return [i for i in range(sweep.n_runs)
            if not is_undamaged([r[SIGMA_F][i]])[0] and abs(frac[i] - fraction) < 1e-9 and r["status"][i] == "done"]


FITS = (("alpha_M_undamaged_per_K", "undamaged-regime fit", "--"), ("alpha_M_damaged_per_K", "damaged-regime fit", "-."))


def fig16_cooling(sweep, run, figure):
    """T [K], the mean strain, the broken bonds and S_c [1/m] (nan where the time series predates it) of
    one run's cooling."""
    ts_path = sweep.dir / "runs" / run / "timeseries.csv"
    if not ts_path.is_file():
        raise StudyError(f"{sweep.dir}: run {run} has no timeseries.csv (needed for {figure})")
    ts, n = read_csv(ts_path)
    for c in ("stage", "T", "eps_xx", "eps_yy", "eps_zz", "broken_bonds"):
        if c not in ts:
            raise StudyError(f"{ts_path} has no column '{c}' (needed for {figure})")
    cool = np.array([s == "dilatometry" for s in ts["stage"]])
    sc = num(ts["crack_area_density"]) if "crack_area_density" in ts else np.full(n, np.nan)
    eps = (num(ts["eps_xx"]) + num(ts["eps_yy"]) + num(ts["eps_zz"])) / 3
    return num(ts["T"])[cool], eps[cool], num(ts["broken_bonds"])[cool], sc[cool]


def fig16_rule(sweep, pick, axes, figure):
    """One failure rule's runs in Figure 16's panels (strain with the two regimes' regressions, the
    strain less the undamaged-regime line, broken bonds, S_c), in the rule's colour: each run's curve,
    each regression's slope from the summary on the line through the mean of the run's recorded points
    in the fit's range (where a least-squares line passes), the first break. Returns the caption lines."""
    ax, dx, bx, cx = axes
    r, name, color = sweep.results, rule_name(sweep, figure), rule_style(sweep, figure)["color"]
    slopes = {key: [] for key, _, _ in FITS}
    for i in pick:
        T, eps, broken, sc = fig16_cooling(sweep, r["run"][i], figure)
        ax.plot(T - C0, eps * PPM, color=color, lw=1, alpha=0.6, label=f"mean thermal strain, {name} (each seed)")
        bx.plot(T - C0, broken, color=color, lw=1.2, alpha=0.8, label=f"{name} (each seed)")
        cx.plot(T - C0, sc, color=color, lw=1.2, alpha=0.8)
        lines = {}
        for key, label, ls in FITS:
            rng = fit_range(r, i, key)
            if rng is None:
                raise StudyError(f"{sweep.dir}/results.csv: run {r['run'][i]} has no stages.0.fits.N.key = "
                                 f"'{key}' (the fit's range, needed for {figure})")
            slope = float(r[key + ".mean"][i])
            slopes[key].append(slope)
            lo, hi = min(rng), max(rng)
            inside = (T >= lo) & (T <= hi)
            if not inside.any():
                continue
            mT, me = T[inside].mean(), eps[inside].mean()
            t = np.array([lo, hi])
            ax.plot(t - C0, (me + slope * (t - mT)) * PPM, color="k", ls=ls, lw=1.2, alpha=0.7, label=label)
            lines[key] = (mT, me, slope, t)
        # The slope change made visible: the strain less the undamaged-regime line, extended.
        if "alpha_M_undamaged_per_K" in lines:
            mT, me, slope, _ = lines["alpha_M_undamaged_per_K"]
            dx.plot(T - C0, (eps - (me + slope * (T - mT))) * PPM, color=color, lw=1, alpha=0.6)
            if "alpha_M_damaged_per_K" in lines:
                mT2, me2, slope2, t = lines["alpha_M_damaged_per_K"]
                dx.plot(t - C0, ((me2 + slope2 * (t - mT2)) - (me + slope * (t - mT))) * PPM, color="k", ls="-.",
                        lw=1.2, alpha=0.7)
        tb = float(r["stages.0.first_break_T_K"][i])
        if tb > 0:
            for a in axes:
                a.axvline(tb - C0, color=color, ls=":", lw=1.2, label=f"first break, {name} (each seed)")
    text = [f"{name}: " + "; ".join(f"{label} α_M = {mean_sd(np.array(slopes[key]) * PPM, 3)}×10⁻⁶ 1/K"
                                     for key, label, _ in FITS) + f" ({seeds_text([len(pick)])}; "
            f"{conditions_text(sweep, figure, rule=False)})"]
    return text


def plot_fig16(sweeps, writer, fraction):
    """Strain, broken bonds and S_c against T of the damaged runs at 45 %, one colour per failure rule
    (one folder each)."""
    figure = "Figure 16"
    picks = [(s, fig16_runs(s, fraction, figure)) for s in sweeps]
    for s, pick in picks:
        if not pick:
            print(f"plot_paper.py: {s.dir}: no finished damaged run at {fraction * 100:.0f} % inclusions: not in "
                  "Figure 16", file=sys.stderr)
    picks = [(s, pick) for s, pick in picks if pick]
    if not picks:
        return
    for s, _ in picks:
        for key in ("alpha_M_undamaged_per_K.mean", "alpha_M_damaged_per_K.mean", "stages.0.first_break_T_K",
                    "alpha_lower_per_K", "alpha_upper_per_K"):
            s.column("results", key, figure)
    fig, axes = plt.subplots(4, 1, figsize=(8, 12), sharex=True, gridspec_kw=dict(height_ratios=(3, 2, 2, 2)))
    text = []
    for s, pick in picks:
        text += fig16_rule(s, pick, axes, figure)
    s, pick = picks[0]
    lo_b = np.nanmean(num([s.results["alpha_lower_per_K"][i] for i in pick])) * PPM
    hi_b = np.nanmean(num([s.results["alpha_upper_per_K"][i] for i in pick])) * PPM
    text.append(f"Levin bounds: [{lo_b:.3f}, {hi_b:.3f}]×10⁻⁶ 1/K")
    ax, dx, bx, cx = axes
    ax.set_ylabel("(ε_xx+ε_yy+ε_zz)/3 [10⁻⁶]")
    dx.set_ylabel("strain less the undamaged-\nregime line [10⁻⁶]")
    bx.set_ylabel("broken bonds [1]")
    cx.set_ylabel("crack surface per volume\nS_c [1/m]")
    cx.set_xlabel("temperature T [°C]")
    for a in axes:
        a.grid(alpha=0.3)
    ax.set_title(f"Figure 16: cooling of damaged samples with {fraction * 100:.0f} % inclusions", fontsize=11)
    legend_below(fig, axes)
    fig.text(0.5, -0.09, "\n".join(text), ha="center", va="top", fontsize=8)
    writer.save(fig, "fig16_thermal_strain.png", s)
