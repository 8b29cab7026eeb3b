"""The handles: one class per opaque C object.

Every handle has close(), works as a context manager and is freed when it
is garbage-collected (weakref.finalize).  A handle keeps references to the
Python objects it is wired to (its context, connected manifolds, an
engine's cylinders, drivetrain, governor, ...) and to its callback thunks,
so the C side can never call a freed callback and objects may be dropped
in any order; the C objects are reference-counted themselves.
"""
import array
import ctypes
import operator
import os
import weakref
from ctypes import byref, c_double, c_int, c_void_p

from . import _lib
from ._lib import (FUEL_FN, LOAD_FN, LOG_FN, OBSERVER_FN, SAMPLE_FN, CylinderOptions,
                   RunOptionsStruct, TurbochargerOptions, lib)
from .enums import (CylinderValue, EngineValue, LogLevel,
                    ManifoldKind, ManifoldValue, SolverStat, TurboValue, WastegateValue)
from .errors import StateError, UnknownNameError, error_for_status

__all__ = [
    "Context", "Manifold", "Cylinder", "RunOptions", "Drivetrain", "Governor", "Turbocharger",
    "Wastegate", "Engine", "Samples",
]


def _real(x, what="value"):
    """A float from a real number; strings and None are refused."""
    if isinstance(x, (str, bytes, bytearray)) or x is None:
        raise TypeError("%s must be a real number, not %s" % (what, type(x).__name__))
    return float(x)


def _int(x, what="value"):
    try:
        return operator.index(x)
    except TypeError:
        raise TypeError("%s must be an integer, not %s" % (what, type(x).__name__)) from None


def _doubles(seq, what):
    if isinstance(seq, (str, bytes)):
        raise TypeError("%s must be a sequence of numbers" % what)
    values = [_real(v, what) for v in seq]
    return (c_double * max(len(values), 1))(*values), len(values)


def _text(b):
    return b.decode("utf-8", "replace") if b is not None else ""


def _store_exception(exc):
    """Called in a callback thunk: keep the first exception of the run."""
    if _lib.pending.exc is None:
        _lib.pending.exc = exc


def _raise_pending(message):
    exc = _lib.take_pending()
    if exc is not None:
        if hasattr(exc, "add_note") and message:
            exc.add_note("(raised in a dieselsim callback; the library said: %s)" % message)
        raise exc


class _Handle:
    """Base of the handles.  Not created directly."""
    _free = None        # name of ds_*_free
    _last_error = None  # name of ds_*_last_error

    def _adopt(self, ptr, ctx):
        self._ptr = ptr
        self._owned = True
        self._ctx = ctx        # the context's Python object (its log thunk)
        self._refs = {}        # slot -> Python object this one keeps alive
        self._sure = {}        # slot -> object the C side certainly references
        self._holders = []     # weakrefs to objects whose C side references this one
        self._thunks = {}      # callback name -> ctypes thunk
        self._finalizer = weakref.finalize(self, getattr(lib(), self._free), ptr)

    # -- lifetime -----------------------------------------------------------
    def close(self):
        """Drop this handle's reference to the C object (once; later calls do
        nothing).  Objects wired to it keep their own references: an engine
        keeps using a closed cylinder, and the cylinder stays readable
        through the engine while the engine is open."""
        if getattr(self, "_owned", False):
            self._owned = False
            self._finalizer()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    @property
    def closed(self):
        """True once the handle can no longer be used."""
        return not self._valid()

    def _valid(self):
        if getattr(self, "_owned", False):
            return True
        for ref in getattr(self, "_holders", ()):
            h = ref()
            if h is not None and any(v is self for v in h._sure.values()) and h._valid():
                return True
        return False

    def _h(self):
        if not self._valid():
            raise StateError("%s is closed" % type(self).__name__)
        return self._ptr

    def _hold(self, slot, obj, sure=True):
        self._refs[slot] = obj
        if sure:
            self._sure[slot] = obj
            if not any(r() is self for r in obj._holders):
                obj._holders.append(weakref.ref(self))
        else:
            self._sure.pop(slot, None)

    def _release(self, slot):
        self._refs.pop(slot, None)
        self._sure.pop(slot, None)

    # -- errors -------------------------------------------------------------
    def last_error(self):
        """The message of the last failed call on this handle ("" if none)."""
        return _text(getattr(lib(), self._last_error)(self._h()))

    def _check(self, status):
        msg = None
        if status != 0:
            msg = _text(getattr(lib(), self._last_error)(self._ptr))
        _raise_pending(msg)
        if status != 0:
            raise error_for_status(status, msg)

    def _get(self, fn, *args):
        out = c_double()
        self._check(fn(self._h(), *args, byref(out)))
        return out.value

    def __repr__(self):
        state = "closed" if self.closed else "0x%x" % self._ptr
        return "<dieselsim.%s %s>" % (type(self).__name__, state)


