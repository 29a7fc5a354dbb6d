#!/usr/bin/python3
"""Draws any result column of a `thermodem sweep` folder against any key it varies.

Usage: /usr/bin/python3 tools/plot_sweep.py DIR COLUMN... [--x KEY] [--out FILE.png]

DIR is a sweep's --out folder (results.csv, table.csv). COLUMN is a column of results.csv without
its unit (`E_M_Pa`, `alpha_M_per_K.mean`, `broken_bonds`, `stages.1.E_M_fit_Pa`), one panel
each. --x is one of the varied keys (the columns of results.csv between `run` and `status`;
default: the first that is not a replicate key, a key whose last part is `seed`). The runs are
grouped by the other varied keys, a line per group; over the replicate keys (the seeds) each
point is table.csv's mean with its sample standard deviation as an error bar, and the single
runs are drawn as small dots (results.csv). With --x a replicate key, the single runs alone.
Where the table has bounds for a column, the same key with `_lower`/`_upper` for `_M`
(E_M_Pa: E_lower_Pa, E_upper_Pa, Hashin-Shtrikman; alpha_M_per_K: alpha_lower_per_K and
alpha_upper_per_K, Levin), they are drawn as a band. Axes carry the units of the headers
(Pa shown as GPa or MPa, 1/K as 10^-6 1/K). A varied key whose values are not numbers (an
interface rule) is drawn as categories.

Writes FILE.png (default DIR/plots/<COLUMN>_vs_<KEY>.png) and FILE.json beside it (what was
drawn: per panel and group the x values, means, sds, counts, single runs and bounds, for a test
to compare with the tables), and prints both paths. Exit 2: DIR is not a sweep folder, a
column or key it does not have (the message names DIR and lists what it has)."""
import argparse
import csv
import difflib
import json
import math
import os
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


class SweepError(Exception):
    """What cannot be drawn: the message names the folder and what is missing."""


def read_table(path):
    """({column: values as strings}, {column: unit}, [columns in order]) of a CSV with units in its header."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise SweepError(f"{path}: empty")
    names, units = [], {}
    for h in rows[0]:
        name, _, unit = h.partition(" [")
        names.append(name.strip())
        units[name.strip()] = unit.rstrip("]")
    cols = {n: [r[i] if i < len(r) else "" for r in rows[1:] if r] for i, n in enumerate(names)}
    return cols, units, names


def number(v):
    """A cell as a float: nan when empty or not a number."""
    try:
        return float(v)
    except ValueError:
        return math.nan


def is_replicate(key):
    return key.split(".")[-1] == "seed"


def display_unit(unit, values):
    """(scale, label) to show values of `unit` as a person reads them."""
    finite = [abs(v) for v in values if math.isfinite(v)]
    top = max(finite) if finite else 0.0
    if unit == "Pa":
        return (1e-9, "GPa") if top >= 1e8 else (1e-6, "MPa") if top >= 1e5 else (1.0, "Pa")
    if unit == "1/K":
        return 1e6, "10⁻⁶ 1/K"
    return 1.0, unit or "1"


def bound_keys(column):
    """The table's lower and upper bound columns for a result column, by the _M convention."""
    base = column[:-len(".mean")] if column.endswith(".mean") else column
    m = re.match(r"^(.+?)_M(_.+)?$", base)
    if not m:
        return None
    return f"{m.group(1)}_lower{m.group(2) or ''}", f"{m.group(1)}_upper{m.group(2) or ''}"


class Sweep:
    def __init__(self, path):
        self.dir = pathlib.Path(path)
        for name in ("results.csv", "table.csv"):
            if not (self.dir / name).is_file():
                raise SweepError(f"{self.dir}: no {name} (not the --out folder of a thermodem sweep)")
        self.results, self.units, names = read_table(self.dir / "results.csv")
        self.table, table_units, self.table_names = read_table(self.dir / "table.csv")
        self.units.update(table_units)
        if "run" not in names or "status" not in names:
            raise SweepError(f"{self.dir}/results.csv: no column 'run' or 'status' (not a sweep's results.csv)")
        self.varied = names[names.index("run") + 1:names.index("status")]
        self.summary_columns = names[names.index("status") + 1:]

    def groups(self, x):
        """The varied keys a line stands for: all but x and the replicate keys."""
        return [k for k in self.varied if k != x and not is_replicate(k)]


