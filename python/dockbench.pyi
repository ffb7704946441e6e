"""Type stubs for the dockbench module (python/dockbench_module.cpp).

Frames and units are in the names: R_cam_station and t_cam_station_mm map
station points (mm) into the camera frame (x right, y down, z forward);
pixels_px are (u, v). Every function raises ValueError with a one-line
message on bad input (TypeError for an argument of the wrong type), and
RuntimeError when a calibration's solver fails.
"""
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import os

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
    @property
    def model(self) -> str: ...  # "none", "radtan", "fisheye"
    @property
    def K(self) -> npt.NDArray[np.float64]: ...  # (3, 3), px
    @staticmethod
    def load(path: str) -> "Camera": ...
    @staticmethod
    def from_yaml(text: str) -> "Camera": ...
    @staticmethod
    def pinhole(focal_px: float, width_px: int, height_px: int) -> "Camera": ...
    @staticmethod
    def from_matrix(K: npt.ArrayLike, width_px: int, height_px: int,
                    distortion: Optional[Sequence[float]] = None, model: str = "radtan",
                    name: str = "") -> "Camera":
        """K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]] (px); OpenCV's coefficients."""
    def with_port(self, path: str) -> "Camera":
        """A copy behind the port of a port file (flat or dome, with its water)."""
    def with_port_yaml(self, text: str) -> "Camera": ...
    def save(self, path: str, format: str = "ros", overwrite: bool = False) -> None:
        """ROS camera_info or OpenCV YAML, atomically; an existing file only with overwrite."""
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
    def from_yaml(text: str) -> "Layout": ...
    @staticmethod
    def from_positions(positions_in_station_mm: npt.ArrayLike,
                       ids: Optional[Sequence[int]] = None, name: str = "") -> "Layout": ...
    def to_yaml(self) -> str: ...
    def save(self, path: str, overwrite: bool = False) -> None: ...
    def __len__(self) -> int: ...

class Candidate:
    R_cam_station: npt.NDArray[np.float64]     # (3, 3)
    t_cam_station_mm: npt.NDArray[np.float64]  # (3,)
    cost: float    # half the sum of squared residuals (px^2); NaN for OpenCV's solvers
    rms_px: float
    origin: str

class PoseResult:
    status: str    # "ok", "too_few_points", "inconsistent_fit", ...
    outcome: str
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
    filter: Optional[Dict[str, Any]]  # with filter=True: as `pose --filter` prints it

def estimate_pose(camera: Camera, layout: Layout, pixels_px: npt.ArrayLike,
                  ids: Optional[Sequence[int]] = None, *, refine: bool = True,
                  flip: bool = True, pixel_sigma_px: float = 0.0, loss: str = "none",
                  loss_scale_px: float = 2.0,
                  attitude_prior: Optional[Tuple[float, float, float]] = None,
                  consistency_gate: float = 3.09, solver: str = "dockbench",
                  opencv_refine_lm: bool = False,
                  axis_pair: Optional[Sequence[int]] = None,
                  filter: bool = False, fps: float = 0.0, accel_noise_m_s2: float = 0.5,
                  angular_accel_noise_deg_s2: float = 30.0,
                  motion_model: str = "constant-velocity",
                  manoeuvre_accel_m_s2: float = 0.05,
                  manoeuvre_angular_accel_deg_s2: float = 1.0,
                  manoeuvre_time_s: float = 1.5, max_coast_s: float = 1.0) -> PoseResult: ...

def estimate_poses(camera: Camera, layout: Layout, pixels_px: npt.ArrayLike,
                   ids: Optional[Sequence[int]] = None,
                   times_s: Optional[Sequence[float]] = None, *, refine: bool = True,
                   flip: bool = True, pixel_sigma_px: float = 0.0, loss: str = "none",
                   loss_scale_px: float = 2.0,
                   attitude_prior: Optional[Tuple[float, float, float]] = None,
                   consistency_gate: float = 3.09, solver: str = "dockbench",
                   opencv_refine_lm: bool = False,
                   axis_pair: Optional[Sequence[int]] = None,
                   filter: bool = False, fps: float = 0.0, accel_noise_m_s2: float = 0.5,
                   angular_accel_noise_deg_s2: float = 30.0,
                   motion_model: str = "constant-velocity",
                   manoeuvre_accel_m_s2: float = 0.05,
                   manoeuvre_angular_accel_deg_s2: float = 1.0,
                   manoeuvre_time_s: float = 1.5, max_coast_s: float = 1.0) -> List[PoseResult]:
    """(F, N, 2) pixels_px: one pose per frame; releases the GIL while solving."""

