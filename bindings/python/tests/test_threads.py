"""Two simulations in two threads (each with its own context) give the
same results as one after the other; a callback exception stays in its
thread."""
import threading
import time
import unittest

from helpers import build_engine, ds


def simulate(load_rate, fuel, python_callbacks=True, t_end=0.25):
    rig = build_engine(fuel=fuel)
    if python_callbacks:
        rig.dt.set_load_callback(lambda omega, t: load_rate * t)
    else:
        rig.dt.set_load_schedule([0.0, t_end], [0.0, load_rate * t_end])
    s = rig.eng.record_samples(1.0, (ds.EngineValue.TIME, ds.EngineValue.SPEED,
                                     ds.EngineValue.BRAKE_TORQUE))
    rig.eng.start(900.0)
    for _ in range(int(round(t_end / 1e-3))):
        rig.eng.advance_time(1e-3)
    return s.data.tobytes()


def in_threads(jobs):
    results = [None] * len(jobs)
    errors = []

    def work(i, job):
        try:
            results[i] = job()
        except BaseException as e:
            errors.append(e)
    threads = [threading.Thread(target=work, args=(i, j)) for i, j in enumerate(jobs)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results, errors


class TestThreads(unittest.TestCase):
    def test_two_threads_equal_sequential(self):
        for callbacks in (True, False):
            a = lambda: simulate(200.0, 30e-6, callbacks)  # noqa: E731
            b = lambda: simulate(50.0, 40e-6, callbacks)   # noqa: E731
            t0 = time.monotonic()
            seq = [a(), b()]
            t1 = time.monotonic()
            par, errors = in_threads([a, b])
            t2 = time.monotonic()
            self.assertEqual(errors, [])
            self.assertNotEqual(seq[0], seq[1])
            self.assertEqual(par, seq)
            print("\n  python callbacks %s: sequential %.2f s, two threads %.2f s"
                  % (callbacks, t1 - t0, t2 - t1), end="")

    def test_exception_stays_in_its_thread(self):
        class Boom(Exception):
            pass

        def failing():
            rig = build_engine()

            def load(omega, t):
                if t > 0.02:
                    raise Boom()
                return 0.0
            rig.dt.set_load_callback(load)
            rig.eng.start(900.0)
            try:
                for _ in range(200):
                    rig.eng.advance_time(1e-3)
            except Boom:
                return "raised"
            return "not raised"

        good = lambda: simulate(100.0, 30e-6)  # noqa: E731
        expected = good()
        results, errors = in_threads([failing, good])
        self.assertEqual(errors, [])
        self.assertEqual(results, ["raised", expected])

    def test_interrupt_from_another_thread(self):
        rig = build_engine(fuel=30e-6)
        rig.eng.start(900.0)
        timer = threading.Timer(0.2, rig.eng.interrupt)
        timer.start()
        t0 = time.monotonic()
        with self.assertRaises(ds.InterruptError) as cm:
            rig.eng.advance_time(1e5)  # hours of work without the interrupt
        timer.join()
        self.assertEqual(cm.exception.status, ds.Status.ERR_INTERRUPTED)
        self.assertLess(time.monotonic() - t0, 30.0)
        t = rig.eng.value(ds.EngineValue.TIME)
        self.assertTrue(0.0 < t < 1e5)
        rig.eng.advance_time(1e-3)  # goes on from the last good step
        self.assertAlmostEqual(rig.eng.value(ds.EngineValue.TIME), t + 1e-3, delta=1e-9)

    def test_stop_releases_the_components(self):
        rig = build_engine(fuel=30e-6)
        rig.eng.start(900.0)
        cyl = rig.eng.cylinder(1)
        with self.assertRaises(ds.StateError):
            cyl.set_port_enabled(ds.Port.INTAKE, False)
        rig.eng.stop()
        cyl.set_port_enabled(ds.Port.INTAKE, True)
        rig.eng.start(900.0)


if __name__ == "__main__":
    unittest.main()
