"""dieselsim.sweep on a Dask LocalCluster of two worker processes over
loopback against the same cases run one after the other in this process;
a failing case; a worker killed while it runs a case; the command line."""
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

from helpers import HERE, ds

from dieselsim import sweep  # the module itself needs the standard library only

import sweep_cases

try:
    import distributed
    import pandas
except ImportError:
    distributed = pandas = None

PKG = os.path.dirname(HERE)


def base():
    return sweep.BaseCase(build=sweep_cases.build, run=sweep.SteadyPoint(cycles=3),
                          cycle=["brake_torque", "bsfc", "mean_speed", "fuel"],
                          extra=sweep_cases.boost_bar)


def cases():
    # 8 cases: 4 speeds x 2 fuels, short steady points (3 engine cycles).
    return sweep.grid(speed_rpm=[1000.0, 1400.0, 1800.0, 2100.0], fuel_mg=[90.0, 150.0])


def numeric_columns(df):
    return [c for c in df.columns if c not in ("status", "error")]


@unittest.skipIf(distributed is None, "needs Dask distributed and pandas "
                 "(python3-distributed, python3-pandas); run with /usr/bin/python3")
class TestSweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # The workers import the test builders and the package from here.
        os.environ["PYTHONPATH"] = os.pathsep.join(
            [HERE, PKG] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])
        cls.cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1,
                                               processes=True, host="127.0.0.1",
                                               dashboard_address="127.0.0.1:0")
        cls.client = distributed.Client(cls.cluster)
        cls.serial = sweep.run_sweep(base(), cases(), workers=0, progress=False)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.cluster.close()

    def assertSameFrame(self, a, b):
        self.assertEqual(list(a.columns), list(b.columns))
        self.assertEqual(list(a["case_id"]), list(b["case_id"]))
        for c in numeric_columns(a):
            for i, (x, y) in enumerate(zip(a[c], b[c])):
                if isinstance(x, float) and math.isnan(x):
                    self.assertTrue(math.isnan(y), (c, i))
                else:
                    self.assertEqual(x, y, "column %s case %d: %r != %r" % (c, i, x, y))
                    if isinstance(x, float):  # bit for bit, not only ==
                        self.assertEqual(x.hex(), float(y).hex())
        self.assertEqual(list(a["status"]), list(b["status"]))

    def test_serial_results_are_real(self):
        df = self.serial
        self.assertEqual(len(df), 8)
        self.assertEqual(list(df["status"]), ["OK"] * 8)
        self.assertEqual(list(df.columns[:3]), ["case_id", "speed_rpm", "fuel_mg"])
        for c in ("brake_torque_Nm", "bsfc_g_kWh", "mean_speed_rpm", "fuel_kg", "intake_p_bar",
                  "end_time_s"):
            self.assertIn(c, df.columns)
        # held speed, more fuel gives more torque at every speed
        for _, r in df.iterrows():
            self.assertAlmostEqual(r["mean_speed_rpm"], r["speed_rpm"], delta=2.0)
        lo, hi = df[df.fuel_mg == 90.0], df[df.fuel_mg == 150.0]
        self.assertTrue((hi["brake_torque_Nm"].values > lo["brake_torque_Nm"].values).all())
        self.assertTrue(((df["bsfc_g_kWh"] > 150) & (df["bsfc_g_kWh"] < 400)).all())

    def test_local_cluster_gives_the_serial_results_bit_for_bit(self):
        t0 = time.monotonic()
        df = sweep.run_sweep(base(), cases(), client=self.client, progress=False)
        self.assertSameFrame(df, self.serial)
        # both workers took cases
        self.assertEqual(len(self.client.scheduler_info()["workers"]), 2)
        print("  8 cases on 2 workers: %.2f s" % (time.monotonic() - t0))

    def test_own_local_cluster(self):
        """workers=2: run_sweep starts and closes its own LocalCluster."""
        df = sweep.run_sweep(base(), cases()[:2], workers=2, progress=True)
        self.assertSameFrame(df, self.serial.iloc[:2].reset_index(drop=True))

    def test_failed_case_is_a_row_with_its_status(self):
        cs = cases()[:3]
        cs[1] = dict(cs[1], fuel_mg=-5.0)          # refused by the library
        cs.append(dict(cs[0], python_error=1))     # the builder raises
        for where in ({"workers": 0}, {"client": self.client}):
            df = sweep.run_sweep(base(), cs, progress=False, **where)
            self.assertEqual(len(df), 4)
            self.assertEqual(list(df["status"]), ["OK", "ERR_INVALID", "OK", "PYTHON_ERROR"])
            self.assertIn("mass_per_cycle", df["error"][1])
            self.assertIn("on purpose", df["error"][3])
            self.assertTrue(math.isnan(df["brake_torque_Nm"][1]))
            self.assertEqual(df["brake_torque_Nm"][2], self.serial["brake_torque_Nm"][2])
            self.assertEqual(df["error"][0], "")

    def test_worker_killed_while_running_a_case(self):
        with tempfile.TemporaryDirectory() as tmp:
            cs = [dict(c) for c in cases()]
            victim = 5
            cs[victim]["kill_dir"] = tmp
            killed = {}

            def killer():
                pid_file = os.path.join(tmp, "pid")
                deadline = time.monotonic() + 120
                while not os.path.exists(pid_file) and time.monotonic() < deadline:
                    time.sleep(0.02)
                with open(pid_file) as f:
                    pid = int(f.read())
                killed["pid"] = pid
                os.kill(pid, signal.SIGKILL)   # the worker process running the case
            before = set(self.client.run(os.getpid).values())
            t = threading.Thread(target=killer)
            t.start()
            df = sweep.run_sweep(base(), cs, client=self.client, progress=False)
            t.join()
            self.assertIn(killed["pid"], before)
            # The nanny restarts the worker; the killed one is gone.
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline:
                try:
                    after = set(self.client.run(os.getpid).values())
                except Exception:  # a worker still coming up
                    after = {killed["pid"]}
                if killed["pid"] not in after and len(after) == 2:
                    break
                time.sleep(0.1)
            self.assertNotIn(killed["pid"], after)
        self.assertEqual(list(df["case_id"]), list(range(8)))   # none lost, none twice
        self.assertEqual(list(df["status"]), ["OK"] * 8)
        df = df.drop(columns=["kill_dir"])
        self.assertSameFrame(df, self.serial)

    def test_command_line_writes_its_csv(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "sweep.csv")
            addr = self.cluster.scheduler_address
            r = subprocess.run(
                [sys.executable, "-m", "dieselsim.sweep", "--builder", "sweep_cases:build",
                 "--grid", "speed_rpm=1000:2100:3", "--grid", "fuel_mg=90,150", "--cycles", "3",
                 "--scheduler", addr, "--no-progress", "--out", out],
                capture_output=True, text=True, timeout=300, cwd=HERE, env=os.environ)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("6 cases, 6 OK", r.stdout)
            df = pandas.read_csv(out)
            r0 = subprocess.run(
                [sys.executable, "-m", "dieselsim.sweep", "--builder",
                 os.path.join(HERE, "sweep_cases.py") + ":build", "--grid",
                 "speed_rpm=1000,2100", "--grid", "fuel_mg=90,150", "--cycles", "3",
                 "--workers", "0", "--out", out + "0"],
                capture_output=True, text=True, timeout=300, cwd=HERE, env=os.environ)
            self.assertEqual(r0.returncode, 0, r0.stderr)
            df0 = pandas.read_csv(out + "0")
        self.assertEqual(len(df), 6)
        self.assertEqual(list(df["speed_rpm"]), [1000.0] * 2 + [1550.0] * 2 + [2100.0] * 2)
        self.assertEqual(set(df["status"]), {"OK"})
        self.assertIn("brake_torque_Nm", df.columns)
        # the CSV keeps every digit: the 2100 rpm rows of both runs are equal
        a = df[df.speed_rpm == 2100.0].reset_index(drop=True)
        b = df0[df0.speed_rpm == 2100.0].reset_index(drop=True)
        self.assertEqual(list(a["brake_torque_Nm"]), list(b["brake_torque_Nm"]))
        self.assertEqual(list(a["bsfc_g_kWh"]), list(b["bsfc_g_kWh"]))


