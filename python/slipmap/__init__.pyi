# Type stubs of the public API. SI units throughout; leg angles in rad from the vertical,
# positive when the toe is ahead of the hip.
import enum
import os
from typing import Any, Literal, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import vibly as vibly

_Floats = Union[float, npt.ArrayLike]
_FloatArray = Union[np.float64, npt.NDArray[np.float64]]
_PerStride = Union[float, Sequence[float], npt.NDArray[np.float64]]
_Liftoff = Literal["rest-length", "zero-force"]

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

class StrideEnd(enum.IntEnum):
    APEX = 0
    FALLS = 1
    TRIPS = 2
    LEG_NOT_PLACED = 3
    NO_STANCE = 4
    DESCENDING_LIFTOFF = 5
    REVERSES = 6
    NO_SOLUTION = 7

class Aim(enum.IntEnum):
    NONE = 0
    REACHED = 1
    UNREACHABLE = 2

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
    energy_input: npt.NDArray[np.float64]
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
    damping: Optional[_Floats] = None,
    damping_ratio: Optional[_Floats] = None,
    energy_input: _Floats = 0.0,
    liftoff: _Liftoff = "rest-length",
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
    damping: Optional[_Floats] = None,
    damping_ratio: Optional[_Floats] = None,
    energy_input: _Floats = 0.0,
    liftoff: _Liftoff = "rest-length",
    method: str = "exact",
    **method_options: Any,
) -> _FloatArray: ...
def simulate(
    apex_height: float,
    apex_speed: float,
    touchdown_angle: _PerStride,
    stiffness: _PerStride,
    *,
    strides: Optional[int] = None,
    mass: float = 1.0,
    leg_length: float = 1.0,
    gravity: float = 9.81,
    damping: Optional[float] = None,
    damping_ratio: Optional[float] = None,
    energy_input: _PerStride = 0.0,
    liftoff: _Liftoff = "rest-length",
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
    damping: Optional[float] = None,
    damping_ratio: Optional[float] = None,
    energy_input: float = 0.0,
    liftoff: _Liftoff = "rest-length",
    method: str = "exact",
    **method_options: Any,
) -> Optional[StancePath]: ...
def methods() -> list[Method]: ...
def outcome_names(codes: npt.ArrayLike) -> npt.NDArray[np.object_]: ...

class FixedPoints:
    shape: tuple[int, ...]
    count: Union[np.int64, npt.NDArray[np.int64]]
    cell: npt.NDArray[np.uint64]
    apex_height: npt.NDArray[np.float64]
    apex_speed: npt.NDArray[np.float64]
    residual: npt.NDArray[np.float64]
    multiplier: npt.NDArray[np.float64]
    multiplier_error: npt.NDArray[np.float64]
    stable: npt.NDArray[np.bool_]
    @property
    def index(self) -> tuple[npt.NDArray[np.intp], ...]: ...
    def of(self, *index: int) -> FixedPoints: ...
    def lowest_stable(self, field: str = "apex_height") -> _FloatArray: ...
    def __len__(self) -> int: ...

class StabilityGrid:
    stiffness: npt.NDArray[np.float64]
    angle_of_attack_deg: npt.NDArray[np.float64]
    touchdown_angle: npt.NDArray[np.float64]
    energy: float
    survived_strides: npt.NDArray[np.int64]
    gaits: FixedPoints
    @property
    def shape(self) -> tuple[int, int]: ...
    @property
    def stable(self) -> npt.NDArray[np.bool_]: ...
    @property
    def stable_apex_height(self) -> npt.NDArray[np.float64]: ...
    @property
    def stable_multiplier(self) -> npt.NDArray[np.float64]: ...

class Viability:
    states: npt.NDArray[np.float64]
    touchdown_angle: npt.NDArray[np.float64]
    energy: float
    failed: npt.NDArray[np.bool_]
    failure: npt.NDArray[np.str_]
    next_state: npt.NDArray[np.float64]
    next_bin: npt.NDArray[np.int64]
    viable: npt.NDArray[np.bool_]
    viable_states: npt.NDArray[np.bool_]
    measure: npt.NDArray[np.float64]