def pose_options() -> List[Dict[str, Any]]:
    """flag, keyword, help, default and runs of each option of `dockbench pose`."""

def calib_options() -> List[Dict[str, Any]]:
    """flag, keyword, help, default and runs of each option of `dockbench calib-air`."""

def study_options() -> Dict[str, List[Dict[str, Any]]]:
    """The overrides of run_ground_study and check_layout / compare_layouts."""

def run_ground_study(study_path: str, *, trials: Optional[int] = None,
                     seed: Optional[int] = None,
                     noise_levels_px: Optional[Sequence[float]] = None,
                     threads: int = 0) -> Dict[str, Any]:
    """Settings, per-level summaries and per-trial arrays (levels, cases, trials)."""

def check_layout(camera: Camera, layout: Layout, envelope_path: str, *,
                 trials: Optional[int] = None, seed: Optional[int] = None,
                 threads: int = 0) -> Dict[str, Any]:
    """Verdict, failures, symmetry and per-cell arrays of `dockbench layout check`."""

def compare_layouts(camera: Camera, layouts: Sequence[Layout], envelope_path: str, *,
                    trials: Optional[int] = None, seed: Optional[int] = None,
                    threads: int = 0) -> Dict[str, Any]:
    """Each layout's check_layout dict and 'by_distance', the report's table as arrays."""

def run_ground_study_cases(camera: Camera, layout: Layout, cases: Sequence[Dict[str, Any]], *,
                           noise_levels_px: Sequence[float] = (0.0, 3.0, 5.0),
                           trials: int = 1000, seed: int = 1, solver: str = "rpnp+refine",
                           opencv_refine_lm: bool = False, ambiguity_cost_ratio: float = 2.0,
                           threads: int = 0) -> Dict[str, Any]:
    """Cases as dicts: id, pixels_px (N, 2) in layout order, R_cam_station, t_cam_station_mm."""

class LightFrame:
    name: str
    status: str    # "ok", "ambiguous", "partial_observation", "no_lights", ...
    message: str
    ok: bool
    has_pose: bool
    pose: PoseResult
    blobs: Dict[str, npt.NDArray[Any]]      # centroid_px (B, 2), centroid_sigma_px, area_px, ...
    detection: Dict[str, Any]
    blob_of_light: npt.NDArray[np.int32]    # (N,), layout order; -1 unmatched
    matched_ids: List[int]
    assignment: Dict[str, Any]
    tracking: str
    navigation: Optional[Dict[str, Any]]
    filter: Optional[Dict[str, Any]]  # with filter=True: as `pose --filter` prints it
    detect_ms: float
    match_ms: float

class LightPoser:
    def __init__(self, camera: Camera, layout: Layout, *, channel: str = "auto",
                 threshold_window_px: int = 0, threshold_percent: float = 15.0,
                 merge: str = "distance", colour_key: str = "auto",
                 roi: Optional[Sequence[int]] = None, centroid_sigma_px: float = 0.0,
                 centroid_sigma_floor_px: Optional[float] = None,
                 shot_noise: float = 0.0, layout_sigma_mm: float = 0.0,
                 attitude_prior: Optional[Tuple[float, float, float]] = None,
                 track: bool = False, field: str = "frame",
                 second_look: bool = True, max_unseen_per_seen: float = 0.25,
                 max_ambiguous_spread: Sequence[float] = (0.10, 10.0),
                 survey: Optional[str] = None, filter: bool = False, fps: float = 0.0,
                 accel_noise_m_s2: float = 0.5, angular_accel_noise_deg_s2: float = 30.0,
                 motion_model: str = "constant-velocity", manoeuvre_accel_m_s2: float = 0.05,
                 manoeuvre_angular_accel_deg_s2: float = 1.0, manoeuvre_time_s: float = 1.5,
                 max_coast_s: float = 1.0) -> None: ...
    def process(self, image: npt.NDArray[Any], name: str = "",
                time_s: Optional[float] = None) -> LightFrame:
        """(H, W) or (H, W, 3) BGR, uint8 or uint16; releases the GIL."""
    @property
    def layout(self) -> Layout: ...
    @property
    def pipeline_camera(self) -> Camera: ...

