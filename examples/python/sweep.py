"""A small sweep: the bundled default scenario (cooling 450 -> 20 °C, then a frozen tensile test)
at several inclusion volume fractions, each a thermodem.run(), against the Hashin–Shtrikman
bounds of thermodem.bounds(). Prints a table and plots E_M and the damage against the
fraction into OUT/sweep.png (each run's files in OUT/vf<fraction>/).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep.py [--elements N] [--fractions 0.1 0.2 0.3]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import thermodem  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--elements", type=int, default=2000, help="sample size (the element size is kept)")
    p.add_argument("--fractions", type=float, nargs="+", default=[0.1, 0.2, 0.3])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", default="out/python_sweep")
    a = p.parse_args()

    side = 1.2866e-3 * (a.elements / 2000.0) ** (1.0 / 3.0)  # the default's element size [m]
    results = []
    print("%8s %10s %10s %10s %12s %8s" % ("fraction", "E_M [GPa]", "E- [GPa]", "E+ [GPa]", "alpha_M [/K]", "damage"))
    for f in a.fractions:
        # force: a run folder holds one run, and this example replaces its own earlier results.
        s = thermodem.run(None, os.path.join(a.out, "vf%.2f" % f), threads=a.threads, force=True,
                          overrides=["sample.build.elements=%d" % a.elements, "sample.build.box_side_m=%.6g" % side,
                                     "sample.inclusions.volume_fraction=%g" % f])
        # The bounds at the fraction the inclusions reached (placement is random).
        b = thermodem.bounds(s["volume_fraction"])
        results.append((s["volume_fraction"], s["E_M_Pa"], s["alpha_M_per_K"]["mean"], s["damage"]))
        print("%8.3f %10.2f %10.2f %10.2f %12.4e %8.4f" % (s["volume_fraction"], s["E_M_Pa"] / 1e9,
                                                          b["E_lower_Pa"] / 1e9, b["E_upper_Pa"] / 1e9,
                                                          s["alpha_M_per_K"]["mean"], s["damage"]))
    vf, E, alpha, damage = (np.array(c) for c in zip(*results))

    grid = np.linspace(0.0, max(0.45, vf.max()), 46)
    rows = [thermodem.bounds(g) for g in grid]
    fig, ax = plt.subplots(figsize=(8, 5.5))
    ax.fill_between(grid, [r["E_lower_Pa"] / 1e9 for r in rows], [r["E_upper_Pa"] / 1e9 for r in rows],
                    color="0.85", label="Hashin–Shtrikman bounds (undamaged)")
    ax.plot(vf, E / 1e9, "o-", color="C0", label="E_M after cooling (damaged)")
    ax.set(xlabel="inclusion volume fraction [1]", ylabel="E_M [GPa]",
           title="Sweep of %d runs, %d elements each" % (len(vf), a.elements))
    twin = ax.twinx()
    twin.plot(vf, damage, "s--", color="C3", label="damage (broken / bonds)")
    twin.set_ylabel("damage [1]", color="C3")
    twin.set_ylim(bottom=0.0)
    handles = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
    ax.legend(handles, [h.get_label() for h in handles], loc="upper left")
    fig.tight_layout()
    os.makedirs(a.out, exist_ok=True)
    png = os.path.join(a.out, "sweep.png")
    fig.savefig(png, dpi=110)
    print(png)


if __name__ == "__main__":
    main()