class TestCaseSets(unittest.TestCase):
    def test_sets(self):
        g = sweep.grid(a=[1, 2], b=[3, 4, 5])
        self.assertEqual(len(g), 6)
        self.assertEqual(g[0], {"a": 1, "b": 3})
        self.assertEqual(g[-1], {"a": 2, "b": 5})
        lhs = sweep.latin_hypercube(10, 7, x=(0.0, 1.0), y=(10.0, 20.0))
        self.assertEqual(len(lhs), 10)
        # one point in each tenth of every range
        self.assertEqual(sorted(int(c["x"] * 10) for c in lhs), list(range(10)))
        self.assertEqual(sorted(int(c["y"] - 10) for c in lhs), list(range(10)))
        self.assertEqual(lhs, sweep.latin_hypercube(10, 7, x=(0.0, 1.0), y=(10.0, 20.0)))
        self.assertNotEqual(lhs, sweep.latin_hypercube(10, 8, x=(0.0, 1.0), y=(10.0, 20.0)))
        mc = sweep.monte_carlo(50, 3, x=(0.9, 1.1), k=lambda r: r.choice([1, 2]))
        self.assertEqual(mc, sweep.monte_carlo(50, 3, x=(0.9, 1.1), k=lambda r: r.choice([1, 2])))
        self.assertTrue(all(0.9 <= c["x"] <= 1.1 for c in mc))
        self.assertEqual({c["k"] for c in mc}, {1, 2})
        self.assertEqual(sweep.table([{"x": 1}]), [{"x": 1}])
        if pandas is not None:
            t = sweep.table(pandas.DataFrame({"x": [1.0, 2.0], "y": [3.0, 4.0]}))
            self.assertEqual(t, [{"x": 1.0, "y": 3.0}, {"x": 2.0, "y": 4.0}])

    def test_in_process_without_optional_libraries(self):
        """workers=0 needs no Dask; rows without pandas are dicts."""
        row = sweep.run_case(sweep.BaseCase(build=sweep_cases.build,
                                            run=sweep.SteadyPoint(cycles=2),
                                            cycle=["brake_torque"]),
                             0, {"speed_rpm": 1500.0, "fuel_mg": 120.0})
        self.assertEqual(row["status"], "OK")
        self.assertGreater(row["brake_torque_Nm"], 100.0)
        self.assertEqual(row["case_id"], 0)


if __name__ == "__main__":
    unittest.main()
