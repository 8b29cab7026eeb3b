"""Exceptions: every failing status of the library becomes one of these,
carrying the handle's message (``ds_*_last_error``)."""
from .enums import Status

__all__ = [
    "DieselSimError", "LibraryNotFoundError", "InvalidArgumentError", "UnknownNameError",
    "VersionError", "OutOfMemoryError", "StateError", "SimulationError", "NotConvergedError",
    "StallError", "CallbackError", "error_for_status",
]


class DieselSimError(Exception):
    """Base class.  ``status`` is a :class:`Status` (None for errors found
    by the binding itself), ``message`` the library's message."""

    def __init__(self, message, status=None):
        self.message = message
        self.status = None if status is None else _status_or_int(status)
        super().__init__(message if status is None else "%s [%s]" % (message, _name(status)))


class LibraryNotFoundError(DieselSimError, OSError):
    """The shared library could not be found or loaded."""


class InvalidArgumentError(DieselSimError, ValueError):
    """An argument was missing, out of range, not finite or inconsistent
    (DS_ERR_NULL, DS_ERR_INVALID)."""


class UnknownNameError(InvalidArgumentError):
    """A stepper name or quantity id is not known (DS_ERR_UNKNOWN_NAME)."""


class VersionError(DieselSimError):
    """Options struct of unknown size (DS_ERR_VERSION), or a library whose
    version does not match the binding."""


class OutOfMemoryError(DieselSimError, MemoryError):
    """DS_ERR_NOMEM."""


class StateError(DieselSimError):
    """Not allowed in the object's present state (DS_ERR_STATE), or the
    Python handle is closed."""


class SimulationError(DieselSimError):
    """The run failed: DS_ERR_SOLVER, DS_ERR_NONFINITE, DS_ERR_PHYSICS, and
    the subclasses below."""


class NotConvergedError(SimulationError):
    """A periodic run did not converge (DS_ERR_NOT_CONVERGED)."""


class StallError(SimulationError):
    """The engine slowed below its stall speed (DS_ERR_STALL)."""


class OverspeedError(SimulationError):
    """The engine ran above its overspeed limit (DS_ERR_OVERSPEED)."""


class SurgeError(SimulationError):
    """A turbocharger stayed in compressor surge beyond its limit (DS_ERR_SURGE)."""


class InterruptError(SimulationError):
    """Engine.interrupt() stopped the call (DS_ERR_INTERRUPTED); the state of
    the last accepted step stays readable and the next advance goes on."""


class IOFailedError(DieselSimError):
    """A file could not be written (DS_ERR_IO), e.g. the CSV recorder's."""


class CallbackError(DieselSimError):
    """A callback asked to stop the run (DS_ERR_CALLBACK).  A callback that
    raises stops the run with its own exception instead."""


_BY_STATUS = {
    Status.ERR_NULL: InvalidArgumentError,
    Status.ERR_INVALID: InvalidArgumentError,
    Status.ERR_NOMEM: OutOfMemoryError,
    Status.ERR_STATE: StateError,
    Status.ERR_VERSION: VersionError,
    Status.ERR_UNKNOWN_NAME: UnknownNameError,
    Status.ERR_SOLVER: SimulationError,
    Status.ERR_NONFINITE: SimulationError,
    Status.ERR_PHYSICS: SimulationError,
    Status.ERR_NOT_CONVERGED: NotConvergedError,
    Status.ERR_CALLBACK: CallbackError,
    Status.ERR_STALL: StallError,
    Status.ERR_OVERSPEED: OverspeedError,
    Status.ERR_SURGE: SurgeError,
    Status.ERR_INTERRUPTED: InterruptError,
    Status.ERR_IO: IOFailedError,
}


def _status_or_int(status):
    try:
        return Status(status)
    except ValueError:
        return int(status)


def _name(status):
    s = _status_or_int(status)
    return s.name if isinstance(s, Status) else "status %d" % s


def error_for_status(status, message):
    """The exception for a failing ``status`` with the library's ``message``."""
    cls = _BY_STATUS.get(_status_or_int(status), DieselSimError)
    return cls(message or "failed", status)
