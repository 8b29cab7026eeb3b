#!/usr/bin/env python3
"""Benchmark (not a test): a sweep of 32 steady points of the turbocharged
DDC Series 60 at full load (the torque-curve example's builder, 1000-2100
rpm, 30 engine cycles each) in one process (workers=0) against a Dask
LocalCluster of 2 worker processes; prints the wall times, their ratio, and
the cost per case.  docs/performance.md has the figures.

    /usr/bin/python3 bindings/python/bench/bench_sweep.py [--points 32] [--cycles 30] [--workers 2]
"""
import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(os.path.dirname(HERE), "examples")
sys.path.insert(0, EXAMPLES)
os.environ["PYTHONPATH"] = os.pathsep.join(
    [EXAMPLES, os.path.dirname(HERE)]
    + [x for x in os.environ.get("PYTHONPATH", "").split(os.pathsep) if x])

import torque_curve  # noqa: E402
from dieselsim import sweep  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--points", type=int, default=32)
    p.add_argument("--cycles", type=int, default=30)
    p.add_argument("--workers", type=int, default=2)
    a = p.parse_args()
    import distributed
    base = torque_curve.base_case(a.cycles)
    cases = sweep.grid(speed_rpm=sweep.linspace(1000.0, 2100.0, a.points))

    t0 = time.monotonic()
    serial = sweep.run_sweep(base, cases, workers=0, progress=False)
    t_serial = time.monotonic() - t0

    t0 = time.monotonic()
    cluster = distributed.LocalCluster(n_workers=a.workers, threads_per_worker=1,
                                       processes=True, host="127.0.0.1",
                                       dashboard_address="127.0.0.1:0")
    client = distributed.Client(cluster)
    client.run(lambda: __import__("dieselsim").version())  # the workers have loaded the library
    t_start = time.monotonic() - t0
    t0 = time.monotonic()
    df = sweep.run_sweep(base, cases, client=client, progress=False)
    t_dask = time.monotonic() - t0
    client.close()
    cluster.close()

    same = all((df[c] == serial[c]).all() for c in df.columns if c not in ("error",))
    ok = int((df.status == "OK").sum())
    print("bench_sweep: %d steady points x %d cycles, %d OK, results identical: %s"
          % (len(df), a.cycles, ok, same))
    print("  one process:          %.2f s  (%.3f s per case)" % (t_serial, t_serial / len(df)))
    print("  %d local workers:      %.2f s  (+ %.2f s to start the cluster)"
          % (a.workers, t_dask, t_start))
    print("  wall-time ratio (one process / %d workers): %.2f sweep only, %.2f with start-up"
          % (a.workers, t_serial / t_dask, t_serial / (t_dask + t_start)))
    print("  cost per case on the cluster: %.3f s wall x %d workers = %.3f worker-s"
          % (t_dask / len(df), a.workers, t_dask * a.workers / len(df)))


if __name__ == "__main__":
    main()
