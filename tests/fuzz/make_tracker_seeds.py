#!/usr/bin/env python3
"""Writes fuzz_tracker's seed corpus (tests/fuzz/corpus/fuzz_tracker/).

Approaches of the pool station (fixtures/layouts/donn_pool_station_drawing.yaml)
seen through the pool camera's pinhole and plumb-bob model
(fixtures/cameras/donn_pool_720x576.yaml), written in the byte layout
fuzz_tracker.cpp reads, so that the fuzzer starts from tracks that start,
track, lose lights and coast rather than from noise the gates reject.
Usage: make_tracker_seeds.py OUTPUT_DIR
"""
import math
import os
import sys

FX, FY, CX, CY = 626.32221032659402, 687.30980178523987, 375.20305913958464, 227.09049094609796
K1, K2, P1, P2 = -0.44183584456103087, 0.39161280764909023, 0.0147450804306606, 0.00013732884840481898
RADIUS_MM = 1061.0
ANGLES_DEG = [63, 27, 333, 297, 243, 207, 153, 117]
LIGHTS = [(RADIUS_MM * math.cos(math.radians(a)), -RADIUS_MM * math.sin(math.radians(a)))
          for a in ANGLES_DEG]


def project(x_mm, y_mm, z_mm):
    x, y = x_mm / z_mm, y_mm / z_mm
    r2 = x * x + y * y
    radial = 1 + K1 * r2 + K2 * r2 * r2
    xd = x * radial + 2 * P1 * x * y + P2 * (r2 + 2 * x * x)
    yd = y * radial + P1 * (r2 + 2 * y * y) + 2 * P2 * x * y
    return FX * xd + CX, FY * yd + CY


def options(flags, layout=127, prior=136, port=0):
    # flags, the six noises and the coasting time at their defaults (127),
    # the floor, the layout's sigma, the prior (pitch 0, roll 0), the gate,
    # 6 iterations, the port.
    return bytes([flags, 127, 127, 127, 127, 127, 127, 127, layout, prior, 200, 5, port])


def frame(z_mm, ids, start, keep, drift_x_mm):
    head = [1, (2 if start else 0) | (1 if ids else 0)]
    head += [round((z_mm - 100) / 100), 128, 128, 64] if start else [0, 0, 0, 0]
    head += [0]
    blobs = []
    for i, (x, y) in enumerate(LIGHTS):
        if keep is not None and i not in keep:
            continue
        u, v = project(x + drift_x_mm, y, z_mm)
        if not (0 <= u < 720 and 0 <= v < 576):
            continue
        ru, rv = round((u + 100) * 64), round((v + 100) * 64)
        id_byte = i + 2 if ids else 0  # (byte % 12) - 1: the 1-based id, or -1
        blobs += [ru & 255, ru >> 8, rv & 255, rv >> 8, 127, id_byte]
    return bytes(head + [len(blobs) // 6] + blobs)


def approach(flags, ids, z0_mm=6000, dz_mm=10, keep=None, **kw):
    out = options(flags, **kw)
    for k in range(40):
        out += frame(z0_mm - dz_mm * k, ids, k == 0, keep(k) if keep else None, 2 * k)
    return out


def fewer_lights(k):
    return range(8) if k < 8 else range(3) if k < 16 else range(1) if k < 24 else []


SEEDS = {
    "cv_unnamed": approach(0, False),
    "singer_layout_prior_ids": approach(1 | 4 | 8 | 16, True),
    "cv_fewer_lights_then_none": approach(0, False, keep=fewer_lights),
    "singer_flat_port_close": approach(1, False, z0_mm=1500, dz_mm=20, port=1),
    "cv_dome_port": approach(4, False, port=2),
}

if __name__ == "__main__":
    for name, data in SEEDS.items():
        with open(os.path.join(sys.argv[1], name), "wb") as f:
            f.write(data)
