#!/usr/bin/env python3
"""Proposes LED core centres on the pool footage for a person to review.

It shares no code and no method with lights/: the detector keys on the
light's colour and measures a region; this tool fits a circle to the outline
of the LED's core, the edge where the weakest channel (red, for blue LEDs)
falls from the core's plateau to the blue halo, and leaves out the part of
the outline where something else (the funnel's white rim, a bracket, another
light) touches the core. A person then looks at every proposal on an 8x crop
(`sheet`) and accepts it or reads the centre off the crop instead; the
labels are what the person accepted or read (tests/data/README.md).

    led_core_labels.py propose SEEDS.csv FRAMES_DIR OUT.csv
        SEEDS.csv: frame,id,u_px,v_px: where to look (the core within
        14 px). OUT.csv: frame,id,u_px,v_px,core_radius_px,rays,touch,cut,
        fit_rms_px,source,seed_u,seed_v (source `fit`, or `none` where no
        outline fits).
    led_core_labels.py sheet LABELS.csv FRAMES_DIR OUT_PREFIX [PER_SHEET]
        Review sheets: per light an 8x crop of the red channel in grey with
        the saturated red (>= 248) outlined in orange and the blue halo's
        edge (blue minus red >= 40) in blue, a grid line every 5 px
        (brighter every 10; the crop's top-left pixel is in the caption),
        the centre
        (magenta), and for `fit` rows the outline points used (green) and
        left out (red).
    led_core_labels.py plateau LABELS.csv FRAMES_DIR OUT.csv
        A second definition of each labelled core's centre, for the cores
        that clip: the centroid of the saturated red (>= 248, 8-connected)
        region within 4 px of the label, none where it is larger than a
        light or runs out of the 61 px crop (a rim's white joined to it).
        OUT.csv: frame,id,u_px,v_px,class,area_px.
    led_core_labels.py levels LABELS.csv FRAMES_DIR
        A Markdown table: per class of light and level (a share of the way
        from the crop's 10th percentile to the core's peak), the median
        offset from the label of the red region above that level which
        holds the label. 0.97 is the saturated plateau of a clipped core.
    led_core_labels.py overview LABELS.csv FRAMES_DIR OUT_PREFIX
        Whole frames, four to a sheet at half size, each label circled in
        green: a person looks for a light in view that carries no circle
        (one the seeds, where the detector found something, missed).

Method, per seed. The red channel is averaged over each pair of rows
(interlaced frames comb: the two fields of a moving light differ), and
what is found on it moved up by the half row the average shifts it. The
core's peak is the brightest averaged red within 14 px of the seed whose
surroundings (8-14 px out) are at least 35 % blue halo (blue minus red >=
40), of up to six local maxima the one whose outline (below) ends in halo
over the longest arc (a rim or bracket beside a light may be brighter, a
lit speck beside it is smaller); the halo's level is the median red there; the outline is where red crosses
halfway between peak and halo, found on 72 rays from the peak (linear
interpolation between samples 0.5 px apart). A ray is left out when before
its crossing red rises again by 15 levels (another bright thing: the white
rim, a bracket, a second light), when 2 px beyond its crossing there is no
halo (the core ends on something else), when it reaches 40 px, or when it
leaves the frame (the core is then `cut`). A circle (algebraic fit, then
Gauss-Newton on the geometric distance, 3 sigma outliers dropped) is fitted
to the crossings if at least 24 rays spanning more than 200 degrees remain.
`touch` is the fraction of rays left out for structure.
"""
import csv
import math
import sys
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw
from scipy import ndimage

SEARCH_PX = 14.0
_Y, _X = np.mgrid[-14:15, -14:15]
RING = ((np.hypot(_X, _Y) >= 8) & (np.hypot(_X, _Y) <= 14)).astype(np.float64)
RAYS = 72
MAX_RAY_PX = 40.0
STEP_PX = 0.5
RISE = 15.0
CORE_CAP_PX = 12.0  # a longer arc than this radius counts no more
MAX_CORE_PX = 25.0  # the largest core radius of the footage is about 20 px


def read_rgb(path):
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)


# row_pair_mean's row r is the mean of rows r - 1 and r: it shows the image
# half a row down, and what is found on it is moved back by this (until
# 2026-12-24 it was not: every fit read 0.5 px too low).
PAIR_SHIFT_PX = 0.5


