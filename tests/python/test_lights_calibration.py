"""The module's lights pipeline, calibration, layout comparison, in-memory
ground study and camera/layout files against the command line on the same
inputs (identical numbers), on exact synthetic truth, and on bad input."""
import glob
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import dockbench

FIXTURES = os.environ["DOCKBENCH_FIXTURES_DIR"]
CLI = os.environ["DOCKBENCH_CLI"]
SHARED = os.environ.get("DOCKBENCH_SHARED_DATA", "")
CAMERA = os.path.join(FIXTURES, "cameras", "synthetic_1280x960.yaml")
LAYOUT = os.path.join(FIXTURES, "layouts", "paper_ring8.yaml")
ENVELOPE = os.path.join(FIXTURES, "envelopes", "envelope_approach.yaml")
OPENCV_LEFT = os.path.join(FIXTURES, "calib", "opencv-left")


def run(*args):
    return subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout


def cli_poses(camera, layout, images, *options):
    out = run("pose", "--camera", camera, "--layout", layout, "--images", images,
              "--format", "json", *options)
    return [json.loads(line) for line in out.splitlines() if line.strip()]


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    """An approach rendered by `dockbench render`: colour 8-bit and gray 16-bit."""
    out = {}
    for name, extra in [("bgr8", []), ("gray16", ["--gray", "--bit-depth", "16"])]:
        folder = str(tmp_path_factory.mktemp(name) / "frames")
        run("render", "--camera", CAMERA, "--layout", LAYOUT, "-o", folder,
            "--approach", "12,3,4", "--water", "clear", "--seed", "7", *extra)
        out[name] = folder
    return out


def frames_of(folder):
    return sorted(glob.glob(os.path.join(folder, "*.png")))


def assert_frame_is_the_commands(frame, record, layout_ids):
    assert frame.status == record["status"]
    assert frame.matched_ids == record.get("matched_ids", [])
    assert frame.detection["components"] == record["detection"]["components"]
    assert len(frame.blobs["centroid_px"]) == record["detection"]["blobs"]
    if frame.has_pose:
        assert np.array_equal(frame.pose.t_cam_station_mm, record["pose"]["t_cam_station_mm"])
        assert np.array_equal(frame.pose.R_cam_station, record["pose"]["R_cam_station"])
        for light in record["lights"]:
            index = frame.blob_of_light[layout_ids.index(light["id"])]
            assert index == light["blob"]
            assert np.array_equal(frame.blobs["centroid_px"][index], light["pixel"])
            assert frame.blobs["centroid_sigma_px"][index] == light["sigma_px"]
            assert (bool(frame.blobs["found_at_prediction"][index]) ==
                    light.get("found_at_prediction", False))
    assert [u[0] for u in frame.assignment["unmatched"]] == [
        u["blob"] for u in record["unmatched_blobs"]]


@pytest.mark.parametrize("kind", ["bgr8", "gray16"])
def test_light_poser_gives_the_commands_frames(rendered, kind):
    camera = dockbench.Camera.load(CAMERA)
    layout = dockbench.Layout.load(LAYOUT)
    records = cli_poses(CAMERA, LAYOUT, rendered[kind])
    poser = dockbench.LightPoser(camera, layout)
    files = frames_of(rendered[kind])
    assert len(files) == len(records) == 4
    for path, record in zip(files, records):
        image = dockbench.read_image(path)
        assert image.dtype == (np.uint8 if kind == "bgr8" else np.uint16)
        assert image.shape == ((960, 1280, 3) if kind == "bgr8" else (960, 1280))
        frame = poser.process(image, os.path.basename(path))
        assert frame.has_pose, frame.message
        assert_frame_is_the_commands(frame, record, poser.layout.ids)


