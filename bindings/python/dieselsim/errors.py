"""Exceptions: every failing status of the library becomes one of these,
carrying the handle's message (``ds_*_last_error``) and the status.  An
error the binding finds itself (an unknown name, a closed handle, a
library of the wrong version) carries the status the library would give:
each class has a ``default_status``."""
from __future__ import annotations

from typing import Dict, Optional, Type, Union

from .enums import Status

__all__ = [
    "DieselSimError", "LibraryNotFoundError", "InvalidArgumentError", "UnknownNameError",
    "VersionError", "OutOfMemoryError", "StateError", "SimulationError", "NotConvergedError",
    "StallError", "OverspeedError", "SurgeError", "InterruptError", "IOFailedError",
    "BudgetError",
    "CallbackError", "error_for_status",
]


class DieselSimError(Exception):
    """Base class.  ``status`` is the library's :class:`Status` (an int for
    a code this binding does not know; None only for LibraryNotFoundError,
    when no library could be loaded), ``message`` the library's message."""

    #: The status of an error of this class raised by the binding itself.
    default_status: Optional[Status] = None

    def __init__(self, message: str, status: Union[Status, int, None] = None) -> None:
        """An error with ``message``; ``status`` defaults to the class's
        ``default_status``."""
        if status is None:
            status = type(self).default_status
        self.message = message
        self.status: Union[Status, int, None] = None if status is None \
            else _status_or_int(status)
        super().__init__(message if status is None else "%s [%s]" % (message, _name(status)))


class LibraryNotFoundError(DieselSimError, OSError):
    """The shared library could not be found or loaded (status None: there
    is no library to give one)."""


class InvalidArgumentError(DieselSimError, ValueError):
    """An argument was missing, out of range, not finite or inconsistent
    (DS_ERR_NULL, DS_ERR_INVALID)."""
    default_status = Status.ERR_INVALID


class UnknownNameError(InvalidArgumentError):
    """A stepper name, quantity name or id is not known (DS_ERR_UNKNOWN_NAME)."""
    default_status = Status.ERR_UNKNOWN_NAME


class VersionError(DieselSimError):
    """Options struct of unknown size (DS_ERR_VERSION), or a library whose
    version does not match the binding."""
    default_status = Status.ERR_VERSION


class OutOfMemoryError(DieselSimError, MemoryError):
    """DS_ERR_NOMEM."""
    default_status = Status.ERR_NOMEM


class StateError(DieselSimError):
    """Not allowed in the object's present state (DS_ERR_STATE), or the
    Python handle is closed."""
    default_status = Status.ERR_STATE


class SimulationError(DieselSimError):
    """The run failed: DS_ERR_SOLVER, DS_ERR_NONFINITE, DS_ERR_PHYSICS, and
    the subclasses below."""
    default_status = Status.ERR_SOLVER


class NotConvergedError(SimulationError):
    """A periodic run did not converge (DS_ERR_NOT_CONVERGED)."""
    default_status = Status.ERR_NOT_CONVERGED


class StallError(SimulationError):
    """The engine slowed below its stall speed [rpm] (DS_ERR_STALL)."""
    default_status = Status.ERR_STALL


class OverspeedError(SimulationError):
    """The engine ran above its overspeed limit [rpm] (DS_ERR_OVERSPEED)."""
    default_status = Status.ERR_OVERSPEED


class SurgeError(SimulationError):
    """A turbocharger stayed in compressor surge beyond its limit [s] (DS_ERR_SURGE)."""
    default_status = Status.ERR_SURGE


class InterruptError(SimulationError):
    """Engine.interrupt() stopped the call (DS_ERR_INTERRUPTED); the state of
    the last accepted step stays readable and the next advance goes on."""
    default_status = Status.ERR_INTERRUPTED


class BudgetError(SimulationError):
    """The call's budget (Engine.set_call_budget) ran out (DS_ERR_BUDGET); the
    state of the last accepted step stays readable and the next advance goes on."""
    default_status = Status.ERR_BUDGET


class IOFailedError(DieselSimError):
    """A file could not be written (DS_ERR_IO), e.g. the CSV recorder's."""
    default_status = Status.ERR_IO


class CallbackError(DieselSimError):
    """A callback asked to stop the run (DS_ERR_CALLBACK).  A callback that
    raises stops the run with its own exception instead."""
    default_status = Status.ERR_CALLBACK


_BY_STATUS: Dict[Union[Status, int], Type[DieselSimError]] = {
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
    Status.ERR_BUDGET: BudgetError,
}


def _status_or_int(status: Union[Status, int]) -> Union[Status, int]:
    try:
        return Status(status)
    except ValueError:
        return int(status)


def _name(status: Union[Status, int]) -> str:
    s = _status_or_int(status)
    return s.name if isinstance(s, Status) else "status %d" % s


def error_for_status(status: Union[Status, int], message: Optional[str]) -> DieselSimError:
    """The exception for a failing ``status`` (a Status or its number) with
    the library's ``message``."""
    cls = _BY_STATUS.get(_status_or_int(status), DieselSimError)
    return cls(message or "failed", status)
