#!/usr/bin/env python3
"""Reference cycles for `gaitkit import-opensim`, computed with NumPy from OpenSim's own
example output (tests/data/opensim: the gait2392 subject01 walking trial's inverse
kinematics and ground reactions, see its README).

- Foot contacts: in each force set of subject01_walk1_grf.mot (columns <prefix>vx, vy,
  vz: `ground_force_` and `1_ground_force_`), the stretches where the vertical force
  (the axis carrying the most force over the file: y here, OpenSim's ground frame) is
  at least 20 N; strike and foot off at the threshold crossings, linear between
  samples. A stretch already on at the file's first sample has no strike.
- Side of a contact: the hip (hip_flexion_r / _l of the motion, linear in time) more
  flexed at the strike (the leading leg), or for a contact without strike the hip more
  extended at the foot off. The trial's ExternalLoads setup
  (Pipelines/Gait2392_Simbody/subject01_walk1_grf.xml) applies `ground_force_` to
  calcn_r and `1_ground_force_` to calcn_l: the script checks the rule gives that.
- Cycles: each side's strike to its next strike with one foot off of the side between,
  inside the motion's time span; curves numpy.interp at start + (end - start)·p/100,
  p = 0..100, foot_off_pct = 100·(off - start)/(end - start).
- Signs (docs/formats.md, OpenSim): pelvis_tilt −1; pelvis_list −1 right, +1 left;
  pelvis_rotation +1 right, −1 left; hip flexion, adduction, rotation +1; knee_angle −1
  (gait2392: flexion negative); ankle_angle +1.

Writes tests/reference/opensim_import_expected.json and the events file
tests/data/opensim/subject01_walk1_events.csv (side,event,time) from the same contacts.
Run from the workspace root: python3 tests/reference/opensim_import_reference.py
"""
import json
import pathlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "opensim"
THRESHOLD = 20.0


def read_mot(path):
    lines = path.read_text().splitlines()
    end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    labels = [c.strip() for c in lines[end + 1].split("\t") if c.strip()]
    rows = [[float(x) for x in l.split()] for l in lines[end + 2:] if l.strip()]
    return labels, np.array(rows)


ik_labels, ik = read_mot(DATA / "subject01_walk1_ik.mot")
grf_labels, grf = read_mot(DATA / "subject01_walk1_grf.mot")
t_ik = ik[:, 0]
col = lambda name: ik[:, ik_labels.index(name)]
t = grf[:, 0]

prefixes = [l[:-2] for l in grf_labels if l.endswith("vx")]
load = [sum(np.abs(grf[:, grf_labels.index(p + "v" + a)]).sum() for p in prefixes) for a in "xyz"]
axis = "xyz"[int(np.argmax(load))]
contacts = []
for p in prefixes:
    v = grf[:, grf_labels.index(p + "v" + axis)]
    on = v >= THRESHOLD
    cross = lambda k: float(t[k - 1] + (t[k] - t[k - 1]) * (THRESHOLD - v[k - 1]) / (v[k] - v[k - 1]))
    stretches = []
    cur = None  # strike time of the open stretch (None: began before the file)
    open_ = bool(on[0])
    for k in range(1, len(v)):
        if not on[k - 1] and on[k]:
            cur, open_ = cross(k), True
        elif on[k - 1] and not on[k]:
            stretches.append((cur, cross(k)))
            cur, open_ = None, False
    if open_:
        stretches.append((cur, None))
    for strike, off in stretches:
        inside = lambda x: x is not None and t_ik[0] <= x <= t_ik[-1]
        if inside(strike):
            r, l = (np.interp(strike, t_ik, col("hip_flexion_r")), np.interp(strike, t_ik, col("hip_flexion_l")))
            side = "R" if r > l else "L"
        elif inside(off):
            r, l = (np.interp(off, t_ik, col("hip_flexion_r")), np.interp(off, t_ik, col("hip_flexion_l")))
            side = "R" if r < l else "L"
        else:
            continue
        contacts.append({"force": p, "side": side, "strike_s": strike, "off_s": off})

for c in contacts:
    expected = "R" if c["force"] == "ground_force_" else "L"
    assert c["side"] == expected, (c, "the ExternalLoads setup applies this set to the other foot")

events = sorted(
    [(c["side"], "foot_strike", c["strike_s"]) for c in contacts if c["strike_s"] is not None]
    + [(c["side"], "foot_off", c["off_s"]) for c in contacts if c["off_s"] is not None],
    key=lambda e: e[2],
)
SIGNS = [
    ("pelvis_tilt", "pelvis_tilt", False, -1, -1),
    ("pelvis_obliquity", "pelvis_list", False, -1, 1),
    ("pelvis_rotation", "pelvis_rotation", False, 1, -1),
    ("hip_flexion", "hip_flexion", True, 1, 1),
    ("hip_adduction", "hip_adduction", True, 1, 1),
    ("hip_rotation", "hip_rotation", True, 1, 1),
    ("knee_flexion", "knee_angle", True, -1, -1),
    ("ankle_dorsiflexion", "ankle_angle", True, 1, 1),
]
cycles = []
for side in "LR":
    strikes = [e[2] for e in events if e[0] == side and e[1] == "foot_strike"]
    for s0, s1 in zip(strikes, strikes[1:]):
        offs = [e[2] for e in events if e[0] == side and e[1] == "foot_off" and s0 < e[2] < s1]
        if len(offs) != 1 or s0 < t_ik[0] or s1 > t_ik[-1]:
            continue
        at = s0 + (s1 - s0) * np.arange(101) / 100.0
        curves = {}
        for column, coord, per_side, right, left in SIGNS:
            name = coord + ("_" + side.lower() if per_side else "")
            sign = right if side == "R" else left
            curves[column] = (sign * np.interp(at, t_ik, col(name))).tolist()
        cycles.append({
            "side": side, "start_s": s0, "end_s": s1, "foot_off_s": offs[0],
            "foot_off_pct": 100.0 * (offs[0] - s0) / (s1 - s0), "curves": curves,
        })
        print(side, s0, s1, offs[0], "knee max", max(curves["knee_flexion"]),
              "hip at IC", curves["hip_flexion"][0])

with open(DATA / "subject01_walk1_events.csv", "w") as f:
    f.write("side,event,time\n")
    for side, ev, time in events:
        f.write(f"{side},{ev},{time!r}\n")
out = {
    "generator": f"tests/reference/opensim_import_reference.py, numpy {np.__version__}",
    "threshold_N": THRESHOLD,
    "vertical_axis": axis,
    "contacts": contacts,
    "events": [{"side": s, "event": e, "time": tm} for s, e, tm in events],
    "cycles": cycles,
}
(ROOT / "tests" / "reference" / "opensim_import_expected.json").write_text(json.dumps(out, indent=1) + "\n")
print("contacts", contacts)
