"""Sweeps: many independent engine runs, on Dask distributed or in this process.

A sweep is a base case (:class:`BaseCase`: a function that builds the engine
from a case's parameters, a run -- :class:`SteadyPoint` or
:class:`Transient` -- and what to collect) and a set of cases (:func:`grid`,
:func:`latin_hypercube`, :func:`monte_carlo`, :func:`table`: a list of
parameter dicts).  :func:`run_sweep` runs every case on a Dask
``LocalCluster`` of worker processes (the default), on any Dask cluster by
scheduler address, or one after the other in this process (``workers=0``),
and returns a pandas DataFrame with one row per case: ``case_id``, the
inputs, the collected results (named with their units, ``brake_torque_Nm``,
``bsfc_g_kWh``, ...), ``status`` (``"OK"`` or the library's status name,
e.g. ``"ERR_STALL"``) and ``error`` (the message, empty when it ran).

A failed case is a row with its status, never a lost sweep.  A worker lost
while it runs a case has that case run again (Dask reschedules it; a case
the scheduler gives up on is submitted again, up to ``retries`` times), and
results are kept by case id, so none is lost or duplicated.

Every case builds its own context and engine, so results do not depend on
where a case runs: a sweep on a cluster gives the same numbers, bit for bit,
as the same cases run one after the other.  The builder and the run's
callbacks are shipped to the workers with cloudpickle: module-level
functions of an importable module are safest.

pandas, dask/distributed and tqdm are needed only here, and imported when a
sweep runs (Debian: python3-pandas, python3-distributed, python3-tqdm).

Command line (the common case, a steady-point sweep of a builder)::

    python3 -m dieselsim.sweep --builder mymodule:build --grid speed_rpm=1000:2100:12 \\
        --workers 2 --out sweep.csv
"""
from __future__ import annotations

import argparse
import importlib
import itertools
import math
import os
import random
import sys
import time
import uuid
from dataclasses import dataclass, field
from typing import (TYPE_CHECKING, Any, Callable, Dict, Iterable, List, Mapping, Optional,
                    Sequence, Tuple, Union)

from .core import Engine, engine_cycle_names
from .enums import EngineValue
from .errors import DieselSimError

if TYPE_CHECKING:  # pragma: no cover
    import pandas

__all__ = [
    "BaseCase", "SteadyPoint", "Transient", "grid", "latin_hypercube", "monte_carlo", "table",
    "run_case", "run_sweep", "CYCLE_UNITS", "cycle_column", "main",
]

#: Parameters of one case: name -> value (numbers, or any picklable value).
Params = Dict[str, Any]
#: A builder: the case's parameters -> a wired, not yet started Engine.
Builder = Callable[[Mapping[str, Any]], Engine]

#: Unit suffix of every engine cycle result (ds_engine_cycle_id, engine.h);
#: the column of result ``name`` is ``name + "_" + unit``.
CYCLE_UNITS: Dict[str, str] = {
    "brake_torque": "Nm", "indicated_torque": "Nm", "friction_torque": "Nm",
    "load_torque": "Nm", "brake_power": "W", "bsfc": "g_kWh", "mean_speed": "rpm",
    "speed_min": "rpm", "speed_max": "rpm", "speed_ripple": "rpm", "fuel": "kg",
    "duration": "s",
}


def cycle_column(name: str) -> str:
    """The column name of engine cycle result ``name``, with its unit
    (``"bsfc"`` -> ``"bsfc_g_kWh"``; a name without a known unit is kept)."""
    unit = CYCLE_UNITS.get(name)
    return name if unit is None else "%s_%s" % (name, unit)


