#!/usr/bin/python3
"""Plots the stepper history of a run (its history.h5, /history group, read with h5py; the rows
of history.csv): (a) the mean strain against temperature, one colour per leg of the thermal
schedule (a leg ends where the temperature turns); (b) the bonds broken within each leg against
temperature, on a logarithmic axis, so that a leg with a few breaks after one with thousands
still shows them (the legend gives each leg's count); (c) temperature and broken bonds against
master time. Prints one line per leg. A branch's history holds the whole chain: the run it
branched from, then the branch.
Usage: /usr/bin/python3 tools/plot_history.py RUN_DIR|HISTORY.h5 [OUT.png]
(default OUT: RUN_DIR/plots/history.png; for HISTORY.h5, plots/<name>.png beside it)"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

C0 = 273.15  # K at 0 °C


def legs(T):
    """Index ranges [a, b] of the monotonic runs of T (a turn starts a new leg, which shares the
    turning point with the leg before); records at constant T belong to the leg they are in."""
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


def leg_name(T, a, b):
    """'cooling', 'heating' or 'hold' with the leg's temperatures in K."""
    kind = "cooling" if T[b] < T[a] else "heating" if T[b] > T[a] else "hold"
    return f"{kind} {T[a]:.2f} → {T[b]:.2f} K"


def draw_legs(ax_eps, ax_breaks, T, eps, broken, t=None, ax_time=None):
    """Draws each leg of a thermal history: mean strain [µm/m] against T [K] on ax_eps, the bonds
    broken within the leg against T on ax_breaks (symmetric log: 0 stays visible, 1 and 1000 both
    readable), and, given master times t [s] and ax_time, T and the broken bonds against t.
    Returns one dict per leg (its rows, temperatures, strains and break count), as drawn."""
    out = []
    bt = ax_time.twinx() if ax_time is not None else None
    for n, (a, b) in enumerate(legs(T)):
        c = f"C{n % 10}"
        in_leg = broken[a:b + 1] - broken[a]
        count = int(in_leg[-1])
        label = f"leg {n + 1}: {leg_name(T, a, b)}, {count} broke"
        ax_eps.plot(T[a:b + 1], eps[a:b + 1] * 1e6, "-", color=c, lw=1.2, label=label)
        ax_breaks.plot(T[a:b + 1], in_leg, "-", color=c, lw=1.2, label=label)
        if ax_time is not None:
            ax_time.plot(t[a:b + 1], T[a:b + 1], "-", color=c, lw=1.2)
            bt.plot(t[a:b + 1], broken[a:b + 1], ":", color=c, lw=1.2)
        out.append({"leg": n + 1, "rows": [int(a), int(b)], "T_start_K": float(T[a]), "T_end_K": float(T[b]),
                    "eps_start": float(eps[a]), "eps_end": float(eps[b]), "broken_start": int(broken[a]),
                    "broken_end": int(broken[b]), "broke_in_leg": count})
    grew = np.nonzero(np.diff(broken) > 0)[0]
    if len(grew) and broken[0] == 0:
        # The record at the end of the advance in which the first bond broke.
        k = int(grew[0]) + 1
        when = f", t = {t[k]:.6g} s" if t is not None else ""
        ax_eps.axvline(T[k], color="C3", ls="--", lw=1, label=f"first break by T = {T[k]:.2f} K{when}")
        ax_breaks.axvline(T[k], color="C3", ls="--", lw=1)
        ax_eps.legend(handles=[ax_eps.get_lines()[-1]], loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8,
                      borderaxespad=0)
        for leg in out:
            if leg["rows"][0] < k <= leg["rows"][1]:
                leg["first_break_T_K"] = float(T[k])
    ax_eps.set_xlabel("temperature T [K]")
    ax_eps.set_ylabel("mean strain (ε_xx+ε_yy+ε_zz)/3 [µm/m]")
    ax_breaks.set_xlabel("temperature T [K]")
    ax_breaks.set_ylabel("bonds broken in the leg [1]")
    ax_breaks.set_yscale("symlog", linthresh=1)
    ax_breaks.set_ylim(bottom=0, top=max(10.0, 2.0 * max(float(np.nanmax(broken - broken[0])), 1.0)))
    for ax in (ax_eps, ax_breaks):
        ax.grid(alpha=0.3)
        celsius_axis(ax)
    # One legend (the legs), outside the axes, right of the breaks panel.
    ax_breaks.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0)
    if ax_time is not None:
        ax_time.set_xlabel("master time t [s]")
        ax_time.set_ylabel("temperature T [K] (solid)")
        bt.set_ylabel("broken bonds, all legs [1] (dotted)")
        ax_time.grid(alpha=0.3)
    return out


def celsius_axis(ax):
    """A secondary x axis on top of a T [K] axis, in °C."""
    ax.secondary_xaxis("top", functions=(lambda k: k - C0, lambda c: c + C0)).set_xlabel("T [°C]", fontsize=8)


def default_out(src):
    """RUN_DIR/plots/<name>.png for RUN_DIR/<name>.h5 (never beside the checkpoints)."""
    folder = src.parent
    if folder.name == "checkpoints":
        folder = folder.parent
    return folder / "plots" / src.with_suffix(".png").name


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    import h5py  # only here: plot_run.py imports this file's functions without it

    src = pathlib.Path(argv[1])
    if src.is_dir():
        src = src / "history.h5"
    out = pathlib.Path(argv[2]) if len(argv) == 3 else default_out(src)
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
    print(f"{src}: {len(T)} records, master time {t[0]:.6g} .. {t[-1]:.6g} s, {int(bonds[-1])} bonds")
    fig, (ax, bx, tx) = plt.subplots(3, 1, figsize=(8, 11), gridspec_kw={"height_ratios": [3, 2, 2]})
    drawn = draw_legs(ax, bx, T, eps, broken, t, tx)
    for leg in drawn:
        a, b = leg["rows"]
        print(f"  leg {leg['leg']}: t {t[a]:.6g} -> {t[b]:.6g} s, T {T[a]:.2f} -> {T[b]:.2f} K "
              f"({T[a] - C0:.2f} -> {T[b] - C0:.2f} °C), mean strain {eps[a]:.5e} -> {eps[b]:.5e}, "
              f"broken bonds {leg['broken_start']} -> {leg['broken_end']} ({leg['broke_in_leg']} in the leg)")
    ax.set_title(f"{src.name}: stepper history, {len(drawn)} legs, {int(broken[-1])} of {int(bonds[-1])} bonds broken")
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130, bbox_inches="tight")
    print(out)


if __name__ == "__main__":
    main(sys.argv)
