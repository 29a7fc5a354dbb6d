#!/usr/bin/python3
"""Draws the figures of André et al. (2017) from `thermodem sweep` folders.

Usage: /usr/bin/python3 tools/plot_paper.py DIR... [--out DIR (default: the repository's docs/paper)]
                                                    [--fig16-fraction 0.45]

Each DIR is the --out folder of one sweep (results.csv, table.csv, sweep.yaml, runs/<id>/). Its
study is recognised from the keys it varies (the columns of results.csv between `run` and
`status`) and the sweep file it ran (sweep.yaml):
  - materials.interface_bonds (with sample.build.elements, or with the elements set, one folder per
    resolution): the resolution study, resolution.png (E_M, alpha_M and the damaged runs' broken-
    bond fraction against the elements per inclusion, one line per interface rule and state, a row
    per inclusion fraction; all such DIRs drawn together);
  - materials.interface_bonds on the single inclusion (scenarios/paper/selsing_resolution.yaml: no
    tensile test, so no E_M_Pa): selsing_resolution.png (the inclusion's mean hydrostatic stress over
    Selsing's pressure against the elements per inclusion, a line per interface rule);
  - sample.build.elements alone: the calibration convergence (scenarios/paper/fig10_11_*),
    fig11_calibration.png (E_M, nu_M and sigma_M_f of the glass against the elements) and, from the
    run at 10,000 elements whose timeseries.csv is kept, fig10_tensile.png (its tensile curves);
  - sample.inclusions.volume_fraction and materials.matrix.sigma_f_mu_Pa (scenarios/paper/
    fig14_15_16.yaml): fig14_undamaged.png (sigma_f_mu = inf), fig15_damaged.png (breakable
    glass, with the undamaged runs), fig16_thermal_strain.png (the damaged runs at 45 %);
  - only seeds, on the free-expansion scenario (fig09_free_expansion.yaml): fig09_free_expansion.png.
Means and standard deviations over the seeds come from table.csv, the single runs (drawn as small
points) from results.csv, the bounds from the summary keys E_lower_Pa, E_upper_Pa (Hashin-
Shtrikman) and alpha_lower_per_K, alpha_upper_per_K (Levin). Writes one PNG per figure into
--out and prints each path. Exit 2: a DIR that is not a sweep folder, whose study is not
recognised, or that lacks a column a figure needs (the message names the DIR and the column).
"""
import argparse
import math
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from plot_run import C0, num, read_csv  # noqa: E402

FRACTION = "sample.inclusions.volume_fraction"
SIGMA_F = "materials.matrix.sigma_f_mu_Pa"
ELEMENTS = "sample.build.elements"
RULE = "materials.interface_bonds"
GPA, PPM = 1e-9, 1e6  # Pa -> GPa, 1/K -> 1e-6/K
REPO = pathlib.Path(__file__).resolve().parent.parent


class StudyError(Exception):
    """A DIR that cannot be drawn: the message names the DIR and what is missing or wrong."""


class Sweep:
    """One sweep folder: results.csv and table.csv by column name (units stripped), the varied keys."""

    def __init__(self, path):
        self.dir = pathlib.Path(path)
        for name in ("results.csv", "table.csv"):
            if not (self.dir / name).is_file():
                raise StudyError(f"{self.dir}: no {name} (not the --out folder of a thermodem sweep)")
        self.results, self.n_runs = read_csv(self.dir / "results.csv")
        self.table, self.n_groups = read_csv(self.dir / "table.csv")
        with open(self.dir / "results.csv", newline="") as f:
            header = [h.split(" [")[0].strip() for h in f.readline().rstrip("\r\n").split(",")]
        if "run" not in header or "status" not in header:
            raise StudyError(f"{self.dir}/results.csv: no column 'run' or 'status' (not a sweep's results.csv)")
        self.varied = header[header.index("run") + 1:header.index("status")]
        sweep = self.dir / "sweep.yaml"
        self.sweep_text = sweep.read_text() if sweep.is_file() else ""
        m = re.search(r"^# the sweep file (\S+)", self.sweep_text, re.M)
        self.sweep_file = m.group(1) if m else ""
        m = re.search(r"^scenario:\s*(\S+)", self.sweep_text, re.M)
        self.scenario = m.group(1) if m else ""

    def column(self, source, key, figure, optional=False):
        """The column `key` of table.csv or results.csv (source 'table' / 'results') as strings.
        optional: a key that can have no value in every run (a summary's null, e.g. the
        hydrostatic stress of an inclusion core no element lies in) gives empty cells instead
        of an error."""
        cols = self.table if source == "table" else self.results
        if key not in cols:
            if optional:
                return [""] * (self.n_groups if source == "table" else self.n_runs)
            raise StudyError(f"{self.dir}/{source}.csv has no column '{key}' (needed for {figure})")
        return cols[key]

    def number(self, source, key, figure, optional=False):
        return num(self.column(source, key, figure, optional))

    def stat(self, key, figure):
        """Mean and sample standard deviation over the seeds per table row (sd 0 where one value)."""
        mean = self.number("table", key + ".mean", figure)
        sd = self.number("table", key + ".sd", figure)
        return mean, np.where(np.isnan(sd), 0.0, sd)


