#!/usr/bin/python3
"""Plots the stepper history of a run (its history.h5, /history group, read with h5py; the rows
of history.csv): the mean strain and the broken bonds against temperature, one colour per leg
of the thermal schedule (a leg ends where the temperature turns), and prints one line per leg.
A branch's history holds the whole chain: the run it branched from, then the branch.
Usage: /usr/bin/python3 tools/plot_history.py RUN_DIR|HISTORY.h5 [OUT.png]
(default OUT: RUN_DIR/history.png, or HISTORY.h5 with .h5 replaced by .png)"""
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

C0 = 273.15  # K at 0 °C


def legs(T):
    """Index ranges [a, b] of the monotonic runs of T (a turn starts a new leg)."""
    out, start, sign = [], 0, 0
    for k in range(1, len(T)):
        s = np.sign(T[k] - T[k - 1])
        if s == 0:
            continue
        if sign != 0 and s != sign:
            out.append((start, k - 1))
            start = k - 1
        sign = s
    out.append((start, len(T) - 1))
    return out


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    src = pathlib.Path(argv[1])
    if src.is_dir():
        src = src / "history.h5"
    out = pathlib.Path(argv[2]) if len(argv) == 3 else src.with_suffix(".png")
    try:
        with h5py.File(src, "r") as f:
            h = f["history"]
            t = h["master_time_s"][()]
            T = h["T_K"][()]
            eps = (h["eps_xx"][()] + h["eps_yy"][()] + h["eps_zz"][()]) / 3
            broken = h["broken_bonds"][()].astype(float)
            bonds = h["bonds"][()]
    except (OSError, KeyError) as e:
        print(f"plot_history.py: {src}: not a thermodem history.h5 with a /history group ({e})", file=sys.stderr)
        sys.exit(2)
    if len(T) == 0:
        print(f"plot_history.py: {src}: the history is empty", file=sys.stderr)
        sys.exit(2)
    print(f"{src}: {len(T)} records, master time {t[0]:.6g} .. {t[-1]:.6g} s, {bonds[-1]} bonds")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    bx = ax.twinx()
    for n, (a, b) in enumerate(legs(T)):
        print(f"  leg {n + 1}: t {t[a]:.6g} -> {t[b]:.6g} s, T {T[a] - C0:.2f} -> {T[b] - C0:.2f} °C, "
              f"mean strain {eps[a]:.5e} -> {eps[b]:.5e}, broken bonds {int(broken[a])} -> {int(broken[b])}")
        c = f"C{n % 10}"
        ax.plot(T[a:b + 1] - C0, eps[a:b + 1] * 1e6, "-", color=c, lw=1.2, label=f"leg {n + 1}")
        bx.plot(T[a:b + 1] - C0, broken[a:b + 1], "--", color=c, lw=1)
    ax.set_xlabel("temperature T [°C]")
    ax.set_ylabel("mean strain (ε_xx+ε_yy+ε_zz)/3 [µm/m] (solid)")
    bx.set_ylabel("broken bonds [1] (dashed)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{src.name}: stepper history")
    fig.savefig(out, dpi=130, bbox_inches="tight")
    print(out)


if __name__ == "__main__":
    main(sys.argv)
