# Type stubs of the public API. SI units throughout; leg angles in rad from the vertical,
# positive when the toe is ahead of the hip.
import enum
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import vibly as vibly

_Floats = Union[float, npt.ArrayLike]
_FloatArray = Union[np.float64, npt.NDArray[np.float64]]

class Outcome(enum.IntEnum):
    OK = 0
    REVERSES = 1
    DESCENDING_LIFTOFF = 2
    FALLS = 3
    NO_STANCE = 4
    NO_SOLUTION = 5
    INVALID_INPUT = 6
    ERROR = 7

class Phase(enum.IntEnum):
    FLIGHT = 0
    STANCE = 1

class Method:
    name: str
    reference: str
    options: dict[str, Any]

class ApexMapResult:
    shape: tuple[int, ...]
    outcome: Union[Outcome, npt.NDArray[np.uint8]]
    next_apex_x: _FloatArray
    next_apex_height: _FloatArray
    next_apex_speed: _FloatArray
    liftoff_vx: _FloatArray
    liftoff_vy: _FloatArray
    liftoff_angle: _FloatArray
    stance_time: _FloatArray
    max_compression: _FloatArray
    def names(self) -> npt.NDArray[np.object_]: ...
    def as_dict(self) -> dict[str, Any]: ...

class Trajectory:
    stride: npt.NDArray[np.uint64]
    phase: npt.NDArray[np.uint8]
    t: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    y: npt.NDArray[np.float64]
    vx: npt.NDArray[np.float64]
    vy: npt.NDArray[np.float64]
    toe_x: npt.NDArray[np.float64]
    def __len__(self) -> int: ...

class Simulation:
    t: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    apex_height: npt.NDArray[np.float64]
    apex_speed: npt.NDArray[np.float64]
    touchdown_angle: npt.NDArray[np.float64]
    stiffness: npt.NDArray[np.float64]
    outcome: npt.NDArray[np.uint8]
    final_apex: bool
    ended_with: Outcome
    trajectory: Optional[Trajectory]

class StancePath:
    outcome: Outcome
    fall_time: float
    toe_x: float
    t: npt.NDArray[np.float64]
    leg_length: npt.NDArray[np.float64]
    leg_angle: npt.NDArray[np.float64]
    leg_length_rate: npt.NDArray[np.float64]
    leg_angle_rate: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    y: npt.NDArray[np.float64]
    vx: npt.NDArray[np.float64]
    vy: npt.NDArray[np.float64]
    def __len__(self) -> int: ...

def apex_map(
    apex_height: _Floats,
    apex_speed: _Floats,
    touchdown_angle: _Floats,
    stiffness: _Floats,
    *,
    mass: _Floats = 1.0,
    leg_length: _Floats = 1.0,
    gravity: _Floats = 9.81,
    method: str = "exact",
    invalid: str = "raise",
    **method_options: Any,
) -> ApexMapResult: ...
def neutral_angle(
    apex_height: _Floats,
    apex_speed: _Floats,
    stiffness: _Floats,
    *,
    mass: _Floats = 1.0,
    leg_length: _Floats = 1.0,
    gravity: _Floats = 9.81,
    method: str = "exact",
    **method_options: Any,
) -> _FloatArray: ...
def simulate(
    apex_height: float,
    apex_speed: float,
    touchdown_angle: Union[float, Sequence[float], npt.NDArray[np.float64]],
    stiffness: Union[float, Sequence[float], npt.NDArray[np.float64]],
    *,
    strides: Optional[int] = None,
    mass: float = 1.0,
    leg_length: float = 1.0,
    gravity: float = 9.81,
    method: str = "exact",
    trajectory: bool = False,
    sample_dt: float = 0.005,
    **method_options: Any,
) -> Simulation: ...
def stance_path(
    apex_height: float,
    apex_speed: float,
    touchdown_angle: float,
    stiffness: float,
    *,
    samples: int = 100,
    mass: float = 1.0,
    leg_length: float = 1.0,
    gravity: float = 9.81,
    method: str = "exact",
    **method_options: Any,
) -> Optional[StancePath]: ...
def methods() -> list[Method]: ...
def outcome_names(codes: npt.ArrayLike) -> npt.NDArray[np.object_]: ...