def test_light_poser_tracks_with_the_commands_options(rendered, tmp_path):
    camera = dockbench.Camera.load(CAMERA)
    layout = dockbench.Layout.load(LAYOUT)
    survey = tmp_path / "survey.yaml"
    survey.write_text("latitude_deg: 36.06\nlongitude_deg: 120.32\ndepth_m: 12.5\n"
                      "heading_deg: 270\n")
    options = ["--track", "--attitude-prior", "0,0,20", "--merge", "none",
               "--no-second-look", "--survey", str(survey)]
    records = cli_poses(CAMERA, LAYOUT, rendered["bgr8"], *options)
    poser = dockbench.LightPoser(camera, layout, track=True, attitude_prior=(0, 0, 20),
                                 merge="none", second_look=False, survey=str(survey))
    fixes = 0
    for path, record in zip(frames_of(rendered["bgr8"]), records):
        frame = poser.process(dockbench.read_image(path))
        assert frame.tracking == record["tracking"]
        assert_frame_is_the_commands(frame, record, poser.layout.ids)
        assert (frame.navigation is None) == ("navigation" not in record)
        if frame.navigation is not None:
            fixes += 1
            for key in ("latitude_deg", "longitude_deg", "depth_m"):
                assert frame.navigation[key] == record["navigation"][key]
    assert fixes >= 3
    with pytest.raises(ValueError, match="no-such-survey.yaml"):
        dockbench.LightPoser(camera, layout, survey=str(tmp_path / "no-such-survey.yaml"))


def test_the_image_is_read_in_any_memory_order(rendered):
    camera = dockbench.Camera.load(CAMERA)
    layout = dockbench.Layout.load(LAYOUT)
    image = dockbench.read_image(frames_of(rendered["bgr8"])[0])
    poser = dockbench.LightPoser(camera, layout)
    a = poser.process(image)
    flipped = np.ascontiguousarray(image[:, ::-1])[:, ::-1]  # a non-contiguous view
    assert not flipped.flags["C_CONTIGUOUS"]
    b = dockbench.LightPoser(camera, layout).process(flipped)
    assert np.array_equal(a.blobs["centroid_px"], b.blobs["centroid_px"])
    gray_3d = dockbench.LightPoser(camera, layout).process(image[:, :, 1:2])
    gray_2d = dockbench.LightPoser(camera, layout).process(np.ascontiguousarray(image[:, :, 1]))
    assert np.array_equal(gray_3d.blobs["centroid_px"], gray_2d.blobs["centroid_px"])


