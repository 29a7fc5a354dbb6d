#!/usr/bin/python3
"""Pictures of docs/thermal.md.

  profiles PNG RUN_DIR...   the temperature per element against x of each run's final ParaView
                            snapshot (a conduction_slab.yaml run, `--set
                            output.snapshots_every_iterations=1`, each with another
                            stages[0].thermal.duration_s), against the finite slab's series:
                            x_minus held at T1 from t = 0, the other faces adiabatic.
  critical PNG SWEEP_DIR    a critical_dT.yaml sweep's results.csv: the bonds the quench broke, the
                            retained E_M and sigma_f_M over the unquenched run's against dT.

The diffusivity a = k / (rho c_p) is the glass's (scenarios/materials/glass.yaml) unless
--diffusivity gives another. Prints each PNG's path; exit 2, naming the file, for a missing or
unreadable input."""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

GLASS_DIFFUSIVITY = 1.0 / (2570 * 840)  # k / (rho c_p) [m^2/s]
WATER_K = 293.15


def fail(message):
    print("plot_thermal: " + message, file=sys.stderr)
    sys.exit(2)


def need(path):
    """path, or exit 2 naming it when it does not exist."""
    if not os.path.exists(path):
        fail("no %s" % path)
    return path


def slab_theta(x, t, a, L, terms=200):
    """(T - T0) / (T1 - T0) of a slab 0 < x < L at T0, x = 0 held at T1 from t = 0, x = L adiabatic
    (Carslaw & Jaeger, Conduction of Heat in Solids, section 3.3)."""
    theta = np.ones_like(x)
    for n in range(terms):
        l = (2 * n + 1) * math.pi / (2 * L)
        theta -= 4 / ((2 * n + 1) * math.pi) * np.sin(l * x) * math.exp(-l * l * a * t)
    return theta


def final_snapshot(run_dir):
    """(x [m], T [K]) per element of the run's last snapshot (the box starts at x = 0)."""
    import vtk  # Debian's python3-vtk9
    from vtk.util.numpy_support import vtk_to_numpy
    folder = os.path.join(run_dir, "snapshots")
    if not os.path.isdir(folder):
        fail("%s has no snapshots/ (run with --set output.snapshots_every_iterations=1)" % run_dir)
    files = sorted((f for f in os.listdir(folder) if f.endswith(".vtu")),
                   key=lambda f: int("".join(c for c in f if c.isdigit()) or 0))
    if not files:
        fail("%s has no .vtu snapshot" % folder)
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(folder, files[-1]))
    reader.Update()
    data = reader.GetOutput()
    x = vtk_to_numpy(data.GetPoints().GetData())[:, 0]
    field = data.GetPointData().GetArray("temperature_K")
    if field is None:
        fail("%s has no temperature_K (not a thermal run)" % os.path.join(folder, files[-1]))
    return x, vtk_to_numpy(field)


def profiles(png, runs, a):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, run_dir in enumerate(runs):
        path = need(os.path.join(run_dir, "summary.json"))
        with open(path) as f:
            summary = json.load(f)
        stage = summary["stages"][0]
        if stage.get("type") != "thermal":
            fail("%s: stages[0] is no thermal stage" % path)
        t, T0, T1 = stage["duration_s"], stage["T_start_K"], stage["T_max_K"]
        x, T = final_snapshot(run_dir)
        L = summary["volume_m3"] ** (1 / 3)
        colour = "C%d" % k
        u = np.linspace(0, L, 300)
        ax.plot(x * 1e3, T, ".", ms=2, color=colour, alpha=0.5, label="elements, t = %.3g s" % t)
        ax.plot(u * 1e3, T0 + (T1 - T0) * slab_theta(u, t, a, L), "k--", lw=0.9,
                label="series, sqrt(a t) / L = %.2f" % (math.sqrt(a * t) / L))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("T [K]")
    ax.set_title("1 mm glass slab, 4,000 elements, x = 0 held 100 K above")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    print(png)


def number(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else math.nan


def critical(png, sweep_dir):
    path = need(os.path.join(sweep_dir, "results.csv"))
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r.get("status") == "done"]
    if not rows:
        fail("%s has no finished run" % path)
    key = next((k for k in rows[0] if k.startswith("temperature.initial_K")), None)
    if key is None:
        fail("%s has no temperature.initial_K column (not a critical_dT sweep)" % path)
    rows.sort(key=lambda r: float(r[key]))
    dT = np.array([float(r[key]) - WATER_K for r in rows])
    col = lambda name: np.array([number(r, next((k for k in r if k.startswith(name)), name)) for r in rows])
    broken, E, sf = col("stages.0.broken_bonds"), col("stages.3.E_M_Pa"), col("stages.4.sigma_f_M_Pa")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(dT, E / E[0], "o-", label="E_M / E_M(dT = 0) (frozen test)")
    ax.plot(dT, sf / sf[0], "s-", label="sigma_f_M / sigma_f_M(dT = 0) (test to failure)")
    ax.set_xlabel("quench dT [K] (into water at 293.15 K, h = 3e4 W/(m^2 K))")
    ax.set_ylabel("retained fraction")
    ax2 = ax.twinx()
    ax2.bar(dT, broken, width=3, color="grey", alpha=0.4, label="bonds broken by the quench")
    ax2.set_ylabel("bonds broken by the quench")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="lower left")
    ax.set_title("Water quench of the 2.2 mm glass cube (2,000 elements)")
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    print(png)
    print("| dT [K] | " + " | ".join("%.0f" % d for d in dT) + " |")
    print("| bonds broken | " + " | ".join("%d" % b for b in broken) + " |")
    print("| E_M [GPa] | " + " | ".join("%.2f" % (e / 1e9) for e in E) + " |")
    print("| sigma_f_M [MPa] | " + " | ".join("%.2f" % (s / 1e6) for s in sf) + " |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="what", required=True)
    a = sub.add_parser("profiles")
    a.add_argument("png")
    a.add_argument("runs", nargs="+")
    a.add_argument("--diffusivity", type=float, default=GLASS_DIFFUSIVITY)
    c = sub.add_parser("critical")
    c.add_argument("png")
    c.add_argument("sweep")
    args = p.parse_args()
    if args.what == "profiles":
        profiles(args.png, args.runs, args.diffusivity)
    else:
        critical(args.png, args.sweep)


if __name__ == "__main__":
    main()
