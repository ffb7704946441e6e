# One row of docs/tracking-renders.md's tables: a filtered run (pose --filter JSON
# lines, --smooth CSV) against the renderer's truth_poses.csv. Arguments: the
# JSON lines, the smoothed CSV, the truth, then the water, process noise,
# fps and centre sigma floor labels of the row (scripts/tracking-renders.sh).
import csv, json, math, sys
rows = [json.loads(line) for line in open(sys.argv[1])]
smoothed = {r["frame"]: r for r in csv.DictReader(open(sys.argv[2]))}
truth = {r["frame"]: r for r in csv.DictReader(open(sys.argv[3]))}
e = {"p": [], "f": [], "s": []}
a = {"p": [], "f": [], "s": []}
statuses = {}
few = coast = 0
nis = dof = inside = components = 0
for d in rows:
    t = truth[d["frame"]]
    xyz = [float(t[k]) for k in ("x_mm", "y_mm", "z_mm")]
    ypr = [float(t[k]) for k in ("yaw_deg", "pitch_deg", "roll_deg")]
    f = d["filter"]
    statuses[f["status"]] = statuses.get(f["status"], 0) + 1
    used = sum(1 for light in f.get("lights", []) if light["used"])
    few += 1 <= used <= 3
    coast += f["status"] == "coasting"
    if f.get("nis_dof", 0) > 0:
        nis += f["nis"]
        dof += f["nis_dof"]
    if "pose" in f and "covariance" in f:
        for i in range(3):
            sigma = math.sqrt(f["covariance"][3 + i][3 + i])
            inside += abs(f["pose"]["t_cam_station_mm"][i] - xyz[i]) <= sigma
            components += 1
    s = smoothed[d["frame"]]
    if "pose" in f and d["status"] in ("ok", "ambiguous") and s["status"] == "smoothed":
        for key, pose in (("p", d["pose"]), ("f", f["pose"])):
            e[key].append(math.dist(pose["t_cam_station_mm"], xyz))
            a[key].append(math.dist(pose["yaw_pitch_roll_deg"], ypr))
        e["s"].append(math.dist([float(s[k]) for k in ("tx_mm", "ty_mm", "tz_mm")], xyz))
        a["s"].append(math.dist([float(s[k]) for k in ("yaw_deg", "pitch_deg", "roll_deg")], ypr))
rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))
print(f"| {sys.argv[6]} | {sys.argv[4]} | {sys.argv[5]} | {sys.argv[7]} | {len(rows)} | {len(e['p'])} | "
      f"{rms(e['p']):.1f} / {rms(e['f']):.1f} / {rms(e['s']):.1f} | "
      f"{rms(e['f']) / rms(e['p']):.2f}, {rms(e['s']) / rms(e['p']):.2f} | "
      f"{rms(a['p']):.2f} / {rms(a['f']):.2f} / {rms(a['s']):.2f} | "
      f"{rms(a['f']) / rms(a['p']):.2f}, {rms(a['s']) / rms(a['p']):.2f} | "
      f"{nis / dof:.2f} ({dof}) | {100.0 * inside / components:.1f} % | {few} | {coast} | "
      + ", ".join(f"{k} {v}" for k, v in sorted(statuses.items())) + " |")