class Context(_Handle):
    """ds_context: created first; owns the error state and the log handler.
    One context and what it created belong to one thread at a time."""
    _free = "ds_context_free"
    _last_error = "ds_context_last_error"

    def __init__(self, log=None, max_level=LogLevel.WARNING):
        out = c_void_p()
        lib().check_plain(lib().ds_context_new(byref(out)))
        self._adopt(out.value, None)
        if log is not None:
            self.set_log_handler(log, max_level)

    def set_log_handler(self, fn, max_level=LogLevel.WARNING):
        """Install ``fn(level: LogLevel, message: str)``; None removes it."""
        if fn is None:
            thunk = LOG_FN()
        else:
            def call(level, message, _user):
                if _lib.pending.exc is not None:
                    return
                try:
                    lvl = LogLevel(level)
                except ValueError:
                    lvl = level
                try:
                    fn(lvl, _text(message))
                except BaseException as e:  # re-raised by the call that logged
                    _store_exception(e)
            thunk = LOG_FN(call)
        self._check(lib().ds_context_set_log_handler(self._h(), thunk,
                                                     _int(max_level, "max_level"), None))
        self._thunks["log"] = thunk

    def _new_ptr(self, fn_name, *args):
        """Call ds_*_new(&out, ctx, *args); the new pointer."""
        out = c_void_p()
        self._check(getattr(lib(), fn_name)(byref(out), self._h(), *args))
        return out.value


def _context(ctx):
    if not isinstance(ctx, Context):
        raise TypeError("ctx must be a dieselsim.Context, not %s" % type(ctx).__name__)
    return ctx


def _init_from_context(self, ctx, fn_name, *args):
    """Constructor body of the handles: ds_*_new through the context."""
    self._adopt(_context(ctx)._new_ptr(fn_name, *args), ctx)


def _handle_of(obj, cls, what):
    if not isinstance(obj, cls):
        raise TypeError("%s must be a dieselsim.%s, not %s"
                        % (what, cls.__name__, type(obj).__name__))
    return obj._h()


class Manifold(_Handle):
    """ds_manifold: a prescribed boundary state, or a filling-and-emptying
    plenum (give it a volume with set_volume())."""
    _free = "ds_manifold_free"
    _last_error = "ds_manifold_last_error"

    def __init__(self, ctx, kind=ManifoldKind.PRESCRIBED, pressure=1.0e5,
                 temperature=298.15, burned_far=0.0, volume=None):
        _init_from_context(self, ctx, "ds_manifold_new", _int(kind, "kind"),
                           _real(pressure, "pressure"), _real(temperature, "temperature"),
                           _real(burned_far, "burned_far"))
        if volume is not None:
            self.set_volume(volume)

    def set_state(self, pressure, temperature, burned_far=0.0):
        """Prescribed state, or a plenum's initial state [Pa, K, -]."""
        self._check(lib().ds_manifold_set_state(self._h(), _real(pressure), _real(temperature),
                                                _real(burned_far)))

    def set_volume(self, volume):
        """Volume of a plenum [m^3]."""
        self._check(lib().ds_manifold_set_volume(self._h(), _real(volume, "volume")))

    def set_wall(self, conductance, wall_temperature):
        """Wall heat loss of a plenum: conductance [W/K], wall temperature [K]."""
        self._check(lib().ds_manifold_set_wall(self._h(), _real(conductance),
                                               _real(wall_temperature)))

    def value(self, id):
        """An instantaneous value (a ManifoldValue)."""
        return self._get(lib().ds_manifold_value, _int(id, "id"))

    def get_state(self):
        """(pressure [Pa], temperature [K], burned_far [-])."""
        p, t, f = c_double(), c_double(), c_double()
        self._check(lib().ds_manifold_get_state(self._h(), byref(p), byref(t), byref(f)))
        return p.value, t.value, f.value

    @property
    def pressure(self):
        return self.value(ManifoldValue.PRESSURE)

    @property
    def temperature(self):
        return self.value(ManifoldValue.TEMPERATURE)