@dataclass
class SteadyPoint:
    """A steady point at a held speed: the engine starts at the case's
    ``speed_param`` [rpm] (or ``speed_rpm`` [rpm] when the case has none),
    its load inertia is set to ``hold_inertia`` [kg m^2] and, after every
    engine cycle, its load torque [N m] to the last cycle's brake torque (a
    dynamometer), for ``cycles`` engine cycles (720 deg each); the results
    are those of the last cycle."""
    cycles: int = 6
    speed_param: str = "speed_rpm"
    speed_rpm: float = 2100.0
    hold_inertia: float = 1.0e4

    def __call__(self, eng: Engine, params: Mapping[str, Any]) -> Dict[str, Any]:
        """Run the point on ``eng`` (built, not started); returns
        {"end_time_s": simulated time [s]}."""
        speed = float(params.get(self.speed_param, self.speed_rpm))
        dt = eng.drivetrain
        if dt is None:
            raise ValueError("SteadyPoint needs an engine with a drivetrain")
        dt.set_load_inertia(self.hold_inertia)
        eng.start(speed)
        for _ in range(self.cycles):
            eng.advance_angle(720.0)
            dt.set_load_torque(eng.cycle_value("brake_torque"))
        return {"end_time_s": eng.time}


#: Inputs during a transient: ``fn(engine, time [s], params)`` before every step.
InputFn = Callable[[Engine, float, Mapping[str, Any]], None]
#: End of a transient: ``fn(engine, time [s]) -> True`` stops it early.
StopFn = Callable[[Engine, float], bool]


@dataclass
class Transient:
    """A transient from ``start_rpm`` [rpm] for ``t_end_s`` [s] in
    co-simulation steps of ``step_s`` [s]; ``inputs`` (optional) is called
    before every step to change fuel, load or set points, ``stop`` (optional)
    after every step may end the run early.  Results: ``end_time_s`` (the
    simulated time at the end [s]), ``stopped`` (1 when ``stop`` ended it,
    else 0), ``end_speed_rpm`` [rpm]."""
    t_end_s: float
    step_s: float = 1e-3
    start_rpm: float = 600.0
    inputs: Optional[InputFn] = None
    stop: Optional[StopFn] = None

    def __call__(self, eng: Engine, params: Mapping[str, Any]) -> Dict[str, Any]:
        """Run the transient on ``eng`` (built, not started); returns the
        results above."""
        eng.start(float(params.get("start_rpm", self.start_rpm)))
        steps = int(round(self.t_end_s / self.step_s))
        stopped = 0
        for k in range(steps):
            t = k * self.step_s
            if self.inputs is not None:
                self.inputs(eng, t, params)
            eng.advance_time(self.step_s)
            if self.stop is not None and self.stop(eng, eng.time):
                stopped = 1
                break
        return {"end_time_s": eng.time, "stopped": stopped,
                "end_speed_rpm": eng.value(EngineValue.SPEED)}


#: A run: ``fn(engine, params) -> {column: value}``; SteadyPoint and Transient are runs.
Run = Callable[[Engine, Mapping[str, Any]], Mapping[str, Any]]
#: Extra results: ``fn(engine, params) -> {column: value}`` after the run.
ExtraFn = Callable[[Engine, Mapping[str, Any]], Mapping[str, Any]]


@dataclass
class BaseCase:
    """What every case of a sweep does: ``build(params)`` returns a wired
    Engine (not started); ``run`` runs it (a SteadyPoint, a Transient or
    any ``fn(engine, params) -> dict``); the results are the run's dict,
    the last engine cycle's results named in ``cycle`` (names of
    ``engine_cycle_names()``, columns with units: ``brake_torque_Nm``,
    ``bsfc_g_kWh``, ...; all of them by default) and what ``extra(engine,
    params)`` returns (e.g. boost pressure [bar] or turbocharger speed
    [rpm])."""
    build: Builder
    run: Run = field(default_factory=SteadyPoint)
    cycle: Optional[Sequence[str]] = None
    extra: Optional[ExtraFn] = None

    def result_columns(self) -> List[str]:
        """The columns of the cycle results this case collects."""
        names = engine_cycle_names() if self.cycle is None else list(self.cycle)
        return [cycle_column(n) for n in names]


# -- case sets -------------------------------------------------------------

def grid(**axes: Iterable[Any]) -> List[Params]:
    """Every combination of the axes' values (the first axis varies
    slowest): ``grid(speed_rpm=[1000, 1500], load=[0.5, 1])`` -> 4 cases."""
    names = list(axes)
    values = [list(v) for v in axes.values()]
    return [dict(zip(names, combo)) for combo in itertools.product(*values)]


