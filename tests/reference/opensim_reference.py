#!/usr/bin/env python3
"""What OpenSim's own reader reads of the .trc and .mot files `gaitkit c3d-export`
writes, and the force plates' loads computed independently by ezc3d.

For each C3D trial with force plates in FILES (tests/data/c3d, tests/data/c3d-corpus)
this script

1. runs `gaitkit c3d-export FILE --trc M.trc --mot G.mot` (the release binary,
   target/release/gaitkit, or $GAITKIT);
2. reads M.trc with OpenSim 4.6's TRC adapter (opensim.TimeSeriesTableVec3) and
   opensim.MarkerData, and G.mot with opensim.Storage and opensim.TimeSeriesTable,
   and stores what they read: the labels, the row count, the rate and metadata, and
   the values at a few rows (a missing marker is NaN to OpenSim: stored as null);
3. applies each plate's loads to a body through opensim.ExternalForce with the
   identifiers `ground_force_<i>_v`, `ground_force_<i>_p`, `ground_torque_<i>_` and
   stores the force, point and torque OpenSim finds at a row's time (so the column
   naming is the one OpenSim's external loads use);
4. reads the C3D with ezc3d 1.7.2 (`extract_forceplat_data=True`: its own plate
   frames from CORNERS, ORIGIN, CHANNEL and the analog scaling) and stores, at the
   same rows, ezc3d's force (N), centre of pressure (mm → m) and free moment Tz
   (N·mm → N·m, a lab vector); and, over every sample where |Fz| ≥ 20 N, the largest
   difference between the values OpenSim read from gaitkit's .mot and ezc3d's.

crates/gait-formats/tests/opensim_reference.rs compares gaitkit's files with these
values: OpenSim's reads exactly (it parses the text gaitkit writes), ezc3d's within
1e-9 (N, m, N·m).

Run from the workspace root (after `cargo build --release --workspace --bin gaitkit`):
    /tmp/venv-opensim/bin/python tests/reference/opensim_reference.py
Venv: python3 -m venv /tmp/venv-opensim && /tmp/venv-opensim/bin/pip install opensim ezc3d numpy
"""
import json
import math
import os
import pathlib
import subprocess
import tempfile

import ezc3d
import numpy as np
import opensim as osim

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
OUT = ROOT / "tests" / "reference" / "opensim_reference.json"
GAITKIT = os.environ.get("GAITKIT", str(ROOT / "target" / "release" / "gaitkit"))
# Paths under tests/data: the three Plug-in Gait trials with plates, and the corpus
# files with type-2 and type-4 plates (Gait.c3d and type-2a/4a store ORIGIN with z < 0,
# the other direction; TYPE-4 and type-4a go through CAL_MATRIX).
FILES = ["c3d/PiG_Motion-FlatFoot-Full.c3d", "c3d/PiG_Motion3_FF.c3d", "c3d/PlugInC3D.c3d",
         "c3d-corpus/Gait.c3d", "c3d-corpus/type-2a.c3d", "c3d-corpus/TYPE-4.C3D",
         "c3d-corpus/type-4a.c3d"]
THRESHOLD_N = 20.0