def row_pair_mean(channel):
    out = channel.copy()
    out[1:] = 0.5 * (channel[1:] + channel[:-1])
    return out


def bilinear(img, x, y):
    h, w = img.shape
    if x < 0 or y < 0 or x > w - 1 or y > h - 1:
        return None
    x0, y0 = int(x), int(y)
    x1, y1 = min(x0 + 1, w - 1), min(y0 + 1, h - 1)
    fx, fy = x - x0, y - y0
    top = img[y0, x0] * (1 - fx) + img[y0, x1] * fx
    bottom = img[y1, x0] * (1 - fx) + img[y1, x1] * fx
    return top * (1 - fy) + bottom * fy


def find_peaks(red, halo, u, v):
    """The brightest local maxima of red near the seed that halo surrounds
    for the most part (a rim or bracket beside a light may be brighter)."""
    h, w = red.shape
    smooth = ndimage.uniform_filter(red, 3)
    local_max = smooth == ndimage.maximum_filter(smooth, 5)
    halo_share = ndimage.convolve(halo.astype(np.float64), RING / RING.sum(),
                                  mode="constant")
    found = []
    reach = int(SEARCH_PX)
    for y in range(max(int(v) - reach, 0), min(int(v) + reach + 1, h)):
        for x in range(max(int(u) - reach, 0), min(int(u) + reach + 1, w)):
            if not local_max[y, x] or math.hypot(x - u, y - v) > SEARCH_PX:
                continue
            if halo_share[y, x] < 0.35 or smooth[y, x] < 150:
                continue
            found.append((smooth[y, x], x, y))
    return [(x, y, value) for value, x, y in sorted(found)[::-1][:6]]


def outline(red, halo, px, py, level):
    points, left_out, touch, cut = [], [], 0, False
    for k in range(RAYS):
        a = 2 * math.pi * k / RAYS
        dx, dy = math.cos(a), math.sin(a)
        prev = lowest = bilinear(red, px, py)
        r, hit = STEP_PX, None
        while r <= MAX_RAY_PX:
            x, y = px + r * dx, py + r * dy
            val = bilinear(red, x, y)
            if val is None:
                cut = True
                break
            if val > lowest + RISE:
                touch += 1
                left_out.append((x, y))
                break
            lowest = min(lowest, val)
            if val < level:
                t = (prev - level) / max(prev - val, 1e-9)
                hx = px + (r - STEP_PX + t * STEP_PX) * dx
                hy = py + (r - STEP_PX + t * STEP_PX) * dy
                bx, by = int(round(hx + 2 * dx)), int(round(hy + 2 * dy))
                inside = 0 <= by < red.shape[0] and 0 <= bx < red.shape[1]
                if inside and halo[by, bx]:
                    hit = (hx, hy, a)
                else:
                    touch += 1
                    left_out.append((hx, hy))
                break
            prev = val
            r += STEP_PX
        if hit is not None:
            points.append(hit)
    return points, left_out, touch / RAYS, cut


def fit_circle(points):
    p = np.array([(x, y) for x, y, _ in points])
    for _ in range(2):
        a = np.column_stack([2 * p[:, 0], 2 * p[:, 1], np.ones(len(p))])
        b = (p ** 2).sum(1)
        cx, cy, c = np.linalg.lstsq(a, b, rcond=None)[0]
        r = math.sqrt(max(c + cx * cx + cy * cy, 1e-9))
        for _ in range(10):
            d = np.hypot(p[:, 0] - cx, p[:, 1] - cy)
            res = d - r
            jac = np.column_stack([(cx - p[:, 0]) / d, (cy - p[:, 1]) / d,
                                   -np.ones(len(p))])
            step = np.linalg.lstsq(jac, -res, rcond=None)[0]
            cx, cy, r = cx + step[0], cy + step[1], r + step[2]
        res = np.hypot(p[:, 0] - cx, p[:, 1] - cy) - r
        rms = math.sqrt((res ** 2).mean())
        keep = np.abs(res) <= max(3 * rms, 0.3)
        if keep.all():
            break
        p = p[keep]
    return cx, cy, r, rms, len(p)


