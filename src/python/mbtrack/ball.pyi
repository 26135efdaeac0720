from typing import Any

import numpy as np
import numpy.typing as npt

def fit(
    times_s: npt.ArrayLike,
    positions_m: npt.ArrayLike,
    *,
    seed: int = 1,
    threads: int = 0,
    population: int = 36,
    generations: int = 600,
    restarts: int = 2,
    radius_m: float = 0.02,
    mass_kg: float = 0.0027,
    table_z_m: float = 0.0,
    time_limit_s: float = 10.0,
) -> dict[str, Any]: ...
def read_observations(
    path: str, format: str = "auto"
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