class RunOptions:
    """ds_run_options as a Python object, filled with the library's
    defaults (ds_run_options_init) and changed by keyword or attribute."""
    _names = ("stepper", "rel_tol", "abs_tol", "max_step_deg", "max_cycles", "periodic_tol",
              "fixed_step_deg")

    def __init__(self, **fields):
        s = RunOptionsStruct()
        lib().check_plain(lib().ds_run_options_init(byref(s), ctypes.sizeof(s)))
        self.stepper = s.stepper.decode() if s.stepper is not None else None
        self.rel_tol = s.rel_tol
        self.abs_tol = s.abs_tol
        self.max_step_deg = s.max_step_deg
        self.max_cycles = s.max_cycles
        self.periodic_tol = s.periodic_tol
        self.fixed_step_deg = s.fixed_step_deg  # 0: adaptive; > 0: the real-time mode [deg]
        for name, value in fields.items():
            if name not in self._names:
                raise TypeError("RunOptions has no field %r" % name)
            setattr(self, name, value)

    def _struct(self):
        s = RunOptionsStruct()
        lib().check_plain(lib().ds_run_options_init(byref(s), ctypes.sizeof(s)))
        if self.stepper is not None:
            if not isinstance(self.stepper, str):
                raise TypeError("stepper must be a str")
            s.stepper = self.stepper.encode()  # the struct keeps the bytes alive
        s.rel_tol = _real(self.rel_tol, "rel_tol")
        s.abs_tol = _real(self.abs_tol, "abs_tol")
        s.max_step_deg = _real(self.max_step_deg, "max_step_deg")
        s.max_cycles = _int(self.max_cycles, "max_cycles")
        s.periodic_tol = _real(self.periodic_tol, "periodic_tol")
        s.fixed_step_deg = _real(self.fixed_step_deg, "fixed_step_deg")
        return s

    def __repr__(self):
        return "RunOptions(%s)" % ", ".join("%s=%r" % (n, getattr(self, n)) for n in self._names)


def cycle_quantity_count():
    """Number of cylinder cycle quantities the loaded library knows."""
    return lib().ds_cycle_quantity_count()


def cycle_quantity_names():
    """The library's names of the cycle quantities, indexed by number."""
    return [_text(lib().ds_cycle_quantity_name(i)) for i in range(cycle_quantity_count())]


def cycle_quantity_unit(quantity):
    """Unit text of a cycle quantity (number, CycleQuantity or name)."""
    u = lib().ds_cycle_quantity_unit(_quantity(quantity))
    return _text(u) if u is not None else None


def _quantity(q):
    if isinstance(q, str):
        names = cycle_quantity_names()
        if q not in names:
            raise UnknownNameError("unknown cycle quantity %r" % q)
        return names.index(q)
    return _int(q, "quantity")


