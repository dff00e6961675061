# Type stubs of the algobs package (the API of __init__.py; the native module: _algobs.pyi).
from os import PathLike
from typing import Any, Dict, Iterator, List, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
PAPER_A: float
PAPER_B: float
PAPER_MU: float

ArrayLike = Union[npt.ArrayLike, Sequence[float]]
EstimatorName = Literal["finite-memory", "algebraic", "backward-difference"]
InputModelName = Literal["smooth", "hold"]
BadSampleName = Literal["error", "restart"]
F64 = npt.NDArray[np.float64]

class AlgobsWarning(UserWarning): ...

class EstimateResult:
    velocity: F64
    acceleration: F64
    disturbance: F64
    ready: npt.NDArray[np.bool_]
    restarted: npt.NDArray[np.bool_]
    warnings: List[str]
    window: Optional[float]
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, np.ndarray]: ...

def estimate(
    t: ArrayLike,
    position: ArrayLike,
    input: ArrayLike,
    *,
    a: float,
    b: float,
    estimator: EstimatorName = ...,
    window: Union[float, str, None] = ...,
    mu: Optional[float] = ...,
    input_model: InputModelName = ...,
    direction_threshold: float = ...,
    startup: Optional[float] = ...,
    time_scale: Optional[float] = ...,
    position_scale: Optional[float] = ...,
    input_scale: Optional[float] = ...,
    wrap: Optional[float] = ...,
    max_gap: Optional[float] = ...,
    on_bad_sample: BadSampleName = ...,
    exact: bool = ...,
    precision: Literal["f64", "f32"] = ...,
    detect_steps: bool = ...,
    step_threshold: Optional[float] = ...,
    min_step: float = ...,
    two_sided: bool = ...,
) -> EstimateResult: ...
def estimate_frame(df: Any, *, time: str = ..., position: str = ..., input: str = ..., **options: Any) -> Any: ...

class Identification:
    a: float
    b: float
    coulomb: Optional[float]
    offset: Optional[float]
    coulomb_plus_offset: Optional[float]
    a_std: float
    b_std: float
    coulomb_std: Optional[float]
    offset_std: Optional[float]
    std: Dict[str, Optional[float]]
    per_direction: Optional[Dict[str, Any]]
    physical: Optional[Dict[str, Optional[float]]]
    physical_std: Optional[Dict[str, Optional[float]]]
    gain: Optional[float]
    relative_residual: float
    residual_rms: float
    windows: int
    direction_fractions: Dict[str, float]
    note: Optional[str]
    units: Dict[str, str]
    warnings: List[str]
    def to_dict(self) -> Dict[str, Any]: ...

def identify(
    t: ArrayLike,
    position: ArrayLike,
    input: ArrayLike,
    *,
    gain: Optional[float] = ...,
    mf_window: Optional[float] = ...
    input_model: InputModelName = ...,
    time_scale: Optional[float] = ...,
    position_scale: Optional[float] = ...,
    input_scale: Optional[float] = ...,
    wrap: Optional[float] = ...,
    max_gap: Optional[float] = ...,
    on_bad_sample: BadSampleName = ...,
) -> Identification: ...

class Log:
    t: F64
    position: F64
    input: F64
    path: Optional[str]
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[F64]: ...
    def to_dict(self) -> Dict[str, F64]: ...

def read_log(
    path: Union[str, "PathLike[str]"],
    *,
    time_col: str = ...,
    position_col: str = ...,
    input_col: str = ...,
    delimiter: Optional[str] = ...,
    on_bad_sample: BadSampleName = ...,
    input_model: InputModelName = ...,
) -> Log: ...

class Simulation:
    t: F64
    theta: F64
    omega: F64
    alpha: F64
    input: F64
    measured: F64
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, F64]: ...
    def to_csv(self, path: Any, truth: bool = ...) -> None: ...

def simulate(
    *,
    a: float = ...,
    b: float = ...,
    mu: float = ...,
    offset: float = ...,
    rate: float = ...,
    duration: float = ...,
    noise: float = ...,
    seed: int = ...,
    initial_position: float = ...,
    initial_velocity: float = ...,
    amplitude: float = ...,
    sine_frequency: Optional[float] = ...,
) -> Simulation: ...

class Estimate:
    velocity: float
    acceleration: float
    disturbance: float
    restarted: bool
    def __iter__(self) -> Iterator[float]: ...
    def to_dict(self) -> Dict[str, float]: ...

class _Streaming:
    def __init__(
        self,
        *,
        a: float,
        b: float,
        window: float = ...,
        step: Optional[float] = ...,
        mu: Optional[float] = ...,
        input_model: InputModelName = ...,
        direction_threshold: float = ...,
        startup: Optional[float] = ...,
        time_scale: Optional[float] = ...,
        position_scale: Optional[float] = ...,
        input_scale: Optional[float] = ...,
        wrap: Optional[float] = ...,
        max_gap: Optional[float] = ...,
        on_bad_sample: BadSampleName = ...,
    ) -> None: ...
    def update(self, t: float, position: float, input: float) -> Optional[Estimate]: ...
    def reset(self) -> None: ...
    @property
    def rows(self) -> int: ...

class FiniteMemoryObserver(_Streaming): ...
class GrowingWindowObserver(_Streaming): ...
class AlgebraicObserver(_Streaming): ...
class BackwardDifference(_Streaming): ...