def test_one_poser_shared_by_threads_gives_each_frame_its_serial_result(rendered):
    camera = dockbench.Camera.load(CAMERA)
    layout = dockbench.Layout.load(LAYOUT)
    images = [dockbench.read_image(p) for p in frames_of(rendered["bgr8"])]
    serial = [dockbench.LightPoser(camera, layout).process(i).pose.t_cam_station_mm
              for i in images]
    shared = dockbench.LightPoser(camera, layout)
    results = {}

    def work(k):
        for _ in range(3):
            results[(k, _)] = shared.process(images[k % len(images)]).pose.t_cam_station_mm

    threads = [threading.Thread(target=work, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for (k, _), t in results.items():
        assert np.array_equal(t, serial[k % len(images)])


def test_bad_images_and_options_raise_with_the_reason():
    camera = dockbench.Camera.load(CAMERA)
    layout = dockbench.Layout.load(LAYOUT)
    poser = dockbench.LightPoser(camera, layout)
    cases = [
        (np.zeros((960, 1280), np.float32), "dtype"),
        (np.zeros((960, 1280, 4), np.uint8), "shape"),
        (np.zeros((960,), np.uint8), "shape"),
        (np.zeros((2, 960, 1280, 3), np.uint8), "shape"),
        ([[0, 1], [2, 3]], "not a numpy array"),
        (np.zeros((0, 5), np.uint8), "empty"),
    ]
    for image, reason in cases:
        with pytest.raises(ValueError, match=reason):
            poser.process(image)
    dark = poser.process(np.zeros((960, 1280), np.uint8))
    assert dark.status == "no_lights" and not dark.has_pose and dark.pose.t_cam_station_mm is None
    assert (dark.blob_of_light == -1).all()
    small = poser.process(np.zeros((480, 640, 3), np.uint8))
    assert small.status == "invalid_image" and "1280 x 960 px" in small.message
    for options, reason in [({"merge": "median"}, "merge"), ({"channel": "uv"}, "channel"),
                            ({"roi": [0, 0, 5000, 10]}, "roi"), ({"field": "top"}, "field"),
                            ({"colour_key": "purple"}, "colour")]:
        with pytest.raises(ValueError, match=reason):
            dockbench.LightPoser(camera, layout, **options)
    with pytest.raises(ValueError, match="missing.png"):
        dockbench.read_image("missing.png")


@pytest.mark.skipif(not os.path.isdir(os.path.join(SHARED, "donn-pool", "frames")),
                    reason="the shared pool footage is not here (DOCKBENCH_SHARED_DATA)")
def test_pool_footage_frames_as_the_command_poses_them(tmp_path):
    camera_path = os.path.join(FIXTURES, "cameras", "donn_pool_720x576.yaml")
    layout_path = os.path.join(FIXTURES, "layouts", "donn_pool_station_drawing.yaml")
    folder = tmp_path / "clip"
    folder.mkdir()
    for n in range(6116, 6122):
        os.symlink(os.path.join(SHARED, "donn-pool", "frames", f"frame_{n}.jpg"),
                   folder / f"frame_{n}.jpg")
    records = cli_poses(camera_path, layout_path, str(folder), "--colour-key", "layout",
                        "--attitude-prior", "0,0,20", "--layout-sigma", "40", "--track")
    poser = dockbench.LightPoser(dockbench.Camera.load(camera_path),
                                 dockbench.Layout.load(layout_path), colour_key="layout",
                                 attitude_prior=(0, 0, 20), layout_sigma_mm=40, track=True)
    posed = 0
    for path, record in zip(sorted(glob.glob(str(folder / "*.jpg"))), records):
        frame = poser.process(dockbench.read_image(path))
        assert frame.detection["colour_keyed"]
        assert_frame_is_the_commands(frame, record, poser.layout.ids)
        posed += frame.has_pose
    assert posed >= 5


def test_calibration_from_images_is_calib_airs(tmp_path):
    target = os.path.join(OPENCV_LEFT, "target.yaml")
    out = tmp_path / "cam.yaml"
    report = tmp_path / "report.json"
    run("calib-air", "--target", target, "--images", OPENCV_LEFT, "--fix-k3", "--folds", "3",
        "-o", str(out), "--json", str(report))
    r = dockbench.calibrate_images(target, OPENCV_LEFT, fix_k3=True, folds=3)
    cli = dockbench.Camera.load(str(out))
    assert np.array_equal(r["camera"].K, cli.K)
    assert r["camera"].distortion == cli.distortion
    with open(report) as f:
        from_cli = json.load(f)
    # cv::calibrateCamera's last digits vary from run to run; dockbench's do not.
    opencv, opencv_cli = r["report"].pop("opencv"), from_cli.pop("opencv")
    assert r["report"] == from_cli
    assert opencv["rms_px"] == pytest.approx(opencv_cli["rms_px"], rel=1e-9)
    assert opencv["camera"]["fx"] == pytest.approx(opencv_cli["camera"]["fx"], rel=1e-9)
    assert len(r["used_views"]) == 13 and len(r["per_view_rms_px"]) == 13
    assert abs(r["rms_px"] - r["opencv_rms_px"]) < 1e-6
    assert r["parameter_names"][:4] == ["fx", "fy", "cx", "cy"]
    cov = np.asarray(r["parameter_covariance"])
    assert np.allclose(np.sqrt(np.diag(cov))[:4], r["parameter_sigma"][:4])
    u = r["uncertainty"]
    assert u["ok"] and u["sigma_px"].shape == (len(u["v_px"]), len(u["u_px"]))
    assert np.nanmin(u["sigma_px"]) == pytest.approx(u["min_px"])
    assert r["cross_validation"]["folds"] == 3
    assert [d["found"] for d in r["detections"]] == [True] * 13
    # The detected corners solve to the same camera through calibrate_corners.
    again = dockbench.calibrate_corners(r["object_points_mm"], r["image_points_px"], 640, 480,
                                        fix_k3=True)
    assert np.array_equal(again["camera"].K, r["camera"].K)
    assert np.array_equal(again["uncertainty"]["sigma_px"], u["sigma_px"], equal_nan=True)


def board_views(camera, rng, views=8):
    """A 9 x 6 board of 25 mm squares seen from several tilted poses."""
    grid = np.array([[25.0 * i, 25.0 * j, 0.0] for j in range(6) for i in range(9)])
    grid -= grid.mean(axis=0)
    object_points, image_points = [], []
    for k in range(views):
        a, b = np.radians(rng.uniform(-30, 30, 2))
        Rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
        Ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
        t = np.array([rng.uniform(-60, 60), rng.uniform(-40, 40), rng.uniform(450, 700)])
        px = camera.project(grid @ (Ry @ Rx).T + t)
        assert np.isfinite(px).all()
        object_points.append(grid)
        image_points.append(px)
    return object_points, image_points


def test_calibration_from_corners_recovers_a_known_camera():
    K = np.array([[820.0, 0.0, 331.0], [0.0, 815.0, 247.0], [0.0, 0.0, 1.0]])
    truth = dockbench.Camera.from_matrix(K, 640, 480, distortion=[-0.21, 0.09, 0.001, -0.0005])
    object_points, image_points = board_views(truth, np.random.default_rng(4))
    r = dockbench.calibrate_corners(object_points, image_points, 640, 480, fix_k3=True)
    assert r["rms_px"] < 1e-6
    assert np.allclose(r["camera"].K, K, atol=1e-5)
    assert np.allclose(r["camera"].distortion[:4], truth.distortion, atol=1e-7)
    rng = np.random.default_rng(5)
    noisy = [p + rng.normal(0.0, 0.2, p.shape) for p in image_points]
    r = dockbench.calibrate_corners(object_points, noisy, 640, 480, fix_k3=True)
    fx_sigma = r["parameter_sigma"][0]
    assert 0.0 < fx_sigma < 5.0 and abs(r["camera"].fx_px - 820.0) < 5 * fx_sigma


def test_bad_corners_and_options_raise_with_the_reason():
    truth = dockbench.Camera.pinhole(800.0, 640, 480)
    obj, img = board_views(truth, np.random.default_rng(6), views=4)
    nan = [p.copy() for p in img]
    nan[1][3, 0] = np.nan
    outside = [p.copy() for p in img]
    outside[2][0] = [-50.0, 10.0]
    cases = [
        ((obj[:2], img[:2]), {}, "at least 3"),
        ((obj, img[:3]), {}, "views"),
        ((obj, nan), {}, r"image_points_px\[1\]: row 3 is not finite"),
        ((obj, outside), {}, r"image_points_px\[2\]: row 0 is outside"),
        ((obj, [p[:10] for p in img]), {}, "pixels for"),
        ((obj, [p[:, :1] for p in img]), {}, "shape"),
        ((obj, img), {"model": "fisheye", "fix_k3": True}, "fisheye"),
        ((obj, img), {"model": "pinhole"}, "model"),
        ((obj, img), {"folds": 1}, "folds"),
        ((obj, img), {"outlier_sigma": 1.0}, "outlier_sigma"),
        ((obj, img), {"uncertainty_step_px": 0.0}, "uncertainty_step_px"),
    ]
    for (o, i), options, reason in cases:
        with pytest.raises(ValueError, match=reason):
            dockbench.calibrate_corners(o, i, 640, 480, **options)
    with pytest.raises(ValueError, match="width_px"):
        dockbench.calibrate_corners(obj, img, 0, 480)
    with pytest.raises(ValueError, match="missing.yaml"):
        dockbench.calibrate_images("missing.yaml", OPENCV_LEFT)
    with pytest.raises(ValueError, match="no image|nothing|not"):
        dockbench.calibrate_images(os.path.join(OPENCV_LEFT, "target.yaml"),
                                   os.path.join(FIXTURES, "layouts"))


def test_camera_and_layout_files_round_trip(tmp_path):
    K = np.array([[700.5, 0.25, 640.125], [0.0, 699.75, 480.5], [0.0, 0.0, 1.0]])
    camera = dockbench.Camera.from_matrix(K, 1280, 960, distortion=[-0.1, 0.02, 0.0, 0.001, 0.0],
                                          name="mine")
    assert camera.model == "radtan" and np.array_equal(camera.K, K)
    path = tmp_path / "camera.yaml"
    camera.save(str(path))
    back = dockbench.Camera.load(str(path))
    assert np.array_equal(back.K, K) and back.distortion == camera.distortion
    points = np.array([[100.0, -50.0, 2000.0], [-800.0, 600.0, 1500.0]])
    assert np.array_equal(back.project(points), camera.project(points))
    assert np.array_equal(dockbench.Camera.from_yaml(camera.to_ros_yaml()).K, K)
    opencv = tmp_path / "camera_opencv.yml"
    camera.save(str(opencv), format="opencv")
    assert np.array_equal(dockbench.Camera.load(str(opencv)).K, K)
    # An existing file the user made is replaced only when asked, and stays
    # as it was otherwise; one dockbench wrote is replaced (the command
    # line's rule).
    mine = tmp_path / "notes.yaml"
    mine.write_text("my notes\n")
    with pytest.raises(ValueError, match=r"not written by dockbench: not replaced \(overwrite=True"):
        camera.save(str(mine))
    assert mine.read_text() == "my notes\n"
    with pytest.raises(ValueError, match="is a folder"):
        camera.save(str(tmp_path))
    camera.save(str(path))
    camera.save(str(mine), overwrite=True)
    assert dockbench.Camera.load(str(mine)).K.shape == (3, 3)
    layout = dockbench.Layout.load(LAYOUT)
    layout_path = tmp_path / "layout.yaml"
    layout.save(str(layout_path))
    again = dockbench.Layout.load(str(layout_path))
    assert np.array_equal(again.positions_in_station_mm, layout.positions_in_station_mm)
    assert dockbench.Layout.from_yaml(layout.to_yaml()).ids == layout.ids
    assert sorted(os.listdir(tmp_path)) == ["camera.yaml", "camera_opencv.yml", "layout.yaml",
                                            "notes.yaml"]
    for K_bad, reason in [(np.eye(2), "shape"), ([[1, 0, 0], [1, 1, 0], [0, 0, 1]], "expected"),
                          ([[-5, 0, 0], [0, 5, 0], [0, 0, 1]], "camera")]:
        with pytest.raises(ValueError, match=reason):
            dockbench.Camera.from_matrix(np.asarray(K_bad, float), 640, 480)
    with pytest.raises(ValueError, match="fisheye has 4"):
        dockbench.Camera.from_matrix(K, 1280, 960, distortion=[0.1], model="fisheye")
    with pytest.raises(ValueError, match="camera YAML"):
        dockbench.Camera.from_yaml("image_width: [")


def test_compare_layouts_is_each_check_and_the_reports_table():
    camera = dockbench.Camera.load(CAMERA)
    names = ["paper_ring8", "ring8_plus_offplane"]
    layouts = [dockbench.Layout.load(os.path.join(FIXTURES, "layouts", n + ".yaml"))
               for n in names]
    compared = dockbench.compare_layouts(camera, layouts, ENVELOPE, trials=6, seed=3)
    table = compared["by_distance"]
    for layout, check in zip(layouts, compared["layouts"]):
        alone = dockbench.check_layout(camera, layout, ENVELOPE, trials=6, seed=3)
        for key, column in alone["cells"].items():
            assert np.array_equal(column, check["cells"][key], equal_nan=True), key
        cells = check["cells"]
        rows = [i for i, name in enumerate(table["layout"]) if name == check["layout"]]
        assert len(rows) == len(np.unique(cells["distance_m"]))
        for i in rows:
            at = (cells["distance_m"] == table["distance_m"][i]) & (cells["solved"] > 0)
            assert table["cells"][i] == np.sum(cells["distance_m"] == table["distance_m"][i])
            if at.any():
                assert table["position_rms_mm"][i] == pytest.approx(
                    np.mean(cells["position_rms_mm"][at]), rel=1e-12)
    with pytest.raises(ValueError, match="at least two"):
        dockbench.compare_layouts(camera, layouts[:1], ENVELOPE)


def test_ground_study_of_cases_in_memory_is_the_study_files(tmp_path):
    camera = dockbench.Camera.load(CAMERA)
    layout = dockbench.Layout.load(LAYOUT)
    cases, yaml_cases = [], []
    for k, (yaw, z) in enumerate([(5.0, 4000.0), (-12.0, 7000.0)]):
        pose = dockbench.estimate_pose(camera, layout, camera.project(
            layout.positions_in_station_mm + [30.0 * k, -20.0, z]))
        R = np.array(pose.R_cam_station)
        t = np.array(pose.t_cam_station_mm)
        pixels = camera.project(layout.positions_in_station_mm @ R.T + t)
        cases.append({"id": f"c{k}", "pixels_px": pixels, "R_cam_station": R,
                      "t_cam_station_mm": t})
        ypr = pose.ypr_deg
        labels = ", ".join(f"{i}: [{u!r}, {v!r}]" for i, (u, v) in zip(layout.ids, pixels))
        yaml_cases.append(
            f"  - id: c{k}\n    pixels: {{{labels}}}\n    ground_truth:\n"
            f"      yaw_pitch_roll_deg: [{ypr[0]!r}, {ypr[1]!r}, {ypr[2]!r}]\n"
            f"      position_mm: [{t[0]!r}, {t[1]!r}, {t[2]!r}]\n")
    study = tmp_path / "study.yaml"
    study.write_text(f"camera: {CAMERA}\nlayout: {LAYOUT}\nnoise_levels_px: [0, 2]\n"
                     f"trials: 50\nseed: 9\ncases:\n" + "".join(yaml_cases))
    from_file = dockbench.run_ground_study(str(study))
    in_memory = dockbench.run_ground_study_cases(camera, layout, cases,
                                                 noise_levels_px=[0, 2], trials=50, seed=9)
    assert in_memory["case_ids"] == ["c0", "c1"]
    assert np.array_equal(in_memory["ok"], from_file["ok"])
    assert np.allclose(in_memory["position_error_mm"], from_file["position_error_mm"],
                       atol=1e-6, equal_nan=True)
    assert np.nanmax(in_memory["position_error_mm"][0]) < 1e-6
    bad = [
        ([dict(cases[0], pixels_px=cases[0]["pixels_px"][:5])], "5 pixels"),
        ([dict(cases[0], R_cam_station=2 * np.eye(3))], "not a rotation"),
        ([dict(cases[0], t_cam_station_mm=[0, 0, -100])], "not in front"),
        ([dict(cases[0], t_cam_station_mm=[0, 0])], "expected 3"),
        ([cases[0], cases[0]], "duplicate"),
        ([{"pixels_px": cases[0]["pixels_px"]}], "needs 'R_cam_station'"),
        ([dict(cases[0], colour="red")], "unknown key 'colour'"),
        (["case"], "expected a dict"),
        ([], "no cases"),
    ]
    for bad_cases, reason in bad:
        with pytest.raises(ValueError, match=reason):
            dockbench.run_ground_study_cases(camera, layout, bad_cases, trials=5)
    with pytest.raises(ValueError, match="solver"):
        dockbench.run_ground_study_cases(camera, layout, cases, solver="p3p")
    with pytest.raises(ValueError, match="trials"):
        dockbench.run_ground_study_cases(camera, layout, cases, trials=0)


def test_a_port_from_its_file_projects_through_it_and_is_saved(tmp_path):
    camera = dockbench.Camera.from_matrix(
        np.array([[1000.0, 0, 640], [0, 1000.0, 480], [0, 0, 1]]), 1280, 960)
    port_file = os.path.join(FIXTURES, "ports", "acrylic_20mm_sea.yaml")
    wet = camera.with_port(port_file)
    assert wet.port == "flat" and camera.port == "none"
    # A point in the water off the axis appears further from the centre than
    # in air: a flat port narrows the field of view by about the water's
    # index (1.34).
    point = np.array([[500.0, 0.0, 3000.0]])
    dry_u = camera.project(point)[0, 0] - 640.0
    wet_u = wet.project(point)[0, 0] - 640.0
    assert 1.25 < wet_u / dry_u < 1.4
    with open(port_file) as f:
        again = camera.with_port_yaml(f.read())
    assert np.array_equal(again.project(point), wet.project(point))
    path = tmp_path / "wet.yaml"
    wet.save(str(path))
    back = dockbench.Camera.load(str(path))
    assert back.port == "flat" and np.array_equal(back.project(point), wet.project(point))
    with pytest.raises(ValueError, match="missing.yaml"):
        camera.with_port("missing.yaml")
    with pytest.raises(ValueError, match="port YAML"):
        camera.with_port_yaml("distance_mm: -5")
    # A complex array is refused, not cast to its real part.
    with pytest.raises(ValueError, match="real numbers"):
        camera.project(np.zeros((2, 3), dtype=complex) + 1j)


def test_light_poser_filter_is_the_commands_and_takes_a_frames_time(rendered):
    camera = dockbench.Camera.load(CAMERA)
    layout = dockbench.Layout.load(LAYOUT)
    records = cli_poses(CAMERA, LAYOUT, rendered["bgr8"], "--filter", "--fps", "2")
    poser = dockbench.LightPoser(camera, layout, filter=True, fps=2.0)
    timed = dockbench.LightPoser(camera, layout, filter=True, fps=2.0)
    for k, (path, record) in enumerate(zip(frames_of(rendered["bgr8"]), records)):
        image = dockbench.read_image(path)
        frame = poser.process(image)
        assert frame.filter["status"] == record["filter"]["status"]
        if "pose" in record["filter"]:
            assert np.allclose(frame.filter["pose"]["t_cam_station_mm"],
                               record["filter"]["pose"]["t_cam_station_mm"], atol=1e-9)
            assert frame.filter["time_s"] == pytest.approx(0.5 * k)
        # The caller's clock instead of the frame's number / fps.
        own = timed.process(image, time_s=10.0 + k)
        if "time_s" in own.filter:
            assert own.filter["time_s"] == pytest.approx(10.0 + k)
    assert dockbench.LightPoser(camera, layout).process(image).filter is None
