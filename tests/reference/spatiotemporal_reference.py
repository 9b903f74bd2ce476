#!/usr/bin/env python3
"""Reference spatiotemporal parameters per gait cycle, from ezc3d and numpy.

For each walking trial with gait events (tests/data/c3d: PiG_Motion-FlatFoot-Full,
PiG_Motion3_FF, PlugInC3D; corpus: PiG_Motion3_noFF) this script reads the file with
ezc3d 1.7.2 and computes, per cycle (a side's foot strike to its next, exactly one foot
off of that side between; event frame = floor(t*rate + 0.5) + 1), by the definitions of
docs/c3d.md ("Spatiotemporal parameters"): stride and step time, cadence, foot off,
opposite foot off / contact (%), single and double support, stride and step length,
walking speed, step width (heel and toe markers LHEE/LTOE/RHEE/RTOE, in m). It also stores
Nexus's own ANALYSIS group as ezc3d reads it. Written to
tests/reference/spatiotemporal/<file stem>.json.

Run from the workspace root:  python3 tests/reference/spatiotemporal_reference.py
"""
import json
import math
import pathlib

import ezc3d
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
FILES = [
    ROOT / "tests/data/c3d/PiG_Motion-FlatFoot-Full.c3d",
    ROOT / "tests/data/c3d/PiG_Motion3_FF.c3d",
    ROOT / "tests/data/c3d/PlugInC3D.c3d",
    ROOT / "tests/data/c3d-corpus/PiG_Motion3_noFF.c3d",
]
OUT = ROOT / "tests/reference/spatiotemporal"


def label_index(labels, core):
    hits = [i for i, l in enumerate(labels) if l.split(":")[-1].strip().lower() == core.lower()]
    return hits[0] if len(hits) == 1 else None


def one(path):
    c = ezc3d.c3d(str(path))
    p = c["parameters"]
    rate = float(c["header"]["points"]["frame_rate"])
    first = int(p["TRIAL"]["ACTUAL_START_FIELD"]["value"][0]) if "TRIAL" in p else int(c["header"]["points"]["first_frame"]) + 1
    e = p["EVENT"]
    n = int(e["USED"]["value"][0])
    t = np.asarray(e["TIMES"]["value"], dtype=float)
    # [2, N] (minutes row, seconds row) or a flat list of (minutes, seconds) pairs.
    t = (t.T if t.ndim == 2 else t.reshape(-1, 2))[:n]
    events = []
    for i in range(n):
        ctx = e["CONTEXTS"]["value"][i].strip()
        lab = e["LABELS"]["value"][i].strip()
        time = 60 * t[i, 0] + t[i, 1]
        idx = math.floor(time * rate + 0.5) + 1 - first
        events.append((ctx, lab, idx))
    labels = p["POINT"]["LABELS"]["value"]
    pts = c["data"]["points"][:3]
    frames = pts.shape[2]
    unit = 1e-3  # POINT:UNITS mm in all four files (checked)
    assert p["POINT"]["UNITS"]["value"][0].strip() == "mm"

    def xyz(name, i):
        k = label_index(labels, name)
        if k is None:
            return None
        v = pts[:, k, i]
        if np.any(np.isnan(v)) or np.all(v == 0):
            return None
        return v

    out = []
    for side, other in (("Left", "Right"), ("Right", "Left")):
        s, o = side[0], other[0]
        fs = sorted(i for (cx, lb, i) in events if cx == side and lb == "Foot Strike")
        fo = sorted(i for (cx, lb, i) in events if cx == side and lb == "Foot Off")
        for a, b in zip(fs, fs[1:]):
            inside = [i for i in fo if a < i < b]
            if len(inside) != 1 or a < 0 or b >= frames or a == b:
                continue
            f = inside[0]
            ofo = [i for (cx, lb, i) in events if cx == other and lb == "Foot Off" and a < i < b]
            ofs = [i for (cx, lb, i) in events if cx == other and lb == "Foot Strike" and a < i < b]
            ofo = min(ofo) if ofo else None
            ofs = min(ofs) if ofs else None
            st = (b - a) / rate
            r = {"side": side, "start_frame": a + first, "end_frame": b + first,
                 "stride_time_s": st, "cadence_steps_per_min": 120 / st,
                 "foot_off_pct": 100 * (f - a) / (b - a),
                 "opposite_foot_off_pct": None if ofo is None else 100 * (ofo - a) / (b - a),
                 "opposite_foot_contact_pct": None if ofs is None else 100 * (ofs - a) / (b - a),
                 "step_time_s": None if ofs is None else (b - ofs) / rate,
                 "single_support_s": (ofs - ofo) / rate if ofo is not None and ofs is not None and ofs > ofo else None,
                 "double_support_s": ((ofo - a) + (f - ofs)) / rate if ofo is not None and ofs is not None and f > ofs else None}
            ta, tb = xyz(s + "TOE", a), xyz(s + "TOE", b)
            stride = None if ta is None or tb is None else tb - ta
            r["stride_length_m"] = None if stride is None else float(np.linalg.norm(stride)) * unit
            ot = None if ofs is None else xyz(o + "TOE", ofs)
            r["step_length_m"] = (float(np.dot(tb - ot, stride / np.linalg.norm(stride))) * unit
                                  if stride is not None and ot is not None else None)
            r["walking_speed_m_s"] = None if stride is None else r["stride_length_m"] / st
            ha, hb = xyz(s + "HEE", a), xyz(s + "HEE", b)
            oh = None if ofs is None else xyz(o + "HEE", ofs)
            if ha is None or hb is None or oh is None:
                r["step_width_m"] = None
            else:
                u = (hb - ha) / np.linalg.norm(hb - ha)
                w = oh - ha
                r["step_width_m"] = float(np.linalg.norm(w - np.dot(w, u) * u)) * unit
            out.append(r)
    analysis = []
    if "ANALYSIS" in p:
        a = p["ANALYSIS"]
        for i in range(int(a["USED"]["value"][0])):
            analysis.append({"context": a["CONTEXTS"]["value"][i], "name": a["NAMES"]["value"][i],
                             "unit": a["UNITS"]["value"][i], "value": float(a["VALUES"]["value"][i])})
    return {"file": path.name, "generator": f"ezc3d {ezc3d.__version__}, numpy {np.__version__}",
            "cycles": out, "analysis": analysis}


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    for path in FILES:
        r = one(path)
        (OUT / (path.stem + ".json")).write_text(json.dumps(r, indent=1) + "\n")
        print(path.name, len(r["cycles"]), "cycles", len(r["analysis"]), "ANALYSIS values")


if __name__ == "__main__":
    main()