def recognise(sweep):
    """The study of a sweep folder: 'selsing', 'resolution', 'calibration', 'two_phase' or
    'free_expansion'."""
    varied = set(sweep.varied)
    if RULE in varied and "E_M_Pa" not in sweep.results and "selsing_pressure_Pa" in sweep.results:
        return "selsing"
    if RULE in varied:
        return "resolution"
    if ELEMENTS in varied:
        return "calibration"
    if FRACTION in varied or SIGMA_F in varied:
        if FRACTION not in varied or SIGMA_F not in varied:
            missing = FRACTION if FRACTION not in varied else SIGMA_F
            raise StudyError(f"{sweep.dir}: a two-phase study must vary both {FRACTION} and {SIGMA_F} "
                             f"(a value narrowed with --set still counts); no varied column '{missing}'")
        extra = [k for k in sweep.varied if k not in (FRACTION, SIGMA_F) and k.split(".")[-1] != "seed"]
        if extra:
            raise StudyError(f"{sweep.dir}: Figures 14-16 take one value of every key but {FRACTION}, {SIGMA_F} "
                             f"and the seed; this sweep varies also column '{extra[0]}'")
        return "two_phase"
    replicates = all(k.split(".")[-1] == "seed" for k in varied)
    if replicates and ("free_expansion" in sweep.scenario or "fig09" in sweep.sweep_file):
        return "free_expansion"
    raise StudyError(f"{sweep.dir}: study not recognised (sweep file '{sweep.sweep_file or '?'}', varied "
                     f"columns: {', '.join(sweep.varied) or 'none'}); expected one of scenarios/paper/: "
                     f"{ELEMENTS} (+ {RULE}: the resolution study), {FRACTION} + {SIGMA_F}, "
                     "or seeds only on the free-expansion scenario")


def is_undamaged(values):
    """Per row: True where the matrix is unbreakable (sigma_f_mu = inf), False for breakable glass."""
    return np.array([v.strip().lower() in ("inf", "+inf", "infinity", ".inf") for v in values])


def series_label(key, value):
    """A readable label for one value of a varied key."""
    if key == SIGMA_F:
        return "undamaged (σ_fµ = ∞)" if is_undamaged([value])[0] else "damaged (breakable glass)"
    if key == RULE:
        return f"interface rule {value}"
    return f"{key.split('.')[-1]}={value if value else 'base'}"


def band(ax, x, lo, hi, label, color="0.75"):
    """The bounds as a shaded band over x, one value per x (a bar 2 wide where there is one x)."""
    x, first = np.unique(x, return_index=True)  # the bounds depend on the fraction alone
    lo, hi = lo[first], hi[first]
    if len(x) > 1:
        ax.fill_between(x, lo, hi, color=color, alpha=0.5, lw=0, label=label, zorder=0)
    else:
        ax.fill_between([x[0] - 1, x[0] + 1], [lo[0]] * 2, [hi[0]] * 2, color=color, alpha=0.5, lw=0,
                        label=label, zorder=0)


def mean_sd(values, digits):
    """'mean ± sd' of values (the sample standard deviation), the mean alone for one value."""
    v = np.asarray(values, dtype=float)
    if len(v) < 2:
        return f"{v.mean():.{digits}f}"
    return f"{v.mean():.{digits}f} ± {v.std(ddof=1):.{digits}f}"


def legend_below(fig, axes, ncol=2):
    """One legend for the figure, under the axes, off the data (handles deduplicated by label)."""
    seen = {}
    for ax in np.atleast_1d(axes).ravel():
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(list(seen.values()), list(seen.keys()), loc="upper center", bbox_to_anchor=(0.5, 0.0),
               ncol=ncol, fontsize=8, frameon=False)


