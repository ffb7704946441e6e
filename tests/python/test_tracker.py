"""The tracker from Python (issue 33): estimate_poses(filter=True) gives per
frame what `dockbench pose --pixels --filter` prints, and the Tracker class
fed the same frames agrees with both; its statuses and refusals."""
import json
import os
import subprocess

import numpy as np
import pytest

import dockbench

FIXTURES = os.environ.get("DOCKBENCH_FIXTURES_DIR", "fixtures")
CAMERA = os.path.join(FIXTURES, "cameras", "donn_pool_720x576.yaml")
LAYOUT = os.path.join(FIXTURES, "layouts", "donn_pool_station_drawing.yaml")
FPS = 30.0


def approach_pixels(camera, layout, frames=90, seed=5, noise_px=0.5):
    """An approach from 8 m at 1 m/s, yawing; (F, N, 2) pixels with 0.5 px of noise."""
    rng = np.random.default_rng(seed)
    points = layout.positions_in_station_mm
    out = []
    for k in range(frames):
        t = k / FPS
        yaw = np.radians(3.0 * np.sin(0.8 * t))
        R = np.array([[np.cos(yaw), 0, np.sin(yaw)], [0, 1, 0], [-np.sin(yaw), 0, np.cos(yaw)]])
        position = np.array([150.0 * np.sin(0.5 * t), -60.0, -(8000.0 - 1000.0 * t)])
        in_cam = (points - position) @ R  # R_station_cam = R: x_cam = R^T (X - p)
        out.append(camera.project(in_cam) + rng.normal(0.0, noise_px, (len(points), 2)))
    return np.array(out)


def write_pixels(path, layout, pixels):
    """The frames' pixels as a `pose --pixels` file, frame k named f<k>."""
    with open(path, "w") as f:
        f.write("frame,id,u,v\n")
        for k, frame in enumerate(pixels):
            for light_id, (u, v) in zip(layout.ids, frame):
                f.write(f"f{k:03d},{light_id},{u!r},{v!r}\n")


@pytest.fixture(scope="module")
def scene():
    return dockbench.Camera.load(CAMERA), dockbench.Layout.load(LAYOUT)


def close(a, b):
    return np.allclose(np.asarray(a, float), np.asarray(b, float), rtol=1e-9, atol=1e-6)


def test_estimate_poses_filter_is_what_the_command_line_prints(scene, tmp_path):
    camera, layout = scene
    pixels = approach_pixels(camera, layout)
    results = dockbench.estimate_poses(camera, layout, pixels, filter=True, fps=FPS,
                                       pixel_sigma_px=0.5, accel_noise_m_s2=0.2,
                                       angular_accel_noise_deg_s2=5.0)
    csv = tmp_path / "pixels.csv"
    write_pixels(csv, layout, pixels)
    out = subprocess.run(
        [os.environ["DOCKBENCH_CLI"], "pose", "--camera", CAMERA, "--layout", LAYOUT,
         "--pixels", str(csv), "--filter", "--fps", str(FPS), "--pixel-sigma", "0.5",
         "--accel-noise", "0.2", "--angular-accel-noise", "5", "-o", "-"],
        check=True, capture_output=True, text=True).stdout.splitlines()
    assert len(out) == len(results)
    statuses = []
    for line, result in zip(out, results):
        printed = json.loads(line)["filter"]
        mine = result.filter
        statuses.append(mine["status"])
        assert mine["status"] == printed["status"]
        if "pose" in printed:
            assert close(mine["pose"]["t_cam_station_mm"], printed["pose"]["t_cam_station_mm"])
            assert close(mine["covariance"], printed["covariance"])
    assert statuses[0] == "started" and set(statuses[1:]) == {"tracking"}


def test_the_tracker_class_agrees_and_smooths(scene):
    camera, layout = scene
    pixels = approach_pixels(camera, layout)
    results = dockbench.estimate_poses(camera, layout, pixels, filter=True, fps=FPS,
                                       pixel_sigma_px=0.5)
    tracker = dockbench.Tracker(camera, layout, keep_history=True)
    for k, frame in enumerate(pixels):
        step = tracker.step(k / FPS, frame, ids=layout.ids, sigma_px=0.5,
                            start=results[0] if k == 0 else None)
        assert step["status"] == results[k].filter["status"]
        assert close(step["pose"]["t_cam_station_mm"],
                     results[k].filter["pose"]["t_cam_station_mm"])
        assert step["nis_dof"] == 16 if k else True
    assert tracker.tracking
    smoothed = tracker.smoothed()
    assert len(smoothed) == len(pixels) and all(s is not None for s in smoothed)
    # The last frame's smoothed state is its filtered one.
    assert close(smoothed[-1]["pose"]["t_cam_station_mm"], step["pose"]["t_cam_station_mm"])


def test_the_tracker_without_ids_names_the_lights_by_prediction(scene):
    camera, layout = scene
    pixels = approach_pixels(camera, layout, frames=10)
    start = dockbench.estimate_pose(camera, layout, pixels[0], pixel_sigma_px=0.5)
    tracker = dockbench.Tracker(camera, layout)
    tracker.step(0.0, pixels[0], ids=layout.ids, sigma_px=0.5, start=start)
    order = np.arange(len(layout.ids))[::-1]
    step = tracker.step(1 / FPS, pixels[1][order], sigma_px=0.5)
    assert step["status"] == "tracking"
    assert [light["id"] for light in sorted(step["lights"], key=lambda l: l["blob"])] == \
        [layout.ids[i] for i in order]


