"""Type stubs of the extension module flightlin._flightlin (PyO3); the
docstrings are those of the compiled module (help(flightlin.Aircraft))."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "__version__",
    "load",
    "default_aircraft",
    "verify",
    "Aircraft",
    "Linearization",
    "System",
    "Trim",
    "Mode",
    "TransferFunction",
    "Mismatch",
]

_Float64Array = npt.NDArray[np.float64]
_Complex128Array = npt.NDArray[np.complex128]
_Range = Union[float, Tuple[float, float, int], Sequence[float]]
_PathLike = Union[str, "os.PathLike[str]"]

@final
class System:
    """One linear model with its names; matrices are new float64 arrays."""

    @property
    def name(self) -> str: ...
    @property
    def rows(self) -> List[str]: ...
    @property
    def states(self) -> List[str]: ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def outputs(self) -> List[str]: ...
    @property
    def state_units(self) -> List[str]: ...
    @property
    def input_units(self) -> List[str]: ...
    @property
    def output_units(self) -> List[str]: ...
    @property
    def M(self) -> _Float64Array: ...
    @property
    def K(self) -> _Float64Array: ...
    @property
    def U(self) -> _Float64Array: ...
    @property
    def A(self) -> _Float64Array: ...
    @property
    def B(self) -> _Float64Array: ...
    @property
    def C(self) -> _Float64Array: ...
    @property
    def D(self) -> _Float64Array: ...
    @property
    def eigenvalues(self) -> _Complex128Array: ...
    def to_control(self) -> Any:
        """A control.StateSpace (python-control imported here)."""
    def tf(self, output: str, input: str, *, full: bool = False) -> TransferFunction: ...

@final
class Linearization:
    """The full model (its matrices are attributes of this object) and the
    chapter's forms when the reference decouples."""

    @property
    def full(self) -> System: ...
    @property
    def longitudinal(self) -> Optional[System]: ...
    @property
    def lateral(self) -> Optional[System]: ...
    @property
    def chapter(self) -> Optional[Dict[str, System]]: ...
    @property
    def decouples(self) -> bool: ...
    @property
    def max_coupling(self) -> Optional[float]: ...
    @property
    def trim(self) -> Optional[Trim]: ...
    @property
    def aircraft(self) -> str: ...
    @property
    def model(self) -> str: ...
    @property
    def rows(self) -> List[str]: ...
    @property
    def states(self) -> List[str]: ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def outputs(self) -> List[str]: ...
    @property
    def M(self) -> _Float64Array: ...
    @property
    def K(self) -> _Float64Array: ...
    @property
    def U(self) -> _Float64Array: ...
    @property
    def A(self) -> _Float64Array: ...
    @property
    def B(self) -> _Float64Array: ...
    @property
    def C(self) -> _Float64Array: ...
    @property
    def D(self) -> _Float64Array: ...
    @property
    def eigenvalues(self) -> _Complex128Array: ...
    def to_control(self) -> Any:
        """A control.StateSpace of the full model (python-control imported here)."""
    def tf(self, output: str, input: str, *, full: bool = False) -> TransferFunction: ...

