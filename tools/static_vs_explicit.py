#!/usr/bin/python3
"""A static run's E_M, nu_M and alpha_M against a recorded explicit run and its zero-rate limit.

    tools/static_vs_explicit.py RUN_DIR RECORDED_DIR [RUN_NAME]

RUN_DIR: a `thermodem run` folder (its summary.json). RECORDED_DIR: a sweep folder of
docs/paper/data (results.csv); its halved-rate pair is RECORDED_DIR + "_half". The zero-rate
limit is the linear extrapolation 2 v(r/2) - v(r). RUN_NAME: the sweep's run (default: series
interfaces, unbreakable glass, 30 %, seed 1).
"""
import csv
import json
import sys

KEYS = [("E_M_Pa", "E_M_Pa [Pa]"), ("nu_M", "nu_M [1]"), ("alpha_M_per_K", "alpha_M_per_K.mean [1/K]"),
        ("alpha_M_fit_per_K", "alpha_M_fit_per_K.mean [1/K]")]


def recorded(folder, run):
    with open(f"{folder}/results.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["run"] == run:
                return row
    sys.exit(f"{folder}/results.csv: no run {run}")


def value(summary, key):
    v = summary[key]
    return v["mean"] if isinstance(v, dict) else v


def main(argv):
    if len(argv) not in (3, 4):
        sys.exit(__doc__)
    run = argv[3] if len(argv) == 4 else "interface_bonds=series_sigma_f_mu_Pa=inf_volume_fraction=0.30_seed=1"
    with open(f"{argv[1]}/summary.json") as f:
        summary = json.load(f)
    full, half = recorded(argv[2], run), recorded(argv[2] + "_half", run)
    print("| | explicit | halved rate | zero-rate limit | static | static vs limit |")
    print("|---|---|---|---|---|---|")
    for key, column in KEYS:
        e, h, s = float(full[column]), float(half[column]), value(summary, key)
        limit = 2 * h - e
        print(f"| {key} | {e:.8g} | {h:.8g} | {limit:.8g} | {s:.8g} | {100 * (s / limit - 1):+.3f} % |")


if __name__ == "__main__":
    main(sys.argv)
