#!/usr/bin/env python3
"""Start-up of the `dockbench` binary: the wall time of short runs, median of
21, with OpenCV's videoio and imgcodecs loaded at start (LD_PRELOAD: the
libraries the binary loaded when it linked them) and without (the plugins,
loaded by a run that reads video or images), in the same run; and the time
`import dockbench` adds to numpy's own import.

    python3 bench/startup.py [BUILD_DIR]      (DOCKBENCH_SHARED_DATA: the pool frame)
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

build = sys.argv[1] if len(sys.argv) > 1 else "build"
db = os.path.join(build, "apps", "dockbench")
linked_before = ":".join(f"/usr/lib/x86_64-linux-gnu/libopencv_{m}.so.406"
                         for m in ("videoio", "imgcodecs"))
with open("fixtures/pose/approach_pixels.csv") as f:
    rows = [line for line in f if not line.startswith("#")][:9]  # header + one frame
one_frame = tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False)
one_frame.write("".join(rows))
one_frame.close()
runs = {
    "dockbench --version": [db, "--version"],
    "pose --pixels, one frame": [
        db, "pose", "--camera", "fixtures/cameras/synthetic_1280x960.yaml", "--layout",
        "fixtures/layouts/paper_ring8.yaml", "--pixels", one_frame.name, "-o", "-"],
}
shared = os.environ.get("DOCKBENCH_SHARED_DATA")
if shared:
    runs["pose --image, one pool frame (720x576 JPEG)"] = [
        db, "pose", "--quiet", "--camera", "fixtures/cameras/donn_pool_720x576.yaml",
        "--layout", "fixtures/layouts/donn_pool_station_drawing.yaml", "--image",
        os.path.join(shared, "donn-pool/frames/frame_6201.jpg"), "--attitude-prior",
        "0,0,20", "--layout-sigma", "40", "-o", "-"]


def median_ms(command, env):
    times = []
    for _ in range(21):
        t = time.perf_counter()
        subprocess.run(command, env=env, capture_output=True, check=True)
        times.append(time.perf_counter() - t)
    return 1000.0 * statistics.median(times)


print("| run | videoio and imgcodecs at start (ms) | plugins (ms) | ratio |")
print("|---|---|---|---|")
for name, command in runs.items():
    before = median_ms(command, dict(os.environ, LD_PRELOAD=linked_before))
    now = median_ms(command, dict(os.environ))
    print(f"| {name} | {before:.0f} | {now:.0f} | {before / now:.2f} |")
os.unlink(one_frame.name)

# Python: the module's import beyond numpy's (both in a fresh interpreter).
python = "/usr/bin/python3"
env = dict(os.environ, PYTHONPATH=os.path.join(build, "python"))
numpy_ms = median_ms([python, "-c", "import numpy"], env)
module_ms = median_ms([python, "-c", "import numpy, dockbench"], env)
print(f"\n`import dockbench` beyond numpy: {module_ms - numpy_ms:.0f} ms "
      f"(numpy {numpy_ms:.0f} ms, both {module_ms:.0f} ms)")
