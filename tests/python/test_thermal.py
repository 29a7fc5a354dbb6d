"""The Python module's Stepper in thermal mode (the scenario's stepper.thermal; docs/python.md):
T_inf and h, and each face's own, drive conduction; the field's outputs; states restored mid-quench
continue bit for bit; bad inputs are InputErrors. Run by ctest as test_thermodem.py is."""
import os
import unittest

import thermodem

from test_thermodem import SCENARIO, ModuleTest


def thermal_scenario(folder, faces):
    """test_thermodem's SCENARIO with the phases' conductivities and heat capacities, in thermal mode
    with `faces` (a YAML list's items) in convection; the file's path."""
    text = SCENARIO.replace("sigma_f_mu_Pa: 2.0e7}", "sigma_f_mu_Pa: 2.0e7, conductivity_W_per_m_K: 1.0, "
                            "specific_heat_J_per_kg_K: 840}")
    text = text.replace("sigma_f_mu_Pa: inf}", "sigma_f_mu_Pa: inf, conductivity_W_per_m_K: 30, "
                        "specific_heat_J_per_kg_K: 880}")
    text += "stepper:\n  thermal: {time_step_s: 0.01, iterations_per_step: 20, faces: [%s]}\n" % faces
    path = os.path.join(folder, "thermal.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


class ThermalTest(unittest.TestCase):
    setUp = ModuleTest.setUp
    tearDown = ModuleTest.tearDown

    def test_thermal_mode_quench_and_state(self):
        """A scenario's stepper.thermal: T_inf and h drive conduction, the field's outputs follow, a state
        restored mid-quench continues bit for bit; bad inputs are InputErrors."""
        path = thermal_scenario(self.dir, "x_minus")

        def quench(s, n):
            out = []
            for _ in range(n):
                s.set_surroundings(293.15, 1e4)
                s.advance(0.05)
                out.append(s.outputs())
            return out

        a = thermodem.Stepper(path, threads=1)
        start = a.outputs()
        self.assertEqual((start["T_min"], start["T_max"]), (393.15, 393.15))
        # The face mean is an area-weighted sum over the face elements: equal to round-off.
        self.assertAlmostEqual(start["T_face_mean"], 393.15, delta=393.15 * 1e-13)
        quench(a, 2)
        middle = a.state_bytes()
        rest = quench(a, 2)
        end = rest[-1]
        # Heat leaves through x_minus alone: the faces' mean below the mean, nothing below T_inf.
        self.assertLess(end["T_mean"], 393.15)
        self.assertGreaterEqual(end["T_min"], 293.15)
        self.assertLessEqual(end["T_max"], 393.15)
        self.assertLess(end["T_face_mean"], end["T_mean"])
        self.assertEqual(end["T_mean"], end["T_sample"])
        self.assertAlmostEqual(a.master_time, 0.2, places=12)
        b = thermodem.Stepper(path, threads=1)
        b.restore_bytes(middle)
        self.assertEqual(quench(b, 2), rest)
        self.assertEqual(b.state_bytes(), a.state_bytes())
        with self.assertRaisesRegex(thermodem.InputError, "T_inf must be a finite value > 0 K"):
            a.set_surroundings(-1.0, 10.0)
        with self.assertRaisesRegex(thermodem.InputError, "h must be a finite value >= 0"):
            a.set_surroundings(300.0, -1.0)

    def test_thermal_face_inputs(self):
        """set_face_surroundings: a face given the all-faces values, or None, is the same quench; its own h
        changes it and comes with the state; a face not in convection, a bad face or value is an InputError."""
        path = thermal_scenario(self.dir, "x_minus, x_plus")

        def quench(s, n, own=None):
            out = []
            for _ in range(n):
                s.set_surroundings(293.15, 1e4)
                if own:
                    own(s)
                s.advance(0.05)
                out.append(s.outputs())
            return out

        reference = quench(thermodem.Stepper(path, threads=1), 2)
        same = quench(thermodem.Stepper(path, threads=1), 2,
                      lambda s: (s.set_face_surroundings("x_minus", T_inf=293.15, h=1e4),
                                 s.set_face_surroundings("x_plus")))
        self.assertEqual(same, reference)
        # x_plus insulated by its own h = 0: less heat leaves.
        half = thermodem.Stepper(path, threads=1)
        half.set_face_surroundings("x_plus", h=0.0)
        insulated = quench(half, 2)
        self.assertGreater(insulated[-1]["T_mean"], reference[-1]["T_mean"])
        # Its own h comes with the state: restored, the quench goes on without setting it again.
        middle = half.state_bytes()
        rest = quench(half, 1)
        back = thermodem.Stepper(path, threads=1)
        back.restore_bytes(middle)
        self.assertEqual(quench(back, 1), rest)
        with self.assertRaisesRegex(thermodem.InputError, "h_y_plus: face y_plus is not in convection"):
            back.set_face_surroundings("y_plus", h=10.0)
        with self.assertRaisesRegex(thermodem.InputError, "no face 'top'"):
            back.set_face_surroundings("top", T_inf=300.0)
        with self.assertRaisesRegex(thermodem.InputError, "h_x_minus must be >= 0 W/\\(m2.K\\), or -1 to follow h"):
            back.set_face_surroundings("x_minus", h=-2.0)
        with self.assertRaisesRegex(thermodem.InputError, "T_inf_x_minus must be finite"):
            back.set_face_surroundings("x_minus", T_inf=float("nan"))


if __name__ == "__main__":
    unittest.main()
