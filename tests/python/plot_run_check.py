#!/usr/bin/python3
"""Checks what tools/plot_run.py drew (RUN_DIR/plots/plots.json) against the run's own records:
summary.json, breaks.csv, history.csv and the headline lines `thermodem run` printed (RUN_LOG).
Every PNG must be in RUN_DIR/plots/ and be a PNG. Exit 1 naming the first mismatch.
Usage: plot_run_check.py RUN_DIR RUN_LOG"""
import csv
import json
import pathlib
import re
import sys


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def same(a, b, what, rel=0.0):
    """a == b (floats: within rel, 0 = exactly, as both come from the same JSON numbers)."""
    if a is None or b is None or abs(a - b) > rel * max(abs(a), abs(b)):
        fail(f"{what}: plotted {a!r}, the run's {b!r}")


def main(run, log):
    run = pathlib.Path(run)
    summary = json.loads((run / "summary.json").read_text())
    plots = json.loads((run / "plots" / "plots.json").read_text())
    text = pathlib.Path(log).read_text()
    with open(run / "breaks.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    kinds = [s["type"] for s in summary["stages"]]

    # Every PNG of the run folder is in plots/, each listed one is a PNG image.
    for p in run.rglob("*.png"):
        if p.parent != run / "plots":
            fail(f"{p}: a PNG outside {run / 'plots'}")
    for name in plots["files"]:
        if (run / "plots" / name).read_bytes()[:8] != b"\x89PNG\r\n\x1a\n":
            fail(f"{run / 'plots' / name} is not a PNG")
    expected = {"dilatometry": ["dilatometry.png", "thermal_strain.png"], "tensile": ["tensile.png"],
                "schedule": ["schedule.png"]}
    for kind in set(kinds):
        for name in expected.get(kind, []):
            if name not in plots["files"]:
                fail(f"a {kind} stage but no {name} in {plots['files']}")
    if rows and "breaks.png" not in plots["files"]:
        fail("bonds broke but no breaks.png")

    # breaks.png: as many points as breaks.csv rows and summary.json's broken bonds, said in the title.
    if rows:
        b = plots["breaks"]
        same(b["points"], len(rows), "breaks.png points vs breaks.csv rows")
        same(b["title_count"], len(rows), "breaks.png title count vs breaks.csv rows")
        same(b["points"], summary["broken_bonds"], "breaks.png points vs summary.json broken_bonds")
        if b["position"] != "bond midpoints":
            fail(f"breaks.png drew {b['position']}, not the bonds' midpoints")
        same(b["inclusion_elements_drawn"], summary.get("inclusion_elements", 0), "inclusion elements drawn")
        Ts = [float(r["T [K]"]) for r in rows]
        same(b["T_min_K"], min(Ts), "lowest break T")
        same(b["T_max_K"], max(Ts), "highest break T")

    # tensile.png: the E_M result and the Hashin-Shtrikman band of summary.json.
    if "tensile" in kinds:
        t = plots["tensile"]
        same(t["E_M_Pa"], summary["E_M_Pa"], "tensile.png E_M")
        if "E_lower_Pa" in summary:
            same(t["bounds_Pa"][0], summary["E_lower_Pa"], "tensile.png E lower bound")
            same(t["bounds_Pa"][1], summary["E_upper_Pa"], "tensile.png E upper bound")
        elif t["bounds_Pa"] is not None:
            fail("tensile.png drew bounds the summary does not have")

    # dilatometry.png: each regression, the one named alpha_M_per_K showing the headline printed
    # by the run ("alpha_M = 9.6545e-06 1/K; ..."), and the Levin band.
    dil = [k for k, kind in enumerate(kinds) if kind == "dilatometry"]
    if dil:
        if [d["stage"] for d in plots["dilatometry"]] != dil:
            fail(f"dilatometry.png drew stages {[d['stage'] for d in plots['dilatometry']]}, the run has {dil}")
        for d in plots["dilatometry"]:
            st = summary["stages"][d["stage"]]
            if d["T_axis"] != "K":
                fail("dilatometry.png's T axis is not in K")
            same(len(d["fits"]), len(st["fits"]), "regressions drawn")
            for f, g in zip(d["fits"], st["fits"]):
                same(f["alpha_per_K"], g["alpha_M_per_K"]["mean"], f"regression {g['key']}")
                same(f["from_K"], g["from_K"], f"regression {g['key']} window start")
                same(f["to_K"], g["to_K"], f"regression {g['key']} window end")
            if "alpha_lower_per_K" in summary:
                same(d["bounds_per_K"][0], summary["alpha_lower_per_K"], "Levin lower bound")
                same(d["bounds_per_K"][1], summary["alpha_upper_per_K"], "Levin upper bound")
        m = re.search(r"^alpha_M = (\S+) 1/K;", text, re.M)
        if m:
            labels = [f["label"] for d in plots["dilatometry"] for f in d["fits"]] + \
                     [d.get("secant_label", "") for d in plots["dilatometry"]]
            shown = [lab for lab in labels if m.group(1) in lab and "headline" in lab]
            if not shown:
                fail(f"no dilatometry legend entry shows the run's headline alpha_M {m.group(1)} 1/K: {labels}")

    # thermal_strain.png: the first break (breaks.csv's first row in the stage), the damage.
    its = [0]
    for s in summary["stages"]:
        its.append(its[-1] + s["iterations"])
    for d in plots["thermal_strain"]:
        k = d["stage"]
        inside = [r for r in rows if its[k] < int(r["iteration"]) <= its[k + 1]]
        before = sum(1 for r in rows if int(r["iteration"]) <= its[k + 1])
        same(d["broken_end"], before, f"stage {k + 1}: broken bonds at the stage end vs breaks.csv")
        if inside:
            same(d["first_break_T_K"], float(inside[0]["T [K]"]), f"stage {k + 1}: first break T vs breaks.csv",
                 rel=1e-5)  # breaks.csv prints 6 significant digits
            same(d["first_break_T_K"], summary["stages"][k]["first_break_T_K"], f"stage {k + 1}: first break T")
        elif "first_break_T_K" in d:
            fail(f"stage {k + 1}: a first break drawn, none in breaks.csv")
        same(d["damage_end"], before / summary["bonds"], f"stage {k + 1}: damage at the stage end", rel=1e-15)
        if k == len(kinds) - 1 or all(summary["stages"][j].get("broken_bonds", 0) == 0 for j in range(k + 1, len(kinds))):
            same(d["damage_end"], summary["damage"], f"stage {k + 1}: damage vs summary.json", rel=1e-15)

    # schedule.png: the legs' break counts add up to the stage's, the first break inside the
    # advance breaks.csv puts it in (T between that record's and the one before).
    for s in plots["schedule"]:
        st = summary["stages"][s["stage"]]
        same(sum(leg["broke_in_leg"] for leg in s["legs"]), st["broken_bonds"], "schedule legs' breaks")
        T_lo = min(min(leg["T_start_K"], leg["T_end_K"]) for leg in s["legs"])
        T_hi = max(max(leg["T_start_K"], leg["T_end_K"]) for leg in s["legs"])
        same(T_lo, st["T_min_K"], "schedule legs' lowest T")
        same(T_hi, st["T_max_K"], "schedule legs' highest T", rel=0.02)  # the first record is after one step
        for a, b in zip(s["legs"], s["legs"][1:]):
            same(b["broken_start"], a["broken_end"], "legs join")
        if rows:
            first = [leg for leg in s["legs"] if "first_break_T_K" in leg]
            if len(first) != 1:
                fail(f"schedule.png: the first break marked in {len(first)} legs")
            leg = first[0]
            Tb = float(rows[0]["T [K]"])
            hist = list(csv.DictReader(open(run / "history.csv", newline="")))
            Th = [float(h["T [K]"]) for h in hist if int(h["stage"]) == s["stage"]]
            k = Th.index(leg["first_break_T_K"])
            lo, hi = sorted((Th[k - 1] if k else Th[k], Th[k]))
            if not lo - 1e-3 <= Tb <= hi + 1e-3:
                fail(f"first break at {Tb} K (breaks.csv) outside the advance {lo} .. {hi} K marked")
    print(f"{run}: {len(plots['files'])} plots match summary.json and breaks.csv "
          f"({len(rows)} breaks, stages {kinds})")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    main(*sys.argv[1:])