@final
class Trim:
    """A trimmed flight condition of a nonlinear aircraft."""

    @property
    def state(self) -> Dict[str, float]: ...
    @property
    def controls(self) -> Dict[str, float]: ...
    @property
    def alpha(self) -> float: ...
    @property
    def beta(self) -> float: ...
    @property
    def airspeed(self) -> float: ...
    @property
    def altitude(self) -> float: ...
    @property
    def rho(self) -> float: ...
    @property
    def residuals(self) -> Dict[str, float]: ...
    @property
    def max_residual(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def controls_at_limit(self) -> List[str]: ...
    @property
    def steady(self) -> bool: ...
    @property
    def condition(self) -> str: ...
    @property
    def reference(self) -> Dict[str, float]: ...
    @property
    def one_sided(self) -> List[str]: ...
    def linearize(self, *, twelve_state: bool = False, outputs: Optional[Sequence[str]] = None) -> Linearization: ...

@final
class Mode:
    """A mode of motion named by its physics."""

    @property
    def name(self) -> str: ...
    @property
    def group(self) -> str: ...
    @property
    def eigenvalue(self) -> complex: ...
    @property
    def wn(self) -> float: ...
    @property
    def zeta(self) -> float: ...
    @property
    def period(self) -> Optional[float]: ...
    @property
    def t_half(self) -> Optional[float]: ...
    @property
    def normalized_on(self) -> str: ...
    @property
    def shape(self) -> Dict[str, Tuple[float, float]]: ...

@final
class TransferFunction:
    """A SISO transfer function output(s)/input(s)."""

    @property
    def output(self) -> str: ...
    @property
    def input(self) -> str: ...
    @property
    def output_unit(self) -> str: ...
    @property
    def input_unit(self) -> str: ...
    @property
    def num(self) -> _Float64Array: ...
    @property
    def den(self) -> _Float64Array: ...
    @property
    def zeros(self) -> _Complex128Array: ...
    @property
    def poles(self) -> _Complex128Array: ...
    @property
    def gain(self) -> float: ...
    @property
    def relative_degree(self) -> Optional[int]: ...
    @property
    def static_gain(self) -> Optional[float]: ...
    @property
    def states(self) -> List[str]: ...
    @property
    def cancelled(self) -> List[str]: ...
    def to_control(self) -> Any:
        """A control.TransferFunction (python-control imported here)."""

@final
class Mismatch:
    """One entry of a hand linearization that differs from the exact one."""

    @property
    def matrix(self) -> str: ...
    @property
    def row(self) -> int: ...
    @property
    def col(self) -> int: ...
    @property
    def row_name(self) -> str: ...
    @property
    def col_name(self) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def hand(self) -> float: ...
    @property
    def exact(self) -> float: ...
    @property
    def conditions(self) -> List[str]: ...
    @property
    def errata(self) -> List[str]: ...

@final
class Aircraft:
    """A derivative aircraft or a nonlinear aircraft."""

    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def source(self) -> str: ...
    def linearize(
        self,
        speed: Optional[float] = None,
        altitude: Optional[float] = None,
        *,
        gamma: Optional[float] = None,
        turn_rate: Optional[float] = None,
        bank: Optional[float] = None,
        load_factor: Optional[float] = None,
        pull_up: Optional[float] = None,
        sideslip: Optional[float] = None,
        zero_sideslip: bool = False,
        twelve_state: bool = False,
        outputs: Optional[Sequence[str]] = None,
    ) -> Linearization: ...
    def trim(
        self,
        speed: float,
        altitude: float,
        *,
        gamma: Optional[float] = None,
        turn_rate: Optional[float] = None,
        bank: Optional[float] = None,
        load_factor: Optional[float] = None,
        pull_up: Optional[float] = None,
        sideslip: Optional[float] = None,
        zero_sideslip: bool = False,
    ) -> Trim: ...
    def modes(
        self,
        speed: Optional[float] = None,
        altitude: Optional[float] = None,
        *,
        gamma: Optional[float] = None,
        turn_rate: Optional[float] = None,
        bank: Optional[float] = None,
        load_factor: Optional[float] = None,
        pull_up: Optional[float] = None,
        sideslip: Optional[float] = None,
        zero_sideslip: bool = False,
        twelve_state: bool = False,
    ) -> List[Mode]: ...
    def tf(
        self,
        output: str,
        input: str,
        *,
        full: bool = False,
        speed: Optional[float] = None,
        altitude: Optional[float] = None,
        gamma: Optional[float] = None,
        turn_rate: Optional[float] = None,
        bank: Optional[float] = None,
        load_factor: Optional[float] = None,
        pull_up: Optional[float] = None,
        sideslip: Optional[float] = None,
        zero_sideslip: bool = False,
    ) -> TransferFunction: ...
    def sweep(self, speed: _Range, altitude: _Range, *, cold: bool = False) -> Dict[str, npt.NDArray[Any]]: ...

def load(
    path: _PathLike,
    set: Optional[Mapping[str, float]] = None,
    jsbsim_root: Optional[_PathLike] = None,
) -> Aircraft:
    """Read an aircraft file: derivative (.toml, .json), build-up (.toml) or
    JSBSim (.xml); `set` and `jsbsim_root` (JSBSim only) as --set and
    --jsbsim-root."""
def default_aircraft() -> Aircraft: ...
def verify(
    hand: Union[_PathLike, Dict[str, Any]],
    *,
    samples: int = 20,
    raise_on_mismatch: bool = False,
) -> List[Mismatch]: ...
