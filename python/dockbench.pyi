"""Type stubs for the dockbench module (python/dockbench_module.cpp).

Frames and units are in the names: R_cam_station and t_cam_station_mm map
station points (mm) into the camera frame (x right, y down, z forward);
pixels_px are (u, v). Every function raises ValueError with a one-line
message on bad input.
"""
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

class Camera:
    name: str
    width_px: int
    height_px: int
    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float
    @property
    def distortion(self) -> List[float]: ...
    @property
    def port(self) -> str: ...  # "none", "flat", "dome"
    @staticmethod
    def load(path: str) -> "Camera": ...
    @staticmethod
    def pinhole(focal_px: float, width_px: int, height_px: int) -> "Camera": ...
    def project(self, points_in_cam_mm: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """(N, 3) camera-frame points (mm) to (N, 2) pixels_px; NaN rows where not projectable."""
    def to_ros_yaml(self) -> str: ...

class Layout:
    name: str
    @property
    def ids(self) -> List[int]: ...
    @property
    def positions_in_station_mm(self) -> npt.NDArray[np.float64]: ...  # (N, 3)
    @staticmethod
    def load(path: str) -> "Layout": ...
    @staticmethod
    def from_positions(positions_in_station_mm: npt.ArrayLike,
                       ids: Optional[Sequence[int]] = None, name: str = "") -> "Layout": ...
    def to_yaml(self) -> str: ...
    def __len__(self) -> int: ...

class Candidate:
    R_cam_station: npt.NDArray[np.float64]     # (3, 3)
    t_cam_station_mm: npt.NDArray[np.float64]  # (3,)
    cost: float    # half the sum of squared residuals (px^2); NaN for OpenCV's solvers
    rms_px: float
    origin: str

class PoseResult:
    status: str    # "ok", "too_few_points", "inconsistent_fit", ...
    ok: bool
    message: str
    solver: str
    candidates: List[Candidate]  # best first
    R_cam_station: Optional[npt.NDArray[np.float64]]
    t_cam_station_mm: Optional[npt.NDArray[np.float64]]
    ypr_deg: Optional[npt.NDArray[np.float64]]
    covariance: Optional[npt.NDArray[np.float64]]  # (6, 6): rotation tangent (rad), t (mm)
    ypr_sigma_deg: Optional[npt.NDArray[np.float64]]
    position_sigma_mm: Optional[npt.NDArray[np.float64]]
    second_to_best_cost_ratio: float

def estimate_pose(camera: Camera, layout: Layout, pixels_px: npt.ArrayLike,
                  ids: Optional[Sequence[int]] = None, *, refine: bool = True,
                  flip: bool = True, pixel_sigma_px: float = 0.0, loss: str = "none",
                  loss_scale_px: float = 2.0,
                  attitude_prior: Optional[Tuple[float, float, float]] = None,
                  consistency_gate: float = 3.09, solver: str = "dockbench",
                  opencv_refine_lm: bool = False) -> PoseResult: ...

def estimate_poses(camera: Camera, layout: Layout, pixels_px: npt.ArrayLike,
                   ids: Optional[Sequence[int]] = None, *, refine: bool = True,
                   flip: bool = True, pixel_sigma_px: float = 0.0, loss: str = "none",
                   loss_scale_px: float = 2.0,
                   attitude_prior: Optional[Tuple[float, float, float]] = None,
                   consistency_gate: float = 3.09, solver: str = "dockbench",
                   opencv_refine_lm: bool = False) -> List[PoseResult]:
    """(F, N, 2) pixels_px: one pose per frame; releases the GIL while solving."""

def run_ground_study(study_path: str, trials: Optional[int] = None,
                     seed: Optional[int] = None,
                     noise_levels_px: Optional[Sequence[float]] = None,
                     threads: int = 0) -> Dict[str, Any]:
    """Settings, per-level summaries and per-trial arrays (levels, cases, trials)."""

def check_layout(camera: Camera, layout: Layout, envelope_path: str,
                 trials: Optional[int] = None, seed: Optional[int] = None,
                 threads: int = 0) -> Dict[str, Any]:
    """Verdict, failures, symmetry and per-cell arrays of `dockbench layout check`."""
