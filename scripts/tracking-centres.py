# docs/tracking-renders.md's table of the identified lights' centres against
# the renderer's truth by range: each light's error per axis (RMS), its
# stated sigma (RMS) and their mean squared ratio, the per-light share of a
# NIS. Arguments: the water label, then pairs of a pose --filter JSON lines
# file and its render folder (truth_pixels.csv, truth_poses.csv).
import csv, json, math, sys

water = sys.argv[1]
bands = {}
for jsonl, folder in zip(sys.argv[2::2], sys.argv[3::2]):
    truth = {}
    for r in csv.DictReader(open(folder + "/truth_pixels.csv")):
        truth.setdefault(r["frame"], {})[int(r["id"])] = (float(r["u"]), float(r["v"]))
    depth = {r["frame"]: float(r["z_mm"]) for r in csv.DictReader(open(folder + "/truth_poses.csv"))}
    for line in open(jsonl):
        d = json.loads(line)
        seen = truth.get(d["frame"], {})
        for light in d.get("lights", []):
            if light["id"] not in seen:
                continue
            u, v = seen[light["id"]]
            e2 = ((light["pixel"][0] - u) ** 2 + (light["pixel"][1] - v) ** 2) / 2.0
            s2 = light["sigma_px"] ** 2
            bands.setdefault(int(depth[d["frame"]] // 2000) * 2, []).append((e2, s2))
for b in sorted(bands):
    v = bands[b]
    e = math.sqrt(sum(x[0] for x in v) / len(v))
    s = math.sqrt(sum(x[1] for x in v) / len(v))
    z2 = sum(x[0] / x[1] for x in v) / len(v)
    print(f"| {water} | {b}-{b + 2} | {len(v)} | {e:.4f} | {s:.4f} | {e / s:.2f} | {z2:.2f} |")
