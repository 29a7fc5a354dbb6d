#!/usr/bin/python3
"""Plots a `thermodem run` output directory: reads RUN_DIR/timeseries.csv (and summary.json,
breaks.csv when present) and writes PNGs into RUN_DIR/plots/, printing each path.
Usage: /usr/bin/python3 tools/plot_run.py RUN_DIR"""
import csv
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

C0 = 273.15  # K at 0 °C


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


def blocks(stage, names):
    """Index arrays of the contiguous runs of rows whose stage is in names, one per stage run."""
    out, cur = [], []
    for i, s in enumerate(stage):
        if s in names and not (cur and s == names[0] and stage[i - 1] != names[0]):
            cur.append(i)
            continue
        if cur:
            out.append(np.array(cur))
        cur = [i] if s in names else []
    if cur:
        out.append(np.array(cur))
    return out


def save(fig, run, name):
    """Writes fig to RUN_DIR/plots/name, prints the path and closes the figure."""
    path = run / "plots" / name
    path.parent.mkdir(exist_ok=True)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    print(path)


def plot_dilatometry(run, ts, title):
    """alpha_M per axis against iteration, with the final mean of each stage (paper Fig. 9)."""
    bs = blocks(ts["stage"], ("dilatometry", "dilatometry_relax"))
    if not bs:
        return
    it = num(ts["iteration"])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k, b in enumerate(bs):
        for axis, color, ls in zip("xyz", ("C0", "C1", "C2"), ("-", "--", ":")):
            a = num(ts["alpha_M" + axis])[b] * 1e6
            ax.plot(it[b], a, color=color, ls=ls, lw=1.3, label=f"α_M{axis}" if k == 0 else None)
        final = np.nanmean([num(ts["alpha_M" + c])[b][-1] for c in "xyz"]) * 1e6
        ax.hlines(final, it[b][0], it[b][-1], colors="k", linestyles="-.", lw=1,
                  label=f"final mean {final:.3f}" if len(bs) == 1 else f"stage {k + 1}: {final:.3f}")
        relax = [i for i in b if ts["stage"][i] == "dilatometry_relax"]
        if relax:
            ax.axvspan(it[relax[0]], it[relax[-1]], color="0.92", zorder=0,
                       label="relaxation" if k == 0 else None)
    ax.set_xlabel("iteration [1]")
    ax.set_ylabel("α_M [10⁻⁶ 1/K]")
    ax.set_title(f"{title}: virtual dilatometry")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, run, "dilatometry.png")


def per_K_text(summary):
    """Text lines for the summary's *_per_K regression results (objects with a mean)."""
    ranges = {f["key"]: (f["from_K"], f["to_K"]) for s in summary.get("stages", [])
              for f in s.get("fits", [])}
    lines = []
    for key, v in summary.items():
        if key.endswith("_per_K") and isinstance(v, dict) and "mean" in v:
            line = f"{key} = {v['mean'] * 1e6:.3f}×10⁻⁶ 1/K"
            if key in ranges:
                line += " ({:.0f} to {:.0f} °C)".format(*(t - C0 for t in ranges[key]))
            lines.append(line)
    return lines


