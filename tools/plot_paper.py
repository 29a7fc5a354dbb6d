#!/usr/bin/python3
"""Draws the figures of André et al. (2017) from `thermodem sweep` folders.

Usage: /usr/bin/python3 tools/plot_paper.py DIR... [--out DIR (default: the repository's docs/paper)]
                                                    [--fig16-fraction 0.45]

Each DIR is the --out folder of one sweep (results.csv, table.csv, sweep.yaml, runs/<id>/). Its
study is recognised from the keys it varies (the columns of results.csv between `run` and
`status`) and the sweep file it ran (sweep.yaml):
  - materials.interface_bonds (with sample.build.elements, or with the elements set, one folder per
    resolution): the resolution study, resolution.png (E_M, alpha_M and the damaged runs' broken-
    bond fraction against the elements per inclusion, one line per interface rule and state, a row
    per inclusion fraction; all such DIRs drawn together);
  - materials.interface_bonds on the single inclusion (scenarios/paper/selsing_resolution.yaml: no
    tensile test, so no E_M_Pa): selsing_resolution.png (the inclusion's mean hydrostatic stress over
    Selsing's pressure against the elements per inclusion, a line per interface rule);
  - sample.build.elements alone: the calibration convergence (scenarios/paper/fig10_11_*),
    fig11_calibration.png (E_M, nu_M and sigma_M_f of the glass against the elements) and, from the
    run at 10,000 elements whose timeseries.csv is kept, fig10_tensile.png (its tensile curves);
  - sample.inclusions.volume_fraction and materials.matrix.sigma_f_mu_Pa (scenarios/paper/
    fig14_15_16.yaml): fig14_undamaged.png (sigma_f_mu = inf), fig15_damaged.png (breakable
    glass, with the undamaged runs), fig16_thermal_strain.png (the damaged runs at 45 %: strain,
    broken bonds and crack surface per volume against T); one such DIR per failure rule
    (fig15_16_softening.yaml: the damaged runs under failure.rule softening), drawn together,
    each rule its own series;
  - sample.inclusions.volume_fraction and seeds alone, the glass breakable (scenarios/paper/
    damage_resolution_softening_*.yaml, one folder per resolution): with the resolution study's
    folders, resolution_damaged.png (the damaged E_M, alpha_M, the broken share, S_c and S_G
    against the sample's elements, one line per failure rule and glass: the resolution folders'
    damaged series-interface runs and these folders; a fixed sigma_f_mu is one line, and the
    folders whose glass is calibrated at their own resolution (damage_resolution_softening_
    calibrated_*.yaml: the matrix's material file, not overridden, with a `calibration:` block for
    the run's elements and failure rule, read from runs/<id>/scenario.yaml and its inputs/ copy)
    are one dashed line per rule, "σ_fµ calibrated per resolution (30.10 / 27.86 MPa)"; each
    point's seed count beside it; a two-phase DIR fills in what a point of its rule and glass
    lacks at the point's cooling rate: fig14_15_16's S_c at 10,000 elements, which the res*
    records predate);
  - only seeds, on the free-expansion scenario (fig09_free_expansion.yaml): fig09_free_expansion.png.
Means and standard deviations over the seeds come from table.csv, the single runs (drawn as small
points) from results.csv, the bounds from the summary keys E_lower_Pa, E_upper_Pa (Hashin-
Shtrikman) and alpha_lower_per_K, alpha_upper_per_K (Levin). Writes one PNG per figure into
--out and prints each path. Exit 2: a DIR that is not a sweep folder, whose study is not
recognised, or that lacks a column a figure needs (the message names the DIR and the column).
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from paper_glass import plot_calibration, plot_free_expansion  # noqa: E402
from paper_resolution import plot_resolution, plot_resolution_damaged, plot_selsing  # noqa: E402
from paper_sweep import REPO, StudyError, Sweep, Writer, recognise  # noqa: E402
from paper_two_phase import plot_two_phase  # noqa: E402

PLOTS = {"calibration": plot_calibration, "free_expansion": plot_free_expansion, "selsing": plot_selsing}


def main(argv):
    parser = argparse.ArgumentParser(prog="plot_paper.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("dirs", nargs="+", metavar="DIR", help="the --out folder of a thermodem sweep")
    parser.add_argument("--out", default=str(REPO / "docs" / "paper"),
                        help="folder for the PNGs (default: docs/paper/ of this repository)")
    parser.add_argument("--fig16-fraction", type=float, default=0.45, metavar="F",
                        help="the inclusion fraction of Figure 16 (default 0.45, the paper's)")
    args = parser.parse_args(argv)
    writer = Writer(args.out)
    try:
        sweeps = [Sweep(d) for d in args.dirs]
        studies = [recognise(s) for s in sweeps]  # every DIR checked before any figure is drawn
        for s in sweeps:
            if "done" not in s.column("results", "status", "any figure"):
                raise StudyError(f"{s.dir}: no finished run yet (results.csv: no status 'done')")
        # one figure per study from all its folders, one folder per failure rule for two_phase
        keys = [(st, s.failure_rule(st)) if st == "two_phase" else st for s, st in zip(sweeps, studies)]
        for k, study in enumerate(studies):
            if keys[k] in keys[:k] and study not in ("resolution", "damage_resolution"):
                first = sweeps[keys.index(keys[k])].dir
                raise StudyError(f"{sweeps[k].dir}: the same study ({study}) as {first}, whose figures "
                                 "it would overwrite; draw it with its own --out")
        of = {study: [s for s, st in zip(sweeps, studies) if st == study] for study in dict.fromkeys(studies)}
        for study, folders in of.items():
            if study in PLOTS:
                for sweep in folders:
                    PLOTS[study](sweep, writer)
        if "two_phase" in of:
            plot_two_phase(of["two_phase"], writer, args.fig16_fraction)
        if "resolution" in of:  # every folder of the resolution study in one figure
            plot_resolution(of["resolution"], writer)
        if "damage_resolution" in of:
            plot_resolution_damaged(of.get("resolution", []) + of["damage_resolution"], writer,
                                    completing=of.get("two_phase", []))
    except StudyError as e:
        writer.discard()
        print(f"plot_paper.py: {e}", file=sys.stderr)
        return 2
    writer.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
