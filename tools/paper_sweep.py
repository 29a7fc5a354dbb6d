"""The sweep folders tools/plot_paper.py and tools/paper_tables.py read (results.csv, table.csv,
sweep.yaml), the study each holds, and the drawing helpers the paper's figures share."""
import math
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from plot_run import num, read_csv  # noqa: E402,F401

FRACTION = "sample.inclusions.volume_fraction"
SIGMA_F = "materials.matrix.sigma_f_mu_Pa"
ELEMENTS = "sample.build.elements"
RULE = "materials.interface_bonds"
GPA, PPM = 1e-9, 1e6  # Pa -> GPa, 1/K -> 1e-6/K
REPO = pathlib.Path(__file__).resolve().parent.parent
RULE_LABELS = {"paper": "paper's rule (eq. 14)", "softening": "softening rule"}  # failure.rule


class StudyError(Exception):
    """A DIR that cannot be drawn: the message names the DIR and what is missing or wrong."""


class Sweep:
    """One sweep folder: results.csv and table.csv by column name (units stripped), the varied keys."""

    def __init__(self, path):
        self.dir = pathlib.Path(path)
        for name in ("results.csv", "table.csv"):
            if not (self.dir / name).is_file():
                raise StudyError(f"{self.dir}: no {name} (not the --out folder of a thermodem sweep)")
        self.results, self.n_runs = read_csv(self.dir / "results.csv")
        self.table, self.n_groups = read_csv(self.dir / "table.csv")
        with open(self.dir / "results.csv", newline="") as f:
            header = [h.split(" [")[0].strip() for h in f.readline().rstrip("\r\n").split(",")]
        if "run" not in header or "status" not in header:
            raise StudyError(f"{self.dir}/results.csv: no column 'run' or 'status' (not a sweep's results.csv)")
        self.varied = header[header.index("run") + 1:header.index("status")]
        sweep = self.dir / "sweep.yaml"
        self.sweep_text = sweep.read_text() if sweep.is_file() else ""
        m = re.search(r"^# the sweep file (\S+)", self.sweep_text, re.M)
        self.sweep_file = m.group(1) if m else ""
        m = re.search(r"^scenario:\s*(\S+)", self.sweep_text, re.M)
        self.scenario = m.group(1) if m else ""

    def column(self, source, key, figure, optional=False):
        """The column `key` of table.csv or results.csv (source 'table' / 'results') as strings.
        optional: a key that can have no value in every run (a summary's null, e.g. the
        hydrostatic stress of an inclusion core no element lies in) gives empty cells instead
        of an error."""
        cols = self.table if source == "table" else self.results
        if key not in cols:
            if optional:
                return [""] * (self.n_groups if source == "table" else self.n_runs)
            raise StudyError(f"{self.dir}/{source}.csv has no column '{key}' (needed for {figure})")
        return cols[key]

    def number(self, source, key, figure, optional=False):
        return num(self.column(source, key, figure, optional))

    def failure_rule(self, figure):
        """The failure rule of the finished runs (summary.json's failure_rule; 'paper' where results.csv
        has no such column: those records predate the key, when the paper's rule was the only one).
        One rule per folder: the figures draw a folder as one rule's series."""
        if "failure_rule" not in self.results:
            return "paper"
        done = self.column("results", "status", figure)
        rules = sorted({r for r, s in zip(self.results["failure_rule"], done) if s == "done"})
        if len(rules) > 1:
            raise StudyError(f"{self.dir}/results.csv: runs of several failure rules ({', '.join(rules)}) in one "
                             f"folder (needed for {figure}: one rule per folder)")
        return rules[0] if rules else "paper"

    def conditions(self, figure):
        """What the finished runs ran with, from their runs/<id>/scenario.yaml: the sorted distinct
        values of the matrix's sigma_f_mu [Pa] (the scenario's override, else its material file's;
        inf: unbreakable), the first dilatometry's dT per iteration [K], the sample's elements, the
        interface rule (materials.interface_bonds) and, over the breakable-glass runs, whether the
        glass is calibrated at the run's resolution (calibrated_here()).
        runs/<id>/scenario.yaml is what each run read: the sweep's set, its --set and the base
        scenario applied, the material file named as the copy in inputs/ that the sweep made (and
        a record keeps), so it tells the glass however the sweep file chose it."""
        sigma, dT, elements, interface, calibrated = set(), set(), set(), set(), set()
        for run, status in zip(self.column("results", "run", figure), self.column("results", "status", figure)):
            if status != "done":
                continue
            path = self.dir / "runs" / run / "scenario.yaml"
            if not path.is_file():
                raise StudyError(f"{self.dir}: run {run} has no scenario.yaml (needed for {figure})")
            scn = yaml.safe_load(path.read_text())
            matrix = scn["materials"]["matrix"]
            value, material = matrix.get("sigma_f_mu_Pa"), {}
            if value is None:
                if not (path.parent / matrix.get("file", "")).is_file():
                    raise StudyError(f"{self.dir}: run {run}: no materials.matrix.file '{matrix.get('file', '')}' "
                                     f"beside its scenario.yaml (the glass's sigma_f_mu_Pa, needed for {figure})")
                material = yaml.safe_load((path.parent / matrix["file"]).read_text())
                value = material["material"]["sigma_f_mu_Pa"]
            sigma.add(float(str(value)))
            dT.update(float(str(s["dilatometry"]["dT_per_iteration_K"])) for s in scn["stages"] if "dilatometry" in s)
            elements.add(int(scn["sample"]["build"]["elements"]))
            interface.add(scn["materials"].get("interface_bonds", "series"))  # the engine's default
            if not math.isinf(float(str(value))):
                calibrated.add(calibrated_here(scn, material))
        return dict(sigma_f=sorted(sigma), dT=sorted(dT), elements=sorted(elements), interface=sorted(interface),
                    calibrated=sorted(calibrated))

    def stat(self, key, figure, optional=False):
        """Mean and sample standard deviation over the seeds per table row (sd 0 where one value);
        optional: nan where table.csv has no such column (a record older than the key)."""
        mean = self.number("table", key + ".mean", figure, optional)
        sd = self.number("table", key + ".sd", figure, optional)
        return mean, np.where(np.isnan(sd), 0.0, sd)


