"""Builders for the sweep tests (importable by the Dask workers: the tests
directory is on their PYTHONPATH)."""
import os
import time

from helpers import ds


def build(params):
    """A six-cylinder engine on prescribed manifolds at the case's boost
    ``boost_bar`` [bar] and fuel ``fuel_mg`` [mg per cylinder per cycle]."""
    ctx = ds.Context()
    p_im = float(params.get("boost_bar", 1.5)) * 1e5
    im = ds.Manifold(ctx, ds.ManifoldKind.PRESCRIBED, p_im, 320.0, 0.0)
    em = ds.Manifold(ctx, ds.ManifoldKind.PRESCRIBED, 0.95 * p_im, 750.0, 0.03)
    eng = ds.Engine(ctx)
    for _ in range(6):
        c = ds.Cylinder(ctx)
        c.connect(ds.Port.INTAKE, im)
        c.connect(ds.Port.EXHAUST, em)
        eng.add_cylinder(c)
        c.close()
    eng.set_firing_order([1, 5, 3, 6, 2, 4])
    dt = ds.Drivetrain(ctx, 4.0)
    eng.set_drivetrain(dt)
    eng.set_fuel(float(params.get("fuel_mg", 100.0)) * 1e-6)  # a negative one fails here
    if params.get("python_error"):
        raise RuntimeError("the builder failed on purpose")
    victim_dir = params.get("kill_dir")
    if victim_dir:
        # The first attempt writes its worker's pid and waits to be killed by
        # the test; the re-run (on another or a restarted worker) goes on.
        pid_file = os.path.join(victim_dir, "pid")
        if not os.path.exists(pid_file):
            with open(pid_file + ".tmp", "w") as f:
                f.write(str(os.getpid()))
            os.rename(pid_file + ".tmp", pid_file)
            deadline = time.monotonic() + 60.0
            while time.monotonic() < deadline:
                time.sleep(0.05)
    return eng


def boost_bar(eng, params):
    """Extra results: the intake manifold pressure [bar]."""
    im = eng.cylinder(1)._refs[("port", int(ds.Port.INTAKE))]
    return {"intake_p_bar": im.pressure * 1e-5}
