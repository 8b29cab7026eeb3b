"""The sweep examples: the full-load torque curve (in this process and on
two local Dask workers, same CSV numbers) and the fueling-step Monte
Carlo, with short runs."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

from helpers import HERE

EXAMPLES = os.path.join(os.path.dirname(HERE), "examples")

try:
    import distributed  # noqa: F401
    import pandas  # noqa: F401
    have_sweep = True
except ImportError:
    have_sweep = False
try:
    import matplotlib  # noqa: F401
    have_mpl = True
except ImportError:
    have_mpl = False


def run(script, *args):
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args],
                       capture_output=True, text=True, timeout=500)
    return r


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@unittest.skipIf(not have_sweep, "needs python3-pandas and python3-distributed")
class TestSweepExamples(unittest.TestCase):
    def test_torque_curve(self):
        with tempfile.TemporaryDirectory() as tmp:
            out0, out2 = os.path.join(tmp, "serial.csv"), os.path.join(tmp, "dask.csv")
            r = run("torque_curve.py", "--workers", "0", "--points", "3", "--cycles", "25",
                    "--out", out0)
            self.assertEqual(r.returncode, 0, r.stderr)
            r2 = run("torque_curve.py", "--workers", "2", "--points", "3", "--cycles", "25",
                     "--no-plot", "--out", out2)
            self.assertEqual(r2.returncode, 0, r2.stderr)
            a, b = rows(out0), rows(out2)
            if have_mpl:
                self.assertTrue(os.path.getsize(os.path.join(tmp, "serial.png")) > 10000)
        self.assertEqual([float(x["speed_rpm"]) for x in a], [1000.0, 1550.0, 2100.0])
        for col in ("speed_rpm", "brake_torque_Nm", "bsfc_g_kWh", "status", "intake_p_bar"):
            self.assertIn(col, a[0])
        self.assertEqual([x["status"] for x in a], ["OK"] * 3)
        self.assertEqual(a, b)  # the same numbers, to the last printed digit
        t = {float(x["speed_rpm"]): float(x["brake_torque_Nm"]) for x in a}
        bsfc = [float(x["bsfc_g_kWh"]) for x in a]
        # full load with the turbocharger: about 1600 N m at rated (paper: 350 kW), more
        # at mid speed where the full-load curve has more fuel
        self.assertTrue(1450 < t[2100.0] < 1750, t)
        self.assertGreater(t[1550.0], t[2100.0])
        self.assertTrue(all(170 < x < 260 for x in bsfc), bsfc)
        self.assertGreater(float(a[2]["intake_p_bar"]), float(a[0]["intake_p_bar"]))

    def test_fueling_step_monte_carlo(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "mc.csv")
            r = run("fueling_step_monte_carlo.py", "--cases", "2", "--workers", "0",
                    "--no-plot", "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("time to rated speed", r.stdout)
            got = rows(out)
        self.assertEqual(len(got), 2)
        for x in got:
            self.assertEqual(x["status"], "OK")
            self.assertTrue(18.9 <= float(x["load_inertia_kgm2"]) <= 23.1)
            self.assertTrue(0.9 <= float(x["friction_scale"]) <= 1.1)
            # the paper's step reaches rated in about 2.4 s with 21 kg m^2
            self.assertTrue(1.8 < float(x["time_to_rated_s"]) < 3.2, x)
        # more inertia per unit of net torque: the slower case has the larger inertia
        # or the larger friction
        slow, fast = sorted(got, key=lambda x: float(x["time_to_rated_s"]))[::-1]
        self.assertTrue(float(slow["load_inertia_kgm2"]) > float(fast["load_inertia_kgm2"])
                        or float(slow["friction_scale"]) > float(fast["friction_scale"]))


if __name__ == "__main__":
    unittest.main()
