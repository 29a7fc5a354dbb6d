#!/usr/bin/env python3
"""The damaged state against the loading rate, from recorded sweep folders
(docs/paper/data/damage_rate_*, and the resolution sweeps' res10k, res33k, whose damaged 30 % runs
it takes at their rate; tools/study_record.sh): per sample size, interface rule, failure rule
(`failure.rule`: paper, softening, nonlocal) and seed, the cooling rate dT_per_iteration_K as a
fraction of the largest of that group, E_M, the damaged alpha_M (300 -> 20 C), the broken share,
the crack surface per volume S_c (summary.json's crack_area_density_per_m) and the crack counted by
the fracture energy dissipated, S_G (dissipated_crack_area_density_per_m; docs/softening.md,
"Counting"; each '-' in records that predate it), the broken share over the element spacing
h = (box volume / elements)^(1/3) and the wall time; then, per quantity, Richardson's zero-rate limit from the two slowest rates,
f0 = f(r) + (f(r) - f(2r)) / (2^p - 1) with the order p assumed 1 (the bias proportional to
the rate), the order the three slowest rates show, p_obs = log2((f(4r) - f(2r)) / (f(2r) - f(r))),
and the fastest rate within 1 % of f0. A run with `rate_control` in its dilatometry is listed
apart (its values and iterations against f0). Last, the limits of every group in one markdown table.
Usage: rate_table.py RECORD_DIR...   (each a sweep folder with results.csv and runs/)"""
import csv
import json
import math
import pathlib
import re
import sys

QUANTITIES = (("E_M", "E"), ("alpha_M", "alpha"), ("broken share", "broken"), ("S_c", "S_c"), ("S_G", "S_G"))


def failure_rule(scenario):
    m = re.search(r"^failure:\s*\{?\s*(?:\n\s*)?rule:\s*(\w+)", scenario, re.M)
    return m.group(1) if m else "paper"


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
            "group": (s["elements"], "series" if "interface_bonds: series" in scen else "matrix",
                      failure_rule(scen), s["seed"]),
            "dT": float(scen.split("dT_per_iteration_K:")[1].split(",")[0].split("\n")[0]),
            "controlled": "rate_control" in dil,
            "control": dil.get("rate_control"),
            "E": s["E_M_Pa"] / 1e9,
            "alpha": s["alpha_M_damaged_per_K"]["mean"] * 1e6,
            "broken": s["broken_bonds"] / s["bonds"],
            "S_c": s.get("crack_area_density_per_m", float("nan")),
            "S_G": s.get("dissipated_crack_area_density_per_m", float("nan")),
            "softening": s.get("softening_bonds", 0),
            "h": (2.2e-3 ** 3 / s["elements"]) ** (1 / 3),
            "wall": timings.get(run.parent.name, float("nan")),
            "iterations": s["iterations"],
            "KU": dil.get("cracking_kinetic_ratio", dil.get("rate_control", {})).get(
                "mean", dil.get("rate_control", {}).get("kinetic_ratio_mean", float("nan"))),
        }


def per_m(value):
    """A crack surface per volume [1/m] as a table cell: '-' where the record has none."""
    return "-" if math.isnan(value) else f"{value:.0f}"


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


def sweep_rate(elements):
    """The resolution sweeps' cooling rate at this size: 0.05 K per iteration at 10,000 elements,
    scaled by the time step, as the element size: resolution_33k.yaml's 0.0335, 100k's 0.0232."""
    return 0.05 * (1e4 / elements) ** (1 / 3)


def describe_order(p_obs):
    if math.isnan(p_obs):
        return "none (the steps change sign, or fewer than 3 rates)"
    return f"{p_obs:.2f}" + (" (the steps do not shrink)" if p_obs <= 0 else "")


def fraction(rate):
    """A rate against the sweep's, as the halving it is (the sweeps round their rates: 0.0335 for 0.03357)."""
    halvings = round(-math.log2(rate))
    if abs(rate * 2 ** halvings - 1) > 0.01:
        return f"{rate:.4g}"
    return "1" if halvings == 0 else f"1/{2 ** halvings}" if halvings > 0 else str(2 ** -halvings)


def main(folders):
    rows = [r for f in folders for r in runs(pathlib.Path(f))]
    summary = []
    for key in sorted({r["group"] for r in rows}):
        fixed = sorted((r for r in rows if r["group"] == key and not r["controlled"]), key=lambda r: r["dT"])
        ctrl = [r for r in rows if r["group"] == key and r["controlled"]]
        if not fixed:
            continue
        top = sweep_rate(key[0])
        print(f"\n{key[0]} elements, {key[1]} interface rule, failure rule {key[2]}, seed {key[3]}")
        print(f"{'rate':>6} {'dT [K/it]':>10} {'E_M [GPa]':>10} {'alpha_M [1e-6/K]':>17} {'broken':>8} "
              f"{'S_c [1/m]':>10} {'S_G [1/m]':>10} {'broken/h [1/mm]':>16} {'softening':>10} {'K/U mean':>9} "
              f"{'iterations':>10} {'wall [s]':>9}")
        for r in sorted(fixed, key=lambda r: -r["dT"]):
            print(f"{fraction(r['dT'] / top):>6} {r['dT']:>10.5g} {r['E']:>10.2f} {r['alpha']:>17.4f} {r['broken']:>8.4f} "
                  f"{per_m(r['S_c']):>10} {per_m(r['S_G']):>10} {r['broken'] / r['h'] / 1e3:>16.3f} "
                  f"{r['softening']:>10} "
                  f"{r['KU']:>9.2g} {r['iterations']:>10} "
                  f"{r['wall']:>9.0f}")
        for name, get in QUANTITIES:
            vals = [(r["dT"] / top, r[get]) for r in fixed if not math.isnan(r[get])]
            if not vals:
                continue
            f0, p_obs = limit(vals)
            within = [rate for rate, f in vals if abs(f - f0) <= 0.01 * abs(f0)]
            fastest = fraction(max(within)) if within else "none"
            print(f"  {name}: limit {f0:.4g} (p = 1), observed order {p_obs:.2f}; fastest rate within 1 %: {fastest}")
            if len(vals) >= 2:
                summary.append((key, name, f0, p_obs, 100 * (vals[0][1] - f0) / f0, fraction(vals[0][0]), fastest))
            for r in ctrl:
                print(f"    controlled {r['id']} (K/U mean {r['KU']:.2g}): {r[get]:.4g} "
                      f"({100 * (r[get] - f0) / f0:+.2f} % of the limit), {r['iterations']} iterations, wall {r['wall']:.0f} s")
    if summary:
        print("\n| elements | interface | failure rule | seed | quantity | limit (p = 1) | observed order "
              "| slowest rate against the limit | fastest rate within 1 % |")
        print("|---|---|---|---|---|---|---|---|---|")
        for (el, iface, rule, seed), name, f0, p_obs, off, slowest, fastest in summary:
            order = describe_order(p_obs)
            print(f"| {el} | {iface} | {rule} | {seed} | {name} | {f0:.4g} | {order} | {off:+.2f} % ({slowest}) | {fastest} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
