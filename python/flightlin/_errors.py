"""The exceptions of flightlin: ``Error`` and one subclass per kind of error
of the crate (``flightlin::Error``), plus ``InputError`` for the arguments of
a call.

``str(e)`` is the message the command line prints after ``flightlin: error:``
for the same input (so it names the command line's options: ``--speed`` is
``speed=``, ``--turn-rate`` is ``turn_rate=``). The fields of the crate's
error are attributes of the exception (``e.field``, ``e.reason``, ...).
"""

from __future__ import annotations

__all__ = [
    "Error",
    "FileError",
    "InvalidParameterError",
    "InputError",
    "OutOfRangeError",
    "TrimNotConvergedError",
    "SingularMassError",
    "EulerSingularityError",
    "MismatchError",
    "Interrupted",
]


class Error(Exception):
    """Every error flightlin raises (``flightlin::Error``)."""


class FileError(Error):
    """An aircraft or hand file that cannot be used: missing, unreadable,
    malformed, a misspelled or missing key, an implausible value
    (``Error::File``). Attributes: ``path``, ``reason`` (naming the key and
    line)."""

    path: str
    reason: str


class InvalidParameterError(Error, ValueError):
    """A non-physical or invalid parameter (``Error::InvalidParameter``), e.g.
    modes asked of a reference that does not decouple. Attributes: ``field``,
    ``reason``."""

    field: str
    reason: str


class InputError(InvalidParameterError):
    """Invalid arguments of a call: two exclusive flight conditions at once,
    a flight condition for a derivative aircraft, no speed for a nonlinear
    one, an unknown output or input name, a bad sweep range. The message is
    the command line's for the same options (``Error::InvalidParameter``
    raised by the argument checks). Attributes: ``field``, ``reason``."""


class OutOfRangeError(Error, ValueError):
    """A value outside the range where a model is defined: an airspeed at or
    below zero, an altitude outside the ISA table, a bank of 90 degrees, a
    non-finite linearization (``Error::OutOfRange``). Attributes: ``field``,
    ``value``, ``reason``."""

    field: str
    value: float
    reason: str


class TrimNotConvergedError(Error):
    """A trim that did not converge: below the minimum speed, beyond the
    maximum thrust, a control beyond its limit (``Error::TrimNotConverged``).
    Attributes: ``reason``, ``iterations``, ``residual`` (the largest scaled
    residual reached), ``worst_equation``."""

    reason: str
    iterations: int
    residual: float
    worst_equation: str


class SingularMassError(Error):
    """The generalized mass matrix ``M = dF/dx'`` is singular or too
    ill-conditioned for ``A = -M^-1 K``, e.g. an alpha-dot derivative
    cancelling the mass (``Error::SingularMass``). Attributes: ``condition``,
    ``cond`` (the 1-norm condition number estimate)."""

    condition: str
    cond: float


class EulerSingularityError(Error):
    """The 3-2-1 Euler kinematics cannot be inverted: a pitch angle at +-90
    degrees (``Error::EulerSingularity``). Attributes: ``theta``,
    ``cos_theta``."""

    theta: float
    cos_theta: float


class MismatchError(Error):
    """A hand linearization differs from the exact one
    (``Error::Mismatch``): raised by ``verify(..., raise_on_mismatch=True)``.
    Attribute: ``report``, the command line's report."""

    report: str


class Interrupted(Error):
    """A long computation stopped by an interrupt (``Error::Interrupted``).
    A sweep stopped by Ctrl-C raises the signal handler's exception
    (``KeyboardInterrupt``), whose ``__cause__`` is one of these saying how
    far it got. Attribute: ``what``."""

    what: str
