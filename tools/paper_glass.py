"""Figures 9-11 of André et al. (2017): the glass's free expansion, its calibration against the
number of elements, and one run's tensile curves."""
import math
import re
import sys

import matplotlib.pyplot as plt
import numpy as np

from paper_sweep import ELEMENTS, GPA, PPM, StudyError, legend_below, mean_sd, num, read_csv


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