def calibrated_here(scn, material):
    """True where a run's matrix glass is calibrated at the run's resolution under its failure rule:
    its sigma_f_mu comes from its material file (scn's materials.matrix names a file and no
    sigma_f_mu_Pa), whose `calibration:` block lists the run's sample.build.elements in
    search_elements and names the run's failure.rule as its failure_rule (none: the paper's, as
    the engine reads it). material: that file's content ({} where the scenario overrides it)."""
    if "sigma_f_mu_Pa" in scn["materials"]["matrix"] or not isinstance(material.get("calibration"), dict):
        return False
    cal = material["calibration"]
    rule = (scn.get("failure") or {}).get("rule", "paper")
    sizes = [int(float(str(n))) for n in cal.get("search_elements") or []]
    return int(scn["sample"]["build"]["elements"]) in sizes and cal.get("failure_rule", "paper") == rule


def recognise(sweep):
    """The study of a sweep folder: 'selsing', 'resolution', 'calibration', 'two_phase',
    'damage_resolution' (the inclusion fraction and seeds varied at one resolution, the glass
    breakable: scenarios/paper/damage_resolution_softening_*.yaml) or 'free_expansion'."""
    varied = set(sweep.varied)
    if RULE in varied and "E_M_Pa" not in sweep.results and "selsing_pressure_Pa" in sweep.results:
        return "selsing"
    if RULE in varied:
        return "resolution"
    if ELEMENTS in varied:
        return "calibration"
    seeds_only = all(k.split(".")[-1] == "seed" for k in varied - {FRACTION})
    if FRACTION in varied and SIGMA_F not in varied and seeds_only:
        return "damage_resolution"
    if FRACTION in varied or SIGMA_F in varied:
        if FRACTION not in varied or SIGMA_F not in varied:
            missing = FRACTION if FRACTION not in varied else SIGMA_F
            raise StudyError(f"{sweep.dir}: a two-phase study must vary both {FRACTION} and {SIGMA_F} "
                             f"(a value narrowed with --set still counts); no varied column '{missing}'")
        extra = [k for k in sweep.varied if k not in (FRACTION, SIGMA_F) and k.split(".")[-1] != "seed"]
        if extra:
            raise StudyError(f"{sweep.dir}: Figures 14-16 take one value of every key but {FRACTION}, {SIGMA_F} "
                             f"and the seed; this sweep varies also column '{extra[0]}'")
        return "two_phase"
    replicates = all(k.split(".")[-1] == "seed" for k in varied)
    if replicates and ("free_expansion" in sweep.scenario or "fig09" in sweep.sweep_file):
        return "free_expansion"
    raise StudyError(f"{sweep.dir}: study not recognised (sweep file '{sweep.sweep_file or '?'}', varied "
                     f"columns: {', '.join(sweep.varied) or 'none'}); expected one of scenarios/paper/: "
                     f"{ELEMENTS} (+ {RULE}: the resolution study), {FRACTION} + {SIGMA_F}, {FRACTION} alone "
                     "(+ seeds: one resolution of a damaged resolution study), "
                     "or seeds only on the free-expansion scenario")


