#!/usr/bin/env python3
"""Wall time of `dockbench pose` on frames through the command line, start-up
and decode included, median of 7 runs: a 30-frame pool clip (with
DOCKBENCH_SHARED_DATA) and 150 rendered 1280 x 960 frames, as the PNGs render
writes and as BMP (with Pillow).

    python3 bench/frames.py [BUILD_DIR]
"""
import glob
import os
import statistics
import subprocess
import sys
import tempfile
import time

build = sys.argv[1] if len(sys.argv) > 1 else "build"
db = os.path.join(build, "apps", "dockbench")


def median_ms(command):
    times = []
    for _ in range(7):
        t = time.perf_counter()
        subprocess.run(command, check=True, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t)
    return 1000.0 * statistics.median(times)


runs = []
shared = os.environ.get("DOCKBENCH_SHARED_DATA")
if shared:
    runs.append(("pool clip 6201 (720x576 JPEG, tracked)", 30, [
        db, "pose", "--quiet", "--camera", "fixtures/cameras/donn_pool_720x576.yaml",
        "--layout", "fixtures/layouts/donn_pool_station_drawing.yaml", "--images",
        os.path.join(shared, "donn-pool/frames/frame_62*.jpg"), "--attitude-prior",
        "0,0,20", "--layout-sigma", "40", "--track", "-o", "/dev/null"]))
with tempfile.TemporaryDirectory() as tmp:
    png = os.path.join(tmp, "png")
    subprocess.run([db, "render", "--camera", "fixtures/cameras/synthetic_1280x960.yaml",
                    "--layout", "fixtures/layouts/paper_ring8.yaml", "--approach",
                    "12,4,150", "--water", "coastal", "--seed", "7", "-o", png],
                   check=True, stdout=subprocess.DEVNULL)
    ring = [db, "pose", "--quiet", "--camera", "fixtures/cameras/synthetic_1280x960.yaml",
            "--layout", "fixtures/layouts/paper_ring8.yaml", "--attitude-prior", "0,0,10",
            "-o", "/dev/null", "--images"]
    runs.append(("150 rendered frames, PNG", 150, ring + [png]))
    try:
        from PIL import Image
        bmp = os.path.join(tmp, "bmp")
        os.makedirs(bmp)
        for f in sorted(glob.glob(os.path.join(png, "frame*.png"))):
            Image.open(f).save(os.path.join(bmp, os.path.basename(f)[:-4] + ".bmp"))
        runs.append(("150 rendered frames, BMP", 150, ring + [bmp]))
    except ImportError:
        pass
    print("| frames | wall (ms) | per frame (ms) |")
    print("|---|---|---|")
    for name, n, command in runs:
        ms = median_ms(command)
        print(f"| {name} | {ms:.0f} | {ms / n:.2f} |")
