#!/usr/bin/env python3
"""Reference values for gait-c3d's C3D import, from an independent reader (ezc3d).

For each walking trial in tests/data/c3d/ this script reads the file with ezc3d,
derives the gait events, cycles and normalised Plug-in Gait curves by the rules of
docs/c3d.md, and stores them in tests/reference/c3d/<file stem>.json:

- event frames: capture frame = floor(t*rate + 0.5) + 1 with t = 60*minutes + seconds
  from EVENT:TIMES; stored index = capture frame - first frame, first frame =
  TRIAL:ACTUAL_START_FIELD (checked against ezc3d's header first frame + 1);
- cycles: each side's foot strike to its next, with exactly one foot off of that side
  strictly inside; skipped with a reason otherwise, or when an angle column has a missing
  sample (ezc3d gives NaN where the residual is negative; an all-zero sample is missing too);
- curves: numpy.interp of the stored frames at start + (end-start)*p/100, p = 0..100;
  ankle_moment = AnkleMoment X / 1000 (N.mm/kg -> N.m/kg), ankle_power = AnklePower Z,
  null for a cycle with a missing kinetics sample.

Also, per cycle, the optional columns of the kinematics table ("optional": null where
the file lacks the output or it has a missing sample in the cycle), and the corpus's
PiG_Motion3_noFF.c3d (the one corpus file with Plug-in Gait outputs and gait events).

It also records that ezc3d rejects Empty.c3d and badParameterOffset.c3d.

Run from the workspace root:  python3 tests/reference/c3d_reference.py
Versions used for the stored files: see "generator" in each JSON.
"""
import json
import pathlib
import sys

import ezc3d
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "c3d"
OUT = ROOT / "tests" / "reference" / "c3d"

ANGLES = [
    ("pelvis_tilt", "PelvisAngles", 0),
    ("pelvis_obliquity", "PelvisAngles", 1),
    ("pelvis_rotation", "PelvisAngles", 2),
    ("hip_flexion", "HipAngles", 0),
    ("hip_adduction", "HipAngles", 1),
    ("hip_rotation", "HipAngles", 2),
    ("knee_flexion", "KneeAngles", 0),
    ("ankle_dorsiflexion", "AnkleAngles", 0),
    ("foot_progression", "FootProgressAngles", 2),
]


# The optional columns (crates/gait-c3d/src/kinematics.rs OPTIONAL_COLUMNS): column,
# Plug-in Gait output, component, factor (moments N.mm/kg -> N.m/kg).
OPTIONAL = [
    ("knee_adduction", "KneeAngles", 1, 1.0), ("knee_rotation", "KneeAngles", 2, 1.0),
    ("ankle_inversion", "AnkleAngles", 1, 1.0), ("ankle_rotation", "AnkleAngles", 2, 1.0),
    ("foot_progression_tilt", "FootProgressAngles", 0, 1.0),
    ("foot_progression_obliquity", "FootProgressAngles", 1, 1.0),
    ("thorax_tilt", "ThoraxAngles", 0, 1.0), ("thorax_obliquity", "ThoraxAngles", 1, 1.0),
    ("thorax_rotation", "ThoraxAngles", 2, 1.0),
    ("spine_flexion", "SpineAngles", 0, 1.0), ("spine_lateral_flexion", "SpineAngles", 1, 1.0),
    ("spine_rotation", "SpineAngles", 2, 1.0),
    ("shoulder_flexion", "ShoulderAngles", 0, 1.0), ("shoulder_abduction", "ShoulderAngles", 1, 1.0),
    ("shoulder_rotation", "ShoulderAngles", 2, 1.0), ("elbow_flexion", "ElbowAngles", 0, 1.0),
    ("hip_moment_sagittal", "HipMoment", 0, 1e-3), ("hip_moment_frontal", "HipMoment", 1, 1e-3),
    ("hip_moment_transverse", "HipMoment", 2, 1e-3),
    ("knee_moment_sagittal", "KneeMoment", 0, 1e-3), ("knee_moment_frontal", "KneeMoment", 1, 1e-3),
    ("knee_moment_transverse", "KneeMoment", 2, 1e-3),
    ("ankle_moment_frontal", "AnkleMoment", 1, 1e-3), ("ankle_moment_transverse", "AnkleMoment", 2, 1e-3),
    ("hip_power", "HipPower", 2, 1.0), ("knee_power", "KneePower", 2, 1.0),
]


def find_label(labels, core):
    """Exact core name (after any 'Subject:' prefix) first, else core + alphanumeric suffix."""
    exact, suffixed = [], []
    for i, lab in enumerate(labels):
        name = lab.split(":")[-1].strip()
        if name.lower() == core.lower():
            exact.append(i)
        elif name.lower().startswith(core.lower()) and all(
            c.isalnum() or c == "_" for c in name[len(core):]
        ):
            suffixed.append(i)
    hits = exact or suffixed
    if len(hits) != 1:
        return None
    return hits[0]


def series(c3d, idx, comp, scale=1.0):
    pts = c3d["data"]["points"][:3, idx, :]
    res = c3d["data"]["meta_points"]["residuals"][0, idx, :]
    missing = (res < 0) | np.any(np.isnan(pts), axis=0) | np.all(pts == 0, axis=0)
    v = pts[comp, :] * scale
    return v, missing


def normalise(v, start, end):
    frames = np.arange(start, end + 1, dtype=float)
    x = start + (end - start) * np.arange(101) / 100.0
    return np.interp(x, frames, v[start:end + 1])