def panel(ax, sweep, column, x, record):
    """One COLUMN against x: a line per group, mean ± sd over the seeds, the runs, the bounds."""
    if column not in sweep.results:
        near = difflib.get_close_matches(column, sweep.summary_columns, n=5, cutoff=0.4)
        raise SweepError(f"{sweep.dir}/results.csv has no column '{column}' (nearest: {', '.join(near) or 'none'}; "
                         f"{len(sweep.summary_columns)} result columns in all)")
    groups = sweep.groups(x)
    over_seeds = not is_replicate(x)
    source = sweep.table if over_seeds else sweep.results
    xs_text = source[x]
    categorical = any(math.isnan(number(v)) for v in xs_text if v != "")
    categories = sorted(set(sweep.results[x]), key=lambda v: (number(v), v))

    def xval(v):
        return float(categories.index(v)) if categorical else number(v)

    ys_all = [number(v) for v in sweep.results[column]]
    scale, unit_label = display_unit(sweep.units.get(column, ""), ys_all)
    keys = sorted(set(tuple(source[g][i] for g in groups) for i in range(len(xs_text))))
    for n, key in enumerate(keys):
        color = f"C{n % 10}"
        label = ", ".join(f"{g.split('.')[-1]}={v if v else 'base'}" for g, v in zip(groups, key)) or "all runs"
        rows = [i for i in range(len(xs_text)) if tuple(source[g][i] for g in groups) == key]
        rows.sort(key=lambda i: xval(xs_text[i]))
        xs = [xval(xs_text[i]) for i in rows]
        entry = {"group": dict(zip(groups, key)), "x": xs}
        if over_seeds:
            mean = [number(sweep.table[column + ".mean"][i]) for i in rows]
            sd = [number(sweep.table[column + ".sd"][i]) for i in rows]
            count = [int(number(sweep.table[column + ".count"][i])) for i in rows]
            ax.errorbar(xs, np.array(mean) * scale, yerr=np.nan_to_num(np.array(sd)) * scale, fmt="o-", color=color,
                        ms=5, capsize=3, label=f"{label}: mean ± sd over the seeds")
            entry.update(mean=mean, sd=sd, count=count)
        runs = [i for i in range(len(sweep.results[x])) if tuple(sweep.results[g][i] for g in groups) == key]
        rx = [xval(sweep.results[x][i]) for i in runs]
        ry = [number(sweep.results[column][i]) for i in runs]
        ax.plot(rx, np.array(ry) * scale, ".", color=color, ms=4, alpha=0.6,
                label=f"{label}: single runs" if over_seeds else label)
        entry["runs"] = {"x": rx, "y": ry}
        record["groups"].append(entry)
    bounds = bound_keys(column)
    if bounds and all(b + ".mean" in sweep.table for b in bounds):
        lo = [number(v) for v in sweep.table[bounds[0] + ".mean"]]
        hi = [number(v) for v in sweep.table[bounds[1] + ".mean"]]
        label = f"bounds {bounds[0]} to {bounds[1]}"
        if x in sweep.table and len(set(sweep.table[x])) > 1:  # bounds along x (they follow the fractions)
            bx = np.array([xval(v) for v in sweep.table[x]])
            ux, first = np.unique(bx, return_index=True)
            ax.fill_between(ux, np.array(lo)[first] * scale, np.array(hi)[first] * scale, color="0.75", alpha=0.5,
                            lw=0, zorder=0, label=label)
        else:  # one x (or the seeds on x): the same bounds across the axis
            bx = np.full(len(lo), xval(sweep.table[x][0]) if x in sweep.table else math.nan)
            ax.axhspan(lo[0] * scale, hi[0] * scale, color="0.75", alpha=0.5, lw=0, zorder=0, label=label)
        record["bounds"] = {"keys": list(bounds), "x": [float(v) for v in bx], "lower": lo, "upper": hi}
    if categorical:
        ax.set_xticks(range(len(categories)))
        ax.set_xticklabels(categories)
    ax.set_xlabel(f"{x} [{sweep.units.get(x) or '1'}]")
    ax.set_ylabel(f"{column} [{unit_label}]")
    record.update(column=column, unit=sweep.units.get(column, ""), shown_as=unit_label, scale=scale)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), fontsize=8, frameon=False)


def main(argv):
    p = argparse.ArgumentParser(description="any result column of a thermodem sweep against a varied key")
    p.add_argument("dir")
    p.add_argument("columns", nargs="+", metavar="COLUMN")
    p.add_argument("--x", help="the varied key on the x axis (default: the first that is not a seed)")
    p.add_argument("--out", help="the PNG to write (default DIR/plots/<COLUMN>_vs_<KEY>.png)")
    a = p.parse_args(argv[1:])
    try:
        sweep = Sweep(a.dir)
        candidates = [k for k in sweep.varied if not is_replicate(k)] or sweep.varied
        x = a.x or (candidates[0] if candidates else None)
        if x not in sweep.varied:
            raise SweepError(f"{sweep.dir}: '{x}' is not a varied key of this sweep (it varies: "
                             f"{', '.join(sweep.varied) or 'nothing'})")
        fig, axes = plt.subplots(1, len(a.columns), figsize=(6.5 * len(a.columns), 5.2), squeeze=False)
        drawn = {"dir": str(sweep.dir), "x": x, "x_unit": sweep.units.get(x, ""), "grouped_by": sweep.groups(x),
                 "panels": []}
        for ax, column in zip(axes[0], a.columns):
            record = {"groups": [], "bounds": None}
            panel(ax, sweep, column, x, record)
            drawn["panels"].append(record)
    except SweepError as e:
        print(f"plot_sweep.py: {e}", file=sys.stderr)
        sys.exit(2)
    fig.suptitle(f"{sweep.dir.name}: {', '.join(a.columns)} against {x}", fontsize=10)
    fig.tight_layout()
    out = pathlib.Path(a.out) if a.out else sweep.dir / "plots" / f"{'+'.join(a.columns)}_vs_{x}.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp.png")
    fig.savefig(tmp, dpi=130, bbox_inches="tight")
    os.replace(tmp, out)
    record_path = out.with_suffix(".json")
    record_path.write_text(json.dumps(drawn, indent=2, sort_keys=True) + "\n")
    print(out)
    print(record_path)


if __name__ == "__main__":
    main(sys.argv)
