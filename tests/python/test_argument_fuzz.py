"""Fuzzing of the module's argument checks: every call with a seeded mix of
valid arguments and junk (wrong types, NaN and infinity, empty, oversized
and oddly strided arrays, out-of-range numbers). A call may succeed or raise
ValueError, TypeError or RuntimeError with a message; it must never crash
the interpreter, hang, or raise anything else. The seed is printed, and the
same seed gives the same calls (FUZZ_SEED overrides it)."""
import os
import tempfile

import numpy as np
import pytest

import dockbench

FIXTURES = os.environ["DOCKBENCH_FIXTURES_DIR"]
CAMERA = dockbench.Camera.load(os.path.join(FIXTURES, "cameras", "synthetic_1280x960.yaml"))
LAYOUT = dockbench.Layout.load(os.path.join(FIXTURES, "layouts", "paper_ring8.yaml"))
ENVELOPE = os.path.join(FIXTURES, "envelopes", "envelope_approach.yaml")
STUDY = os.path.join(FIXTURES, "groundtest", "paper_cases.yaml")
SEED = int(os.environ.get("FUZZ_SEED", "20261218"))
DESIGN_DIR = tempfile.mkdtemp(prefix="dockbench_fuzz_")
DESIGN_SPEC = os.path.join(DESIGN_DIR, "spec.yaml")
with open(os.path.join(DESIGN_DIR, "env.yaml"), "w") as f:
    f.write("distances_m: [4, 8]\ntrials_per_cell: 2\n")
with open(DESIGN_SPEC, "w") as f:
    f.write(f"camera: {os.path.abspath(FIXTURES)}/cameras/synthetic_1280x960.yaml\n"
            "envelope: env.yaml\nlights: 6\nplacement: {radius_mm: 600}\n"
            "search: {starts: 1, iterations: 1, finalists: 1}\n")
DESIGN = dockbench.LayoutDesignProblem.read(DESIGN_SPEC)
CANDIDATE = dockbench.design_start(DESIGN, 6, 0)
ALLOWED = (ValueError, TypeError, RuntimeError)


def junk(rng):
    """One value of a kind no argument expects, or at the edge of what it does."""
    shape = tuple(int(n) for n in rng.integers(0, 5, rng.integers(0, 4)))
    choices = [
        lambda: None, lambda: True, lambda: -1, lambda: 0, lambda: 3, lambda: 2**70,
        lambda: float("nan"), lambda: float("inf"), lambda: -1e308, lambda: "",
        lambda: "x" * 5000, lambda: "/nonexistent/file.yaml", lambda: FIXTURES,
        lambda: [], lambda: [[]], lambda: [1, "a"], lambda: {"a": 1}, lambda: object(),
        lambda: CAMERA, lambda: LAYOUT,
        lambda: rng.normal(size=shape), lambda: np.full(shape, np.nan),
        lambda: rng.integers(0, 255, shape).astype(np.uint8),
        lambda: np.zeros(shape, dtype=complex), lambda: np.zeros(shape, dtype=object),
        lambda: np.zeros((1 << 20, 0)), lambda: np.zeros((8, 2))[:, ::-1],
        lambda: np.full((8, 2), np.inf), lambda: np.zeros((960, 1280, 3), np.uint8)[::-1],
        lambda: np.zeros((960, 1280, 2), np.uint16), lambda: np.eye(3) * 2,
    ]
    return choices[rng.integers(len(choices))]()


def pixels(rng):
    return CAMERA.project(LAYOUT.positions_in_station_mm + [rng.normal(0, 300),
                                                            rng.normal(0, 300), 5000.0])


def board(rng, views=5):
    grid = np.array([[20.0 * i, 20.0 * j, 0.0] for j in range(4) for i in range(5)])
    obj, img = [], []
    for _ in range(views):
        a = rng.normal(0, 0.3)
        R = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
        px = CAMERA.project(grid @ R.T + [rng.normal(0, 50), rng.normal(0, 50), 600.0])
        obj.append(grid)
        img.append(px + rng.normal(0, 0.3, px.shape))
    return obj, img


BOARD = board(np.random.default_rng(1))


def case(rng):
    return {"id": str(rng.integers(3)), "pixels_px": pixels(rng), "R_cam_station": np.eye(3),
            "t_cam_station_mm": [0.0, 0.0, 5000.0]}