class Writer:
    """Collects the figures and writes them into --out only when every DIR has been drawn, each PNG
    through a temporary file and a rename, so an error writes nothing."""

    def __init__(self, out):
        self.out = pathlib.Path(out)
        self.pending = []

    def save(self, fig, name, sweep):
        self.pending.append((fig, name))

    def discard(self):
        for fig, _ in self.pending:
            plt.close(fig)
        self.pending = []

    def flush(self):
        self.out.mkdir(parents=True, exist_ok=True)
        for fig, name in self.pending:
            path = self.out / name
            tmp = path.with_name(path.name + ".tmp.png")
            fig.savefig(tmp, dpi=130, bbox_inches="tight")
            plt.close(fig)
            tmp.replace(path)
            print(path)
        self.pending = []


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


# The glass's converged values the paper states (section 5.3, Figure 10: "0.23 and 72 GPa") and
# its strength (Table 2, 50 MPa): the targets of the calibration.
GLASS_TARGETS = {"nu_M": 0.23, "E_M": 72e9, "sigma_f_M": 50e6}


def glass_target(ax, key, scale):
    """The paper's value of GLASS_TARGETS[key] (times scale) as a dashed line on ax."""
    ax.axhline(GLASS_TARGETS[key] * scale, color="0.4", ls="--", lw=1,
               label="the paper's glass (72 GPa, 0.23, 50 MPa)")


def plot_calibration(sweep, writer):
    """Figure 11: E_M, nu_M (the frozen tensile test, stage 0) and sigma_M_f against the elements."""
    figure = "Figure 11"
    x = sweep.number("table", ELEMENTS, figure)
    done = sweep.number("table", "done", figure) > 0
    xr = sweep.number("results", ELEMENTS, figure)
    ok = np.array(sweep.column("results", "status", figure)) == "done"
    panels = (("stages.0.E_M_Pa", GPA, "E_M [GPa]", "(a) Young's modulus", "E_M"),
              ("stages.0.nu_M", 1.0, "ν_M [1]", "(b) Poisson's ratio", "nu_M"),
              ("sigma_f_M_Pa", 1e-6, "σ_M_f [MPa]", "(c) tensile strength", "sigma_f_M"))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    fig.subplots_adjust(wspace=0.32)
    order = np.argsort(x[done])
    for ax, (key, scale, ylabel, title, target) in zip(axes, panels):
        glass_target(ax, target, scale)
        mean, sd = sweep.stat(key, figure)
        ax.errorbar(x[done][order], mean[done][order] * scale, yerr=sd[done][order] * scale, color="C0",
                    marker="o", capsize=3, label="mean ± sd over seeds")
        ax.plot(xr[ok], sweep.number("results", key, figure)[ok] * scale, ls="none", marker=".", ms=4,
                color="C0", alpha=0.5, label="each sample")
        ax.set_xlabel("discrete elements [1]")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
    fig.suptitle("Figure 11: convergence of the calibrated glass with the number of elements")
    legend_below(fig, axes, ncol=3)
    writer.save(fig, "fig11_calibration.png", sweep)
    plot_tensile_curves(sweep, writer)


