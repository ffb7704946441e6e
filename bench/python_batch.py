#!/usr/bin/env python3
"""The Python module's pose calls against the C++ loop they wrap, on the same
frames in the same run: estimate_poses (one call over every frame, the GIL
released) and estimate_pose in a Python loop, each as a ratio to
workflow::PosePixelFrames timed by bench/pose_pixels_bench. Prints a Markdown
table (docs/python.md keeps one).

  PYTHONPATH=build/python python3 bench/python_batch.py [--frames N] [--seed S]
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

import numpy as np

import dockbench

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
CAMERA = os.path.join(ROOT, "fixtures", "cameras", "synthetic_1280x960.yaml")
LAYOUT = os.path.join(ROOT, "fixtures", "layouts", "paper_ring8.yaml")


def frames_of(camera, layout, n, seed):
    """n views of the ring from 3 to 10 m, 0.5 px of noise; seeded."""
    rng = np.random.default_rng(seed)
    out = np.empty((n, len(layout), 2))
    for f in range(n):
        t = np.array([rng.uniform(-500, 500), rng.uniform(-500, 500), rng.uniform(3000, 10000)])
        a, b = np.radians(rng.uniform(-15, 15, 2))
        R = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]]) @ \
            np.array([[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]])
        out[f] = camera.project(layout.positions_in_station_mm @ R.T + t)
    return out + rng.normal(0.0, 0.5, out.shape)


def best_of(repeats, f):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--bench", default=os.path.join(ROOT, "build", "bench",
                                                        "pose_pixels_bench"))
    args = parser.parse_args()
    camera, layout = dockbench.Camera.load(CAMERA), dockbench.Layout.load(LAYOUT)
    frames = frames_of(camera, layout, args.frames, args.seed)
    with tempfile.TemporaryDirectory() as tmp:
        pixels = os.path.join(tmp, "pixels.csv")
        with open(pixels, "w") as f:
            f.write("frame,id,u,v\n")
            for k, frame in enumerate(frames):
                for i, (u, v) in zip(layout.ids, frame):
                    f.write(f"{k},{i},{u!r},{v!r}\n")
        run = subprocess.run([args.bench, CAMERA, LAYOUT, pixels, "--benchmark_format=json",
                              "--benchmark_filter=PosePixelFrames/covariance",
                              "--benchmark_min_time=2"], check=True, capture_output=True,
                             text=True)
    cpp_s = json.loads(run.stdout)["benchmarks"][0]["real_time"] / 1000.0  # ms
    batch_s = best_of(5, lambda: dockbench.estimate_poses(camera, layout, frames,
                                                          pixel_sigma_px=0.5))
    loop_s = best_of(3, lambda: [dockbench.estimate_pose(camera, layout, f, pixel_sigma_px=0.5)
                                 for f in frames])
    n = len(frames)
    print(f"{n} frames of the paper's ring, 3-10 m, 0.5 px noise, seed {args.seed}; "
          "pose with covariance; best of 5 (batch) and 3 (loop) runs, C++ by Google Benchmark.")
    print()
    print("| call | us per frame | ratio to the C++ loop |")
    print("|---|---:|---:|")
    for name, s in [("C++ workflow::PosePixelFrames", cpp_s),
                    ("Python estimate_poses (one call)", batch_s),
                    ("Python estimate_pose in a loop", loop_s)]:
        print(f"| {name} | {1e6 * s / n:.1f} | {s / cpp_s:.2f} |")


if __name__ == "__main__":
    main()