def one_file(path):
    c3d = ezc3d.c3d(str(path))
    p = c3d["parameters"]
    rate = float(c3d["header"]["points"]["frame_rate"])
    asf = [int(x) for x in p["TRIAL"]["ACTUAL_START_FIELD"]["value"]]
    first = (asf[0] & 0xFFFF) + ((asf[1] & 0xFFFF) << 16 if len(asf) > 1 else 0)
    assert first == c3d["header"]["points"]["first_frame"] + 1, "ezc3d header disagrees"
    nframes = c3d["data"]["points"].shape[2]
    ev = p["EVENT"]
    n = int(ev["USED"]["value"][0])
    times = np.asarray(ev["TIMES"]["value"], dtype=float)
    # ezc3d gives (2, N) for a [2, N] parameter and a flat 2N vector otherwise; both
    # hold (minutes, seconds) pairs column by column.
    pairs = times.reshape(2, n, order="F") if times.ndim == 1 else times
    t = 60.0 * pairs[0] + pairs[1]
    events = []
    for i in range(n):
        ctx = ev["CONTEXTS"]["value"][i].strip().lower()
        lab = ev["LABELS"]["value"][i].strip().lower()
        if ctx not in ("left", "right") or lab not in ("foot strike", "foot off"):
            continue
        cf = int(np.floor(t[i] * rate + 0.5)) + 1
        events.append({
            "side": "L" if ctx == "left" else "R",
            "kind": "FootStrike" if lab == "foot strike" else "FootOff",
            "time_s": float(t[i]),
            "capture_frame": cf,
            "index": cf - first,
        })
    labels = p["POINT"]["LABELS"]["value"]
    out = {
        "generator": f"ezc3d {ezc3d.__version__ if hasattr(ezc3d, '__version__') else '?'}, numpy {np.__version__}",
        "file": path.name,
        "point_rate_hz": rate,
        "first_frame": first,
        "frames": int(nframes),
        "subject_names": [s.strip() for s in p["SUBJECTS"]["NAMES"]["value"]],
        "events": events,
        "sides": {},
    }
    for side in ("L", "R"):
        cols = {}
        for col, name, comp in ANGLES:
            idx = find_label(labels, side + name)
            cols[col] = series(c3d, idx, comp)
        mi = find_label(labels, side + "AnkleMoment")
        pi = find_label(labels, side + "AnklePower")
        moment = series(c3d, mi, 0, 1e-3) if mi is not None else None
        power = series(c3d, pi, 2) if pi is not None else None
        opt = {}
        for col, name, comp, factor in OPTIONAL:
            k = find_label(labels, side + name)
            opt[col] = series(c3d, k, comp, factor) if k is not None else None
        fs = sorted(e["index"] for e in events if e["side"] == side and e["kind"] == "FootStrike")
        fo = sorted(e["index"] for e in events if e["side"] == side and e["kind"] == "FootOff")
        cycles, skipped = [], []
        for a, b in zip(fs, fs[1:]):
            inside = [o for o in fo if a < o < b]
            rec = {"start_frame": a + first, "end_frame": b + first}
            if not (0 <= a < nframes and 0 <= b < nframes):
                skipped.append({**rec, "reason": "OutsideData"})
                continue
            if len(inside) != 1:
                skipped.append({**rec, "reason": "NoFootOff" if not inside else "SeveralFootOffs"})
                continue
            gap = next((col for col, _, _ in ANGLES if cols[col][1][a:b + 1].any()), None)
            if gap is not None:
                skipped.append({**rec, "reason": "Gap", "column": gap})
                continue
            kin = {}
            for key, s in (("ankle_moment", moment), ("ankle_power", power)):
                kin[key] = None if s is None or s[1][a:b + 1].any() else normalise(s[0], a, b).tolist()
            cycles.append({
                **rec,
                "start": a,
                "end": b,
                "foot_off": inside[0],
                "foot_off_pct": 100.0 * (inside[0] - a) / (b - a),
                "angles": {col: normalise(cols[col][0], a, b).tolist() for col, _, _ in ANGLES},
                **kin,
                "optional": {col: (None if sr is None or sr[1][a:b + 1].any()
                                   else normalise(sr[0], a, b).tolist())
                             for col, sr in opt.items()},
            })
        out["sides"][side] = {"cycles": cycles, "skipped": skipped}
    return out


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    rejected = {}
    for name in ("Empty.c3d", "badParameterOffset.c3d"):
        try:
            ezc3d.c3d(str(DATA / name))
            rejected[name] = None
        except Exception as e:  # ezc3d raises RuntimeError / IOError
            rejected[name] = f"{type(e).__name__}: {e}"
    (OUT / "rejected.json").write_text(json.dumps(rejected, indent=1) + "\n")
    corpus = ROOT / "tests" / "data" / "c3d-corpus"
    for name in ("PiG_Motion-FlatFoot-Full.c3d", "PiG_Motion3_FF.c3d", "PlugInC3D.c3d",
                 "PiG_Motion3_noFF.c3d"):
        ref = one_file((corpus if name == "PiG_Motion3_noFF.c3d" else DATA) / name)
        (OUT / (pathlib.Path(name).stem + ".json")).write_text(json.dumps(ref, indent=1) + "\n")
        for side, s in ref["sides"].items():
            print(name, side, len(s["cycles"]), "cycles,", len(s["skipped"]), "skipped", file=sys.stderr)


if __name__ == "__main__":
    main()