def plot_tensile_curves(sweep, writer):
    """Figure 10: one run's nu_M, E_M and sigma_xx against eps_xx: the frozen tensile test (stage 0)
    and the destructive one (the last stage), its peak marked. Drawn from the first run at 10,000
    elements (else the first run) that has its timeseries.csv; none: Figure 10 is not drawn."""
    figure = "Figure 10"
    r = sweep.results
    elements = sweep.number("results", ELEMENTS, figure)
    done = [i for i in range(sweep.n_runs) if r["status"][i] == "done"
            and (sweep.dir / "runs" / r["run"][i] / "timeseries.csv").is_file()]
    if not done:
        print(f"plot_paper.py: {sweep.dir}: no run has its timeseries.csv: Figure 10 not drawn "
              "(tools/study_record.sh --timeseries=PATTERN keeps one)", file=sys.stderr)
        return
    i = next((k for k in done if elements[k] == 10000), done[0])
    ts_path = sweep.dir / "runs" / r["run"][i] / "timeseries.csv"
    ts, _ = read_csv(ts_path)
    for c in ("stage", "eps_xx", "sigma_xx", "E_M", "nu_M"):
        if c not in ts:
            raise StudyError(f"{ts_path} has no column '{c}' (needed for {figure})")
    stage = np.array(ts["stage"])
    tensile = np.flatnonzero(stage == "tensile")
    if tensile.size == 0:
        raise StudyError(f"{ts_path}: no tensile rows (needed for {figure})")
    # The tests are the runs of consecutive tensile rows: the first (frozen) and the last.
    breaks = np.flatnonzero(np.diff(tensile) > 1)
    first = tensile[:breaks[0] + 1] if breaks.size else tensile
    last = tensile[breaks[-1] + 1:] if breaks.size else tensile
    eps, sigma = num(ts["eps_xx"]), num(ts["sigma_xx"])
    E, nu = num(ts["E_M"]), num(ts["nu_M"])
    tests = [(first, "frozen test (E_M, ν_M: stage 0)", "C0")]
    if last[0] != first[0]:
        tests.append((last, "destructive test", "C3"))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    fig.subplots_adjust(wspace=0.32)
    for rows, label, color in tests:
        rows = rows[np.abs(eps[rows]) > 0]  # the secant values start after the first step
        axes[0].plot(eps[rows] * PPM, nu[rows], color=color, lw=1.2, label=label)
        axes[1].plot(eps[rows] * PPM, E[rows] * GPA, color=color, lw=1.2, label=label)
        axes[2].plot(eps[rows] * PPM, sigma[rows] * 1e-6, color=color, lw=1.2, label=label)
    peak = sweep.number("results", "sigma_f_M_Pa", figure, optional=True)[i]
    at = sweep.number("results", f"stages.{last_peak_stage(r, i)}.strain_at_peak", figure, optional=True)[i]
    if math.isfinite(peak) and math.isfinite(at):
        axes[2].plot([at * PPM], [peak * 1e-6], marker="v", color="k", ls="none",
                     label=f"failure: σ_M_f = {peak * 1e-6:.1f} MPa")
    for ax, key, scale in ((axes[0], "nu_M", 1.0), (axes[1], "E_M", GPA), (axes[2], "sigma_f_M", 1e-6)):
        glass_target(ax, key, scale)
    for ax, ylabel, title in zip(axes, ("ν_M [1]", "E_M (secant) [GPa]", "σ_M,xx [MPa]"),
                                 ("(a) Poisson's ratio", "(b) Young's modulus", "(c) tensile stress")):
        ax.set_xlabel("ε_M,xx [10⁻⁶]")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
    # The secant values swing at the first steps, where the strain is near zero: the axes show
    # the converged range (the paper's Figure 10 (a), (b) are drawn so too).
    axes[0].set_ylim(0.15, 0.26)
    axes[1].set_ylim(60, 80)
    fig.suptitle(f"Figure 10: the virtual tensile tests of the glass ({int(elements[i]):,} elements, "
                 f"run {r['run'][i]})")
    legend_below(fig, axes, ncol=4)
    writer.save(fig, "fig10_tensile.png", sweep)


def last_peak_stage(r, i):
    """The index of the last stage with a strain_at_peak in run i's results row (the destructive test)."""
    keys = [k for k in r if re.fullmatch(r"stages\.(\d+)\.strain_at_peak", k) and r[k][i]]
    return max(int(k.split(".")[1]) for k in keys) if keys else 0


def plot_free_expansion(sweep, writer):
    """Figure 9: alpha_Mx, alpha_My, alpha_Mz against the iterations, every sample, and alpha_mu."""
    figure = "Figure 9"
    r = sweep.results
    ok = [i for i in range(sweep.n_runs) if r["status"][i] == "done"]
    if not ok:
        raise StudyError(f"{sweep.dir}: no finished run (needed for {figure})")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    alpha_mu = None
    for i in ok:
        run = sweep.dir / "runs" / r["run"][i]
        ts_path = run / "timeseries.csv"
        if not ts_path.is_file():
            raise StudyError(f"{sweep.dir}: run {r['run'][i]} has no timeseries.csv (needed for {figure})")
        ts, _ = read_csv(ts_path)
        for c in ("iteration", "alpha_Mx", "alpha_My", "alpha_Mz"):
            if c not in ts:
                raise StudyError(f"{ts_path} has no column '{c}' (needed for {figure})")
        it = num(ts["iteration"])
        for axis, color in zip("xyz", ("C0", "C1", "C2")):
            ax.plot(it, num(ts["alpha_M" + axis]) * PPM, color=color, lw=1, alpha=0.8,
                    label=f"α_M{axis} (each sample)")
        if alpha_mu is None:
            alpha_mu = scenario_alpha_mu(run)
    if alpha_mu is not None:
        ax.axhline(alpha_mu * PPM, color="k", ls="--", lw=1, label=f"α_µ = {alpha_mu * PPM:.2f}×10⁻⁶ 1/K")
    finals = []
    for axis in "xyz":
        finals.append(f"α_M{axis} = {mean_sd(sweep.number('results', f'alpha_M_per_K.{axis}', figure)[ok] * PPM, 4)}")
    ax.set_xlabel("iteration [1]")
    ax.set_ylabel("α_M [10⁻⁶ 1/K]")
    ax.set_title("Figure 9: free thermal expansion", fontsize=11)
    ax.grid(alpha=0.3)
    legend_below(fig, ax, ncol=4)
    fig.text(0.5, -0.1, f"end of run, mean ± sd over {len(ok)} sample(s) [10⁻⁶ 1/K]: " + ", ".join(finals),
             ha="center", va="top", fontsize=8)
    writer.save(fig, "fig09_free_expansion.png", sweep)


