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

class MultiViewSequence:
    """A multi-view folder; seq[i] is (colors: list of uint8[H, W, 3], depths: list of uint16[H, W] or None)."""
    @property
    def cameras(self) -> list[dict[str, Any]]: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def views(self) -> list[int]: ...
    @property
    def has_depth(self) -> bool: ...
    @property
    def groundtruth_path(self) -> Optional[str]: ...
    def __len__(self) -> int: ...
    def __getitem__(
        self, i: int
    ) -> tuple[list[npt.NDArray[np.uint8]], Optional[list[npt.NDArray[np.uint16]]]]: ...

def read_multiview(path: str, views: Optional[list[int]] = None) -> MultiViewSequence: ...

class HandObjectResult:
    """One multiframe's outcome of HandObjectTracker (world frame, mm)."""
    @property
    def frame(self) -> int: ...
    @property
    def status(self) -> str: ...
    @property
    def keypoints_mm(self) -> Optional[npt.NDArray[np.float64]]: ...  # (21, 3); None without a pose
    @property
    def params(self) -> npt.NDArray[np.float64]: ...  # (27 + 7 + sizes,); empty without a pose
    @property
    def object(self) -> Optional[dict[str, Any]]: ...  # type, world_from_object (4, 4), size_mm
    @property
    def objective(self) -> float: ...
    @property
    def terms(self) -> dict[str, Any]: ...  # skin, edge, depth, penalty, total; skin_per_view: list[float]
    @property
    def cues_ms(self) -> float: ...
    @property
    def search_ms(self) -> float: ...
    def to_json(self) -> str: ...

class HandObjectTracker:
    """The multi-view hand-object tracker of `mbtrack track` on a multi-view folder."""
    def __init__(
        self,
        cameras: Union[list[dict[str, Any]], str],
        object: Optional[str] = "cuboid",
        side: str = "right",
        seed: int = 1,
        threads: int = 0,
        *,
        cues: str = "color",
        hand_spec: HandSpecLike = None,
        reinit_after: int = 3,
        lost_skin_term: Optional[float] = None,
        doubtful_skin_term: Optional[float] = None,
        particles: int = 64,
        generations: int = 40,
    ) -> None: ...
    def set_pose(
        self, hand_params: Any, world_from_object: Any = None, size_mm: Optional[list[float]] = None
    ) -> None: ...
    def initialize(
        self,
        colors: list[npt.NDArray[np.uint8]],
        depths: Optional[list[npt.NDArray[Any]]] = None,
        frame: Optional[int] = None,
    ) -> HandObjectResult: ...
    def track(
        self,
        colors: list[npt.NDArray[np.uint8]],
        depths: Optional[list[npt.NDArray[Any]]] = None,
        frame: Optional[int] = None,
    ) -> HandObjectResult: ...
    @property
    def num_params(self) -> int: ...
    @property
    def object(self) -> Optional[str]: ...

def render(
    params: Any, camera: CameraLike, side: str = "right", hand_spec: HandSpecLike = None
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.uint8]]: ...
