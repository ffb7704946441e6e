"""The dockbench Python module against the C++ command line on the bundled
fixtures (the same numbers), on exact synthetic truth, and on bad input
(ValueError with the command line's one-line message, never a crash)."""
import csv
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import dockbench

FIXTURES = os.environ["DOCKBENCH_FIXTURES_DIR"]
CLI = os.environ["DOCKBENCH_CLI"]
CAMERA = os.path.join(FIXTURES, "cameras", "synthetic_1280x960.yaml")
LAYOUT = os.path.join(FIXTURES, "layouts", "paper_ring8.yaml")
STUDY = os.path.join(FIXTURES, "groundtest", "paper_cases.yaml")


def rotation(yaw_deg, pitch_deg, roll_deg):
    y, p, r = np.radians([yaw_deg, pitch_deg, roll_deg])
    rz = np.array([[np.cos(r), -np.sin(r), 0], [np.sin(r), np.cos(r), 0], [0, 0, 1]])
    ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    rx = np.array([[1, 0, 0], [0, np.cos(p), -np.sin(p)], [0, np.sin(p), np.cos(p)]])
    return ry @ rx @ rz


def view(camera, layout, R, t):
    return camera.project(layout.positions_in_station_mm @ R.T + t)


@pytest.fixture(scope="module")
def scene():
    camera = dockbench.Camera.load(CAMERA)
    layout = dockbench.Layout.load(LAYOUT)
    R = rotation(10.0, -5.0, 20.0)
    t = np.array([150.0, -80.0, 6000.0])
    return camera, layout, R, t


def test_camera_and_layout_read_the_fixtures(scene):
    camera, layout, _, _ = scene
    assert (camera.width_px, camera.height_px) == (1280, 960)
    assert camera.port == "none"
    assert len(layout) == 8 and layout.ids == list(range(8))
    assert layout.positions_in_station_mm.shape == (8, 3)
    radii = np.linalg.norm(layout.positions_in_station_mm[:, :2], axis=1)
    assert np.allclose(radii, 600.0)
    again = dockbench.Layout.from_positions(layout.positions_in_station_mm, layout.ids)
    assert again.ids == layout.ids


def test_projection_is_the_pinhole_of_a_pinhole_camera():
    camera = dockbench.Camera.pinhole(1000.0, 1280, 960)
    px = camera.project(np.array([[100.0, -50.0, 2000.0], [0.0, 0.0, -5.0]]))
    assert np.allclose(px[0], [camera.cx_px + 50.0, camera.cy_px - 25.0])
    assert np.isnan(px[1]).all()  # behind the camera


def test_plain_python_lists_are_taken_where_arrays_are(scene):
    # The stubs say ArrayLike: what numpy converts is taken, a string is a TypeError.
    camera, layout, R, t = scene
    pixels = view(camera, layout, R, t)
    from_list = dockbench.estimate_pose(camera, layout, pixels.tolist())
    assert from_list.ok and np.allclose(from_list.t_cam_station_mm, t, atol=1e-4)
    again = dockbench.Layout.from_positions(layout.positions_in_station_mm.tolist(),
                                            list(layout.ids))
    assert np.array_equal(again.positions_in_station_mm, layout.positions_in_station_mm)
    px = camera.project([[100.0, -50.0, 2000.0]])
    assert px.shape == (1, 2)
    assert np.allclose(dockbench.Camera.from_matrix(camera.K.tolist(), 1280, 960).K, camera.K)
    with pytest.raises(TypeError, match="pixels_px: expected an array of numbers"):
        dockbench.estimate_pose(camera, layout, "pixels")
    with pytest.raises(ValueError, match="pixels_px"):
        dockbench.estimate_pose(camera, layout, [[1, 2], ["a", "b"]])


def test_an_exact_view_gives_the_pose_back(scene):
    camera, layout, R, t = scene
    pose = dockbench.estimate_pose(camera, layout, view(camera, layout, R, t))
    assert pose.ok and pose.status == "ok", pose.message
    assert np.allclose(pose.R_cam_station, R, atol=1e-7)
    assert np.allclose(pose.t_cam_station_mm, t, atol=1e-4)
    assert pose.solver == "dockbench-rpnp+refine"
    assert pose.candidates[0].origin


