"""Tests of the Python module thermodem (docs/python.md), run by ctest with Debian's
/usr/bin/python3 and PYTHONPATH=build/python; THERMODEM_BINARY and THERMODEM_BUILD_DIR name
the built driver and the build folder. Every comparison with the driver or the FMU is exact:
the module runs the same engine code, so the same inputs must give the same bits."""
import csv
import gc
import json
import math
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest
import warnings
import xml.etree.ElementTree as ET
import zipfile

import numpy as np

import thermodem

BINARY = os.environ["THERMODEM_BINARY"]
BUILD = os.environ["THERMODEM_BUILD_DIR"]
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# A small two-phase sample that cracks within 80 K of cooling, cooled by a schedule stage
# (6 advances of 100 s) as `thermodem run` steps it.
SCENARIO = """name: python
seed: 2
sample:
  build: {elements: 600, box_side_m: 0.86e-3, solid_fraction: 0.55}
  inclusions: {volume_fraction: 0.3, mean_radius_m: 0.17e-3}
materials:
  matrix: {name: glass, E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570, sigma_f_mu_Pa: 2.0e7}
  inclusion: {name: alumina, E_mu_Pa: 2.0e13, R_mu: 0.1, alpha_mu_per_K: 2.0e-6, density_kg_per_m3: 3900, sigma_f_mu_Pa: inf}
integrator: {local_damping: 0.3}
temperature: {initial_K: 393.15}
stages:
  - schedule: {points: [[0, 393.15], [600, 313.15]], master_step_s: 100, max_dT_per_iteration_K: 0.1}
"""
POINTS = [(0.0, 393.15), (600.0, 313.15)]
STEP = 100.0


def temperature_at(t):
    """ScheduleStage::temperature_at, operation for operation (the same bits)."""
    (t0, T0), (t1, T1) = POINTS
    if t <= t0:
        return T0
    if t <= t1:
        return T0 + (T1 - T0) * ((t - t0) / (t1 - t0))
    return T1


def schedule_steps():
    """(t, t_next) of each advance, as ScheduleStage::next_time cuts the schedule."""
    t, end = POINTS[0][0], POINTS[-1][0]
    while t < end:
        n = t + STEP
        n = end if n >= end - 1e-9 * STEP else n
        yield t, n
        t = n


def advance_through(stepper, steps):
    outputs = []
    for t, n in steps:
        stepper.set_temperature(temperature_at(n))
        stepper.advance(n - t)
        outputs.append(stepper.outputs())
    return outputs


class ModuleTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="thermodem-python-")
        self.scenario = os.path.join(self.dir, "s.yaml")
        with open(self.scenario, "w") as f:
            f.write(SCENARIO)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def cli(self, *args):
        # In a sanitizer build the interpreter runs with the ASan runtime preloaded
        # (tools/sanitizers/sanitizer_env.cmake); the driver carries its own, and both in one
        # process is refused: the driver runs without the preload.
        env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
        return subprocess.run([BINARY, *args], cwd=self.dir, capture_output=True, text=True, env=env)

    def test_outputs_are_the_fmus(self):
        """outputs() has exactly the FMU's output variables, names and units from its modelDescription.xml."""
        with zipfile.ZipFile(os.path.join(BUILD, "fmu", "thermodem.fmu")) as z:
            md = ET.fromstring(z.read("modelDescription.xml"))
        fmu = {}
        for v in md.iter("ScalarVariable"):
            if v.get("causality") == "output":
                typed = v[0]
                fmu[v.get("name")] = (typed.tag, typed.get("unit", ""))
        declared = thermodem.output_variables()
        self.assertEqual({k: (d["type"], d["unit"]) for k, d in declared.items()}, fmu)
        s = thermodem.Stepper(self.scenario, threads=1)
        o = s.outputs()
        self.assertEqual(set(o), set(fmu))
        for name, (kind, _) in fmu.items():
            self.assertIsInstance(o[name], int if kind == "Integer" else float, name)
        self.assertEqual(o["bonds"], s.bonds)
        self.assertEqual(o["T_sample"], 393.15)
        self.assertEqual(o["broken_bonds"], 0)
        self.assertEqual(o["crack_area_density"], 0.0)
        self.assertEqual(declared["crack_area_density"]["unit"], "1/m")

    def test_views_change_after_advance_without_fetching_again(self):
        s = thermodem.Stepper(self.scenario, threads=1)
        x, y, z = s.positions
        broken, phases, radii = s.broken, s.phases, s.radii
        self.assertEqual(x.shape, (s.elements,))
        self.assertEqual(broken.shape, (s.bonds,))
        for a in (x, y, z, broken, phases, radii):  # views of the engine's memory: no copy, read-only
            self.assertFalse(a.flags.owndata)
            self.assertFalse(a.flags.writeable)
        with self.assertRaises(ValueError):
            x[0] = 0.0
        self.assertTrue(np.shares_memory(x, s.positions[0]))
        before = (x.copy(), y.copy(), broken.copy())
        self.assertEqual(int(broken.sum()), 0)
        s.set_temperature(313.15)
        s.advance(600.0)
        # The same array objects, not fetched again, now hold the new state.
        self.assertFalse(np.array_equal(x, before[0]))
        self.assertFalse(np.array_equal(y, before[1]))
        self.assertGreater(s.broken_bonds, 0)
        self.assertEqual(int(broken.sum()), s.broken_bonds)
        self.assertTrue(np.array_equal(x, s.positions[0]))
        # Cooling by 80 K shrinks the sample: the mean distance from the centroid drops.
        r0 = np.hypot(before[0] - before[0].mean(), before[1] - before[1].mean()).mean()
        r1 = np.hypot(x - x.mean(), y - y.mean()).mean()
        self.assertLess(r1, r0)
        # A view keeps its engine alive after the stepper is gone.
        last = x.copy()
        del s
        gc.collect()
        self.assertTrue(np.array_equal(x, last))

    def test_save_and_restore_continue_bit_identically(self):
        steps = list(schedule_steps())
        self.assertEqual(len(steps), 6)
        checkpoint = os.path.join(self.dir, "at300.h5")
        # Uninterrupted: six advances, a checkpoint after the third.
        a = thermodem.Stepper(self.scenario, threads=1)
        advance_through(a, steps[:3])
        a.save(checkpoint)
        outputs_a = advance_through(a, steps[3:])
        state_a = a.state_bytes()
        self.assertGreater(a.broken_bonds, 0)
        # A new stepper on the checkpoint continues with the same bits.
        b = thermodem.Stepper(checkpoint, threads=1)
        self.assertEqual(b.master_time, 300.0)
        self.assertEqual(advance_through(b, steps[3:]), outputs_a)
        self.assertEqual(b.state_bytes(), state_a)
        # Restored in place, past the checkpoint: the views stay where they were and show it.
        c = thermodem.Stepper(self.scenario, threads=1)
        x, broken = c.positions[0], c.broken
        address = (x.__array_interface__["data"][0], broken.__array_interface__["data"][0])
        advance_through(c, steps[:5])
        c.restore(checkpoint)
        self.assertEqual((x.__array_interface__["data"][0], broken.__array_interface__["data"][0]), address)
        fresh = thermodem.Stepper(checkpoint, threads=1)
        self.assertTrue(np.array_equal(x, fresh.positions[0]))
        self.assertTrue(np.array_equal(broken, fresh.broken))
        self.assertEqual(c.master_time, 300.0)
        self.assertEqual(advance_through(c, steps[3:]), outputs_a)
        self.assertEqual(c.state_bytes(), state_a)
        # The same through bytes (the FMU state's encoding).
        d = thermodem.Stepper(self.scenario, threads=1)
        advance_through(d, steps[:3])
        middle = d.state_bytes()
        advance_through(d, steps[3:4])
        d.restore_bytes(middle)
        self.assertEqual(advance_through(d, steps[3:]), outputs_a)
        self.assertEqual(d.state_bytes(), state_a)

    def test_restore_of_another_sample_leaves_old_views_valid(self):
        other = os.path.join(self.dir, "other.yaml")
        with open(other, "w") as f:
            f.write(SCENARIO.replace("elements: 600", "elements: 300"))
        checkpoint = os.path.join(self.dir, "other.h5")
        thermodem.Stepper(other, threads=1).save(checkpoint)
        s = thermodem.Stepper(self.scenario, threads=1)
        x = s.positions[0]
        kept = x.copy()
        s.restore(checkpoint)
        self.assertEqual(s.elements, thermodem.Stepper(checkpoint, threads=1).elements)
        self.assertNotEqual(s.elements, len(x))
        gc.collect()
        self.assertTrue(np.array_equal(x, kept))  # the old engine is still alive behind it

    def test_stepper_follows_thermodem_run_bit_for_bit(self):
        """The Python stepper on the scenario gives history.csv's outputs; run() writes the driver's files."""
        summary = thermodem.run(self.scenario, os.path.join(self.dir, "py"), threads=1)
        self.assertEqual(summary["name"], "python")
        with open(os.path.join(self.dir, "py", "history.csv")) as f:
            history = list(csv.DictReader(f))
        s = thermodem.Stepper(self.scenario, threads=1)
        outputs = advance_through(s, schedule_steps())
        self.assertEqual(len(outputs), len(history))
        for o, row in zip(outputs, history):
            self.assertEqual(o["iterations"], int(row["iteration"]))
            self.assertEqual(o["T_sample"], float(row["T [K]"]))
            for axis in "xyz":
                self.assertEqual(o["sigma_%s%s" % (axis, axis)], float(row["sigma_%s%s [Pa]" % (axis, axis)]))
                self.assertEqual(o["eps_%s%s" % (axis, axis)], float(row["eps_%s%s [1]" % (axis, axis)]))
            self.assertEqual(o["broken_bonds"], int(row["broken_bonds [1]"]))
            self.assertEqual(o["crack_area_density"], float(row["crack_area_density [1/m]"]))
        self.assertEqual(s.broken_bonds, summary["broken_bonds"])
        self.assertEqual(s.outputs()["crack_area_density"], summary["crack_area_density_per_m"])
        self.assertEqual(s.outputs()["dissipated_crack_area_density"], summary["dissipated_crack_area_density_per_m"])
        r = self.cli("run", "s.yaml", "--out", "cli", "--threads", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("timeseries.csv", "breaks.csv", "history.csv"):
            with open(os.path.join(self.dir, "py", name), "rb") as p, open(os.path.join(self.dir, "cli", name), "rb") as c:
                self.assertEqual(p.read(), c.read(), name)

    def test_bad_input_raises_with_the_engines_message(self):
        bad = os.path.join(self.dir, "bad.yaml")
        with open(bad, "w") as f:
            f.write(SCENARIO.replace("elements: 600", "elements: -600"))
        r = self.cli("run", bad, "--out", "bad")
        self.assertEqual(r.returncode, 2)
        message = r.stderr.strip().removeprefix("thermodem: error: ")
        self.assertIn("bad.yaml", message)
        with self.assertRaises(thermodem.ScenarioError) as e:
            thermodem.Stepper(bad)
        self.assertEqual(str(e.exception), message)
        self.assertIsInstance(e.exception, thermodem.InputError)
        self.assertIsInstance(e.exception, ValueError)
        with self.assertRaises(thermodem.ScenarioError) as e:
            thermodem.run(bad, os.path.join(self.dir, "bad"))
        self.assertEqual(str(e.exception), message)
        # A checkpoint that is not one: the message `thermodem inspect` gives.
        broken_file = os.path.join(self.dir, "cut.h5")
        checkpoint = os.path.join(self.dir, "good.h5")
        thermodem.Stepper(self.scenario, threads=1).save(checkpoint)
        with open(checkpoint, "rb") as f, open(broken_file, "wb") as g:
            g.write(f.read()[:4096])
        r = self.cli("inspect", broken_file)
        self.assertEqual(r.returncode, 2)
        with self.assertRaises(thermodem.CheckpointError) as e:
            thermodem.Stepper(broken_file)
        self.assertEqual(str(e.exception), r.stderr.strip().removeprefix("thermodem: error: "))
        # The stepper's own checks.
        s = thermodem.Stepper(self.scenario, threads=1)
        with self.assertRaisesRegex(ValueError, "temperature must be a finite value > 0 K"):
            s.set_temperature(-1.0)
        with self.assertRaisesRegex(ValueError, "imposed strain must be finite and below 0.1"):
            thermodem.Stepper(self.scenario, threads=1, boundary="imposed_strain").set_imposed_strain(0.2, 0.0, 0.0)
        with self.assertRaisesRegex(ValueError, "master step must be finite and >= 0"):
            s.advance(math.nan)
        with self.assertRaisesRegex(ValueError, "boundary must be 'free' or 'imposed_strain'"):
            thermodem.Stepper(self.scenario, boundary="clamped")
        with self.assertRaisesRegex(ValueError, "only threads= can be given"):
            thermodem.Stepper(checkpoint, overrides=["seed=3"])

    def test_bounds_are_the_clis(self):
        r = self.cli("bounds", "--fraction", "0.3", "--json")
        self.assertEqual(thermodem.bounds(0.3), json.loads(r.stdout))
        r = self.cli("bounds", "--json", "--matrix-E", "70e9", "--delta-T", "300")
        self.assertEqual(thermodem.bounds(matrix_E=70e9, delta_T=300), json.loads(r.stdout))
        r = self.cli("bounds", "--matrix-nu", "0.7")
        self.assertEqual(r.returncode, 2)
        with self.assertRaisesRegex(ValueError, r"matrix_nu must lie in \(-1, 0.5\), got 0.7"):
            thermodem.bounds(0.3, matrix_nu=0.7)
        # Hashin-Shtrikman at the ends: the phases' own moduli (eq. 4-9).
        self.assertAlmostEqual(thermodem.bounds(0.0)["E_lower_Pa"], 72e9, delta=72e9 * 1e-12)
        self.assertAlmostEqual(thermodem.bounds(1.0)["E_upper_Pa"], 340e9, delta=340e9 * 1e-12)

    def test_export_is_the_clis(self):
        checkpoint = os.path.join(self.dir, "c.h5")
        s = thermodem.Stepper(self.scenario, threads=1)
        advance_through(s, list(schedule_steps())[:2])
        s.save(checkpoint)
        s.export_vtu(os.path.join(self.dir, "py.vtu"))
        r = self.cli("export", "c.h5", "--out", "cli.vtu")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.dir, "py.vtu"), "rb") as p, open(os.path.join(self.dir, "cli.vtu"), "rb") as c:
            self.assertEqual(p.read(), c.read())

    def test_advance_releases_the_gil(self):
        s = thermodem.Stepper(self.scenario, threads=1, relaxation="every_step")
        self.assertEqual(s.settings["relaxation"], "every_step")
        s.set_temperature(313.15)
        span = {}

        def work():
            span["start"] = time.perf_counter()
            s.advance(600.0)
            span["end"] = time.perf_counter()

        worker = threading.Thread(target=work)
        ticks = []
        worker.start()
        while worker.is_alive():
            ticks.append(time.perf_counter())
            time.sleep(0)
        worker.join()
        inside = [t for t in ticks if span["start"] <= t <= span["end"]]
        gaps = np.diff([span["start"], *inside, span["end"]])
        # With the GIL held through the advance this thread would stand still for all of it; it
        # may still be descheduled by a busy machine, but not for half of it.
        self.assertGreater(span["end"] - span["start"], 0.05)
        self.assertLess(gaps.max(), 0.5 * (span["end"] - span["start"]))
        self.assertGreater(s.iteration, 800)  # 80 K at 0.1 K per iteration, then the relaxation (at least 30)
        self.assertEqual(s.outputs()["iterations"], s.iteration)

    def test_threads_take_the_clis_range(self):
        """threads= as --threads: 0 (all the CPUs) to 4096, anything else InputError naming the range."""
        for bad in (-1, 100000):
            r = self.cli("run", "s.yaml", "--out", "cli", "--threads", str(bad))
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("4096", r.stderr)
            for call in (lambda: thermodem.Stepper(self.scenario, threads=bad),
                         lambda: thermodem.run(self.scenario, os.path.join(self.dir, "py"), threads=bad)):
                with self.assertRaisesRegex(thermodem.InputError, r"threads must be None, 0 \(all the CPUs\) or a "
                                            r"count up to 4096, got %d" % bad):
                    call()
        self.assertFalse(os.path.exists(os.path.join(self.dir, "py")))
        self.assertEqual(thermodem.Stepper(self.scenario, threads=2).threads, 2)

    def test_run_into_another_runs_folder_names_the_keywords(self):
        """run(out=another run's folder): InputError naming out and force=True, not the CLI's flags."""
        out = os.path.join(self.dir, "py")
        os.makedirs(out)
        with open(os.path.join(out, "summary.json"), "w") as f:
            f.write("{}")
        with self.assertRaises(thermodem.InputError) as e:
            thermodem.run(self.scenario, out, threads=1)
        message = str(e.exception)
        self.assertIn("out " + out + " holds another run's files", message)
        self.assertIn("force=True", message)
        self.assertNotIn("--", message)
        r = self.cli("run", "s.yaml", "--out", "py")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--force", r.stderr)

    def test_imposed_strain_needs_the_imposed_boundary(self):
        """On free faces set_imposed_strain would be ignored: it is refused; with them it moves the faces."""
        free = thermodem.Stepper(self.scenario, threads=1)
        with self.assertRaisesRegex(thermodem.InputError, "boundary is 'free'.*boundary='imposed_strain'"):
            free.set_imposed_strain(1e-4, 0.0, 0.0)
        held = thermodem.Stepper(self.scenario, threads=1, boundary="imposed_strain", relaxation="every_step")
        held.set_temperature(held.temperature)
        held.set_imposed_strain(1e-4, 0.0, 0.0)
        held.advance(10.0)
        o = held.outputs()
        # The faces are placed at L_ref (1 + eps): the box strain is the input to round-off.
        self.assertAlmostEqual(o["eps_xx"], 1e-4, delta=1e-12)
        self.assertGreater(o["sigma_xx"], 0.0)  # pulled in x: tension

    def test_close_and_with(self):
        """close() lets go of the engine; views stay valid; a closed stepper raises ValueError."""
        with thermodem.Stepper(self.scenario, threads=1) as s:
            x = s.positions[0]
            n = s.elements
            self.assertFalse(s.closed)
        self.assertTrue(s.closed)
        self.assertEqual(len(x), n)
        self.assertTrue(np.all(np.isfinite(x)))
        for call in (lambda: s.advance(1.0), lambda: s.outputs(), lambda: s.temperature, lambda: s.settings,
                     lambda: s.save(os.path.join(self.dir, "c.h5"))):
            with self.assertRaisesRegex(ValueError, "the Stepper is closed"):
                call()
        s.close()  # again: nothing

    def test_settings_have_one_name_each(self):
        """The keywords are settings' keys; every numeric one round-trips; the FMU's names warn."""
        given = {"max_dT_per_iteration_K": 0.2, "relax_sigma_tolerance_Pa": 500.0, "relax_eps_tolerance": 2e-9,
                 "relax_max_iterations": 77}
        s = thermodem.Stepper(self.scenario, threads=1, relaxation="none", **given)
        got = s.settings
        self.assertEqual(set(got), set(given) | {"relaxation", "boundary"})
        self.assertEqual({k: got[k] for k in given}, given)
        self.assertIsInstance(got["relax_max_iterations"], int)
        # The scenario's stage gives 0.1 K; a stepper opened with its own settings gives them back.
        self.assertEqual(thermodem.Stepper(self.scenario, threads=1).settings["max_dT_per_iteration_K"], 0.1)
        again = thermodem.Stepper(self.scenario, threads=1,
                                  **{k: v for k, v in got.items() if k not in ("boundary",)})
        self.assertEqual(again.settings, got)
        with self.assertWarnsRegex(DeprecationWarning, "now max_dT_per_iteration_K"):
            old = thermodem.Stepper(self.scenario, threads=1, max_dT_per_iteration=0.3)
        self.assertEqual(old.settings["max_dT_per_iteration_K"], 0.3)
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'max_dT'"):
            thermodem.Stepper(self.scenario, max_dT=0.3)
        with self.assertRaisesRegex(thermodem.InputError, "max_dT_per_iteration_K must be > 0 K, got -1"):
            thermodem.Stepper(self.scenario, max_dT_per_iteration_K=-1.0)
        with self.assertRaisesRegex(thermodem.InputError, "relax_max_iterations must be a whole number"):
            thermodem.Stepper(self.scenario, relax_max_iterations=2.5)
        with self.assertRaisesRegex(thermodem.InputError, "relax_eps_tolerance must be a number, got 'small'"):
            thermodem.Stepper(self.scenario, relax_eps_tolerance="small")
        # numpy's numbers are numbers.
        s = thermodem.Stepper(self.scenario, threads=1, relax_max_iterations=np.int64(77),
                              max_dT_per_iteration_K=np.float64(0.2))
        self.assertEqual((s.settings["relax_max_iterations"], s.settings["max_dT_per_iteration_K"]), (77, 0.2))

    def test_physics_guards_warn_from_the_stepper_and_run(self):
        """Undamped, a stepped cooling that cracks warns once (PhysicsWarning), naming the key; damped it is silent."""
        # The vibration guard alone: at 0.05 K per iteration the cracks' K / U may also average above
        # guards.cracking_kinetic_ratio, whose warning the C++ and FMU tests check.
        quiet = "guards: {cracking_kinetic_ratio: inf}\n"
        damped = os.path.join(self.dir, "damped.yaml")
        with open(damped, "w") as f:
            f.write(SCENARIO + quiet)
        undamped = os.path.join(self.dir, "undamped.yaml")
        with open(undamped, "w") as f:
            f.write(SCENARIO.replace("local_damping: 0.3", "local_damping: 0") + quiet)
        # 393 -> 193 K at the paper's 0.05 K per iteration in 100 s steps of 10 K: the ramp
        # outlasts the step guard's ring-down (Stepper.vibration()["ring_down_iterations"], 797).
        steps = [(100.0 * k, 100.0 * (k + 1)) for k in range(20)]
        for path, expected in ((damped, 0), (undamped, 1)):
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                s = thermodem.Stepper(path, threads=1, max_dT_per_iteration_K=0.05)
                self.assertLess(s.vibration()["ring_down_iterations"], 2000)
                for t, n in steps:
                    s.set_temperature(393.15 - 0.1 * n)
                    s.advance(n - t)
                self.assertGreater(s.broken_bonds, 0)
            found = [w for w in caught if issubclass(w.category, thermodem.PhysicsWarning)]
            self.assertEqual(len(found), expected, [str(w.message) for w in found])
            if expected:
                self.assertIn("raise integrator.local_damping (0 here", str(found[0].message))
                self.assertIn("max_dT_per_iteration_K", str(found[0].message))
        self.assertTrue(issubclass(thermodem.PhysicsWarning, RuntimeWarning))
        # run(): the warnings of summary.json, one PhysicsWarning each.
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            summary = thermodem.run(undamped, os.path.join(self.dir, "run"), threads=1)
        found = [str(w.message) for w in caught if issubclass(w.category, thermodem.PhysicsWarning)]
        self.assertEqual(len(found), len(summary["warnings"]))
        self.assertGreater(len(found), 0)
        self.assertTrue(all("integrator.local_damping" in m for m in found), found)
        self.assertTrue(found[0].startswith("stage 0 (schedule): "), found[0])

    def test_a_material_calibrated_under_another_failure_rule_warns(self):
        """glass.yaml (calibrated under the paper's rule) under failure.rule softening: one PhysicsWarning
        from the Stepper and from run(), naming the file, the key and the matching file; the matching file
        is silent."""
        materials = os.path.join(SOURCE, "scenarios", "materials")
        glass = os.path.join(materials, "glass.yaml")
        softening = os.path.join(materials, "glass_softening.yaml")

        def scenario(name, material):
            path = os.path.join(self.dir, name + ".yaml")
            with open(path, "w") as f:
                f.write("name: rule\nsample:\n  build: {elements: 300, box_side_m: 6.0e-4}\nmaterials:\n"
                        "  matrix: {file: %s}\nfailure: {rule: softening}\nstages:\n"
                        "  - relax: {iterations: 20}\n" % material)
            return path

        def physics_warnings(make):
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                make()
            return [str(w.message) for w in caught if issubclass(w.category, thermodem.PhysicsWarning)]

        mismatched = scenario("mismatched", glass)
        found = physics_warnings(lambda: thermodem.Stepper(mismatched, threads=1))
        self.assertEqual(len(found), 1, found)
        for part in ("materials.matrix: " + glass, "calibration.failure_rule", "under failure rule 'paper'",
                     "failure.rule is 'softening'", "(" + softening + ")", "thermodem calibrate"):
            self.assertIn(part, found[0])
        ran = physics_warnings(lambda: thermodem.run(mismatched, os.path.join(self.dir, "mismatched"), threads=1))
        self.assertEqual(ran, ["stage 0 (relax): " + found[0]])
        matching = scenario("matching", softening)
        self.assertEqual(physics_warnings(lambda: thermodem.Stepper(matching, threads=1)), [])


if __name__ == "__main__":
    unittest.main()
