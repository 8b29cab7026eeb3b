"""The paper's six-cylinder DDC Series 60 wired through the Python binding,
in the air-path configurations of examples/ddc60_engine.h (prescribed
manifolds, or the turbocharged air path with a wastegate); the constants
are those of examples/ddc_series60.h."""
import os
import sys

try:
    import dieselsim as ds
except ImportError:  # run from the source tree: use the package beside us
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    import dieselsim as ds

RATED_RPM = 2100.0
FULL_LOAD_FUEL_MG = 182.0
BOOST_PA = 2.6e5
INTAKE_T = 320.0
EXHAUST_PA = 2.55e5
EXHAUST_T = 850.0
EXHAUST_FAR = 0.035
ENGINE_INERTIA = 4.0
LOAD_INERTIA = 21.0
INTAKE_VOLUME = 0.0213
EXHAUST_VOLUME = 0.0200

PRESCRIBED, TURBO = "prescribed", "turbo"


class Ddc60:
    """The engine and what it is wired to; close() frees them in the order
    of the C example's ddc60_close()."""

    def __init__(self, air, load_inertia, cylinder_options=None):
        """``cylinder_options``: a ds.CylinderOptions for the six cylinders
        (default: the preset)."""
        self.ctx = ds.Context()
        self.eng = self.dt = self.ambient = self.intake = self.exhaust = None
        self.tc = self.wg = None
        ctx = self.ctx
        if air == PRESCRIBED:
            self.intake = ds.Manifold(ctx, ds.ManifoldKind.PRESCRIBED, BOOST_PA, INTAKE_T, 0.0)
            self.exhaust = ds.Manifold(ctx, ds.ManifoldKind.PRESCRIBED, EXHAUST_PA, EXHAUST_T,
                                       EXHAUST_FAR)
        else:
            self.ambient = ds.Manifold(ctx, ds.ManifoldKind.PRESCRIBED, 1.0e5, 298.15, 0.0)
            self.intake = ds.Manifold(ctx, ds.ManifoldKind.PLENUM, 1.0e5, 310.0, 0.0,
                                      volume=INTAKE_VOLUME)
            self.exhaust = ds.Manifold(ctx, ds.ManifoldKind.PLENUM, 1.05e5, 700.0, 0.02,
                                       volume=EXHAUST_VOLUME)
        self.eng = ds.Engine(ctx)
        options = ds.CylinderOptions() if cylinder_options is None else cylinder_options
        for _ in range(6):
            c = ds.Cylinder(ctx, options)
            c.connect(ds.Port.INTAKE, self.intake)
            c.connect(ds.Port.EXHAUST, self.exhaust)
            self.eng.add_cylinder(c, 0.0)
            c.close()  # the engine keeps it
        self.eng.set_firing_order([1, 5, 3, 6, 2, 4])
        self.dt = ds.Drivetrain(ctx, ENGINE_INERTIA)
        self.dt.set_load_inertia(load_inertia)
        self.eng.set_drivetrain(self.dt)
        if air == PRESCRIBED:
            return
        self.tc = ds.Turbocharger(ctx, intercooler=1)
        self.tc.connect(ds.TurboPort.COMPRESSOR_IN, self.ambient)
        self.tc.connect(ds.TurboPort.COMPRESSOR_OUT, self.intake)
        self.tc.connect(ds.TurboPort.TURBINE_IN, self.exhaust)
        self.tc.connect(ds.TurboPort.TURBINE_OUT, self.ambient)
        self.eng.add_turbocharger(self.tc)
        # Wastegate around the turbine, opened by boost from 2.6 bar.
        self.wg = ds.Wastegate(ctx, 8.8e-4)
        self.wg.connect(ds.WastegatePort.INLET, self.exhaust)
        self.wg.connect(ds.WastegatePort.OUTLET, self.ambient)
        self.wg.set_actuator(self.intake, 2.6e5, 0.2e5)
        self.eng.add_wastegate(self.wg)

    def close(self):
        for h in (self.eng, self.dt, self.tc, self.wg, self.ambient, self.intake, self.exhaust,
                  self.ctx):
            if h is not None:
                h.close()