# Per call: the valid value of each argument (a function of the generator),
# and how many calls; options are keywords.
CALLS = [
    (dockbench.estimate_pose,
     [lambda r: CAMERA, lambda r: LAYOUT, pixels],
     {"ids": lambda r: None, "loss": lambda r: "huber", "pixel_sigma_px": lambda r: 0.5,
      "attitude_prior": lambda r: (0.0, 0.0, 10.0), "solver": lambda r: "opencv-sqpnp",
      "consistency_gate": lambda r: 3.0}, 400),
    (dockbench.estimate_poses,
     [lambda r: CAMERA, lambda r: LAYOUT, lambda r: np.stack([pixels(r), pixels(r)])],
     {"refine": lambda r: False, "flip": lambda r: True}, 200),
    (dockbench.Camera.project, [lambda r: CAMERA, lambda r: r.normal(0, 1e3, (5, 3))], {}, 200),
    (dockbench.Camera.from_matrix,
     [lambda r: np.array([[800.0, 0, 640], [0, 800, 480], [0, 0, 1]]), lambda r: 1280,
      lambda r: 960],
     {"distortion": lambda r: [-0.1, 0.01, 0.0, 0.0], "model": lambda r: "radtan"}, 300),
    (dockbench.Camera.pinhole, [lambda r: 800.0, lambda r: 640, lambda r: 480], {}, 100),
    (dockbench.Camera.from_yaml, [lambda r: CAMERA.to_ros_yaml()], {}, 100),
    (dockbench.Layout.from_positions, [lambda r: LAYOUT.positions_in_station_mm],
     {"ids": lambda r: LAYOUT.ids, "name": lambda r: "x"}, 200),
    (dockbench.Layout.from_yaml, [lambda r: LAYOUT.to_yaml()], {}, 100),
    (dockbench.LightPoser, [lambda r: CAMERA, lambda r: LAYOUT],
     {"merge": lambda r: "kmeans", "roi": lambda r: [0, 0, 640, 480],
      "threshold_percent": lambda r: 10.0, "field": lambda r: "even",
      "attitude_prior": lambda r: (0.0, 0.0, 20.0), "colour_key": lambda r: "blue"}, 300),
    (dockbench.LightPoser(CAMERA, LAYOUT).process,
     [lambda r: r.integers(0, 255, (96, 128)).astype(np.uint8)], {"name": lambda r: "f"}, 200),
    (dockbench.calibrate_corners,
     [lambda r: BOARD[0], lambda r: BOARD[1], lambda r: 1280, lambda r: 960],
     {"model": lambda r: "fisheye", "folds": lambda r: 2, "huber_px": lambda r: 1.0,
      "uncertainty_step_px": lambda r: 100.0}, 150),
    (dockbench.run_ground_study_cases,
     [lambda r: CAMERA, lambda r: LAYOUT, lambda r: [case(r)]],
     {"trials": lambda r: 2, "noise_levels_px": lambda r: [0.0, 1.0], "seed": lambda r: 1,
      "solver": lambda r: "rpnp"}, 150),
    (dockbench.run_ground_study, [lambda r: STUDY],
     {"trials": lambda r: 1, "noise_levels_px": lambda r: [1.0], "threads": lambda r: 1}, 10),
    (dockbench.check_layout, [lambda r: CAMERA, lambda r: LAYOUT, lambda r: ENVELOPE],
     {"trials": lambda r: 1, "threads": lambda r: 1}, 4),
    (dockbench.design_layout, [lambda r: DESIGN_SPEC],
     {"threads": lambda r: 1, "client": lambda r: None}, 12),
    (dockbench.design_start, [lambda r: DESIGN, lambda r: 6, lambda r: 0], {}, 30),
    (dockbench.check_design_finalist, [lambda r: DESIGN, lambda r: CANDIDATE], {}, 30),
]


@pytest.mark.filterwarnings("error")  # a silent cast (complex to real) is a defect too
@pytest.mark.parametrize("function, positional, keywords, count", CALLS,
                         ids=[c[0].__qualname__ if hasattr(c[0], "__qualname__")
                              else str(c[0]) for c in CALLS])
def test_junk_arguments_raise_or_work_and_never_crash(function, positional, keywords, count):
    rng = np.random.default_rng([SEED, CALLS.index((function, positional, keywords, count))])
    print("FUZZ_SEED", SEED)
    outcomes = {"ok": 0, "refused": 0}
    for _ in range(count):
        args = [make(rng) if rng.random() < 0.7 else junk(rng) for make in positional]
        kwargs = {k: make(rng) if rng.random() < 0.7 else junk(rng)
                  for k, make in keywords.items() if rng.random() < 0.5}
        try:
            function(*args, **kwargs)
            outcomes["ok"] += 1
        except ALLOWED as e:
            assert str(e), f"{type(e).__name__} without a message"
            outcomes["refused"] += 1
    # Both outcomes occur: the mix reaches past the first check.
    assert outcomes["ok"] > 0 and outcomes["refused"] > 0, outcomes