class Tracker:
    def __init__(self, camera: Camera, layout: Layout, *, accel_noise_m_s2: float = 0.5,
                 angular_accel_noise_deg_s2: float = 30.0,
                 motion_model: str = "constant-velocity", manoeuvre_accel_m_s2: float = 0.05,
                 manoeuvre_angular_accel_deg_s2: float = 1.0, manoeuvre_time_s: float = 1.5,
                 max_coast_s: float = 1.0,
                 layout_sigma_mm: float = 0.0,
                 attitude_prior: Optional[Tuple[float, float, float]] = None,
                 centroid_sigma_floor_px: Optional[float] = None,
                 keep_history: bool = False) -> None: ...
    def step(self, time_s: float, pixels_px: npt.ArrayLike,
             ids: Optional[Sequence[int]] = None, sigma_px: Union[float, npt.ArrayLike] = 1.0,
             start: Optional[PoseResult] = None) -> Dict[str, Any]:
        """One frame's lights at time_s: as `pose --filter` prints its "filter"."""
    @property
    def tracking(self) -> bool: ...
    def smoothed(self) -> List[Optional[Dict[str, Any]]]:
        """With keep_history=True: every step's smoothed state (None where none)."""

def read_image(path: str) -> npt.NDArray[Any]:
    """The file decoded as the command line does: uint8 or uint16, BGR."""

def calibrate_images(target_path: str, images: str, *, sector_based: bool = False,
                     subpix_window: int = 11, subpix_iterations: int = 30,
                     subpix_epsilon: float = 1e-4, charuco_min_corners: int = 8,
                     model: str = "radtan", fix_k3: bool = False, zero_tangent: bool = False,
                     fix_aspect_ratio: bool = False, fix_principal_point: bool = False,
                     huber_px: float = 0.0, outlier_sigma: float = 0.0,
                     view_outlier_ratio: float = 3.0, compare_with_opencv: bool = True,
                     folds: int = 0, uncertainty_step_px: float = 20.0,
                     uncertainty_distance_m: float = 0.0) -> Dict[str, Any]:
    """`dockbench calib-air`: camera, figures, report (its JSON) and the uncertainty map."""

def calibrate_corners(object_points_mm: Sequence[npt.ArrayLike],
                      image_points_px: Sequence[npt.ArrayLike], width_px: int, height_px: int,
                      *, model: str = "radtan", fix_k3: bool = False,
                      zero_tangent: bool = False, fix_aspect_ratio: bool = False,
                      fix_principal_point: bool = False, huber_px: float = 0.0,
                      outlier_sigma: float = 0.0, view_outlier_ratio: float = 3.0,
                      compare_with_opencv: bool = True, folds: int = 0,
                      uncertainty_step_px: float = 20.0,
                      uncertainty_distance_m: float = 0.0) -> Dict[str, Any]:
    """The same solver on per-view (N, 3) target points (mm) and (N, 2) pixels_px."""

class LayoutDesignProblem:
    """A layout design spec with its camera, envelope and start layout (picklable)."""
    @staticmethod
    def read(path: Union[str, "os.PathLike[str]"]) -> LayoutDesignProblem: ...
    starts: List[Tuple[int, int]]

def design_start(problem: LayoutDesignProblem, num_lights: int, start_index: int) -> str:
    """One start of the search (a Dask task): its candidate as JSON."""

def check_design_finalist(problem: LayoutDesignProblem, candidate_json: str) -> str:
    """A finalist's Monte Carlo (a Dask task): the candidate as JSON with it."""

def design_layout(spec: Union[str, "os.PathLike[str]", LayoutDesignProblem],
                  client: Any = None, threads: int = 0) -> Dict[str, Any]:
    """`dockbench layout design`: design.json's dict plus 'best_layout' (a Layout);
    with a dask.distributed Client, on its workers with the same result."""
