#!/usr/bin/env python3
"""Prints the Figure 11 table (E_M, nu_M per size and seed, mean and spread) from the
summary.json files of tools/tensile_convergence.sh. Usage: convergence_table.py OUT_DIR"""
import json
import pathlib
import statistics
import sys

root = pathlib.Path(sys.argv[1])
rows = {}
for f in sorted(root.glob("n*_s*/summary.json")):
    s = json.loads(f.read_text())
    rows.setdefault(s["elements"], []).append(s)
print(f"{'elements':>8} {'seed':>4} {'bonds':>7} {'Z':>6} {'E_M [GPa]':>10} {'nu_M':>7}")
for n in sorted(rows):
    for s in sorted(rows[n], key=lambda s: s["seed"]):
        print(f"{n:>8} {s['seed']:>4} {s['bonds']:>7} {s['coordination']:>6.3f} {s['E_M_Pa'] / 1e9:>10.2f} {s['nu_M']:>7.4f}")
    E = [s["E_M_Pa"] / 1e9 for s in rows[n]]
    nu = [s["nu_M"] for s in rows[n]]
    sd = lambda v: statistics.stdev(v) if len(v) > 1 else 0.0
    print(f"{n:>8} mean {'':>7} {'':>6} {statistics.mean(E):>10.2f} {statistics.mean(nu):>7.4f}"
          f"   (sd {sd(E):.2f} GPa, {sd(nu):.4f})")
