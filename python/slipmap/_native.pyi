# The native module (python/src): flat float64 columns in, NumPy arrays out. Use the
# documented functions of the package instead; these are their engines.
from typing import Optional, Sequence

import numpy as np
import numpy.typing as npt

OUTCOMES: list[str]
FIELDS: list[str]
PAPER_MASS: float
PAPER_LEG_LENGTH: float
PAPER_GRAVITY: float

_RowError = Optional[tuple[int, str]]

def methods() -> list[tuple[str, str, str]]: ...
def apex_map(
    method: str, options: str, columns7: Sequence[npt.NDArray[np.float64]]
) -> tuple[npt.NDArray[np.uint8], npt.NDArray[np.float64], _RowError]: ...
def neutral_angle(
    method: str, options: str, columns6: Sequence[npt.NDArray[np.float64]]
) -> tuple[npt.NDArray[np.float64], _RowError]: ...
def simulate(
    method: str,
    options: str,
    apex_height: float,
    apex_speed: float,
    touchdown_angles: Sequence[float],
    stiffnesses: Sequence[float],
    mass: float,
    leg_length: float,
    gravity: float,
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
    samples: int,
) -> dict: ...