def fit_from(red, halo, px, py, peak_red):
    yy, xx = np.mgrid[0:red.shape[0], 0:red.shape[1]]
    dist = np.hypot(xx - px, yy - py)
    around = halo & (dist >= 8) & (dist <= 20)
    if around.sum() < 20:
        return None
    halo_red = float(np.median(red[around]))
    if peak_red - halo_red < 20:
        return None
    level = 0.5 * (peak_red + halo_red)
    points, left_out, touch, cut = outline(red, halo, px, py, level)
    result = dict(points=points, left_out=left_out, touch=touch, cut=cut)
    if len(points) < 24:
        return result
    angles = sorted(a for _, _, a in points)
    gaps = np.diff(angles + [angles[0] + 2 * math.pi])
    if 2 * math.pi - gaps.max() < math.radians(200):
        return result
    cx, cy, r, rms, used = fit_circle(points)
    result.update(u=cx, v=cy, r=r, rms=rms, used=used)
    return result


def propose_one(rgb, u, v):
    """The fit, among the candidate peaks', whose outline ends in halo over
    the longest arc (rays ending in halo times radius: a bracket's or rim's
    outline ends on structure, a lit speck beside the core is small)."""
    red = row_pair_mean(rgb[:, :, 0])
    blue = row_pair_mean(rgb[:, :, 2])
    halo = (blue - red >= 40) & (blue >= 150)
    best = None
    for px, py, peak_red in find_peaks(red, halo, u, v + PAIR_SHIFT_PX):
        fit = fit_from(red, halo, px, py, peak_red)
        if fit is None:
            continue
        key = (len(fit["points"]) * min(fit["r"], CORE_CAP_PX)
               if "u" in fit and fit["r"] <= MAX_CORE_PX else -1,
               -math.hypot(px - u, py - v - PAIR_SHIFT_PX))
        if best is None or key > best[0]:
            best = (key, fit)
    if best is None:
        return None
    fit = best[1]
    fit["points"] = [(x, y - PAIR_SHIFT_PX, a) for x, y, a in fit["points"]]
    fit["left_out"] = [(x, y - PAIR_SHIFT_PX) for x, y in fit["left_out"]]
    if "v" in fit:
        fit["v"] -= PAIR_SHIFT_PX
    return fit


def propose(seeds_csv, frames, out_csv):
    rows = list(csv.DictReader(open(seeds_csv)))
    cache = {}
    with open(out_csv, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["frame", "id", "u_px", "v_px", "core_radius_px", "rays",
                      "touch", "cut", "fit_rms_px", "source", "seed_u", "seed_v"])
        for row in rows:
            if row["frame"] not in cache:
                cache.clear()
                cache[row["frame"]] = read_rgb(Path(frames) / row["frame"])
            fit = propose_one(cache[row["frame"]], float(row["u_px"]),
                              float(row["v_px"]))
            if fit is None or "u" not in fit:
                out.writerow([row["frame"], row["id"], row["u_px"],
                              row["v_px"], "", "", "", "", "", "none",
                              row["u_px"], row["v_px"]])
                continue
            out.writerow([row["frame"], row["id"], "%.2f" % fit["u"],
                          "%.2f" % fit["v"], "%.2f" % fit["r"], fit["used"],
                          "%.2f" % fit["touch"], int(fit["cut"]),
                          "%.2f" % fit["rms"], "fit", row["u_px"],
                          row["v_px"]])


def outline_of(mask):
    inner = ndimage.binary_erosion(mask, border_value=1)
    return mask & ~inner


def review_image(rgb):
    """What the reviewer judges a core by: the weakest channel in grey (a
    colour view shows the cyan inner halo as white), the saturated part of
    it outlined in orange and the edge of the blue halo in blue, so that a
    core and the structure touching it are two lobes of one outline."""
    red = rgb[:, :, 0]
    grey = np.repeat(red[:, :, None], 3, axis=2).astype(np.uint8)
    grey[outline_of(red >= 248)] = (255, 160, 0)
    grey[outline_of(rgb[:, :, 2] - red >= 40)] = (0, 120, 255)
    return grey


