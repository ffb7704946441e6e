#!/usr/bin/env python3
"""Peak resident memory and wall time of `dockbench pose --pixels` over 10^4,
10^5 and 10^6 frames (the bundled approach's pixels, each frame under its own
name), from the kernel's figures for each run (os.wait4).

    python3 bench/memory.py [BUILD_DIR] [MAX_FRAMES]
"""
import os
import subprocess
import sys
import tempfile
import time

build = sys.argv[1] if len(sys.argv) > 1 else "build"
max_frames = int(sys.argv[2]) if len(sys.argv) > 2 else 10**6
db = os.path.join(build, "apps", "dockbench")
rows = [line for line in open("fixtures/pose/approach_pixels.csv")
        if not line.startswith("#")]
frames = {}
for line in rows[1:]:
    frame, rest = line.split(",", 1)
    frames.setdefault(frame, []).append(rest)
pattern = list(frames.values())

print("| frames | input (MB) | peak resident (MB) | wall (s) | per frame (us) |")
print("|---|---|---|---|---|")
with tempfile.TemporaryDirectory() as tmp:
    n = 10**4
    while n <= max_frames:
        pixels = os.path.join(tmp, f"pixels_{n}.csv")
        with open(pixels, "w") as out:
            out.write(rows[0])
            for k in range(n):
                for rest in pattern[k % len(pattern)]:
                    out.write(f"f{k},{rest}")
        command = [db, "pose", "--camera", "fixtures/cameras/synthetic_1280x960.yaml",
                   "--layout", "fixtures/layouts/paper_ring8.yaml", "--pixels", pixels,
                   "--pixel-sigma", "0.5", "-o", os.path.join(tmp, f"poses_{n}.jsonl")]
        t = time.perf_counter()
        process = subprocess.Popen(command, stderr=subprocess.DEVNULL)
        _, status, usage = os.wait4(process.pid, 0)
        wall = time.perf_counter() - t
        assert os.waitstatus_to_exitcode(status) == 0, command
        size = os.path.getsize(pixels) / 1e6
        print(f"| {n} | {size:.0f} | {usage.ru_maxrss / 1024:.0f} | {wall:.1f} | "
              f"{1e6 * wall / n:.0f} |")
        os.remove(pixels)
        n *= 10