def test_the_tracker_floors_each_pixels_sigma_at_the_given_floor(scene):
    """Pixels stated at 0.02 px: the filter weighs them at its 0.25 px floor
    unless a floor is given (as pose --centroid-sigma-floor)."""
    camera, layout = scene
    pixels = approach_pixels(camera, layout, frames=6, noise_px=0.02)
    start = dockbench.estimate_pose(camera, layout, pixels[0], pixel_sigma_px=0.02)
    sigmas = []
    for options in ({}, {"centroid_sigma_floor_px": 0.02}):
        tracker = dockbench.Tracker(camera, layout, **options)
        tracker.step(0.0, pixels[0], ids=layout.ids, sigma_px=0.02, start=start)
        for k in range(1, len(pixels)):
            step = tracker.step(k / FPS, pixels[k], ids=layout.ids, sigma_px=0.02)
        assert step["status"] == "tracking", step
        sigmas.append(np.sqrt(np.trace(np.asarray(step["covariance"])[3:, 3:])))
    assert sigmas[1] < 0.5 * sigmas[0], sigmas
    with pytest.raises(ValueError, match="centroid_sigma_floor_px"):
        dockbench.Tracker(camera, layout, centroid_sigma_floor_px=-1.0)


def test_the_tracker_refuses_what_it_cannot_use(scene):
    camera, layout = scene
    with pytest.raises(TypeError, match="solver"):
        dockbench.Tracker(camera, layout, solver="opencv-epnp")
    with pytest.raises(ValueError, match="accel_noise_m_s2"):
        dockbench.Tracker(camera, layout, accel_noise_m_s2=0.0)
    tracker = dockbench.Tracker(camera, layout)
    with pytest.raises(ValueError, match="sigma_px"):
        tracker.step(0.0, np.zeros((2, 2)), sigma_px=-1.0)
    first = tracker.step(1.0, np.zeros((0, 2)))
    assert first["status"] == "initialising"
    again = tracker.step(0.5, np.zeros((0, 2)))
    assert again["status"] == "invalid_time" and "not after" in again["message"]
    with pytest.raises(ValueError, match="frame '0' has no time: give fps"):
        dockbench.estimate_poses(camera, layout, np.zeros((1, 8, 2)), filter=True,
                                 pixel_sigma_px=0.5)
    with pytest.raises(ValueError, match="times_s: 2 times for 1 frames"):
        dockbench.estimate_poses(camera, layout, np.zeros((1, 8, 2)), times_s=[0, 1],
                                 filter=True, pixel_sigma_px=0.5)


def test_estimate_poses_takes_the_frames_times(scene):
    camera, layout = scene
    pixels = approach_pixels(camera, layout, frames=5)
    times = [0.0, 0.1, 0.25, 0.3, 0.7]
    results = dockbench.estimate_poses(camera, layout, pixels, times_s=times, filter=True,
                                       pixel_sigma_px=0.5)
    assert [r.filter["time_s"] for r in results] == times


def test_singers_model_from_python_is_the_command_lines(scene, tmp_path):
    """motion_model="singer" with its parameters as keywords gives what
    `pose --filter --motion-model singer` prints; its parameters without it
    are refused."""
    camera, layout = scene
    pixels = approach_pixels(camera, layout, frames=30)
    singer = {"motion_model": "singer", "manoeuvre_accel_m_s2": 0.2,
              "manoeuvre_time_s": 2.0}
    results = dockbench.estimate_poses(camera, layout, pixels, filter=True, fps=FPS,
                                       pixel_sigma_px=0.5, **singer)
    tracker = dockbench.Tracker(camera, layout, **singer)
    for k, frame in enumerate(pixels):
        step = tracker.step(k / FPS, frame, ids=layout.ids, sigma_px=0.5,
                            start=results[0] if k == 0 else None)
        assert step["status"] == results[k].filter["status"]
        assert close(step["covariance"], results[k].filter["covariance"])
    csv = tmp_path / "pixels.csv"
    write_pixels(csv, layout, pixels)
    out = subprocess.run(
        [os.environ["DOCKBENCH_CLI"], "pose", "--camera", CAMERA, "--layout", LAYOUT,
         "--pixels", str(csv), "--filter", "--fps", str(FPS), "--pixel-sigma", "0.5",
         "--motion-model", "singer", "--manoeuvre-accel", "0.2", "--manoeuvre-time", "2",
         "-o", "-"], check=True, capture_output=True, text=True).stdout.splitlines()
    printed = json.loads(out[-1])["filter"]
    assert close(printed["pose"]["t_cam_station_mm"], step["pose"]["t_cam_station_mm"])
    assert close(printed["acceleration_cam_mm_s2"], step["acceleration_cam_mm_s2"])
    assert "angular_acceleration_cam_deg_s2" in printed
    plain = dockbench.estimate_poses(camera, layout, pixels, filter=True, fps=FPS,
                                     pixel_sigma_px=0.5)
    assert not close(plain[-1].filter["covariance"], step["covariance"])
    assert "acceleration_cam_mm_s2" not in plain[-1].filter
    with pytest.raises(ValueError, match="manoeuvre_time_s.*apply with motion_model"):
        dockbench.Tracker(camera, layout, manoeuvre_time_s=2.0)
    with pytest.raises(ValueError, match="motion_model"):
        dockbench.Tracker(camera, layout, motion_model="jerk")