def plot_thermal_strain(run, ts, summary, title):
    """Mean thermal strain and broken bonds against temperature (paper Fig. 16)."""
    bs = blocks(ts["stage"], ("dilatometry", "dilatometry_relax"))
    if not bs:
        return
    T = num(ts["T"]) - C0
    eps = (num(ts["eps_xx"]) + num(ts["eps_yy"]) + num(ts["eps_zz"])) / 3 * 1e6
    broken = num(ts["broken_bonds"])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k, b in enumerate(bs):
        ax.plot(T[b], eps[b], "C0.-", ms=3, lw=1, label="mean thermal strain" if k == 0 else None)
    ax.set_xlabel("temperature T [°C]")
    ax.set_ylabel("(ε_xx+ε_yy+ε_zz)/3 [µm/m]", color="C0")
    ax.grid(alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    lines = per_K_text(summary)
    idx = np.concatenate(bs)
    if np.nanmax(np.append(broken[idx], 0)) > 0:
        bx = ax.twinx()
        for k, b in enumerate(bs):
            bx.plot(T[b], broken[b], "C3-", lw=1.2, label="broken bonds" if k == 0 else None)
        bx.set_ylabel("broken bonds [1]", color="C3")
        h, lab = bx.get_legend_handles_labels()
        handles, labels = handles + h, labels + lab
    elif not np.all(np.isnan(broken[idx])):
        lines.append("no bond broke")
    ax.legend(handles, labels, loc="lower right", fontsize=8)
    if lines:
        ax.text(0.02, 0.97, "\n".join(lines), transform=ax.transAxes, va="top", fontsize=8,
                bbox=dict(boxstyle="round", fc="white", ec="0.6", alpha=0.9))
    ax.set_title(f"{title}: thermal strain")
    save(fig, run, "thermal_strain.png")


def plot_tensile(run, ts, summary, title):
    """nu_M, E_M and sigma_xx against eps_xx of the tensile stages (paper Fig. 10 a-c)."""
    bs = blocks(ts["stage"], ("tensile",))
    if not bs:
        return
    eps = num(ts["eps_xx"]) * 1e6
    panels = [("nu_M", 1, "ν_M [1]", "(a) Poisson's ratio", "nu_M", "{:.4f}"),
              ("E_M", 1e-9, "E_M [GPa]", "(b) Young's modulus", "E_M_Pa", "{:.2f} GPa"),
              ("sigma_xx", 1e-6, "σ_xx [MPa]", "(c) stress", None, "")]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, (col, scale, ylabel, sub, key, fmt) in zip(axes, panels):
        y = num(ts[col]) * scale
        for k, b in enumerate(bs):
            ax.plot(eps[b], y[b], ".-" if len(b) < 80 else "-", ms=3, lw=1,
                    label=f"stage {k + 1}" if len(bs) > 1 else None)
        if key in summary:
            v = summary[key] * scale
            ax.axhline(v, color="k", ls="-.", lw=0.8, label="result " + fmt.format(v))
        ax.set_xlabel("ε_xx [µm/m]")
        ax.set_ylabel(ylabel)
        ax.set_title(sub, fontsize=10)
        ax.grid(alpha=0.3)
    if "sigma_f_M_Pa" in summary:
        sf = summary["sigma_f_M_Pa"] / 1e6
        axes[2].axhline(sf, color="C3", ls="--", lw=1, label=f"σ_f,M = {sf:.2f} MPa")
        for st in summary.get("stages", []):
            if "strain_at_peak" in st:
                axes[2].plot(st["strain_at_peak"] * 1e6, st["sigma_f_M_Pa"] / 1e6, "C3x", ms=8)
    for ax in axes:
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="best")
    fig.suptitle(f"{title}: virtual tensile test")
    fig.tight_layout()
    save(fig, run, "tensile.png")


def plot_breaks(run, title):
    """3D scatter of the bond-break positions, coloured by temperature."""
    path = run / "breaks.csv"
    if not path.exists():
        return
    b, n = read_csv(path)
    if n == 0:
        return
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    s = ax.scatter(*(num(b[c]) * 1e3 for c in "xyz"), c=num(b["T"]) - C0, cmap="coolwarm",
                   s=max(2, min(20, 4000 / n)), depthshade=False)
    fig.colorbar(s, ax=ax, shrink=0.6, pad=0.1, label="temperature at break [°C]")
    for setter, c in zip((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel), "xyz"):
        setter(f"{c} [mm]")
    ax.set_title(f"{title}: {n} bond breaks")
    save(fig, run, "breaks.png")


def main(argv):
    """Reads RUN_DIR and writes every plot its stages allow."""
    if len(argv) != 2:
        print("usage: plot_run.py RUN_DIR", file=sys.stderr)
        sys.exit(2)
    run = pathlib.Path(argv[1])
    if not (run / "timeseries.csv").is_file():
        print(f"plot_run.py: {run / 'timeseries.csv'} not found", file=sys.stderr)
        sys.exit(2)
    ts, _ = read_csv(run / "timeseries.csv")
    summary = json.loads((run / "summary.json").read_text()) if (run / "summary.json").is_file() else {}
    title = summary.get("name", run.name)
    plot_dilatometry(run, ts, title)
    plot_thermal_strain(run, ts, summary, title)
    plot_tensile(run, ts, summary, title)
    plot_breaks(run, title)


if __name__ == "__main__":
    main(sys.argv)
