#!/usr/bin/python3
"""Prints the tables of docs/paper-reproduction.md (Markdown) from `thermodem sweep` folders.

Usage: /usr/bin/python3 tools/paper_tables.py DIR... [--rate-check BASE HALF]... [--out FILE]

Each DIR is the --out folder of one sweep of scenarios/paper/, recognised as tools/plot_paper.py
recognises it (the same Sweep reader and study names). Per study, one table of the means and
sample standard deviations over the seeds (table.csv), the counts of finished runs, the bounds
(Hashin-Shtrikman for E_M, Levin with the HS moduli for alpha_M) and where the mean lies against
them: "in", or "below"/"above" by how much of the bound. Nothing is typed in by hand: every
number comes from the tables, so the report can be regenerated when a sweep grows. Exit 2 as
plot_paper.py's (a DIR that is not a sweep folder, an unknown study, a missing column).
With folders of a damaged resolution study (damage_resolution_softening_*, _calibrated_*), the
damaged state per failure rule and glass against the elements (resolution_damaged.png's points:
E_M, alpha_M, the broken share, S_c and S_G, "—" where a record predates a key; the glass is a
fixed sigma_f_mu or "calibrated per resolution", as plot_paper.py tells them), then per series and
inclusion fraction the relative change of E_M, alpha_M, S_c and S_G from each resolution to every
larger one ("10k → 33k"), with its standard error. `--rate-check BASE HALF` adds
the quasi-static check: two resolution sweeps, the second run with
the cooling's and the tensile test's rates per iteration halved, their common cases side by side.
"""
import argparse
import math
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from paper_resolution import CALIBRATED, damaged_points  # noqa: E402
from paper_sweep import (ELEMENTS, FRACTION, GPA, PPM, RULE, RULE_LABELS, SIGMA_F, StudyError, Sweep,  # noqa: E402
                         conditions_text, is_undamaged, recognise)
from plot_run import C0  # noqa: E402


def pm(mean, sd, scale, digits):
    """'mean ± sd' scaled, the sd left out where there is one value (sd nan)."""
    if math.isnan(mean):
        return "—"
    if math.isnan(sd):
        return f"{mean * scale:.{digits}f}"
    return f"{mean * scale:.{digits}f} ± {sd * scale:.{digits}f}"


def against(mean, lo, hi, sd=math.nan):
    """Where the mean lies against [lo, hi]: 'in', or 'below (−x %)' / 'above (+x %)' of the bound,
    with ', within 1 sd' where the bound is less than one standard deviation over the seeds away."""
    if any(math.isnan(v) for v in (mean, lo, hi)):
        return "—"
    near = ", within 1 sd" if not math.isnan(sd) and min(abs(mean - lo), abs(mean - hi)) < sd else ""
    if mean < lo:
        return f"below ({(mean / lo - 1) * 100:+.1f} %{near})"
    if mean > hi:
        return f"above ({(mean / hi - 1) * 100:+.1f} %{near})"
    return "in"


class Rows:
    """table.csv of one sweep as columns of numbers (mean / sd of a key), row selection by mask."""

    def __init__(self, sweep, figure):
        self.s, self.figure = sweep, figure

    def mean(self, key, optional=False):
        return self.s.number("table", key + ".mean", self.figure, optional)

    def sd(self, key):
        return self.s.number("table", key + ".sd", self.figure)

    def sd_optional(self, key):
        return self.s.number("table", key + ".sd", self.figure, optional=True)

    def col(self, key):
        return self.s.number("table", key, self.figure)

    def text(self, key):
        return self.s.column("table", key, self.figure)