class Cylinder(_Handle):
    """ds_cylinder: one cylinder's cycle model.  ``options`` is a
    CylinderOptions (default: the DDC Series 60 preset); keyword arguments
    change its fields."""
    _free = "ds_cylinder_free"
    _last_error = "ds_cylinder_last_error"

    def __init__(self, ctx, options=None, **fields):
        if options is None:
            options = CylinderOptions(**fields)
        elif not isinstance(options, CylinderOptions):
            raise TypeError("options must be a dieselsim.CylinderOptions")
        elif fields:
            copy = CylinderOptions()
            ctypes.memmove(byref(copy), byref(options), ctypes.sizeof(copy))
            _lib._set_fields(copy, fields)
            options = copy
        _init_from_context(self, ctx, "ds_cylinder_new", byref(options))

    def get_options(self):
        """The options the cylinder was created with (a CylinderOptions)."""
        o = CylinderOptions()
        self._check(lib().ds_cylinder_get_options(self._h(), byref(o)))
        return o

    def connect(self, port, manifold):
        """Connect a Port's valves to a Manifold (kept referenced)."""
        port = _int(port, "port")
        self._check(lib().ds_cylinder_connect(self._h(), port,
                                              _handle_of(manifold, Manifold, "manifold")))
        self._hold(("port", port), manifold)

    def set_port_enabled(self, port, enabled):
        self._check(lib().ds_cylinder_set_port_enabled(self._h(), _int(port, "port"),
                                                       1 if enabled else 0))

    def set_flow_coefficients(self, port, l_over_d, cf):
        """Flow-coefficient table of a port: lifts/diameter and coefficients."""
        x, n = _doubles(l_over_d, "l_over_d")
        y, m = _doubles(cf, "cf")
        if n != m:
            raise ValueError("l_over_d and cf must have the same length")
        self._check(lib().ds_cylinder_set_flow_coefficients(self._h(), _int(port, "port"), n,
                                                            x, y))

    def set_fuel(self, mass_per_cycle):
        """Fuel per cycle [kg]."""
        self._check(lib().ds_cylinder_set_fuel(self._h(), _real(mass_per_cycle, "fuel")))

    def get_fuel(self):
        return self._get(lib().ds_cylinder_get_fuel)

    fuel = property(get_fuel, set_fuel, doc="fuel per cycle [kg]")

    def set_observer(self, fn):
        """Per-step observer ``fn(cylinder, crank_deg, time)``; a true return
        value stops the run (StateError), an exception stops it and is
        re-raised.  None removes it."""
        if fn is None:
            thunk = OBSERVER_FN()
        else:
            me = weakref.ref(self)

            def call(_cyl, crank_deg, time, _user):
                if _lib.pending.exc is not None:
                    return 1
                try:
                    return 1 if fn(me(), crank_deg, time) else 0
                except BaseException as e:
                    _store_exception(e)
                    return 1
            thunk = OBSERVER_FN(call)
        self._check(lib().ds_cylinder_set_observer(self._h(), thunk, None))
        self._thunks["observer"] = thunk

    def run_periodic(self, speed_rpm, options=None):
        """Run alone at constant speed to a periodic steady state; returns the
        number of cycles computed.  ``options``: a RunOptions or None."""
        s = options._struct() if options is not None else None
        cycles = c_int()
        self._check(lib().ds_cylinder_run_periodic(self._h(), _real(speed_rpm, "speed_rpm"),
                                                   byref(s) if s is not None else None,
                                                   byref(cycles)))
        return cycles.value

    def cycle_value(self, quantity):
        """A result of the last complete cycle: CycleQuantity, number or name."""
        return self._get(lib().ds_cylinder_cycle_value, _quantity(quantity))

    def cycle_values(self):
        """Every cycle quantity the library knows, as {name: value}."""
        return {name: self.cycle_value(i) for i, name in enumerate(cycle_quantity_names())}

    def value(self, id):
        """An instantaneous value (a CylinderValue) at the last accepted step."""
        return self._get(lib().ds_cylinder_value, _int(id, "id"))

    def run_stat(self, stat):
        """Solver statistic (a SolverStat) of the last run_periodic()."""
        return self._get(lib().ds_cylinder_run_stat, _int(stat, "stat"))


class Drivetrain(_Handle):
    """ds_drivetrain: engine and load inertias and the load torque."""
    _free = "ds_drivetrain_free"
    _last_error = "ds_drivetrain_last_error"

    def __init__(self, ctx, engine_inertia):
        _init_from_context(self, ctx, "ds_drivetrain_new", _real(engine_inertia, "inertia"))

    def set_engine_inertia(self, inertia):
        self._check(lib().ds_drivetrain_set_engine_inertia(self._h(), _real(inertia)))

    def set_load_inertia(self, inertia):
        self._check(lib().ds_drivetrain_set_load_inertia(self._h(), _real(inertia)))

    def set_vehicle(self, mass, tire_radius, wheel_inertia):
        self._check(lib().ds_drivetrain_set_vehicle(self._h(), _real(mass), _real(tire_radius),
                                                    _real(wheel_inertia)))

    def set_gears(self, gearbox, final_drive=1.0, transfer_case=1.0):
        self._check(lib().ds_drivetrain_set_gears(self._h(), _real(gearbox), _real(final_drive),
                                                  _real(transfer_case)))

    @property
    def load_inertia(self):
        return self._get(lib().ds_drivetrain_get_load_inertia)

    @property
    def engine_inertia(self):
        return self._get(lib().ds_drivetrain_get_engine_inertia)

    def set_load_torque(self, torque):
        """Constant load torque [N m]; replaces a schedule or callback."""
        self._check(lib().ds_drivetrain_set_load_torque(self._h(), _real(torque, "torque")))

    def set_load_schedule(self, time, torque):
        """Load torque against time, linear between points."""
        t, n = _doubles(time, "time")
        q, m = _doubles(torque, "torque")
        if n != m:
            raise ValueError("time and torque must have the same length")
        self._check(lib().ds_drivetrain_set_load_schedule(self._h(), n, t, q))

    def set_load_callback(self, fn):
        """Load torque ``fn(omega [rad/s], time [s]) -> torque [N m]``, called
        at every derivative evaluation.  An exception stops the run and is
        re-raised.  None returns to a zero load."""
        if fn is None:
            thunk = LOAD_FN()
        else:
            def call(omega, time, out, _user):
                if _lib.pending.exc is not None:
                    return 1
                try:
                    out[0] = _real(fn(omega, time), "load torque")
                    return 0
                except BaseException as e:
                    _store_exception(e)
                    return 1
            thunk = LOAD_FN(call)
        self._check(lib().ds_drivetrain_set_load_callback(self._h(), thunk, None))
        self._thunks["load"] = thunk

    def load_torque(self, omega, time):
        """Evaluate the load torque as a run would."""
        return self._get(lib().ds_drivetrain_load_torque, _real(omega, "omega"),
                         _real(time, "time"))

    def set_starter(self, speed_rpm, torque):
        """Starter torque at the crankshaft [N m] against crankshaft speed
        [rpm], linear between points; the last point is the free speed, with
        torque 0."""
        w, n = _doubles(speed_rpm, "speed_rpm")
        q, m = _doubles(torque, "torque")
        if n != m:
            raise ValueError("speed_rpm and torque must have the same length")
        self._check(lib().ds_drivetrain_set_starter(self._h(), n, w, q))

    def set_starter_on(self, on):
        """Engage (True) or release (False) the starter; allowed during a run."""
        self._check(lib().ds_drivetrain_set_starter_on(self._h(), 1 if on else 0))

    def starter_torque(self, speed_rpm):
        """The starter's torque [N m] at crankshaft speed ``speed_rpm`` [rpm]
        as a run applies it (0 when off)."""
        return self._get(lib().ds_drivetrain_starter_torque, _real(speed_rpm, "speed_rpm"))