def linspace(lo: float, hi: float, n: int) -> List[float]:
    """``n`` evenly spaced values from ``lo`` to ``hi`` (both included; the
    unit is that of the bounds)."""
    if n < 1:
        raise ValueError("n must be at least 1")
    if n == 1:
        return [float(lo)]
    return [lo + (hi - lo) * i / (n - 1) for i in range(n)]


def latin_hypercube(n: int, seed: int, **ranges: Tuple[float, float]) -> List[Params]:
    """``n`` cases of a Latin hypercube over ``ranges`` (name -> (low,
    high), in the parameter's own unit [as the builder takes it]): each range is cut into ``n`` equal
    strata and every stratum is used once per parameter, at a random place
    inside it.  The same ``seed`` gives the same cases."""
    if n < 1:
        raise ValueError("n must be at least 1")
    rng = random.Random(seed)
    columns: Dict[str, List[float]] = {}
    for name, (lo, hi) in ranges.items():
        strata = list(range(n))
        rng.shuffle(strata)
        columns[name] = [lo + (hi - lo) * (s + rng.random()) / n for s in strata]
    return [{name: columns[name][i] for name in ranges} for i in range(n)]


#: A Monte Carlo distribution: (low, high) for a uniform one, or ``fn(rng) -> value``.
Distribution = Union[Tuple[float, float], Callable[[random.Random], Any]]


def monte_carlo(n: int, seed: int, **dists: Distribution) -> List[Params]:
    """``n`` random cases: each parameter drawn from its distribution
    (``(low, high)``: uniform, in the parameter's unit [as the builder
    takes it]; or a function of a
    ``random.Random``, e.g. ``lambda r: r.gauss(21.0, 1.0)``).  The same
    ``seed`` gives the same cases."""
    if n < 1:
        raise ValueError("n must be at least 1")
    rng = random.Random(seed)
    cases: List[Params] = []
    for _ in range(n):
        case: Params = {}
        for name, d in dists.items():
            if callable(d):
                case[name] = d(rng)
            else:
                lo, hi = d
                case[name] = rng.uniform(lo, hi)
        cases.append(case)
    return cases


def table(rows: Any) -> List[Params]:
    """An explicit table of cases: a sequence of dicts, or a pandas
    DataFrame (one case per row)."""
    to_dict = getattr(rows, "to_dict", None)
    if callable(to_dict):
        records = to_dict("records")
        return [dict(r) for r in records]
    return [dict(r) for r in rows]


# -- running one case --------------------------------------------------------

def run_case(base: BaseCase, case_id: int, params: Mapping[str, Any]) -> Dict[str, Any]:
    """Run one case and return its row: ``case_id``, the inputs, the
    results (NaN when the case failed), ``status`` ("OK", the library's
    status name such as "ERR_STALL", or "PYTHON_ERROR" for an exception of
    the user's code) and ``error`` (the message, "" when it ran).  Never
    raises for a failing case."""
    row: Dict[str, Any] = {"case_id": case_id}
    row.update(params)
    status, error = "OK", ""
    results: Dict[str, Any] = {}
    eng: Optional[Engine] = None
    try:
        eng = base.build(params)
        results.update(base.run(eng, params))
        names = engine_cycle_names() if base.cycle is None else list(base.cycle)
        for n in names:
            results[cycle_column(n)] = eng.cycle_value(n)
        if base.extra is not None:
            results.update(base.extra(eng, params))
    except DieselSimError as e:
        status = e.status.name if e.status is not None and hasattr(e.status, "name") \
            else ("STATUS_%s" % e.status if e.status is not None else "ERROR")
        error = e.message
    except Exception as e:  # the user's builder or callbacks
        status, error = "PYTHON_ERROR", "%s: %s" % (type(e).__name__, e)
    finally:
        if eng is not None:
            eng.close()
    if status != "OK":
        for c in base.result_columns():
            results.setdefault(c, math.nan)
    row.update(results)
    row["status"] = status
    row["error"] = error
    return row


# -- running a sweep ---------------------------------------------------------

def _frame(rows: Sequence[Mapping[str, Any]], inputs: Sequence[str]) -> "pandas.DataFrame":
    import pandas as pd
    df = pd.DataFrame(sorted(rows, key=lambda r: int(r["case_id"])))
    if len(df) == 0:
        return df
    first = ["case_id"] + [c for c in inputs if c in df.columns]
    last = ["status", "error"]
    middle = [c for c in df.columns if c not in first and c not in last]
    return df[first + middle + last]