class Terrain:
    first_level: float
    step_x: npt.NDArray[np.float64]
    step_height: npt.NDArray[np.float64]
    def __init__(self, first_level: float = 0.0, steps: npt.ArrayLike = ()) -> None: ...
    @classmethod
    def random(
        cls,
        roughness: float,
        *,
        seed: int = 1,
        keys: Sequence[int] = (0, 0),
        step_length: tuple[float, float] = (0.5, 1.5),
        run_up: float = 1.0,
        length: float = 100.0,
        leg_length: float = 1.0,
    ) -> Terrain: ...
    @classmethod
    def from_csv(cls, path: Union[str, os.PathLike[str]]) -> Terrain: ...
    def height_at(self, x: _Floats) -> _FloatArray: ...

class Trial:
    t: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    apex_height: npt.NDArray[np.float64]
    ground_under_apex: npt.NDArray[np.float64]
    apex_speed: npt.NDArray[np.float64]
    touchdown_angle: npt.NDArray[np.float64]
    landing_level: npt.NDArray[np.float64]
    toe_x: npt.NDArray[np.float64]
    aim: npt.NDArray[np.uint8]
    predicted_miss: npt.NDArray[np.float64]
    model_evaluations: npt.NDArray[np.uint32]
    end: npt.NDArray[np.uint8]
    next_apex_height: npt.NDArray[np.float64]
    apex_height_error: npt.NDArray[np.float64]
    decision_seconds: npt.NDArray[np.float64]
    controller: str
    survived: int
    outcome: str
    rms_error: Optional[float]
    reachable_rms_error: Optional[float]
    reachable_apexes: int
    unreachable: int
    total_model_evaluations: int
    def ends(self) -> npt.NDArray[np.str_]: ...
    def __len__(self) -> int: ...

def apex_energy(
    apex_height: _Floats,
    apex_speed: _Floats,
    *,
    mass: _Floats = 1.0,
    gravity: _Floats = 9.81,
) -> _FloatArray: ...
def fixed_points(
    touchdown_angle: _Floats,
    stiffness: _Floats,
    *,
    energy: Optional[_Floats] = None,
    apex_speed: Optional[_Floats] = None,
    max_height: Optional[_Floats] = None,
    mass: _Floats = 1.0,
    leg_length: _Floats = 1.0,
    gravity: _Floats = 9.81,
    method: str = "exact",
    scan_points: int = 64,
    height_tolerance: float = 1e-13,
    derivative_step: float = 4e-3,
    **method_options: Any,
) -> FixedPoints: ...
def stability_grid(
    stiffness: npt.ArrayLike,
    angle_of_attack_deg: npt.ArrayLike,
    apex_height: float,
    apex_speed: float,
    *,
    mass: float = 1.0,
    leg_length: float = 1.0,
    gravity: float = 9.81,
    method: str = "exact",
    survival_limit: int = 24,
    backwards_is_failure: bool = True,
    scan_points: int = 64,
    height_tolerance: float = 1e-13,
    derivative_step: float = 4e-3,
    **method_options: Any,
) -> StabilityGrid: ...
def viability(
    states: npt.ArrayLike,
    touchdown_angle: npt.ArrayLike,
    energy: float,
    stiffness: float,
    *,
    mass: float = 1.0,
    leg_length: float = 1.0,
    gravity: float = 9.81,
    method: str = "exact",
    backwards_is_failure: bool = True,
    **method_options: Any,
) -> Viability: ...
def run_trial(
    apex_height: float,
    apex_speed: float,
    stiffness: float,
    *,
    controller: Union[str, Mapping[str, Any]] = "fixed-angle",
    terrain: Optional[Terrain] = None,
    strides: int = 100,
    target_height: Optional[float] = None,
    target_speed: Optional[float] = None,
    mass: float = 1.0,
    leg_length: float = 1.0,
    gravity: float = 9.81,
    method: str = "exact",
    **method_options: Any,
) -> Trial: ...
