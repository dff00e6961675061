# The native module (crates/algobs-py/src/lib.rs, observer.rs); use the API of algobs/__init__.py instead.
from typing import List, Optional, Tuple, TypedDict

import numpy as np
import numpy.typing as npt

F64 = npt.NDArray[np.float64]
B = npt.NDArray[np.bool_]

class Spec(TypedDict):
    a: float
    b: float
    estimator: str
    window: float
    mu: Optional[float]
    input_model: str
    direction_threshold: float
    startup: Optional[float]

class Prep(TypedDict):
    time_scale: Optional[float]
    position_scale: Optional[float]
    input_scale: Optional[float]
    wrap: Optional[float]
    max_gap: Optional[float]
    on_bad_sample: str

def estimate(
    t: F64, position: F64, input: F64, spec: Spec, prep: Prep, exact: bool, precision: str,
    detect_steps: bool, step_threshold: Optional[float], min_step: float, two_sided: bool,
    auto_window: bool,
) -> Tuple[Tuple[F64, F64, F64, B, B], List[str], Optional[float]]: ...
def identify(
    t: F64, position: F64, input: F64, gain: Optional[float], mf_window: Optional[float], input_model_name: str,
    prep: Prep,
) -> Tuple[str, List[str]]: ...
def read_log(
    path: str, time_col: str, position_col: str, input_col: str, delimiter: Optional[str], on_bad_sample: str
) -> Tuple[F64, F64, F64]: ...
def simulate(
    a: float, b: float, mu: float, offset: float, rate: float, duration: float, noise: float, seed: int,
    initial_position: float, initial_velocity: float, amplitude: float, sine_frequency: Optional[float],
) -> List[F64]: ...

class Streamer:
    rows: int
    def __init__(self, spec: Spec, step: Optional[float], prep: Prep) -> None: ...
    def update(
        self, t: float, position: float, input: float
    ) -> Tuple[float, float, float, bool, bool, Optional[List[str]]]: ...
    def reset(self) -> None: ...
    def take_warnings(self) -> List[str]: ...
