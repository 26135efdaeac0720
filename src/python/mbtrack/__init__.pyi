from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

from . import ball as ball

CameraLike = Union[dict[str, Any], str]
HandSpecLike = Union[None, dict[str, Any], str]

class Sequence:
    """An RGB-D sequence folder; seq[i] is (depth uint16[H, W] mm, color uint8[H, W, 3] or None)."""
    @property
    def camera(self) -> dict[str, Any]: ...
    @property
    def has_color(self) -> bool: ...
    @property
    def first_index(self) -> int: ...
    @property
    def groundtruth_path(self) -> Optional[str]: ...
    def __len__(self) -> int: ...
    def __getitem__(
        self, i: int
    ) -> tuple[npt.NDArray[np.uint16], Optional[npt.NDArray[np.uint8]]]: ...

def read_sequence(path: str, format: str = "mbtrack") -> Sequence: ...

class Hand:
    """One hand's pose in a frame."""
    @property
    def side(self) -> str: ...
    @property
    def status(self) -> str: ...
    @property
    def keypoints_mm(self) -> npt.NDArray[np.float64]: ...  # (21, 3)
    @property
    def params(self) -> npt.NDArray[np.float64]: ...  # (27,)
    @property
    def fit(self) -> dict[str, float]: ...

class TrackResult:
    """One frame's outcome of HandTracker.track."""
    @property
    def frame(self) -> int: ...
    @property
    def status(self) -> str: ...
    @property
    def has_pose(self) -> bool: ...
    @property
    def objective(self) -> float: ...
    @property
    def keypoints_mm(self) -> Optional[npt.NDArray[np.float64]]: ...  # (21 * hands, 3)
    @property
    def hands(self) -> list[Hand]: ...
    @property
    def skin_ms(self) -> float: ...
    @property
    def segmentation_ms(self) -> float: ...
    @property
    def search_ms(self) -> float: ...
    def to_json(self) -> str: ...

class HandTracker:
    """`mbtrack track --init auto` with its defaults, one frame at a time."""
    def __init__(
        self,
        camera: CameraLike,
        hands: int = 1,
        side: str = "right",
        seed: int = 1,
        threads: int = 0,
        *,
        view: str = "facing",
        hand_spec: HandSpecLike = None,
        depth_only: bool = False,
    ) -> None: ...
    def track(
        self,
        depth: npt.NDArray[Any],
        color: Optional[npt.NDArray[np.uint8]] = None,
        frame: Optional[int] = None,
    ) -> TrackResult: ...
    def set_pose(self, params: Any) -> None: ...
    @property
    def hands(self) -> int: ...

def render(
    params: Any, camera: CameraLike, side: str = "right", hand_spec: HandSpecLike = None
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.uint8]]: ...