def test_the_same_numbers_as_the_command_line(scene, tmp_path):
    camera, layout, R, t = scene
    rng = np.random.default_rng(20261215)
    pixels = view(camera, layout, R, t) + rng.normal(0.0, 0.5, (8, 2))
    with open(tmp_path / "px.csv", "w") as f:
        f.write("frame,id,u,v\n")
        for i, (u, v) in zip(layout.ids, pixels):
            f.write(f"f,{i},{u!r},{v!r}\n")
    for options, flags in [({}, []), ({"loss": "huber"}, ["--loss", "huber"]),
                           ({"solver": "opencv-sqpnp"}, ["--solver", "opencv-sqpnp"])]:
        out = tmp_path / ("out%d.jsonl" % len(flags))
        subprocess.run([CLI, "pose", "--camera", CAMERA, "--layout", LAYOUT, "--pixels",
                        str(tmp_path / "px.csv"), "-o", str(out)] + flags, check=True)
        printed = json.loads(out.read_text().splitlines()[0])
        pose = dockbench.estimate_pose(camera, layout, pixels, **options)
        assert printed["status"] == pose.status
        assert printed["solver"] == pose.solver
        assert np.allclose(printed["pose"]["t_cam_station_mm"], pose.t_cam_station_mm,
                           rtol=0, atol=1e-6)
        assert np.allclose(printed["pose"]["R_cam_station"], pose.R_cam_station,
                           rtol=0, atol=1e-9)


def test_the_batch_is_the_single_call_frame_by_frame_and_thread_safe(scene):
    camera, layout, R, t = scene
    rng = np.random.default_rng(7)
    batch = view(camera, layout, R, t)[None] + rng.normal(0.0, 1.0, (40, 8, 2))
    poses = dockbench.estimate_poses(camera, layout, batch, pixel_sigma_px=1.0)
    assert len(poses) == 40
    for frame, pose in zip(batch, poses):
        one = dockbench.estimate_pose(camera, layout, frame, pixel_sigma_px=1.0)
        assert one.status == pose.status
        assert np.array_equal(one.t_cam_station_mm, pose.t_cam_station_mm)
    results = [None] * 4

    def work(k):
        results[k] = dockbench.estimate_poses(camera, layout, batch, pixel_sigma_px=1.0)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for r in results:
        assert [p.t_cam_station_mm.tolist() for p in r] == \
            [p.t_cam_station_mm.tolist() for p in poses]
    assert poses[0].covariance.shape == (6, 6)
    assert poses[0].position_sigma_mm.shape == (3,)


def test_subsets_of_lights_by_id(scene):
    camera, layout, R, t = scene
    pixels = view(camera, layout, R, t)
    ids = [layout.ids[i] for i in (0, 2, 3, 5, 6)]
    pose = dockbench.estimate_pose(camera, layout, pixels[[0, 2, 3, 5, 6]], ids=ids)
    assert pose.ok
    assert np.allclose(pose.t_cam_station_mm, t, atol=1e-3)


@pytest.mark.parametrize("call, message", [
    (lambda c, l, p: dockbench.estimate_pose(c, l, p[:, :1]), "pixels_px: expected shape"),
    (lambda c, l, p: dockbench.estimate_pose(c, l, np.where(p > 600, np.nan, p)),
     "not finite"),
    (lambda c, l, p: dockbench.estimate_pose(c, l, p[:5]), "give ids="),
    (lambda c, l, p: dockbench.estimate_pose(c, l, p, ids=[1, 2]), "ids: 2 ids for 8"),
    (lambda c, l, p: dockbench.estimate_pose(c, l, p, ids=list(range(90, 98))),
     "landmark id 90 is not in layout"),
    (lambda c, l, p: dockbench.estimate_pose(c, l, p, loss="l1"), "loss: unknown loss"),
    (lambda c, l, p: dockbench.estimate_pose(c, l, p, solver="opencv-x"), "solver: unknown solver"),
    (lambda c, l, p: dockbench.estimate_pose(c, l, p, pixel_sigma_px=-1), "options:"),
    (lambda c, l, p: dockbench.estimate_poses(c, l, p), "expected shape (F, N, 2)"),
    (lambda c, l, p: dockbench.Camera.load("/nonexistent/cam.yaml"), "/nonexistent/cam.yaml"),
    (lambda c, l, p: dockbench.Layout.load(CAMERA), "synthetic_1280x960.yaml"),
    (lambda c, l, p: dockbench.Layout.from_positions(np.zeros((3, 3))), "layout:"),
    (lambda c, l, p: dockbench.run_ground_study(STUDY, trials=0), "trials: must be in [1, 1e7]"),
    (lambda c, l, p: dockbench.run_ground_study("/nonexistent.yaml"), "/nonexistent.yaml"),
])
def test_bad_input_is_a_value_error_with_one_line(scene, call, message):
    camera, layout, R, t = scene
    with pytest.raises(ValueError) as e:
        call(camera, layout, view(camera, layout, R, t))
    assert message in str(e.value)
    assert "\n" not in str(e.value)