class Governor(_Handle):
    """ds_governor: fuel per cylinder per cycle at each start of injection."""
    _free = "ds_governor_free"
    _last_error = "ds_governor_last_error"

    def __init__(self, ctx):
        _init_from_context(self, ctx, "ds_governor_new")

    def set_constant(self, fuel):
        self._check(lib().ds_governor_set_constant(self._h(), _real(fuel, "fuel")))

    def set_step(self, t_step, fuel_min, fuel_max):
        """Strategy A."""
        self._check(lib().ds_governor_set_step(self._h(), _real(t_step), _real(fuel_min),
                                               _real(fuel_max)))

    def set_ramp(self, t_start, duration, fuel_min, fuel_max):
        """Strategy B."""
        self._check(lib().ds_governor_set_ramp(self._h(), _real(t_start), _real(duration),
                                               _real(fuel_min), _real(fuel_max)))

    def set_polynomial(self, t_start, duration, fuel_min, fuel_max, coeff):
        """Strategy C: P(s) = sum coeff[k] s^(k+1)."""
        c, n = _doubles(coeff, "coeff")
        self._check(lib().ds_governor_set_polynomial(self._h(), _real(t_start), _real(duration),
                                                     _real(fuel_min), _real(fuel_max), n, c))

    def set_pi(self, setpoint_rpm, kp, ki, bias):
        self._check(lib().ds_governor_set_pi(self._h(), _real(setpoint_rpm), _real(kp),
                                             _real(ki), _real(bias)))

    def set_setpoint(self, setpoint_rpm):
        self._check(lib().ds_governor_set_setpoint(self._h(), _real(setpoint_rpm)))

    def set_callback(self, fn):
        """Fuel ``fn(time [s], rpm) -> fuel [kg]`` at every start of injection;
        the limits still apply.  An exception stops the run and is re-raised."""
        if fn is None:
            raise TypeError("fn must be callable (use set_constant() to go back)")

        def call(time, rpm, out, _user):
            if _lib.pending.exc is not None:
                return 1
            try:
                out[0] = _real(fn(time, rpm), "fuel")
                return 0
            except BaseException as e:
                _store_exception(e)
                return 1
        thunk = FUEL_FN(call)
        self._check(lib().ds_governor_set_callback(self._h(), thunk, None))
        self._thunks["fuel"] = thunk

    def set_full_load(self, rpm, fuel):
        """Full-load fuel against speed; empty sequences remove the limit."""
        r, n = _doubles(rpm, "rpm")
        f, m = _doubles(fuel, "fuel")
        if n != m:
            raise ValueError("rpm and fuel must have the same length")
        self._check(lib().ds_governor_set_full_load(self._h(), n, r, f))

    def set_full_load_ddc60(self):
        self._check(lib().ds_governor_set_full_load_ddc60(self._h()))

    def set_droop(self, rated_rpm, cutoff_rpm):
        self._check(lib().ds_governor_set_droop(self._h(), _real(rated_rpm), _real(cutoff_rpm)))

    def set_smoke_limit(self, min_afr, volumetric_efficiency, displacement, intake):
        """Smoke limiter on the air of ``intake`` (a Manifold; None removes it)."""
        h = None if intake is None else _handle_of(intake, Manifold, "intake")
        self._check(lib().ds_governor_set_smoke_limit(self._h(), _real(min_afr),
                                                      _real(volumetric_efficiency),
                                                      _real(displacement), h))
        if intake is not None:
            self._hold("smoke", intake, sure=False)

    def fuel(self, time, rpm):
        """The fuel the governor gives at a time and speed [kg]."""
        return self._get(lib().ds_governor_fuel, _real(time, "time"), _real(rpm, "rpm"))


