"""A furnace cooling driven by a Python function of time, through thermodem.Stepper.

The bundled default sample (30 % alumina inclusions in glass, 2,000 elements) cools from
450 °C toward the room by Newton's law, T(t) = T_room + (T_0 - T_room) exp(-t / tau), in master
steps of `--step` seconds. After each step the script reads the FMU's outputs (stresses,
strains, broken bonds) and, without fetching them again, the numpy views of the element
positions and the bonds' broken flags. It plots the temperature against time, the mean strain
and the broken bonds against temperature, and where the bonds broke (their midpoints, seen
along z, the inclusions drawn), into OUT/cooling.png.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/cooling.py [--elements N] [--out DIR]
"""
import argparse
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import thermodem  # noqa: E402

T0, T_ROOM = 723.15, 293.15  # [K]: the default scenario's start, and the room


def furnace(t, tau):
    """Newton's cooling [K] at master time t [s], time constant tau [s]."""
    return T_ROOM + (T0 - T_ROOM) * math.exp(-t / tau)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--elements", type=int, default=2000, help="sample size (the element size is kept)")
    p.add_argument("--tau", type=float, default=1800.0, help="furnace time constant [s]")
    p.add_argument("--hours", type=float, default=3.0, help="cooling time [h]")
    p.add_argument("--step", type=float, default=300.0, help="master step [s]")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", default="out/python_cooling")
    a = p.parse_args()

    side = 1.2866e-3 * (a.elements / 2000.0) ** (1.0 / 3.0)  # the default's element size [m]
    s = thermodem.Stepper(None, threads=a.threads,
                          overrides=["sample.build.elements=%d" % a.elements, "sample.build.box_side_m=%.6g" % side])
    print("%s: %d elements, %d bonds, T = %.2f K" % (s.scenario_name, s.elements, s.bonds, s.temperature))
    x, y, z = s.positions  # views: they follow the engine from here on
    broken, phases, radii = s.broken, s.phases, s.radii
    i, j = s.bond_ends

    o = s.outputs()
    rows = [(0.0, o["T_sample"], 0.0, o["broken_bonds"])]
    t, end = 0.0, a.hours * 3600.0
    while t < end - 1e-9:
        h = min(a.step, end - t)
        s.set_temperature(furnace(t + h, a.tau))  # the temperature to reach by the end of the step
        s.advance(h)
        t += h
        o = s.outputs()
        rows.append((t, o["T_sample"], (o["eps_xx"] + o["eps_yy"] + o["eps_zz"]) / 3.0, o["broken_bonds"]))
        print("t = %6.0f s  T = %7.2f K  mean strain %.4e  broken %5d (damage %.4f)  iteration %d"
              % (t, o["T_sample"], rows[-1][2], o["broken_bonds"], o["damage"], o["iterations"]))
    assert int(broken.sum()) == s.broken_bonds  # the view saw every break
    times, T, strain, n_broken = (np.array(c) for c in zip(*rows))

    fig, ax = plt.subplots(2, 2, figsize=(11, 8.5))
    ax[0, 0].plot(times / 3600.0, T, "o-", ms=3, label="sample (after each step)")
    tt = np.linspace(0.0, end, 300)
    ax[0, 0].plot(tt / 3600.0, [furnace(u, a.tau) for u in tt], "k--", lw=1, label="furnace T(t), tau = %.0f s" % a.tau)
    ax[0, 0].set(xlabel="master time [h]", ylabel="T [K]", title="Temperature")
    ax[0, 0].legend(loc="upper right")
    # Levin's bounds on the undamaged CTE, at the inclusion elements' volume fraction.
    r3 = radii ** 3
    fraction = float(r3[phases == 1].sum() / r3.sum())
    b = thermodem.bounds(fraction)
    ax[0, 1].fill_between(T, b["alpha_lower_per_K"] * (T - T0), b["alpha_upper_per_K"] * (T - T0), color="0.85",
                          label="Levin bounds x (T - T0), undamaged, f = %.3f" % fraction)
    ax[0, 1].plot(T, strain, "o-", ms=3, label="sample")
    ax[0, 1].set(xlabel="T [K]", ylabel="mean strain [1]", title="Thermal strain (from the start)")
    ax[0, 1].legend(loc="upper right")
    ax[0, 1].invert_xaxis()
    ax[1, 0].plot(T, n_broken, "o-", ms=3, color="C3")
    ax[1, 0].set(xlabel="T [K]", ylabel="broken bonds", title="Broken bonds of %d" % s.bonds)
    ax[1, 0].invert_xaxis()
    inclusion = phases == 1
    ax[1, 1].scatter(x[inclusion] * 1e3, y[inclusion] * 1e3, s=6, c="0.8", label="inclusion elements")
    cut = broken == 1
    ax[1, 1].scatter((x[i[cut]] + x[j[cut]]) * 0.5e3, (y[i[cut]] + y[j[cut]]) * 0.5e3, s=3, c="C3",
                     label="broken bonds (midpoints)")
    ax[1, 1].set(xlabel="x [mm]", ylabel="y [mm]", title="Cracks, seen along z", aspect="equal")
    ax[1, 1].legend(loc="upper left", bbox_to_anchor=(0.0, -0.12), ncol=2, fontsize="small")
    fig.suptitle("thermodem: furnace cooling from Python, %d elements; %d bonds broken (damage %.3f)"
                 % (s.elements, s.broken_bonds, s.broken_bonds / s.bonds))
    fig.tight_layout()
    os.makedirs(a.out, exist_ok=True)
    png = os.path.join(a.out, "cooling.png")
    fig.savefig(png, dpi=110)
    print(png)


if __name__ == "__main__":
    main()