def test_a_wrong_type_is_a_type_error(scene):
    camera, layout, _, _ = scene
    with pytest.raises(TypeError):
        dockbench.estimate_pose(camera, layout, "pixels")
    with pytest.raises(TypeError):
        dockbench.estimate_pose(camera, None, np.zeros((8, 2)))


def test_too_few_points_is_a_status_not_an_exception(scene):
    camera, layout, R, t = scene
    pixels = view(camera, layout, R, t)
    pose = dockbench.estimate_pose(camera, layout, pixels[:3], ids=layout.ids[:3])
    assert not pose.ok and pose.status == "too_few_points"
    assert pose.R_cam_station is None


def test_the_ground_study_matches_the_command_lines_trials(tmp_path):
    study = dockbench.run_ground_study(STUDY, trials=20, seed=5, threads=2)
    L, C = len(study["noise_levels_px"]), len(study["case_ids"])
    assert study["position_error_mm"].shape == (L, C, 20)
    assert study["error_ypr_deg_xyz_mm"].shape == (L, C, 20, 6)
    for level, summary in zip(range(L), study["levels"]):
        assert summary["failures"] == int((~study["ok"][level]).sum())
    again = dockbench.run_ground_study(STUDY, trials=20, seed=5, threads=1)
    assert np.array_equal(again["position_error_mm"], study["position_error_mm"],
                          equal_nan=True)
    other = dockbench.run_ground_study(STUDY, trials=20, seed=6)
    assert not np.array_equal(other["position_error_mm"], study["position_error_mm"],
                              equal_nan=True)
    out = tmp_path / "gt"
    subprocess.run([CLI, "groundtest", STUDY, "-o", str(out), "--trials", "20", "--seed", "5",
                    "--no-plots", "--quiet"], check=True)
    with open(out / "trials.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == L * C * 20
    case_index = {c: i for i, c in enumerate(study["case_ids"])}
    for row in rows:
        level = study["noise_levels_px"].index(float(row["sigma_px"]))
        c, k = case_index[row["case"]], int(row["trial"])
        assert (row["status"] == "ok") == bool(study["ok"][level, c, k])
        if row["status"] == "ok":
            assert abs(float(row["pos_err_mm"]) - study["position_error_mm"][level, c, k]) \
                <= 5e-7 + 1e-9 * abs(float(row["pos_err_mm"]))


def test_the_layout_check_matches_the_command_lines_cells(scene, tmp_path):
    camera, layout, _, _ = scene
    envelope = os.path.join(FIXTURES, "envelopes", "envelope_approach.yaml")
    check = dockbench.check_layout(camera, layout, envelope, trials=20, threads=2)
    out = tmp_path / "lc"
    # The paper's ring fails this envelope's requirements: exit 3, the report written.
    run = subprocess.run([CLI, "layout", "check", "--layout", LAYOUT, "--camera", CAMERA,
                          "--envelope", envelope, "--trials", "20", "--quiet", "--no-plots",
                          "-o", str(out)])
    assert run.returncode == 3 and check["pass"] is False
    with open(out / "cells.csv") as f:
        rows = list(csv.DictReader(f))
    cells = check["cells"]
    assert len(rows) == len(cells["distance_m"]) > 0
    assert check["trials_per_cell"] == 20 and check["layout"] == rows[0]["layout"]
    for k, row in enumerate(rows):
        for name in ["distance_m", "bearing_deg", "crlb_rotation_deg", "crlb_position_mm",
                     "solved", "rotation_rms_deg", "position_p95_mm", "gross_rate"]:
            printed = row[name]
            if printed == "n/a":
                assert np.isnan(cells[name][k]), (k, name)
            else:
                assert abs(float(printed) - cells[name][k]) <= 5e-4 * max(1.0, abs(float(printed))), \
                    (k, name, printed, cells[name][k])
    again = dockbench.check_layout(camera, layout, envelope, trials=20, threads=1)
    assert np.array_equal(again["cells"]["position_rms_mm"], cells["position_rms_mm"],
                          equal_nan=True)
    with pytest.raises(ValueError, match=r"trials: must be in \[1, 1e7\]"):
        dockbench.check_layout(camera, layout, envelope, trials=0)
    with pytest.raises(ValueError, match="nonexistent"):
        dockbench.check_layout(camera, layout, "/nonexistent/envelope.yaml")


def test_the_type_stubs_name_every_public_name():
    """dockbench.pyi declares each class and function the module has, and each
    class's public attributes, so that an editor's completion is the module."""
    import ast
    stubs = ast.parse(open(os.path.join(os.path.dirname(dockbench.__file__),
                                        "dockbench.pyi")).read())
    declared = {}
    for node in stubs.body:
        if isinstance(node, ast.ClassDef):
            declared[node.name] = {n.name if not isinstance(n, ast.AnnAssign) else n.target.id
                                   for n in node.body
                                   if isinstance(n, (ast.FunctionDef, ast.AnnAssign))}
        elif isinstance(node, ast.FunctionDef):
            declared[node.name] = set()
    public = {n for n in dir(dockbench) if not n.startswith("_")}
    assert public == set(declared), public ^ set(declared)
    for name in public:
        member = getattr(dockbench, name)
        if isinstance(member, type):
            attributes = {a for a in dir(member) if not a.startswith("_")}
            assert attributes <= declared[name], (name, attributes - declared[name])


def test_each_pose_option_is_one_flag_and_one_keyword_of_the_same_table():
    """The command line's flags and these keywords come from one table
    (workflow/pose_request.h): every option has its flag in `dockbench pose
    --help`, its keyword in the stubs of the calls of its run, and each call
    takes exactly the keywords of its run."""
    import ast
    import subprocess
    options = dockbench.pose_options()
    assert len(options) >= 20
    help_text = subprocess.run([os.environ["DOCKBENCH_CLI"], "pose", "--help"],
                               capture_output=True, text=True, check=True).stdout
    stubs = ast.parse(open(os.path.join(os.path.dirname(dockbench.__file__),
                                        "dockbench.pyi")).read())

    def keywords(name, cls=None):
        for node in stubs.body:
            if cls and isinstance(node, ast.ClassDef) and node.name == cls:
                node = next(n for n in node.body if getattr(n, "name", "") == name)
            elif cls or not (isinstance(node, ast.FunctionDef) and node.name == name):
                continue
            return {a.arg for a in node.args.kwonlyargs}
        raise AssertionError(name)

    runs = {"pixels": [keywords("estimate_pose"), keywords("estimate_poses")],
            "frames": [keywords("__init__", "LightPoser")]}
    for run, stub_sets in runs.items():
        wanted = {o["keyword"] for o in options if run in o["runs"]}
        for stub in stub_sets:
            assert stub == wanted, (run, stub ^ wanted)
    for o in options:
        assert o["flag"] + " " in help_text, o["flag"]
    # Each call takes its run's keywords and refuses the other run's by name.
    camera = dockbench.Camera.pinhole(800.0, 1280, 960)
    layout = dockbench.Layout.from_positions(
        [[300.0 * np.cos(a), 300.0 * np.sin(a), 0.0] for a in np.linspace(0, 6, 8)])
    pixels = camera.project(layout.positions_in_station_mm + [0.0, 0.0, 5000.0])
    for o in options:
        if "pixels" in o["runs"]:
            dockbench.estimate_pose(camera, layout, pixels, **{o["keyword"]: None})
        else:
            with pytest.raises(TypeError, match=o["keyword"]):
                dockbench.estimate_pose(camera, layout, pixels, **{o["keyword"]: None})
        if "frames" in o["runs"]:
            dockbench.LightPoser(camera, layout, **{o["keyword"]: None})
        else:
            with pytest.raises(TypeError, match=o["keyword"]):
                dockbench.LightPoser(camera, layout, **{o["keyword"]: None})


def test_a_keyword_of_the_wrong_type_is_a_type_error_naming_it():
    camera = dockbench.Camera.pinhole(800.0, 1280, 960)
    layout = dockbench.Layout.from_positions(
        [[300.0 * np.cos(a), 300.0 * np.sin(a), 0.0] for a in np.linspace(0, 6, 8)])
    for kwargs, kind in [({"track": 1}, TypeError), ({"threshold_window_px": 2.5}, TypeError),
                         ({"threshold_percent": "15"}, TypeError),
                         ({"roi": np.float64(3.0)}, TypeError),
                         ({"roi": [0, 0, 10]}, ValueError),
                         ({"threshold_window_px": 2**70}, ValueError),
                         ({"layout_sigma_mm": float("nan")}, ValueError),
                         ({"merge": "median"}, ValueError)]:
        with pytest.raises(kind, match=next(iter(kwargs))):
            dockbench.LightPoser(camera, layout, **kwargs)
    poser = dockbench.LightPoser(camera, layout, roi=np.array([0, 0, 640, 480]),
                                 attitude_prior=np.array([0.0, 0.0, 20.0]),
                                 threshold_window_px=np.int64(31))
    assert poser.layout.ids == layout.ids


def test_each_calib_option_is_one_flag_and_one_keyword_of_the_same_table():
    """calib-air's flags and calibrate_images' / calibrate_corners' keywords
    come from one table (workflow/calib_request.h), as pose's do."""
    import ast
    import subprocess
    options = dockbench.calib_options()
    help_text = subprocess.run([os.environ["DOCKBENCH_CLI"], "calib-air", "--help"],
                               capture_output=True, text=True, check=True).stdout
    water_help = subprocess.run([os.environ["DOCKBENCH_CLI"], "calib-water", "--help"],
                                capture_output=True, text=True, check=True).stdout
    stubs = ast.parse(open(os.path.join(os.path.dirname(dockbench.__file__),
                                        "dockbench.pyi")).read())
    kw = {node.name: {a.arg for a in node.args.kwonlyargs} for node in stubs.body
          if isinstance(node, ast.FunctionDef)}
    assert kw["calibrate_images"] == {o["keyword"] for o in options}
    assert kw["calibrate_corners"] == {o["keyword"] for o in options if "corners" in o["runs"]}
    for o in options:
        assert o["flag"] + " " in help_text, o["flag"]
        # calib-water's --model is its own (the water model): the others are shared.
        if o["flag"] != "--model":
            assert o["flag"] + " " in water_help, o["flag"]
    with pytest.raises(TypeError, match="subpix_window"):
        dockbench.calibrate_corners([], [], 640, 480, subpix_window=5)
    with pytest.raises(ValueError, match="fix_k3 / zero_tangent: the fisheye model"):
        dockbench.calibrate_corners([], [], 640, 480, model="fisheye", fix_k3=True)
    with pytest.raises(ValueError, match="folds: 0 .off. or at least 2"):
        dockbench.calibrate_corners([], [], 640, 480, folds=1)


def test_each_study_override_is_one_flag_and_one_keyword_of_the_same_table():
    """groundtest's and layout check's overrides come from one table each
    (workflow/study_request.h): the flag in the command's help, the keyword
    in the stubs, the same checks under either name."""
    import ast
    import subprocess
    tables = dockbench.study_options()
    stubs = ast.parse(open(os.path.join(os.path.dirname(dockbench.__file__),
                                        "dockbench.pyi")).read())
    kw = {node.name: {a.arg for a in node.args.kwonlyargs} for node in stubs.body
          if isinstance(node, ast.FunctionDef)}
    for call, command, calls in [("run_ground_study", ["groundtest"], ["run_ground_study"]),
                                 ("check_layout", ["layout", "check"],
                                  ["check_layout", "compare_layouts"])]:
        help_text = subprocess.run([os.environ["DOCKBENCH_CLI"], *command, "--help"],
                                   capture_output=True, text=True, check=True).stdout
        for stub in calls:
            assert kw[stub] == {o["keyword"] for o in tables[call]}, stub
        for o in tables[call]:
            assert o["flag"] + " " in help_text, (command, o["flag"])
    with pytest.raises(ValueError, match=r"threads: must be in \[0, 1024\]"):
        dockbench.run_ground_study(STUDY, threads=-1)
    with pytest.raises(ValueError, match=r"seed: expected an integer in \[0, 2\^64 - 1\]"):
        dockbench.run_ground_study(STUDY, seed=-1)
    with pytest.raises(TypeError, match="seed: expected an int"):
        dockbench.run_ground_study(STUDY, seed=1.5)
    camera = dockbench.Camera.pinhole(800.0, 1280, 960)
    layout = dockbench.Layout.from_positions(
        [[300.0 * np.cos(a), 300.0 * np.sin(a), 0.0] for a in np.linspace(0, 6, 8)])
    with pytest.raises(TypeError, match="unexpected keyword argument 'noise_levels_px'"):
        dockbench.check_layout(camera, layout, "x.yaml", noise_levels_px=[1.0])


def test_a_pose_says_its_outcome_in_the_shared_vocabulary():
    camera = dockbench.Camera.pinhole(800.0, 1280, 960)
    layout = dockbench.Layout.from_positions(
        [[300.0 * np.cos(a), 300.0 * np.sin(a), 0.0] for a in np.linspace(0, 6, 8)])
    pixels = camera.project(layout.positions_in_station_mm + [0.0, 0.0, 5000.0])
    good = dockbench.estimate_pose(camera, layout, pixels, pixel_sigma_px=0.5)
    assert (good.status, good.outcome) == ("ok", "ok")
    few = dockbench.estimate_pose(camera, layout, pixels[:3], ids=layout.ids[:3])
    assert (few.status, few.outcome) == ("too_few_points", "no_result")