def sheet(labels_csv, frames, prefix, per_sheet=16, half=20, scale=8):
    rows = [r for r in csv.DictReader(open(labels_csv)) if r.get("u_px")]
    size = (2 * half + 1) * scale
    cols = 4
    for s in range(0, len(rows), per_sheet):
        chunk = rows[s:s + per_sheet]
        lines = (len(chunk) + cols - 1) // cols
        page = Image.new("RGB", (cols * (size + 6), lines * (size + 20)))
        caption = ImageDraw.Draw(page)
        for k, row in enumerate(chunk):
            rgb = read_rgb(Path(frames) / row["frame"])
            u, v = float(row["u_px"]), float(row["v_px"])
            x0, y0 = int(round(u)) - half, int(round(v)) - half
            img = Image.fromarray(review_image(rgb)).crop(
                (x0, y0, x0 + 2 * half + 1, y0 + 2 * half + 1))
            img = img.resize((size, size), Image.NEAREST)
            draw = ImageDraw.Draw(img)
            for i in range(2 * half + 2):
                for coord, vertical in ((x0 + i, True), (y0 + i, False)):
                    if coord % 5:
                        continue
                    colour = (255, 60, 60) if coord % 10 == 0 else (150, 60, 60)
                    line = ([(i * scale, 0), (i * scale, size)] if vertical else
                            [(0, i * scale), (size, i * scale)])
                    draw.line(line, fill=colour)

            def to_crop(x, y):
                return (x - x0 + 0.5) * scale, (y - y0 + 0.5) * scale

            if row.get("source") == "fit":
                fit = propose_one(rgb, float(row.get("seed_u", u)),
                                  float(row.get("seed_v", v)))
                for x, y, _ in (fit or {}).get("points", []):
                    cx, cy = to_crop(x, y)
                    draw.point([(cx, cy), (cx + 1, cy)], fill=(0, 255, 0))
                for x, y in (fit or {}).get("left_out", []):
                    cx, cy = to_crop(x, y)
                    draw.point([(cx, cy), (cx + 1, cy)], fill=(255, 0, 0))
            cx, cy = to_crop(u, v)
            draw.line([(cx - 8, cy), (cx + 8, cy)], fill=(255, 0, 255))
            draw.line([(cx, cy - 8), (cx, cy + 8)], fill=(255, 0, 255))
            x, y = (k % cols) * (size + 6), (k // cols) * (size + 20)
            page.paste(img, (x, y))
            caption.text((x + 2, y + size + 4),
                         "%d %s L%s x0=%d y0=%d %s" % (
                             s + k, row["frame"][6:10], row["id"], x0, y0,
                             row.get("source", "")), fill=(255, 255, 255))
        page.save("%s%02d.png" % (prefix, s // per_sheet))


def overview(labels_csv, frames, prefix):
    by_frame = {}
    for row in csv.DictReader(open(labels_csv)):
        by_frame.setdefault(row["frame"], []).append(row)
    names = sorted(by_frame)
    for s in range(0, len(names), 4):
        page = Image.new("RGB", (720, 576))
        for k, name in enumerate(names[s:s + 4]):
            img = Image.open(Path(frames) / name).convert("RGB")
            draw = ImageDraw.Draw(img)
            for row in by_frame[name]:
                if row.get("u_px"):
                    u, v = float(row["u_px"]), float(row["v_px"])
                    draw.ellipse([u - 7, v - 7, u + 7, v + 7], outline=(0, 255, 0), width=3)
            draw.text((5, 5), name, fill=(255, 255, 0))
            page.paste(img.resize((360, 288)), ((k % 2) * 360, (k // 2) * 288))
        page.save("%s%02d.png" % (prefix, s // 4))


SATURATED = 248  # a clipped core's red, JPEG's ringing allowed for
MAX_PLATEAU_PX = 1500


def plateau_of(red, u, v, radius=30):
    """The centroid of the saturated red region (8-connected) nearest the
    label within 4 px, and its area; None where the core does not clip, or
    the region is larger than a light or reaches the crop's edge (a rim's
    white joined to it)."""
    h, w = red.shape
    x0, y0 = max(0, int(u) - radius), max(0, int(v) - radius)
    crop = red[y0:min(h, int(v) + radius + 1), x0:min(w, int(u) + radius + 1)]
    parts, n = ndimage.label(crop >= SATURATED, structure=np.ones((3, 3)))
    yy, xx = np.mgrid[0:crop.shape[0], 0:crop.shape[1]]
    best = None
    for k in range(1, n + 1):
        inside = parts == k
        d = np.min(np.hypot(xx[inside] - (u - x0), yy[inside] - (v - y0)))
        if d <= 4.0 and (best is None or d < best[0]):
            best = (d, inside)
    if best is None:
        return None
    inside = best[1]
    if (inside.sum() > MAX_PLATEAU_PX or inside[0, :].any() or inside[-1, :].any()
            or inside[:, 0].any() or inside[:, -1].any()):
        return None
    return xx[inside].mean() + x0, yy[inside].mean() + y0, int(inside.sum())


def plateau(labels_csv, frames, out_csv):
    rows = [r for r in csv.DictReader(open(labels_csv)) if r.get("u_px")]
    cache = {}
    with open(out_csv, "w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(["frame", "id", "u_px", "v_px", "class", "area_px"])
        for row in rows:
            if row["frame"] not in cache:
                cache.clear()
                cache[row["frame"]] = read_rgb(Path(frames) / row["frame"])[:, :, 0]
            found = plateau_of(cache[row["frame"]], float(row["u_px"]), float(row["v_px"]))
            if found is not None:
                out.writerow([row["frame"], row["id"], "%.2f" % found[0], "%.2f" % found[1],
                              row["class"], found[2]])


LEVELS = (0.3, 0.5, 0.7, 0.8, 0.9, 0.97)


def level_offsets(red, u, v, radius=30):
    """Per level (a share of the way from the crop's 10th percentile to the
    peak within 3 px of the label), the centroid of the region of red above
    it that holds the label, minus the label; None where the region is not
    the light's (no region at the label, or one larger than a light)."""
    h, w = red.shape
    x0, y0 = max(0, int(round(u)) - radius), max(0, int(round(v)) - radius)
    crop = red[y0:min(h, int(round(v)) + radius + 1),
               x0:min(w, int(round(u)) + radius + 1)]
    yy, xx = np.mgrid[0:crop.shape[0], 0:crop.shape[1]]
    cu, cv = u - x0, v - y0
    peak = crop[np.hypot(yy - cv, xx - cu) <= 3].max()
    base = np.percentile(crop, 10)
    out = []
    for level in LEVELS:
        parts, _ = ndimage.label(crop >= base + level * (peak - base))
        k = parts[int(round(cv)), int(round(cu))]
        region = parts == k
        out.append(None if k == 0 or region.sum() > 2000 else
                   (xx[region].mean() - cu, yy[region].mean() - cv))
    return out


def levels(labels_csv, frames):
    """How the centre of a core depends on the level it is cut at: the
    labels' outline (halfway from the halo to the peak) against the regions
    above each level, the saturated plateau's at the top. A core whose
    bright pixels are symmetric about its centre gives 0 at every level."""
    rows = [r for r in csv.DictReader(open(labels_csv)) if r.get("u_px")]
    found = {}
    cache = {}
    for row in rows:
        if row["frame"] not in cache:
            cache.clear()
            cache[row["frame"]] = read_rgb(Path(frames) / row["frame"])[:, :, 0]
        offsets = level_offsets(cache[row["frame"]], float(row["u_px"]),
                                float(row["v_px"]))
        for key in (row["class"], "all"):
            found.setdefault(key, []).append(offsets)
    print("| lights | level | regions | centroid - label, u median (px) | v median (px) |")
    print("|---|---|---|---|---|")
    for key in sorted(found):
        for i, level in enumerate(LEVELS):
            d = np.array([o[i] for o in found[key] if o[i] is not None])
            print("| %s %d | %.2f | %d | %+.2f | %+.2f |" % (
                key, len(found[key]), level, len(d), np.median(d[:, 0]),
                np.median(d[:, 1])))


def main(argv):
    if len(argv) >= 5 and argv[1] == "propose":
        propose(argv[2], argv[3], argv[4])
    elif len(argv) >= 5 and argv[1] == "sheet":
        sheet(argv[2], argv[3], argv[4],
              int(argv[5]) if len(argv) > 5 else 16)
    elif len(argv) >= 5 and argv[1] == "overview":
        overview(argv[2], argv[3], argv[4])
    elif len(argv) >= 4 and argv[1] == "levels":
        levels(argv[2], argv[3])
    elif len(argv) >= 5 and argv[1] == "plateau":
        plateau(argv[2], argv[3], argv[4])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
