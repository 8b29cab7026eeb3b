#!/usr/bin/env python3
"""A Monte Carlo of the paper's fueling step (strategy A: idle at 600 rpm
for one second, then the full 182 mg step; examples/fueling_step.py) over
+-10 % load inertia (21 kg m^2 nominal) and +-10 % friction
(CylinderOptions.friction_scale), as a sweep: the spread of the time from
the step to rated speed (2100 rpm).

    fueling_step_monte_carlo.py [--cases N] [--seed S] [--workers N]
                                [--scheduler ADDRESS] [--plot FILE.png] --out FILE.csv

Each case finds its own idle fuel ("just enough to overcome friction", the
bisection of the example), then runs the step until rated speed or 8 s.
The CSV has one row per case: load_inertia_kgm2, friction_scale,
idle_fuel_mg, time_to_rated_s, status, error; the summary (min, mean,
max, standard deviation) is printed.  Needs pandas (and Dask distributed
unless --workers 0); the histogram needs matplotlib.
"""
import argparse
import math
import os
import sys

import transient as tr
from transient import ddc, ds
from dieselsim import sweep

NOMINAL_INERTIA = 21.0  # kg m^2 (the paper's)
RATED_RPM = ddc.RATED_RPM
T_END = 8.0  # s


def build(params):
    """The prescribed-air-path engine of the fueling-step example with the
    case's friction; the governor steps from the case's idle fuel."""
    c = tr.Cli(None, T_END, params["load_inertia_kgm2"])
    c.friction_scale = params["friction_scale"]
    fuel_min = tr.idle_fuel(c, 0.0)
    fuel_max = ddc.FULL_LOAD_FUEL_MG * 1e-6
    d = tr.open_engine(c)
    gov = ds.Governor(d.ctx)
    gov.set_step(tr.T_START, fuel_min, fuel_max)
    gov.set_droop(ddc.RATED_RPM, tr.CUTOFF_RPM)
    d.eng.set_governor(gov)
    d.eng.ddc = (d, fuel_min, fuel_max)
    return d.eng


def inputs(eng, t, params):
    """Before every 1 ms step: the dynamometer holds 600 rpm until the
    step, then the case's load inertia [kg m^2]; the manifolds follow the
    fuel (the example's boost input)."""
    d, fuel_min, fuel_max = eng.ddc
    if t >= tr.T_START - 1e-12 and t < tr.T_START + 0.5 * tr.STEP:
        d.dt.set_load_inertia(params["load_inertia_kgm2"])
    tr.update_manifolds(d, fuel_min, fuel_max)


def at_rated(eng, t):
    """The end of a case: rated speed reached."""
    return eng.speed_rpm >= RATED_RPM


def time_to_rated(eng, params):
    """Time from the fuel step to rated speed [s] (NaN if not reached)."""
    d, fuel_min, _ = eng.ddc
    reached = eng.speed_rpm >= RATED_RPM
    return {"time_to_rated_s": eng.time - tr.T_START if reached else math.nan,
            "idle_fuel_mg": fuel_min * 1e6}


def base_case():
    """The sweep's base case: the transient from 600 rpm until rated speed."""
    return sweep.BaseCase(build=build,
                          run=sweep.Transient(t_end_s=T_END, step_s=tr.STEP, start_rpm=600.0,
                                              inputs=inputs, stop=at_rated),
                          cycle=["brake_torque"], extra=time_to_rated)


def cases(n, seed):
    """``n`` cases, uniform within +-10 % of the nominal load inertia and friction."""
    return sweep.monte_carlo(n, seed, load_inertia_kgm2=(0.9 * NOMINAL_INERTIA,
                                                         1.1 * NOMINAL_INERTIA),
                             friction_scale=(0.9, 1.1))


def main(argv=None):
    p = argparse.ArgumentParser(description="Monte Carlo of the fueling step")
    p.add_argument("--cases", type=int, default=16)
    p.add_argument("--seed", type=int, default=1997)
    p.add_argument("--workers", type=int, default=None,
                   help="worker processes (0: in this process, no Dask)")
    p.add_argument("--scheduler", default=None, help="address of a Dask scheduler")
    p.add_argument("--plot", default=None, help="histogram (default: OUT with .png)")
    p.add_argument("--no-plot", action="store_true")
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    if a.scheduler is not None:
        import cloudpickle
        for m in (ddc, tr, sys.modules[__name__]):
            cloudpickle.register_pickle_by_value(m)
    else:
        here = os.path.dirname(os.path.abspath(__file__))
        os.environ["PYTHONPATH"] = os.pathsep.join(
            [here, os.path.dirname(here)]
            + [x for x in os.environ.get("PYTHONPATH", "").split(os.pathsep) if x])
    df = sweep.run_sweep(base_case(), cases(a.cases, a.seed), workers=a.workers,
                         scheduler=a.scheduler, out=a.out)
    ok = df[df.status == "OK"]["time_to_rated_s"].dropna()
    print("fueling_step_monte_carlo: %d cases, %d reached %.0f rpm" % (len(df), len(ok), RATED_RPM))
    if len(ok):
        print("  time to rated speed: min %.3f s, mean %.3f s, max %.3f s, std %.3f s"
              % (ok.min(), ok.mean(), ok.max(), ok.std() if len(ok) > 1 else 0.0))
    print("fueling_step_monte_carlo: wrote %s" % a.out)
    if not a.no_plot and len(ok):
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            return 0
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
        ax[0].hist(ok, bins=max(5, len(ok) // 3))
        ax[0].set_xlabel("time from the fuel step to %.0f rpm [s]" % RATED_RPM)
        ax[0].set_ylabel("cases")
        good = df[df.status == "OK"]
        sc = ax[1].scatter(good.load_inertia_kgm2, good.friction_scale, c=good.time_to_rated_s)
        ax[1].set_xlabel("load inertia [kg m^2]")
        ax[1].set_ylabel("friction scale [-]")
        fig.colorbar(sc, ax=ax[1], label="time to rated [s]")
        fig.tight_layout()
        png = a.plot or os.path.splitext(a.out)[0] + ".png"
        fig.savefig(png, dpi=110)
        print("fueling_step_monte_carlo: wrote %s" % png)
    return 0 if len(ok) == len(df) else 1


if __name__ == "__main__":
    sys.exit(main())
