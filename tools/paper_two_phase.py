"""Figures 14-16 of André et al. (2017): the two-phase samples against the inclusion fraction,
undamaged and damaged, and the damaged runs' strain and broken bonds against T."""
import sys

import matplotlib.pyplot as plt
import numpy as np

from paper_sweep import (FRACTION, GPA, PPM, SIGMA_F, StudyError, band, is_undamaged, legend_below, mean_sd,
                         num, read_csv)
from plot_run import C0


def against_fraction(ax, sweep, rows, key, scale, label, style, figure):
    """Mean +/- sd of `key` over the seeds against the inclusion fraction [%], rows of table.csv,
    and each run of results.csv as a small point."""
    x = sweep.number("table", FRACTION, figure)[rows] * 100
    mean, sd = sweep.stat(key, figure)
    order = np.argsort(x)
    ax.errorbar(x[order], mean[rows][order] * scale, yerr=sd[rows][order] * scale, capsize=3,
                label=label + " (mean ± sd over seeds)", **style)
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
DAMAGED = dict(color="C3", marker="s", ms=5, lw=1.3)


def plot_two_phase(sweep, writer, fraction=0.45):
    figure = "Figures 14-16"
    und = is_undamaged(sweep.column("table", SIGMA_F, figure))
    done = sweep.number("table", "done", figure) > 0
    # Figure 14: both phases unbreakable; the CTE of the whole cooling.
    if (und & done).any():
        fig, ax_E, ax_a = fraction_axes("Figure 14: undamaged two-phase samples against the bounds")
        bounds_vs_fraction(ax_E, ax_a, sweep, "Figure 14")
        against_fraction(ax_E, sweep, und & done, "E_M_Pa", GPA, "E_M", UNDAMAGED, "Figure 14")
        against_fraction(ax_a, sweep, und & done, "alpha_M_fit_per_K.mean", PPM,
                         "α_M (fit 450 → 20 °C)", UNDAMAGED, "Figure 14")
        legend_below(fig, (ax_E, ax_a))
        writer.save(fig, "fig14_undamaged.png", sweep)
    # Figure 15: breakable glass, its damaged E_M and the CTE of the damaged regime (300 -> 20 C).
    if (~und & done).any():
        fig, ax_E, ax_a = fraction_axes("Figure 15: damaged against undamaged two-phase samples")
        bounds_vs_fraction(ax_E, ax_a, sweep, "Figure 15")
        if (und & done).any():
            against_fraction(ax_E, sweep, und & done, "E_M_Pa", GPA, "undamaged E_M", UNDAMAGED, "Figure 15")
            against_fraction(ax_a, sweep, und & done, "alpha_M_fit_per_K.mean", PPM,
                             "undamaged α_M (450 → 20 °C)", UNDAMAGED, "Figure 15")
        against_fraction(ax_E, sweep, ~und & done, "E_M_Pa", GPA, "damaged E_M", DAMAGED, "Figure 15")
        against_fraction(ax_a, sweep, ~und & done, "alpha_M_damaged_per_K.mean", PPM,
                         "damaged α_M (300 → 20 °C)", DAMAGED, "Figure 15")
        legend_below(fig, (ax_E, ax_a))
        writer.save(fig, "fig15_damaged.png", sweep)
        plot_fig16(sweep, writer, fraction)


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