class Turbocharger(_Handle):
    """ds_turbocharger; ``options`` a TurbochargerOptions (default the DDC
    Series 60 match), keyword arguments change its fields."""
    _free = "ds_turbocharger_free"
    _last_error = "ds_turbocharger_last_error"

    def __init__(self, ctx, options=None, **fields):
        if options is None:
            options = TurbochargerOptions(**fields)
        elif not isinstance(options, TurbochargerOptions):
            raise TypeError("options must be a dieselsim.TurbochargerOptions")
        elif fields:
            copy = TurbochargerOptions()
            ctypes.memmove(byref(copy), byref(options), ctypes.sizeof(copy))
            _lib._set_fields(copy, fields)
            options = copy
        _init_from_context(self, ctx, "ds_turbocharger_new", byref(options))

    def set_surge_limit(self, max_seconds):
        """End the run with SurgeError after this much time in surge [s]."""
        self._check(lib().ds_turbocharger_set_surge_limit(self._h(),
                                                          _real(max_seconds, "max_seconds")))

    def set_compressor_map(self, text):
        if not isinstance(text, str):
            raise TypeError("text must be a str")
        self._check(lib().ds_turbocharger_set_compressor_map(self._h(), text.encode()))

    def load_compressor_map(self, path):
        self._check(lib().ds_turbocharger_load_compressor_map(self._h(), os.fsencode(path)))

    def connect(self, port, manifold):
        """Connect a TurboPort to a Manifold (kept referenced)."""
        port = _int(port, "port")
        self._check(lib().ds_turbocharger_connect(self._h(), port,
                                                  _handle_of(manifold, Manifold, "manifold")))
        self._hold(("port", port), manifold)

    def value(self, id):
        """An instantaneous value (a TurboValue)."""
        return self._get(lib().ds_turbocharger_value, _int(id, "id"))

    @property
    def speed_rpm(self):
        return self.value(TurboValue.SPEED)


class Wastegate(_Handle):
    """ds_wastegate: a turbine bypass orifice of ``max_area`` [m^2]."""
    _free = "ds_wastegate_free"
    _last_error = "ds_wastegate_last_error"

    def __init__(self, ctx, max_area):
        _init_from_context(self, ctx, "ds_wastegate_new", _real(max_area, "max_area"))

    def connect(self, port, manifold):
        port = _int(port, "port")
        self._check(lib().ds_wastegate_connect(self._h(), port,
                                               _handle_of(manifold, Manifold, "manifold")))
        self._hold(("port", port), manifold)

    def set_actuator(self, sense, open_pressure, span):
        self._check(lib().ds_wastegate_set_actuator(self._h(),
                                                    _handle_of(sense, Manifold, "sense"),
                                                    _real(open_pressure), _real(span)))
        self._hold("sense", sense, sure=False)

    def set_opening(self, u):
        self._check(lib().ds_wastegate_set_opening(self._h(), _real(u, "u")))

    def value(self, id):
        """An instantaneous value (a WastegateValue)."""
        return self._get(lib().ds_wastegate_value, _int(id, "id"))

    @property
    def opening(self):
        return self.value(WastegateValue.OPENING)


def engine_cycle_names():
    """The library's names of the engine cycle quantities, by number."""
    names = []
    while True:
        n = lib().ds_engine_cycle_name(len(names))
        if n is None:
            return names
        names.append(_text(n))


class Samples:
    """Samples recorded by Engine.record_samples(): one row per sample, one
    column per quantity, kept in a flat array.array('d') (row-major)."""

    def __init__(self, columns):
        self.columns = list(columns)
        self.data = array.array("d")

    def __len__(self):
        return len(self.data) // len(self.columns)

    def column(self, name):
        """One column as an array.array('d')."""
        j = self.columns.index(name)
        return self.data[j::len(self.columns)]

    def memoryview(self):
        """A read-only 2-D memoryview (rows, columns) of the data."""
        m = memoryview(self.data).toreadonly()
        if len(self) == 0:
            return m
        return m.cast("B").cast("d", [len(self), len(self.columns)])

    def numpy(self):
        """The data as a numpy array of shape (rows, columns) (a copy);
        needs numpy."""
        import numpy
        return numpy.array(self.data, dtype=numpy.float64).reshape(len(self), len(self.columns))


