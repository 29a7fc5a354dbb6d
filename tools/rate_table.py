#!/usr/bin/env python3
"""The damaged state against the loading rate, from recorded sweep folders
(docs/paper/data/damage_rate_*, and the resolution sweeps' res10k, res33k, whose damaged 30 % runs
it takes at their rate; tools/study_record.sh): per sample size, interface
rule and seed, the cooling rate dT_per_iteration_K as a fraction of the largest in the folders, E_M,
the damaged alpha_M (300 -> 20 C), the broken share, the broken share over the element
spacing h = (box volume / elements)^(1/3) (a proxy of the crack surface per volume) and the
wall time; then, per quantity, Richardson's zero-rate limit from the two slowest rates,
f0 = f(r) + (f(r) - f(2r)) / (2^p - 1) with the order p assumed 1 (the bias proportional to
the rate), the order the three slowest rates show, p_obs = log2((f(4r) - f(2r)) / (f(2r) - f(r))),
and the fastest rate within 1 % of f0.
A run with `rate_control` in its dilatometry is listed apart (its E_M, alpha_M, broken share
and wall time against f0).
Usage: rate_table.py RECORD_DIR...   (each a sweep folder with results.csv and runs/)"""
import csv
import json
import math
import pathlib
import sys


def runs(folder):
    timings = {}
    tpath = folder / "timings.csv"
    if tpath.exists():
        for r in csv.DictReader(tpath.open()):
            if r["wall [s]"]:
                timings[r["run"]] = float(r["wall [s]"])
    for run in sorted((folder / "runs").glob("*/summary.json")):
        s = json.loads(run.read_text())
        scen = (run.parent / "scenario.yaml").read_text()
        if s["broken_bonds"] == 0 or abs(s["volume_fraction_target"] - 0.30) > 1e-9:
            continue  # an undamaged or a 45 % run of a recorded resolution sweep
        dil = s["stages"][0]
        yield {
            "id": run.parent.name,
            "elements": s["elements"],
            "seed": s["seed"],
            "rule": "series" if "interface_bonds: series" in scen else "matrix",
            "dT": float(scen.split("dT_per_iteration_K:")[1].split(",")[0].split("\n")[0]),
            "controlled": "rate_control" in dil,
            "control": dil.get("rate_control"),
            "E": s["E_M_Pa"] / 1e9,
            "alpha": s["alpha_M_damaged_per_K"]["mean"] * 1e6,
            "broken": s["broken_bonds"] / s["bonds"],
            "h": (2.2e-3 ** 3 / s["elements"]) ** (1 / 3),
            "wall": timings.get(run.parent.name, float("nan")),
            "iterations": s["iterations"],
        }


def limit(values):
    """values: [(rate, f)] sorted by rate ascending; Richardson (p = 1) from the two slowest."""
    if len(values) < 2:
        return float("nan"), float("nan")
    (r1, f1), (r2, f2) = values[0], values[1]
    f0 = f1 + (f1 - f2) * r1 / (r2 - r1)  # p = 1 for any rate ratio; (f1 - f2) for halvings
    p_obs = float("nan")
    if len(values) >= 3 and f1 != f2:
        q = (values[2][1] - f2) / (f2 - f1)
        if q > 0:
            p_obs = math.log2(q)
    return f0, p_obs


def main(folders):
    rows = [r for f in folders for r in runs(pathlib.Path(f))]
    keys = sorted({(r["elements"], r["rule"], r["seed"]) for r in rows})
    for key in keys:
        fixed = sorted((r for r in rows if (r["elements"], r["rule"], r["seed"]) == key and not r["controlled"]),
                       key=lambda r: r["dT"])
        ctrl = [r for r in rows if (r["elements"], r["rule"], r["seed"]) == key and r["controlled"]]
        if not fixed:
            continue
        top = max(r["dT"] for r in fixed)
        print(f"\n{key[0]} elements, {key[1]} rule, seed {key[2]}")
        print(f"{'rate':>6} {'dT [K/it]':>10} {'E_M [GPa]':>10} {'alpha_M [1e-6/K]':>17} {'broken':>8} "
              f"{'broken/h [1/mm]':>16} {'iterations':>10} {'wall [s]':>9}")
        for r in sorted(fixed, key=lambda r: -r["dT"]):
            print(f"{r['dT'] / top:>6.4g} {r['dT']:>10.5g} {r['E']:>10.2f} {r['alpha']:>17.4f} {r['broken']:>8.4f} "
                  f"{r['broken'] / r['h'] / 1e3:>16.3f} {r['iterations']:>10} {r['wall']:>9.0f}")
        for name, get in (("E_M", "E"), ("alpha_M", "alpha"), ("broken", "broken")):
            vals = [(r["dT"] / top, r[get]) for r in fixed]
            f0, p_obs = limit(vals)
            within = [rate for rate, f in vals if abs(f - f0) <= 0.01 * abs(f0)]
            print(f"  {name}: limit {f0:.4g} (p = 1), observed order {p_obs:.2f}; "
                  f"fastest rate within 1 %: {max(within) if within else 'none'}")
            for r in ctrl:
                print(f"    controlled {r['id']} (K/U mean {r['control']['kinetic_ratio_mean']:.2g}): {r[get]:.4g} ({100 * (r[get] - f0) / f0:+.2f} % of the limit), "
                      f"{r['iterations']} iterations, wall {r['wall']:.0f} s")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