def plot_fig16(sweep, writer, fraction):
    """Strain and broken bonds against T of the damaged runs at 45 %, the undamaged- and damaged-
    regime regressions (slope from the summary; the line through the mean of the run's recorded
    points in the fit's range, where a least-squares line passes) and the first break."""
    figure = "Figure 16"
    r = sweep.results
    frac = sweep.number("results", FRACTION, figure)
    pick = [i for i in range(sweep.n_runs)
            if not is_undamaged([r[SIGMA_F][i]])[0] and abs(frac[i] - fraction) < 1e-9
            and r["status"][i] == "done"]
    if not pick:
        print(f"plot_paper.py: {sweep.dir}: no finished damaged run at {fraction * 100:.0f} % inclusions: "
              "Figure 16 not drawn", file=sys.stderr)
        return
    for key in ("alpha_M_undamaged_per_K.mean", "alpha_M_damaged_per_K.mean", "stages.0.first_break_T_K",
                "alpha_lower_per_K", "alpha_upper_per_K"):
        sweep.column("results", key, figure)
    fig, (ax, dx, bx) = plt.subplots(3, 1, figsize=(8, 9.5), sharex=True,
                                     gridspec_kw=dict(height_ratios=(3, 2, 2)))
    fits = (("alpha_M_undamaged_per_K", "undamaged-regime fit", "C0"),
            ("alpha_M_damaged_per_K", "damaged-regime fit", "C3"))
    slopes = {key: [] for key, _, _ in fits}
    for i in pick:
        ts_path = sweep.dir / "runs" / r["run"][i] / "timeseries.csv"
        if not ts_path.is_file():
            raise StudyError(f"{sweep.dir}: run {r['run'][i]} has no timeseries.csv (needed for {figure})")
        ts, _ = read_csv(ts_path)
        for c in ("stage", "T", "eps_xx", "eps_yy", "eps_zz", "broken_bonds"):
            if c not in ts:
                raise StudyError(f"{ts_path} has no column '{c}' (needed for {figure})")
        cool = np.array([s == "dilatometry" for s in ts["stage"]])
        T = num(ts["T"])[cool]
        eps = (num(ts["eps_xx"]) + num(ts["eps_yy"]) + num(ts["eps_zz"]))[cool] / 3
        ax.plot(T - C0, eps * PPM, color="0.35", lw=1, alpha=0.8, label="mean thermal strain (each seed)")
        bx.plot(T - C0, num(ts["broken_bonds"])[cool], color="C2", lw=1.2, alpha=0.8,
                label="broken bonds (each seed)")
        lines = {}
        for key, label, color in fits:
            rng = fit_range(r, i, key)
            slope = float(r[key + ".mean"][i])
            slopes[key].append(slope)
            if rng is None:
                raise StudyError(f"{sweep.dir}/results.csv: run {r['run'][i]} has no stages.0.fits.N.key = "
                                 f"'{key}' (the fit's range, needed for {figure})")
            lo, hi = min(rng), max(rng)
            inside = (T >= lo) & (T <= hi)
            if not inside.any():
                continue
            mT, me = T[inside].mean(), eps[inside].mean()
            t = np.array([lo, hi])
            ax.plot(t - C0, (me + slope * (t - mT)) * PPM, color=color, ls="--", lw=1.6, label=label)
            lines[key] = (mT, me, slope)
        # The slope change made visible: the strain less the undamaged-regime line, extended.
        if "alpha_M_undamaged_per_K" in lines:
            mT, me, slope = lines["alpha_M_undamaged_per_K"]
            dx.plot(T - C0, (eps - (me + slope * (T - mT))) * PPM, color="0.35", lw=1, alpha=0.8)
            if "alpha_M_damaged_per_K" in lines:
                mT2, me2, slope2 = lines["alpha_M_damaged_per_K"]
                lo, hi = sorted(fit_range(r, i, "alpha_M_damaged_per_K"))
                t = np.linspace(lo, hi, 2)
                dx.plot(t - C0, ((me2 + slope2 * (t - mT2)) - (me + slope * (t - mT))) * PPM, color="C3",
                        ls="--", lw=1.6)
        tb = float(r["stages.0.first_break_T_K"][i])
        if tb > 0:
            for a in (ax, dx, bx):
                a.axvline(tb - C0, color="C1", ls=":", lw=1.2, label="first break (each seed)")
    lo_b = np.nanmean(num([r["alpha_lower_per_K"][i] for i in pick])) * PPM
    hi_b = np.nanmean(num([r["alpha_upper_per_K"][i] for i in pick])) * PPM
    text = []
    for key, label, _ in fits:
        text.append(f"{label}: α_M = {mean_sd(np.array(slopes[key]) * PPM, 3)}×10⁻⁶ 1/K")
    text.append(f"Levin bounds: [{lo_b:.3f}, {hi_b:.3f}]×10⁻⁶ 1/K; {len(pick)} run(s)")
    ax.set_ylabel("(ε_xx+ε_yy+ε_zz)/3 [10⁻⁶]")
    dx.set_ylabel("strain less the undamaged-\nregime line [10⁻⁶]")
    bx.set_ylabel("broken bonds [1]")
    bx.set_xlabel("temperature T [°C]")
    for a in (ax, dx, bx):
        a.grid(alpha=0.3)
    ax.set_title(f"Figure 16: cooling of damaged samples with {fraction * 100:.0f} % inclusions", fontsize=11)
    legend_below(fig, (ax, dx, bx))
    fig.text(0.5, -0.07, "\n".join(text), ha="center", va="top", fontsize=8)
    writer.save(fig, "fig16_thermal_strain.png", sweep)