class Engine(_Handle):
    """ds_engine: cylinders phased by firing order, the crankshaft, the air
    path and the governor integrated as one system."""
    _free = "ds_engine_free"
    _last_error = "ds_engine_last_error"

    def __init__(self, ctx):
        _init_from_context(self, ctx, "ds_engine_new")
        self._cylinders = []
        self._turbos = 0
        self._wastegates = 0

    # -- wiring -------------------------------------------------------------
    def add_cylinder(self, cylinder, firing_delay_deg=0.0):
        """Add a Cylinder as the next cylinder number (kept referenced)."""
        h = _handle_of(cylinder, Cylinder, "cylinder")
        self._check(lib().ds_engine_add_cylinder(self._h(), h, _real(firing_delay_deg)))
        self._cylinders.append(cylinder)
        self._hold(("cylinder", len(self._cylinders)), cylinder)

    def set_firing_order(self, order):
        """Evenly spaced firing in this order of cylinder numbers."""
        vals = [_int(v, "order") for v in order]
        arr = (c_int * max(len(vals), 1))(*vals)
        self._check(lib().ds_engine_set_firing_order(self._h(), len(vals), arr))

    def firing_delay(self, number):
        return self._get(lib().ds_engine_get_firing_delay, _int(number, "number"))

    @property
    def cylinder_count(self):
        return lib().ds_engine_cylinder_count(self._h())

    def cylinder(self, number):
        """The Cylinder with 1-based ``number``."""
        number = _int(number, "number")
        if not 1 <= number <= len(self._cylinders):
            raise IndexError("no cylinder %d (the engine has %d)"
                             % (number, len(self._cylinders)))
        return self._cylinders[number - 1]

    @property
    def cylinders(self):
        return tuple(self._cylinders)

    def set_drivetrain(self, drivetrain):
        self._check(lib().ds_engine_set_drivetrain(
            self._h(), _handle_of(drivetrain, Drivetrain, "drivetrain")))
        self._hold("drivetrain", drivetrain)

    def add_turbocharger(self, tc):
        self._check(lib().ds_engine_add_turbocharger(
            self._h(), _handle_of(tc, Turbocharger, "turbocharger")))
        self._turbos += 1
        self._hold(("turbocharger", self._turbos), tc)

    def add_wastegate(self, wg):
        self._check(lib().ds_engine_add_wastegate(
            self._h(), _handle_of(wg, Wastegate, "wastegate")))
        self._wastegates += 1
        self._hold(("wastegate", self._wastegates), wg)

    def set_governor(self, governor):
        """Set the Governor (kept referenced); None removes it."""
        h = None if governor is None else _handle_of(governor, Governor, "governor")
        self._check(lib().ds_engine_set_governor(self._h(), h))
        if governor is None:
            self._release("governor")
        else:
            self._hold("governor", governor)

    def set_fuel(self, mass_per_cycle):
        self._check(lib().ds_engine_set_fuel(self._h(), _real(mass_per_cycle, "fuel")))

    def set_run_options(self, options):
        """Integration settings (a RunOptions); None restores the defaults."""
        s = options._struct() if options is not None else None
        self._check(lib().ds_engine_set_run_options(self._h(),
                                                    byref(s) if s is not None else None))

    def set_stall_speed(self, rpm):
        self._check(lib().ds_engine_set_stall_speed(self._h(), _real(rpm, "rpm")))

    def set_overspeed(self, rpm):
        """Speed above which a run stops with OverspeedError [rpm]."""
        self._check(lib().ds_engine_set_overspeed(self._h(), _real(rpm, "rpm")))

    # -- snapshots ----------------------------------------------------------
    def save_state(self):
        """The complete simulation state as bytes (ds_engine_save_state)."""
        size = ctypes.c_size_t()
        self._check(lib().ds_engine_state_size(self._h(), byref(size)))
        buf = ctypes.create_string_buffer(size.value)
        self._check(lib().ds_engine_save_state(self._h(), buf, size.value))
        return buf.raw

    def restore_state(self, snapshot):
        """Restore bytes from save_state(); refused (InvalidArgumentError) for
        an engine wired differently."""
        if not isinstance(snapshot, (bytes, bytearray)):
            raise TypeError("snapshot must be bytes")
        buf = ctypes.create_string_buffer(bytes(snapshot), len(snapshot))
        self._check(lib().ds_engine_restore_state(self._h(), buf, len(snapshot)))

    # -- running ------------------------------------------------------------
    def start(self, speed_rpm):
        self._check(lib().ds_engine_start(self._h(), _real(speed_rpm, "speed_rpm")))

    def stop(self):
        """End the run: the components are released and may be rewired or
        changed again; values need a new start()."""
        self._check(lib().ds_engine_stop(self._h()))

    def interrupt(self):
        """Make a running advance_time()/advance_angle() (in another thread)
        raise InterruptError at its next step; safe to call from any thread
        while the engine is alive."""
        self._check(lib().ds_engine_interrupt(self._h()))

    def advance_time(self, dt):
        """Advance by ``dt`` seconds (the co-simulation step).  The GIL is
        released while the library integrates."""
        self._check(lib().ds_engine_advance_time(self._h(), _real(dt, "dt")))

    def advance_angle(self, deg):
        """Advance by ``deg`` degrees of reference crank angle."""
        self._check(lib().ds_engine_advance_angle(self._h(), _real(deg, "deg")))

    # -- outputs ------------------------------------------------------------
    def value(self, id):
        """An instantaneous value (an EngineValue)."""
        return self._get(lib().ds_engine_value, _int(id, "id"))

    @property
    def speed_rpm(self):
        return self.value(EngineValue.SPEED)

    @property
    def time(self):
        return self.value(EngineValue.TIME)

    def cycle_value(self, id):
        """A result of the last complete engine cycle: EngineCycle, number or name."""
        if isinstance(id, str):
            names = engine_cycle_names()
            if id not in names:
                    raise UnknownNameError("unknown engine cycle quantity %r" % id)
            id = names.index(id)
        return self._get(lib().ds_engine_cycle_value, _int(id, "id"))

    def cycle_values(self):
        """Every engine cycle quantity as {name: value}."""
        return {name: self.cycle_value(i) for i, name in enumerate(engine_cycle_names())}

    def solver_stat(self, stat):
        return self._get(lib().ds_engine_solver_stat, _int(stat, "stat"))

    def solver_stats(self):
        """{name: count} of the SolverStat statistics since start()."""
        return {s.name.lower(): self.solver_stat(s) for s in SolverStat}

    def set_sampler(self, fn, interval_deg=1.0):
        """Call ``fn(engine)`` every ``interval_deg`` of crank angle at the
        interpolated state; a true return value stops the run
        (CallbackError), an exception stops it and is re-raised.  None
        removes the sampler."""
        if fn is None:
            thunk = SAMPLE_FN()
        else:
            me = weakref.ref(self)

            def call(_eng, _user):
                if _lib.pending.exc is not None:
                    return 1
                try:
                    return 1 if fn(me()) else 0
                except BaseException as e:
                    _store_exception(e)
                    return 1
            thunk = SAMPLE_FN(call)
        self._check(lib().ds_engine_set_sampler(self._h(), thunk, _real(interval_deg), None))
        self._thunks["sampler"] = thunk

    def record_samples(self, interval_deg=1.0, values=(EngineValue.TIME, EngineValue.SPEED),
                       cylinder_values=()):
        """Install a sampler (replacing any) that records ``values``
        (EngineValues) and, for every cylinder added so far, ``cylinder_values``
        (CylinderValues) every ``interval_deg``; returns the Samples,
        filled as the engine runs."""
        ev = [EngineValue(v) for v in values]
        cv = [CylinderValue(v) for v in cylinder_values]
        cyls = [c._ptr for c in self._cylinders]
        cols = [v.name.lower() for v in ev]
        cols += ["%s_%d" % (v.name.lower(), n) for n in range(1, len(cyls) + 1) for v in cv]
        samples = Samples(cols)
        out = c_double()
        ref = byref(out)
        L = lib()
        append = samples.data.append

        def record(eng):
            h = eng._ptr
            for v in ev:
                st = L.ds_engine_value(h, v, ref)
                if st != 0:
                    raise error_for_status(st, _text(L.ds_engine_last_error(h)))
                append(out.value)
            for c in cyls:
                for v in cv:
                    L.ds_cylinder_value(c, v, ref)
                    append(out.value)
        self.set_sampler(record, interval_deg)
        return samples

    def record_csv(self, path, interval_deg=1.0):
        """Write samples to a CSV file (see ds_engine_record_csv); None closes it."""
        p = None if path is None else os.fsencode(path)
        self._check(lib().ds_engine_record_csv(self._h(), p,
                                               _real(interval_deg, "interval_deg")))

