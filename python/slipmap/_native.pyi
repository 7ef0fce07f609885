# The native module (python/src): flat float64 columns in, NumPy arrays out. Use the
# documented functions of the package instead; these are their engines.
from typing import Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

OUTCOMES: list[str]
FIELDS: list[str]
PAPER_MASS: float
PAPER_LEG_LENGTH: float
PAPER_GRAVITY: float
LIFTOFF_RULES: list[str]
FAILURES: list[str]
STRIDE_ENDS: list[str]
SCAN_POINTS: int
HEIGHT_TOLERANCE: float
DERIVATIVE_STEP: float
SURVIVAL_LIMIT: int

_RowError = Optional[tuple[int, str]]
# The leg's losses: damping, damping_ratio (None when not given; for the row-wise functions
# only whether each is given), energy_input and liftoff.
_Losses = dict[str, Union[None, float, str]]

def methods() -> list[tuple[str, str, str]]: ...
def apex_map(
    method: str, options: str, columns10: Sequence[npt.NDArray[np.float64]], losses: _Losses
) -> tuple[npt.NDArray[np.uint8], npt.NDArray[np.float64], _RowError]: ...
def neutral_angle(
    method: str, options: str, columns9: Sequence[npt.NDArray[np.float64]], losses: _Losses
) -> tuple[npt.NDArray[np.float64], _RowError]: ...
def simulate(
    method: str,
    options: str,
    apex_height: float,
    apex_speed: float,
    touchdown_angles: Sequence[float],
    stiffnesses: Sequence[float],
    energy_inputs: Sequence[float],
    mass: float,
    leg_length: float,
    gravity: float,
    losses: _Losses,
    sample_dt: Optional[float] = None,
) -> dict: ...
def stance_path(
    method: str,
    options: str,
    apex_height: float,
    apex_speed: float,
    touchdown_angle: float,
    stiffness: float,
    mass: float,
    leg_length: float,
    gravity: float,
    losses: _Losses,
    samples: int,
) -> dict: ...
def apex_energy(
    columns4: Sequence[npt.NDArray[np.float64]],
) -> tuple[npt.NDArray[np.float64], _RowError]: ...
def fixed_points(
    method: str,
    options: str,
    columns7: Sequence[npt.NDArray[np.float64]],
    at_speed: bool,
    scan_points: int,
    height_tolerance: float,
    derivative_step: float,
) -> tuple[dict, _RowError]: ...
def stability_grid(
    method: str,
    options: str,
    stiffness: Sequence[float],
    angle_of_attack_deg: Sequence[float],
    apex_height: float,
    apex_speed: float,
    mass: float,
    leg_length: float,
    gravity: float,
    scan_points: int,
    height_tolerance: float,
    derivative_step: float,
    survival_limit: int,
    backwards_is_failure: bool,
) -> dict: ...
def viability(
    method: str,
    options: str,
    states: Sequence[float],
    actions: Sequence[float],
    energy: float,
    stiffness: float,
    mass: float,
    leg_length: float,
    gravity: float,
    backwards_is_failure: bool,
) -> dict: ...
def check_terrain(first_level: float, edges: Sequence[float], levels: Sequence[float]) -> None: ...
def read_terrain(path: str) -> tuple[float, list[float], list[float]]: ...
def random_terrain(
    roughness: float,
    shortest_step: float,
    longest_step: float,
    run_up: float,
    length: float,
    leg_length: float,
    seed: int,
    keys: Sequence[int],
) -> tuple[float, list[float], list[float]]: ...
def run_trial(
    method: str,
    options: str,
    controller: str,
    apex_height: float,
    apex_speed: float,
    stiffness: float,
    mass: float,
    leg_length: float,
    gravity: float,
    first_level: float,
    edges: Sequence[float],
    levels: Sequence[float],
    strides: int,
    target: str,
    target_value: float,
) -> dict: ...
