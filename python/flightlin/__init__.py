"""flightlin: rigid-aircraft flight dynamics, from Python.

Trims, exact dual-number linearization (``M x' + K x = U u``, ``A``, ``B``;
``C``, ``D`` of the outputs), the chapter's decoupled forms, modes, transfer
functions and envelope sweeps of the flightlin crate, with the same numbers
as the ``flightlin`` command line (bit for bit). Matrices are numpy
``float64`` arrays, eigenvalues ``complex128``; ``to_control()`` gives
python-control systems. SI units and radians throughout.

>>> import flightlin
>>> navion = flightlin.default_aircraft()
>>> lin = navion.linearize()
>>> lin.A.shape
(9, 9)

The guide is docs/python.md in the repository.
"""

from __future__ import annotations

from typing import Any, Mapping

from ._errors import (
    EulerSingularityError,
    Error,
    FileError,
    InputError,
    Interrupted,
    InvalidParameterError,
    MismatchError,
    OutOfRangeError,
    SingularMassError,
    TrimNotConvergedError,
)
from ._flightlin import (
    Aircraft,
    Linearization,
    Mismatch,
    Mode,
    System,
    TransferFunction,
    Trim,
    __version__,
    default_aircraft,
    load,
    verify,
)

__all__ = [
    "Aircraft",
    "Linearization",
    "Mismatch",
    "Mode",
    "System",
    "TransferFunction",
    "Trim",
    "default_aircraft",
    "load",
    "verify",
    "to_pandas",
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
    "__version__",
]


def to_pandas(result: Mapping[str, Any]) -> Any:
    """A ``pandas.DataFrame`` of a sweep's result (``Aircraft.sweep()``), one
    row per grid point and the columns in the CSV's order.

    pandas is imported here, only when asked for; ImportError says how to
    install it when it is missing.
    """
    try:
        import pandas  # type: ignore[import-untyped]
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "to_pandas() needs pandas, which could not be imported; install it with `pip install pandas`"
        ) from e
    if not isinstance(result, Mapping):
        reason = "expected the dict of columns of Aircraft.sweep()"
        err = InputError(f"invalid parameter `result`: {reason}")
        err.field, err.reason = "result", reason
        raise err
    return pandas.DataFrame({k: result[k] for k in result})