def _progress(total: int, enabled: bool) -> Any:
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="case", desc="sweep", file=sys.stderr)


def run_sweep(base: BaseCase, cases: Sequence[Mapping[str, Any]], *,
              workers: Optional[int] = None, scheduler: Optional[str] = None,
              out: Optional[Union[str, "os.PathLike[str]"]] = None, progress: bool = True,
              retries: int = 3, client: Any = None) -> "pandas.DataFrame":
    """Run every case and return the DataFrame (one row per case, sorted by
    ``case_id``; see :func:`run_case`), also written to ``out`` as CSV when
    given.

    Where: ``workers=0`` runs the cases one after the other in this process
    (no Dask); ``scheduler`` (an address such as ``tcp://host:8786``) uses
    that Dask cluster; ``client`` a ``distributed.Client`` of your own;
    otherwise a ``LocalCluster`` of ``workers`` processes (default: the CPU
    count) with one thread each is started for the sweep and closed after.
    ``progress`` shows a tqdm bar on stderr (if tqdm is installed).
    ``retries``: how many times a case is submitted again after the
    scheduler gave up on it (a worker lost while running it, more often than
    Dask's own ``allowed-failures``); after that the row has status
    "WORKER_LOST"."""
    if workers is not None and workers < 0:
        raise ValueError("workers must be >= 0")
    cases = [dict(c) for c in cases]
    inputs: List[str] = []
    for c in cases:
        inputs += [k for k in c if k not in inputs]
    bar = _progress(len(cases), progress)
    rows: Dict[int, Dict[str, Any]] = {}
    try:
        if workers == 0 and scheduler is None and client is None:
            for i, c in enumerate(cases):
                rows[i] = run_case(base, i, c)
                if bar is not None:
                    bar.update(1)
        else:
            _run_dask(base, list(cases), rows, bar, workers, scheduler, client, retries)
    finally:
        if bar is not None:
            bar.close()
    df = _frame(list(rows.values()), inputs)
    if out is not None:
        df.to_csv(out, index=False)
    return df


def _run_dask(base: BaseCase, cases: Sequence[Mapping[str, Any]], rows: Dict[int, Dict[str, Any]], bar: Any,
              workers: Optional[int], scheduler: Optional[str], client: Any,
              retries: int) -> None:
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    own_client = client is None
    if client is None:
        if scheduler is not None:
            client = Client(scheduler)
        else:
            n = workers if workers is not None else (os.cpu_count() or 1)
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address="127.0.0.1:0")
            client = Client(cluster)
    try:
        tag = uuid.uuid4().hex[:12]
        attempts: Dict[int, int] = {}

        def submit(i: int) -> Any:
            attempts[i] = attempts.get(i, 0) + 1
            key = "dieselsim-case-%s-%d-%d" % (tag, i, attempts[i])
            return client.submit(run_case, base, i, cases[i], key=key, pure=False)

        future_case = {}
        futures = []
        for i in range(len(cases)):
            f = submit(i)
            future_case[f.key] = i
            futures.append(f)
        ac = as_completed(futures)
        for f in ac:
            i = future_case[f.key]
            if i in rows:  # a late duplicate: the case is done already
                f.release()
                continue
            if f.status == "finished":
                rows[i] = f.result()
            else:
                try:
                    f.result()
                    err = "unknown failure"
                except Exception as e:  # KilledWorker, CancelledError, ...
                    err = "%s: %s" % (type(e).__name__, e)
                if attempts[i] <= retries:
                    g = submit(i)
                    future_case[g.key] = i
                    ac.add(g)
                    f.release()
                    continue
                row: Dict[str, Any] = {"case_id": i}
                row.update(cases[i])
                for c in base.result_columns():
                    row[c] = math.nan
                row["status"] = "WORKER_LOST"
                row["error"] = err
                rows[i] = row
            f.release()
            if bar is not None:
                bar.update(1)
    finally:
        if own_client:
            client.close()
        if cluster is not None:
            cluster.close()


# -- command line ------------------------------------------------------------