def markdown(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def done_of(t):
    return [f"{int(d)}/{int(n)}" for d, n in zip(t.col("done"), t.col("runs"))]


def tables_two_phase(sweep, fraction16=0.45):
    out = []
    t = Rows(sweep, "Figures 14-16")
    rule = conditions_text(sweep, "Figures 14-16")
    und = is_undamaged(t.text(SIGMA_F))
    frac = t.col(FRACTION)
    done = t.col("done") > 0
    runs = done_of(t)
    E, Esd = t.mean("E_M_Pa"), t.sd("E_M_Pa")
    Elo, Ehi = t.mean("E_lower_Pa"), t.mean("E_upper_Pa")
    alo, ahi = t.mean("alpha_lower_per_K"), t.mean("alpha_upper_per_K")
    order = np.argsort(frac)
    rows = []
    for i in order:
        if und[i] and done[i]:
            a, asd = t.mean("alpha_M_fit_per_K.mean")[i], t.sd("alpha_M_fit_per_K.mean")[i]
            rows.append([f"{frac[i] * 100:.0f}", runs[i], pm(E[i], Esd[i], GPA, 1),
                         f"[{Elo[i] * GPA:.1f}, {Ehi[i] * GPA:.1f}]", against(E[i], Elo[i], Ehi[i], Esd[i]),
                         pm(a, asd, PPM, 3), f"[{alo[i] * PPM:.3f}, {ahi[i] * PPM:.3f}]", against(a, alo[i], ahi[i], asd)])
    if rows:
        out.append("**Figure 14** (both phases unbreakable; α_M: the regression over 450 → 20 °C)\n\n" + markdown(
            ["inclusions [%]", "runs", "E_M [GPa]", "HS bounds [GPa]", "E_M", "α_M [10⁻⁶/K]",
             "Levin bounds [10⁻⁶/K]", "α_M"], rows))
    rows = []
    for i in order:
        if not und[i] and done[i]:
            a, asd = t.mean("alpha_M_damaged_per_K.mean")[i], t.sd("alpha_M_damaged_per_K.mean")[i]
            d, dsd = t.mean("damage")[i], t.sd("damage")[i]
            sc, scsd = t.mean("crack_area_density_per_m", optional=True)[i], t.sd_optional("crack_area_density_per_m")[i]
            rows.append([f"{frac[i] * 100:.0f}", runs[i], pm(E[i], Esd[i], GPA, 1),
                         against(E[i], Elo[i], Ehi[i], Esd[i]), pm(a, asd, PPM, 3), against(a, alo[i], ahi[i], asd),
                         pm(d, dsd, 100, 2), pm(sc, scsd, 1, 0)])
    if rows:
        out.append(f"**Figure 15** ({rule}; breakable glass; α_M: the regression over 300 → 20 °C, as the paper's; "
                   "bounds as in Figure 14)\n\n" + markdown(
                       ["inclusions [%]", "runs", "damaged E_M [GPa]", "E_M against HS", "damaged α_M [10⁻⁶/K]",
                        "α_M against Levin", "broken bonds [%]", "S_c [1/m]"], rows))
    rows = []
    for i in order:
        if not und[i] and done[i] and abs(frac[i] - fraction16) < 1e-9:
            tb, tbsd = t.mean("stages.0.first_break_T_K")[i], t.sd("stages.0.first_break_T_K")[i]
            au, ausd = t.mean("alpha_M_undamaged_per_K.mean")[i], t.sd("alpha_M_undamaged_per_K.mean")[i]
            ad, adsd = t.mean("alpha_M_damaged_per_K.mean")[i], t.sd("alpha_M_damaged_per_K.mean")[i]
            rows.append([f"{frac[i] * 100:.0f}", runs[i], pm(tb - C0, tbsd, 1, 1), pm(au, ausd, PPM, 3),
                         against(au, alo[i], ahi[i], ausd), pm(ad, adsd, PPM, 3), against(ad, alo[i], ahi[i], adsd),
                         f"[{alo[i] * PPM:.3f}, {ahi[i] * PPM:.3f}]"])
    if rows:
        out.append(f"**Figure 16** ({rule}; breakable glass; the two regimes of the strain against T)\n\n" + markdown(
            ["inclusions [%]", "runs", "first break [°C]", "α_M 450 → 300 °C [10⁻⁶/K]", "against Levin",
             "α_M 300 → 20 °C [10⁻⁶/K]", "against Levin", "Levin bounds [10⁻⁶/K]"], rows))
    return out


def tables_calibration(sweep):
    t = Rows(sweep, "Figure 11")
    n = t.col(ELEMENTS)
    runs = done_of(t)
    rows = [[f"{int(n[i]):,}", runs[i], pm(t.mean("stages.0.E_M_Pa")[i], t.sd("stages.0.E_M_Pa")[i], GPA, 2),
             pm(t.mean("stages.0.nu_M")[i], t.sd("stages.0.nu_M")[i], 1, 4),
             pm(t.mean("sigma_f_M_Pa")[i], t.sd("sigma_f_M_Pa")[i], 1e-6, 1)]
            for i in np.argsort(n) if t.col("done")[i] > 0]
    return ["**Figure 11** (the calibrated glass, frozen tensile test for E_M and ν_M, destructive for "
            "σ_M_f)\n\n" + markdown(["elements", "runs", "E_M [GPa]", "ν_M", "σ_M_f [MPa]"], rows)]


def tables_free_expansion(sweep):
    t = Rows(sweep, "Figure 9")
    rows = [[runs] + [pm(t.mean(f"alpha_M_per_K.{a}")[0], t.sd(f"alpha_M_per_K.{a}")[0], PPM, 4) for a in "xyz"]
            for runs in done_of(t)[:1]]
    return ["**Figure 9** (free expansion of the glass sample, α_µ of the scenario)\n\n" +
            markdown(["runs", "α_Mx [10⁻⁶/K]", "α_My [10⁻⁶/K]", "α_Mz [10⁻⁶/K]"], rows)]


def tables_resolution(sweeps):
    rows = []
    for sweep in sweeps:
        t = Rows(sweep, "the resolution study")
        n = len(t.col("done"))
        frac = t.col(FRACTION) if FRACTION in sweep.varied else t.mean("volume_fraction_target")
        und = is_undamaged(t.text(SIGMA_F)) if SIGMA_F in sweep.varied else np.ones(n, bool)
        rule = t.text(RULE)
        E, Esd = t.mean("E_M_Pa"), t.sd("E_M_Pa")
        Elo, Ehi = t.mean("E_lower_Pa"), t.mean("E_upper_Pa")
        alo, ahi = t.mean("alpha_lower_per_K"), t.mean("alpha_upper_per_K")
        a_key = np.where(und, "alpha_M_fit_per_K.mean", "alpha_M_damaged_per_K.mean")
        runs = done_of(t)
        for i in range(n):
            if t.col("done")[i] <= 0:
                continue
            a, asd = t.mean(a_key[i])[i], t.sd(a_key[i])[i]
            rows.append((t.mean("elements")[i], frac[i], rule[i], not und[i],
                         [f"{int(round(t.mean('elements')[i])):,}", f"{t.mean('elements_per_inclusion')[i]:.0f}",
                          f"{frac[i] * 100:.0f}", rule[i], "undamaged" if und[i] else "damaged", runs[i],
                          pm(E[i], Esd[i], GPA, 1), against(E[i], Elo[i], Ehi[i], Esd[i]), pm(a, asd, PPM, 3),
                          against(a, alo[i], ahi[i], asd), pm(t.mean("damage")[i], t.sd("damage")[i], 100, 2)]))
    rows.sort(key=lambda r: (r[1], r[3], r[2], r[0]))
    return ["**Resolution study** (α_M: 450 → 20 °C undamaged, 300 → 20 °C damaged; bounds as in Figure "
            "14 at the fraction)\n\n" + markdown(
                ["elements", "elements per inclusion", "inclusions [%]", "interface rule", "state", "runs",
                 "E_M [GPa]", "E_M against HS", "α_M [10⁻⁶/K]", "α_M against Levin", "broken bonds [%]"],
                [r[4] for r in rows])]


DAMAGED_CELLS = (("E", GPA, 2), ("a", PPM, 3), ("dmg", 100, 2), ("Sc", 1, 0), ("SG", 1, 0))  # quantity, scale, digits
DRIFT = (("E", "E_M"), ("a", "α_M"), ("Sc", "S_c"), ("SG", "S_G"))


def tables_resolution_damaged(sweeps, completing):
    """The damaged state against the resolution per failure rule and glass (resolution_damaged.png's
    points), then the drift: per series and fraction, each quantity's relative change between every
    two resolutions, the smaller first."""
    figure = "the damaged resolution study"
    series, _ = damaged_points(sweeps, completing, figure)
    rows = []
    for (rule, glass), entry in series.items():
        for (f, n), p in entry["points"].items():
            cell = {q: (pm(p[q][0], p[q][1] if p[q][2] > 1 else math.nan, scale, digits) if q in p else "—")
                    for q, scale, digits in DAMAGED_CELLS}
            seeds = "/".join(dict.fromkeys(str(v[2]) for v in p.values()))
            dT = "/".join(dict.fromkeys(v[3] for v in p.values()))
            sigma = entry["sigma"][n] + (f" ({CALIBRATED})" if glass == CALIBRATED else "")
            rows.append((f, rule, glass, n, [f"{f * 100:.0f}", RULE_LABELS.get(rule, rule), sigma, f"{n:,}", seeds, dT]
                         + [cell[q] for q, _, _ in DAMAGED_CELLS]))
    rows.sort(key=lambda r: r[:4])
    return ["**Damaged resolution study** (series interface bonds; mean ± sd over the seeds; α_M: 300 → 20 °C; "
            "S_c: the broken bonds' facets, S_G: the crack counted by the fracture energy dissipated; "
            "— : not in the records)\n\n" + markdown(
                ["inclusions [%]", "failure rule", "σ_fµ [MPa]", "elements", "seeds", "dT [K/it]", "E_M [GPa]",
                 "α_M [10⁻⁶/K]", "broken bonds [%]", "S_c [1/m]", "S_G [1/m]"], [r[4] for r in rows]),
            tables_drift(series)]


def size_text(n):
    """10000 -> '10k', 33000 -> '33k', 200 -> '200'."""
    return f"{n // 1000}k" if n >= 1000 and n % 1000 == 0 else f"{n:,}"


def drift(p, q, quantity):
    """The relative change of a quantity's mean from point p to point q, '+1.43 ± 0.90 %' with the
    standard error of that change from the two means' (sd / sqrt(seeds)); without it where a point
    has one seed; '—' where a point lacks the quantity."""
    if quantity not in p or quantity not in q:
        return "—"
    (m1, sd1, k1, _), (m2, sd2, k2, _) = p[quantity], q[quantity]
    change = f"{(m2 / m1 - 1) * 100:+.2f}"
    if min(k1, k2) < 2:
        return change + " %"
    se = m2 / m1 * math.hypot(sd1 / (m1 * math.sqrt(k1)), sd2 / (m2 * math.sqrt(k2)))
    return f"{change} ± {se * 100:.2f} %"


def tables_drift(series):
    """Per series and inclusion fraction, from each resolution to every larger one: the relative
    change of E_M, alpha_M, S_c and S_G (drift())."""
    rows = []
    for entry in series.values():
        points = entry["points"]
        for f in sorted({f for f, _ in points}):
            sizes = sorted(n for g, n in points if g == f)
            for i, n1 in enumerate(sizes):
                for n2 in sizes[i + 1:]:
                    p, q = points[(f, n1)], points[(f, n2)]
                    rows.append([entry["name"], f"{f * 100:.0f}", f"{size_text(n1)} → {size_text(n2)}"]
                                + [drift(p, q, k) for k, _ in DRIFT])
    title = "**Damaged resolution study: the change with the resolution**"
    if not rows:
        return title + ": none (no series has two resolutions at one inclusion fraction)"
    return (title + " (the seed means' relative change from the smaller to the larger sample, ± its standard "
            "error from the two means' sd / √seeds)\n\n"
            + markdown(["series", "inclusions [%]", "elements"] + [name for _, name in DRIFT], rows))


def case_key(elements, fraction, rule, undamaged):
    """A resolution case as resolution_cases() and run_values() key it (the rate check pairs by it)."""
    return (int(round(elements)), round(fraction, 4), rule, "undamaged" if undamaged else "damaged")


def resolution_cases(sweep):
    """{(elements, fraction, rule, state): (E_M, sd, nu_M, sd, alpha_M, sd, runs)} of a resolution sweep."""
    t = Rows(sweep, "the quasi-static check")
    n = len(t.col("done"))
    frac = t.col(FRACTION) if FRACTION in sweep.varied else t.mean("volume_fraction_target")
    und = is_undamaged(t.text(SIGMA_F)) if SIGMA_F in sweep.varied else np.ones(n, bool)
    cases = {}
    for i in range(n):
        if t.col("done")[i] <= 0:
            continue
        a_key = "alpha_M_fit_per_K.mean" if und[i] else "alpha_M_damaged_per_K.mean"
        cases[case_key(t.mean("elements")[i], frac[i], t.text(RULE)[i], und[i])] = (t.mean("E_M_Pa")[i], t.sd("E_M_Pa")[i], t.mean("nu_M")[i], t.sd("nu_M")[i],
                      t.mean(a_key)[i], t.sd(a_key)[i], done_of(t)[i])
    return cases


def run_values(sweep):
    """{run id: (case, E_M, nu_M, alpha_M)} of the finished runs of a resolution sweep (results.csv);
    case: case_key()."""
    fig = "the quasi-static check"
    ids, status = sweep.column("results", "run", fig), sweep.column("results", "status", fig)
    n = len(ids)
    frac = sweep.number("results", FRACTION if FRACTION in sweep.varied else "volume_fraction_target", fig)
    und = is_undamaged(sweep.column("results", SIGMA_F, fig)) if SIGMA_F in sweep.varied else np.ones(n, bool)
    rule, elements = sweep.column("results", RULE, fig), sweep.number("results", "elements", fig)
    E, nu = sweep.number("results", "E_M_Pa", fig), sweep.number("results", "nu_M", fig)
    a_fit = sweep.number("results", "alpha_M_fit_per_K.mean", fig)
    a_dam = sweep.number("results", "alpha_M_damaged_per_K.mean", fig, optional=True)
    out = {}
    for i in range(n):
        if status[i] != "done":
            continue
        out[ids[i]] = (case_key(elements[i], frac[i], rule[i], und[i]), E[i], nu[i], a_fit[i] if und[i] else a_dam[i])
    return out


def tables_rate_check(base, half):
    """The same runs (same seeds) at the sweep's rates and at half of them, per case: the mean change
    of E_M and alpha_M over the paired seeds against the seed spread of the base sweep (the sample
    standard deviation over its seeds, relative to the mean): quasi-static where the change is the
    smaller."""
    b, h = run_values(base), run_values(half)
    spread = resolution_cases(base)
    paired = {}
    for run, (case, *half_values) in h.items():
        if run in b and b[run][0] == case:
            paired.setdefault(case, []).append((b[run][1:], half_values))
    rows = []
    for case in sorted(paired, key=lambda k: (k[1], k[3], k[2], k[0])):
        pairs = paired[case]
        (E1, n1, a1), (E2, n2, a2) = (np.array([p[k] for p in pairs]).T for k in (0, 1))
        dE, da = np.mean(E2 / E1 - 1), np.mean(a2 / a1 - 1)
        E_mean, E_sd, _, _, a_mean, a_sd, runs = spread[case]
        sE, sa = E_sd / E_mean, a_sd / a_mean  # nan with one seed
        verdict = "—" if math.isnan(sE) else (
            "yes" if abs(dE) <= sE and abs(da) <= sa else
            "no (" + ", ".join(x for x, d, sd in (("E_M", dE, sE), ("α_M", da, sa)) if abs(d) > sd) + ")")
        rows.append([f"{case[0]:,}", f"{case[1] * 100:.0f}", case[2], case[3], str(len(pairs)),
                     f"{np.mean(E1) * GPA:.2f} / {np.mean(E2) * GPA:.2f}", f"{dE * 100:+.2f} %", f"{sE * 100:.2f} % ({runs})",
                     f"{np.mean(n1):.4f} / {np.mean(n2):.4f}",
                     f"{np.mean(a1) * PPM:.4f} / {np.mean(a2) * PPM:.4f}", f"{da * 100:+.3f} %",
                     f"{sa * 100:.3f} %", verdict])
    return ["**Quasi-static check** (the same samples at the sweep's rates per iteration / at half of them: the "
            "cooling's dT per iteration and the tensile test's displacement per iteration; the change is the mean "
            "over the paired seeds, the seed spread the base sweep's standard deviation over all its seeds)\n\n" +
            markdown(["elements", "inclusions [%]", "interface rule", "state", "seeds paired", "E_M [GPa]", "change",
                      "E_M seed spread (runs)", "ν_M", "α_M [10⁻⁶/K]", "change", "α_M seed spread",
                      "within the spread"], rows)]


def tables_selsing(sweep):
    t = Rows(sweep, "the Selsing resolution study")
    p = t.mean("selsing_pressure_Pa")
    rows = []
    for i in np.lexsort((t.text(RULE), t.mean("elements"))):
        if t.col("done")[i] <= 0:
            continue
        core = t.mean("inclusion_core_hydrostatic_stress_Pa", optional=True)[i]  # nan: no element off the rim
        rows.append([f"{int(round(t.mean('elements')[i])):,}", f"{t.mean('elements_per_inclusion')[i]:.0f}",
                     t.text(RULE)[i], f"{p[i] / 1e6:.1f}",
                     f"{-t.mean('inclusion_hydrostatic_stress_Pa')[i] / p[i]:.3f}",
                     f"{-core / p[i]:.3f}" if not math.isnan(core) else "— (no core element)"])
    return ["**Selsing** (one inclusion, cooled by 430 K; the inclusion's mean hydrostatic stress over −p)\n\n" +
            markdown(["elements", "elements per inclusion", "interface rule", "p_Selsing [MPa]",
                      "−σ_h / p (all its elements)", "−σ_h / p (its core)"], rows)]


def main(argv):
    parser = argparse.ArgumentParser(prog="paper_tables.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("dirs", nargs="+", metavar="DIR", help="the --out folder of a thermodem sweep")
    parser.add_argument("--out", help="write the tables to FILE (default: standard output)")
    parser.add_argument("--fig16-fraction", type=float, default=0.45, metavar="F")
    parser.add_argument("--rate-check", nargs=2, action="append", default=[], metavar=("BASE", "HALF"),
                        help="a resolution sweep and the same at half the rates per iteration")
    args = parser.parse_args(argv)
    try:
        sweeps = [Sweep(d) for d in args.dirs]
        studies = [recognise(s) for s in sweeps]
        parts = []
        for sweep, study in zip(sweeps, studies):
            if study == "two_phase":
                parts += tables_two_phase(sweep, args.fig16_fraction)
            elif study == "calibration":
                parts += tables_calibration(sweep)
            elif study == "free_expansion":
                parts += tables_free_expansion(sweep)
            elif study == "selsing":
                parts += tables_selsing(sweep)
        resolution = [s for s, study in zip(sweeps, studies) if study == "resolution"]
        if resolution:
            parts += tables_resolution(resolution)
        damage_resolution = [s for s, study in zip(sweeps, studies) if study == "damage_resolution"]
        if damage_resolution:
            parts += tables_resolution_damaged(resolution + damage_resolution,
                                               [s for s, study in zip(sweeps, studies) if study == "two_phase"])
        for base, half in args.rate_check:
            pair = [Sweep(base), Sweep(half)]
            for s in pair:
                if recognise(s) != "resolution":
                    raise StudyError(f"--rate-check {s.dir}: not a resolution sweep")
            parts += tables_rate_check(*pair)
            sweeps += pair
    except StudyError as e:
        print(f"paper_tables.py: {e}", file=sys.stderr)
        return 2
    text = "\n\n".join(parts) + "\n\nFrom: " + ", ".join(dict.fromkeys(f"`{s.dir}`" for s in sweeps)) + "\n"
    if args.out:
        path = pathlib.Path(args.out)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(text)
        tmp.replace(path)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