def clean(v):
    """NaN and inf (ezc3d's centre of pressure off the plate) as null: JSON has neither."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items()}
    if isinstance(v, list):
        return [clean(x) for x in v]
    return v


def num(x):
    return None if math.isnan(x) else float(x)


def trc_part(path):
    t = osim.TimeSeriesTableVec3(str(path))
    md = osim.MarkerData(str(path))
    n = t.getNumRows()
    labels = list(t.getColumnLabels())
    rows = sorted({0, n // 2, n - 1})
    cols = sorted({0, 1, len(labels) // 2, len(labels) - 1})
    nan = 0
    for c in range(t.getNumColumns()):
        col = t.getDependentColumnAtIndex(c)
        nan += sum(1 for r in range(n) if math.isnan(col[r][0]))
    times = t.getIndependentColumn()
    values = []
    for r in rows:
        row = t.getRowAtIndex(r)
        for c in cols:
            v = row[c]
            values.append({"row": r, "marker": labels[c], "xyz": [num(v[0]), num(v[1]), num(v[2])]})
    meta = {k: t.getTableMetaDataAsString(k) for k in
            ["DataRate", "CameraRate", "NumFrames", "NumMarkers", "Units",
             "OrigDataRate", "OrigDataStartFrame", "OrigNumFrames"]}
    return {
        "labels": labels,
        "rows": n,
        "metadata": meta,
        "first_time": times[0],
        "last_time": times[n - 1],
        "missing_samples": nan,
        "marker_data": {
            "frames": md.getNumFrames(),
            "rate": md.getDataRate(),
            "camera_rate": md.getCameraRate(),
            "start_time": md.getStartFrameTime(),
            "units": md.getUnits().getAbbreviation(),
            "markers": md.getMarkerNames().getSize(),
        },
        "values": values,
    }


def mot_part(path, c3d_path):
    s = osim.Storage(str(path))
    t = osim.TimeSeriesTable(str(path))
    labels = ["time"] + list(t.getColumnLabels())
    storage_labels = [s.getColumnLabels().get(i) for i in range(s.getColumnLabels().getSize())]
    n = t.getNumRows()
    data = np.array([[t.getRowAtIndex(r)[c] for c in range(t.getNumColumns())] for r in range(n)])
    times = np.array(t.getIndependentColumn())
    c = ezc3d.c3d(str(c3d_path), extract_forceplat_data=True)
    plates = c["data"]["platform"]
    # Rows: the first, and per plate its peak and four more in contact.
    rows = {0}
    for i, p in enumerate(plates):
        on = np.flatnonzero(np.abs(p["force"][2]) >= THRESHOLD_N)
        rows.add(int(on[np.argmax(np.abs(p["force"][2][on]))]))
        rows.update(int(on[k]) for k in np.linspace(0, len(on) - 1, 4).astype(int))
    rows = sorted(rows)
    model = osim.Model()
    body = osim.Body("foot", 1.0, osim.Vec3(0), osim.Inertia(1, 1, 1))
    model.addBody(body)
    model.addJoint(osim.FreeJoint("free", model.getGround(), body))
    forces = []
    for i in range(len(plates)):
        ef = osim.ExternalForce(s, f"ground_force_{i + 1}_v", f"ground_force_{i + 1}_p",
                                f"ground_torque_{i + 1}_", "foot", "ground", "ground")
        ef.setName(f"plate{i + 1}")
        model.addForce(ef)
        forces.append(ef)
    model.initSystem()
    vec = lambda v: [v[0], v[1], v[2]]
    ezc = []
    diffs = []
    for i, p in enumerate(plates):
        F = p["force"]
        C = p["center_of_pressure"] / 1000.0
        T = p["Tz"] / 1000.0
        on = np.abs(F[2]) >= THRESHOLD_N
        mine = data[:, 9 * i: 9 * i + 9]
        diffs.append({
            "plate": i + 1,
            "samples_in_contact": int(on.sum()),
            "force_N": float(np.abs(mine[on, 0:3] - F[:, on].T).max()),
            "cop_m": float(np.abs(mine[on, 3:6] - C[:, on].T).max()),
            "free_moment_Nm": float(np.abs(mine[on, 6:9] - T[:, on].T).max()),
        })
        for r in rows:
            ezc.append({
                "plate": i + 1,
                "row": r,
                "in_contact": bool(on[r]),
                "force": F[:, r].tolist(),
                "cop": C[:, r].tolist(),
                "free_moment": T[:, r].tolist(),
                "opensim_external_force": {
                    "force": vec(forces[i].getForceAtTime(float(times[r]))),
                    "point": vec(forces[i].getPointAtTime(float(times[r]))),
                    "torque": vec(forces[i].getTorqueAtTime(float(times[r]))),
                },
            })
    return {
        "labels": labels,
        "storage_labels": storage_labels,
        "rows": n,
        "storage_size": s.getSize(),
        "first_time": s.getFirstTime(),
        "last_time": s.getLastTime(),
        "values": [{"row": r, "time": float(times[r]), "values": data[r].tolist()} for r in rows],
        "ezc3d": ezc,
        "largest_difference_to_ezc3d": diffs,
    }


def main():
    # OpenSim logs to opensim.log in the working directory by default: not in the tree.
    osim.Logger.removeFileSink()
    out = {
        "generator": f"tests/reference/opensim_reference.py: opensim {osim.__version__}, "
                     f"ezc3d {ezc3d.__version__ if hasattr(ezc3d, '__version__') else '1.7.2'}, "
                     f"numpy {np.__version__}",
        "threshold_N": THRESHOLD_N,
        "files": {},
    }
    with tempfile.TemporaryDirectory() as tmp:
        for stem in FILES:
            c3d = DATA / stem
            trc = pathlib.Path(tmp) / (c3d.stem + ".trc")
            mot = pathlib.Path(tmp) / (c3d.stem + ".mot")
            subprocess.run([GAITKIT, "c3d-export", str(c3d), "--trc", str(trc), "--mot", str(mot)],
                           check=True, capture_output=True)
            out["files"][stem] = {"trc": trc_part(trc), "mot": mot_part(mot, c3d)}
            for d in out["files"][stem]["mot"]["largest_difference_to_ezc3d"]:
                print(stem, d)
    OUT.write_text(json.dumps(clean(out), indent=1, allow_nan=False) + "\n")
    print("wrote", OUT)


if __name__ == "__main__":
    main()
