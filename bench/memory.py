#!/usr/bin/env python3
"""Peak resident memory and wall time of `dockbench pose --pixels` over 10^4,
10^5 and 10^6 frames (the bundled approach's pixels, each frame under its own
name), from the kernel's figures for each run (os.wait4). With
DOCKBENCH_SHARED_DATA, the same for pose on frames over 10^3, 10^4 and 10^5
of the pool's JPEGs (cycled), tracked and with --report: as a folder of
links to them (--images) and as one MJPG AVI of their bytes (--video).

    python3 bench/memory.py [BUILD_DIR] [MAX_FRAMES] [MAX_CAMERA_FRAMES]
"""
import glob
import struct
import os
import subprocess
import sys
import tempfile
import time

build = sys.argv[1] if len(sys.argv) > 1 else "build"
max_frames = int(sys.argv[2]) if len(sys.argv) > 2 else 10**6
max_camera_frames = int(sys.argv[3]) if len(sys.argv) > 3 else 10**5
db = os.path.join(build, "apps", "dockbench")
rows = [line for line in open("fixtures/pose/approach_pixels.csv")
        if not line.startswith("#")]
frames = {}
for line in rows[1:]:
    frame, rest = line.split(",", 1)
    frames.setdefault(frame, []).append(rest)
pattern = list(frames.values())

def run(command):
    """Peak resident MB and wall seconds of one run."""
    t = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.perf_counter() - t
    assert os.waitstatus_to_exitcode(status) == 0, command
    return usage.ru_maxrss / 1024, wall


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
        peak, wall = run(command)
        size = os.path.getsize(pixels) / 1e6
        print(f"| {n} | {size:.0f} | {peak:.0f} | {wall:.1f} | "
              f"{1e6 * wall / n:.0f} |")
        os.remove(pixels)
        n *= 10


def write_mjpg_avi(path, jpegs, count, fps=25):
    """An AVI 1.0 of `count` frames cycling through the JPEG files' bytes
    (RIFF: hdrl with avih, strl with strh and strf; movi of 00dc chunks;
    idx1), which OpenCV's FFmpeg back-end reads as MJPG."""
    data = [open(j, "rb").read() for j in jpegs]
    width, height = 720, 576

    def chunk(tag, payload):
        return tag + struct.pack("<I", len(payload)) + payload + b"\0" * (len(payload) % 2)

    avih = struct.pack("<14I", 1000000 // fps, 0, 0, 0x10, count, 0, 1, 0, width, height,
                       0, 0, 0, 0)
    strh = (b"vidsMJPG" + struct.pack("<IHHIIIIIIII", 0, 0, 0, 0, 1, fps, 0, count, 0,
                                      0xFFFFFFFF, 0) + struct.pack("<4h", 0, 0, width, height))
    strf = struct.pack("<IiiHH4sIiiII", 40, width, height, 1, 24, b"MJPG", width * height * 3,
                       0, 0, 0, 0)
    strl = b"LIST" + struct.pack("<I", 4 + 8 + len(strh) + 8 + len(strf)) + b"strl" + \
        chunk(b"strh", strh) + chunk(b"strf", strf)
    hdrl_body = b"hdrl" + chunk(b"avih", avih) + strl
    hdrl = b"LIST" + struct.pack("<I", len(hdrl_body)) + hdrl_body
    sizes = [len(data[k % len(data)]) for k in range(count)]
    movi_size = 4 + sum(8 + n + n % 2 for n in sizes)
    riff_size = 4 + len(hdrl) + 8 + movi_size + 8 + 16 * count
    with open(path, "wb") as out:
        out.write(b"RIFF" + struct.pack("<I", riff_size) + b"AVI " + hdrl)
        out.write(b"LIST" + struct.pack("<I", movi_size) + b"movi")
        for k in range(count):
            out.write(chunk(b"00dc", data[k % len(data)]))
        out.write(b"idx1" + struct.pack("<I", 16 * count))
        offset = 4
        for n in sizes:
            out.write(b"00dc" + struct.pack("<III", 0x10, offset, n))
            offset += 8 + n + n % 2


shared = os.environ.get("DOCKBENCH_SHARED_DATA")
if shared:
    jpegs = sorted(glob.glob(os.path.join(shared, "donn-pool/frames/frame_*.jpg")))
    pose = [db, "pose", "--quiet", "--camera", "fixtures/cameras/donn_pool_720x576.yaml",
            "--layout", "fixtures/layouts/donn_pool_station_drawing.yaml", "--attitude-prior",
            "0,0,20", "--layout-sigma", "40", "--track", "--no-plots"]
    print()
    print("| pose on pool frames | frames | peak resident (MB) | wall (s) | per frame (ms) |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        n = 10**3
        while n <= max_camera_frames:
            folder = os.path.join(tmp, f"images_{n}")
            os.makedirs(folder)
            for k in range(n):
                os.symlink(jpegs[k % len(jpegs)], os.path.join(folder, f"f{k:07d}.jpg"))
            video = os.path.join(tmp, f"video_{n}.avi")
            write_mjpg_avi(video, jpegs, n)
            for mode, source in (("--images", folder), ("--video", video)):
                out = os.path.join(tmp, f"out_{n}{mode}")
                peak, wall = run(pose + [mode, source, "-o", out + ".jsonl", "--report",
                                         out + "_report"])
                print(f"| {mode} | {n} | {peak:.0f} | {wall:.1f} | {1e3 * wall / n:.2f} |",
                      flush=True)
            for name in os.listdir(tmp):
                path = os.path.join(tmp, name)
                if os.path.isdir(path):
                    subprocess.run(["rm", "-rf", path], check=True)
                else:
                    os.remove(path)
            n *= 10