def seeds_text(counts):
    """'4 seeds' where every point has the same count of finished runs, else '1-4 seeds per point'."""
    counts = sorted({int(c) for c in counts})
    if len(counts) == 1:
        return f"{counts[0]} seed{'s' if counts[0] != 1 else ''}"
    return f"{counts[0]}-{counts[-1]} seeds per point"


def conditions_text(sweep, figure, rule=True):
    """'softening rule, σ_fµ 30.10 MPa, cooling 0.05 K per iteration' of a folder's breakable-glass
    runs (without the rule's name: rule=False)."""
    c = sweep.conditions(figure)
    sigma = [f"{v * 1e-6:.2f}" for v in c["sigma_f"] if not np.isinf(v)]
    dT = [f"{v:g}" for v in c["dT"]]
    name = RULE_LABELS.get(sweep.failure_rule(figure), sweep.failure_rule(figure)) + ", " if rule else ""
    return f"{name}σ_fµ {' / '.join(sigma) or '∞'} MPa, cooling {' / '.join(dT)} K per iteration"


def is_undamaged(values):
    """Per row: True where the matrix is unbreakable (sigma_f_mu = inf), False for breakable glass."""
    return np.array([v.strip().lower() in ("inf", "+inf", "infinity", ".inf") for v in values])


def series_label(key, value):
    """A readable label for one value of a varied key."""
    if key == SIGMA_F:
        return "undamaged (σ_fµ = ∞)" if is_undamaged([value])[0] else "damaged (breakable glass)"
    if key == RULE:
        return f"interface rule {value}"
    return f"{key.split('.')[-1]}={value if value else 'base'}"


def band(ax, x, lo, hi, label, color="0.75"):
    """The bounds as a shaded band over x, one value per x (a bar 2 wide where there is one x)."""
    x, first = np.unique(x, return_index=True)  # the bounds depend on the fraction alone
    lo, hi = lo[first], hi[first]
    if len(x) > 1:
        ax.fill_between(x, lo, hi, color=color, alpha=0.5, lw=0, label=label, zorder=0)
    else:
        ax.fill_between([x[0] - 1, x[0] + 1], [lo[0]] * 2, [hi[0]] * 2, color=color, alpha=0.5, lw=0,
                        label=label, zorder=0)


def mean_sd(values, digits):
    """'mean ± sd' of values (the sample standard deviation), the mean alone for one value."""
    v = np.asarray(values, dtype=float)
    if len(v) < 2:
        return f"{v.mean():.{digits}f}"
    return f"{v.mean():.{digits}f} ± {v.std(ddof=1):.{digits}f}"


def legend_below(fig, axes, ncol=2):
    """One legend for the figure, under the axes, off the data (handles deduplicated by label)."""
    seen = {}
    for ax in np.atleast_1d(axes).ravel():
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(list(seen.values()), list(seen.keys()), loc="upper center", bbox_to_anchor=(0.5, 0.0),
               ncol=ncol, fontsize=8, frameon=False)


class Writer:
    """Collects the figures and writes them into --out only when every DIR has been drawn, each PNG
    through a temporary file and a rename, so an error writes nothing."""

    def __init__(self, out):
        self.out = pathlib.Path(out)
        self.pending = []

    def save(self, fig, name, sweep):
        self.pending.append((fig, name))

    def discard(self):
        for fig, _ in self.pending:
            plt.close(fig)
        self.pending = []

    def flush(self):
        self.out.mkdir(parents=True, exist_ok=True)
        for fig, name in self.pending:
            path = self.out / name
            tmp = path.with_name(path.name + ".tmp.png")
            fig.savefig(tmp, dpi=130, bbox_inches="tight")
            plt.close(fig)
            tmp.replace(path)
            print(path)
        self.pending = []