def _load_builder(spec: str) -> Builder:
    module, _, name = spec.partition(":")
    if not name:
        raise SystemExit("--builder must be MODULE:FUNCTION (or FILE.py:FUNCTION)")
    if module.endswith(".py"):
        sys.path.insert(0, os.path.dirname(os.path.abspath(module)))
        module = os.path.splitext(os.path.basename(module))[0]
    fn = getattr(importlib.import_module(module), name)
    if not callable(fn):
        raise SystemExit("%s is not callable" % spec)
    return fn  # type: ignore[no-any-return]


def _axis(text: str) -> Tuple[str, List[float]]:
    name, eq, spec = text.partition("=")
    if not eq:
        raise argparse.ArgumentTypeError("an axis is NAME=LO:HI:N or NAME=V1,V2,...")
    if ":" in spec:
        lo, hi, n = spec.split(":")
        return name, linspace(float(lo), float(hi), int(n))
    return name, [float(v) for v in spec.split(",")]


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The command line (``python3 -m dieselsim.sweep --help``): a
    steady-point sweep (SteadyPoint, every engine cycle result) of a
    builder over a grid, Latin hypercube or Monte Carlo of parameters, or
    a CSV table of cases; writes the CSV.  Returns the exit status (0 when
    the sweep ran, even if some cases failed; 1 when every case failed)."""
    p = argparse.ArgumentParser(prog="python3 -m dieselsim.sweep", description=main.__doc__)
    p.add_argument("--builder", required=True,
                   help="MODULE:FUNCTION or FILE.py:FUNCTION: params dict -> Engine")
    p.add_argument("--grid", action="append", type=_axis, default=[], metavar="AXIS",
                   help="NAME=LO:HI:N or NAME=V1,V2,... (repeat for more axes)")
    p.add_argument("--lhs", type=int, metavar="N", help="Latin hypercube of N cases over "
                   "the --range parameters")
    p.add_argument("--monte-carlo", type=int, metavar="N", help="N uniform random cases "
                   "over the --range parameters")
    p.add_argument("--range", action="append", default=[], metavar="NAME=LO:HI",
                   help="a parameter range for --lhs or --monte-carlo")
    p.add_argument("--seed", type=int, default=1, help="seed of --lhs and --monte-carlo")
    p.add_argument("--cases", metavar="FILE.csv", help="explicit table of cases")
    p.add_argument("--cycles", type=int, default=6, help="engine cycles per steady point")
    p.add_argument("--workers", type=int, default=None,
                   help="local worker processes (0: in this process, no Dask)")
    p.add_argument("--scheduler", default=None, help="address of a Dask scheduler")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--out", required=True, help="the CSV file to write")
    a = p.parse_args(argv)

    cases: List[Params]
    if a.cases:
        import pandas as pd
        cases = table(pd.read_csv(a.cases))
    elif a.lhs or a.monte_carlo:
        ranges = {}
        for r in a.range:
            name, _, spec = r.partition("=")
            lo, hi = spec.split(":")
            ranges[name] = (float(lo), float(hi))
        if not ranges:
            p.error("--lhs and --monte-carlo need --range NAME=LO:HI")
        cases = latin_hypercube(a.lhs, a.seed, **ranges) if a.lhs else \
            monte_carlo(a.monte_carlo, a.seed, **ranges)
    elif a.grid:
        cases = grid(**dict(a.grid))
    else:
        p.error("give --grid, --lhs, --monte-carlo or --cases")
    base = BaseCase(build=_load_builder(a.builder), run=SteadyPoint(cycles=a.cycles))
    t0 = time.monotonic()
    df = run_sweep(base, cases, workers=a.workers, scheduler=a.scheduler, out=a.out,
                   progress=not a.no_progress)
    ok = int((df["status"] == "OK").sum())
    print("sweep: %d cases, %d OK, %d failed, %.1f s; wrote %s"
          % (len(df), ok, len(df) - ok, time.monotonic() - t0, a.out))
    return 0 if ok > 0 or len(df) == 0 else 1


if __name__ == "__main__":
    # Run the importable module's main, so that what goes to the workers
    # refers to dieselsim.sweep rather than to __main__.
    from dieselsim.sweep import main as _main
    sys.exit(_main())