def scenario_alpha_mu(run):
    """alpha_mu_per_K of the matrix as the run's scenario.yaml gives it, inline or in its material
    file (a `file:` under materials.matrix), or None."""
    text = (run / "scenario.yaml").read_text() if (run / "scenario.yaml").is_file() else ""
    m = re.search(r"alpha_mu_per_K:\s*([-+0-9.eE]+)", text)
    if m:
        return float(m.group(1))
    m = re.search(r"matrix:\s*\{?\s*file:\s*([^\s,}]+)", text)
    if m and (run / m.group(1)).is_file():
        m = re.search(r"alpha_mu_per_K:\s*([-+0-9.eE]+)", (run / m.group(1)).read_text())
        return float(m.group(1)) if m else None
    return None


def resolution_rows(sweep, figure):
    """The table.csv rows of one resolution folder as arrays: fraction, elements, elements per
    inclusion, undamaged?, done?, series label, E_M and alpha_M (mean, sd) and the four bounds."""
    t, n = sweep.table, sweep.n_groups
    # The fraction: the varied key, else the scenario's (a `set:` value) from the summary.
    frac = sweep.number("table", FRACTION if FRACTION in sweep.varied else "volume_fraction_target.mean", figure)
    und = is_undamaged(t[SIGMA_F]) if SIGMA_F in sweep.varied else np.ones(n, bool)
    other = [k for k in sweep.varied if k not in (ELEMENTS, FRACTION) and k.split(".")[-1] != "seed"]
    E, E_sd = sweep.stat("E_M_Pa", figure)
    a, a_sd = sweep.stat("alpha_M_fit_per_K.mean", figure)
    if (~und).any():  # the damaged runs' CTE: the regression over the damaged regime
        a_dam, a_dam_sd = sweep.stat("alpha_M_damaged_per_K.mean", figure)
        a, a_sd = np.where(und, a, a_dam), np.where(und, a_sd, a_dam_sd)
    dmg, dmg_sd = sweep.stat("damage", figure)
    return dict(
        dmg=dmg, dmg_sd=dmg_sd, fraction=np.round(frac, 9), elements=sweep.stat("elements", figure)[0],
        epi=sweep.stat("elements_per_inclusion", figure)[0], und=und,
        done=sweep.number("table", "done", figure) > 0,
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


PLOTS = {"calibration": plot_calibration, "free_expansion": plot_free_expansion, "selsing": plot_selsing}


def main(argv):
    parser = argparse.ArgumentParser(prog="plot_paper.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("dirs", nargs="+", metavar="DIR", help="the --out folder of a thermodem sweep")
    parser.add_argument("--out", default=str(REPO / "docs" / "paper"),
                        help="folder for the PNGs (default: docs/paper/ of this repository)")
    parser.add_argument("--fig16-fraction", type=float, default=0.45, metavar="F",
                        help="the inclusion fraction of Figure 16 (default 0.45, the paper's)")
    args = parser.parse_args(argv)
    writer = Writer(args.out)
    try:
        sweeps = [Sweep(d) for d in args.dirs]
        studies = [recognise(s) for s in sweeps]  # every DIR checked before any figure is drawn
        for s in sweeps:
            if "done" not in s.column("results", "status", "any figure"):
                raise StudyError(f"{s.dir}: no finished run yet (results.csv: no status 'done')")
        for k, study in enumerate(studies):
            if study in studies[:k] and study != "resolution":
                first = sweeps[studies.index(study)].dir
                raise StudyError(f"{sweeps[k].dir}: the same study ({study}) as {first}, whose figures "
                                 "it would overwrite; draw it with its own --out")
        for sweep, study in zip(sweeps, studies):
            if study == "two_phase":
                plot_two_phase(sweep, writer, args.fig16_fraction)
            elif study != "resolution":
                PLOTS[study](sweep, writer)
        resolution = [s for s, study in zip(sweeps, studies) if study == "resolution"]
        if resolution:  # every folder of the resolution study in one figure
            plot_resolution(resolution, writer)
    except StudyError as e:
        writer.discard()
        print(f"plot_paper.py: {e}", file=sys.stderr)
        return 2
    writer.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
