"""Scale: `dockbench pose --pixels` streams its input and output, so its
resident memory does not grow with the number of frames (issue 35). The
check is a ratio of the loader's and kernel's own figures (peak resident
set of each run, os.wait4), not a time: a fast or slow machine cannot fool
it."""
import os
import subprocess

FIXTURES = os.environ.get("DOCKBENCH_FIXTURES_DIR", "fixtures")
CAMERA = os.path.join(FIXTURES, "cameras", "synthetic_1280x960.yaml")
LAYOUT = os.path.join(FIXTURES, "layouts", "paper_ring8.yaml")


def write_frames(path, n):
    """n frames of the bundled approach's pixels, each under its own name."""
    rows = [line for line in open(os.path.join(FIXTURES, "pose", "approach_pixels.csv"))
            if not line.startswith("#")]
    frames = {}
    for line in rows[1:]:
        frame, rest = line.split(",", 1)
        frames.setdefault(frame, []).append(rest)
    pattern = list(frames.values())
    with open(path, "w") as out:
        out.write(rows[0])
        for k in range(n):
            for rest in pattern[k % len(pattern)]:
                out.write(f"f{k},{rest}")


def peak_resident_kb(command):
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    assert process.returncode == 0, process.stderr.read()
    return usage.ru_maxrss


def test_pose_pixels_memory_does_not_grow_with_the_frames(tmp_path):
    peaks = {}
    for n in (10**4, 10**5):
        pixels = tmp_path / f"pixels_{n}.csv"
        write_frames(pixels, n)
        output = tmp_path / f"poses_{n}.csv"
        peaks[n] = peak_resident_kb(
            [os.environ["DOCKBENCH_CLI"], "pose", "--camera", CAMERA, "--layout", LAYOUT,
             "--pixels", str(pixels), "--pixel-sigma", "0.5", "--format", "csv",
             "-o", str(output)])
        with open(output) as f:
            assert sum(1 for _ in f) == n + 1  # the header and a row a frame
    # Ten times the frames: at most 25 % more memory (holding them all was
    # 127 MB against 578 MB).
    assert peaks[10**5] <= 1.25 * peaks[10**4], peaks
