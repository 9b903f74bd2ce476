"""Reference values of the leg-level and optional-column parameters in `gaitkit analyze`,
computed independently of gaitkit with numpy, pandas and scipy.

1. The shipped sample data/sample/ (SYNTHETIC - NOT PATIENT DATA), the paper's criteria
   (analyze_reference.apply_criteria): each included leg's Gait Profile Score against the
   Free-speed rows of the shipped Schwartz et al. (2008) table, as in
   gait_indices_reference.py (Baker et al. 2009: GVS = RMS over the 51 normative samples,
   GPS = RMS of the nine GVS, per cycle, the leg's GPS the mean over its cycles); then per group the Spearman correlation of gps with
   ankle_plantarflexion over stance (scipy.stats.spearmanr, t-approximation p) and the
   Student t-test of gps hemiplegia vs diplegia (scipy.stats.ttest_ind); and, with the
   criteria off, the left_right paired t-test (scipy.stats.ttest_rel) of gps, the
   involved hemiplegic leg against the other leg of the same visit.
2. The fixture tests/data/leg_params/ (three Plug-in Gait captures of tests/data/c3d
   imported by `gaitkit import-c3d`, see its study.toml): left against right legs,
   Student t-tests (scipy.stats.ttest_ind) of walking_speed (the mean of the leg's cycles
   in spatiotemporal.csv, empty cells skipped) and of knee_rotation over stance (the
   optional column, trial-averaged, mean over 0..toe-off, both ends included).

Run from the workspace root: python3 tests/reference/leg_params_reference.py
Writes tests/reference/leg_params_expected.json (full precision; versions recorded).
"""
import json
import math
import pathlib
import platform
import sys

import numpy as np
import pandas as pd
import scipy
import scipy.stats as st

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import analyze_reference as ar  # noqa: E402  (criteria, curves, windows)

ROOT = HERE.parents[1]
SAMPLE = ROOT / "data/sample"
NORMATIVE = ROOT / "crates/gaitstats/data/normative/schwartz2008.csv"
FIXTURE = ROOT / "tests/data/leg_params"
OUT = HERE / "leg_params_expected.json"
GPS_VARIABLES = ["pelvis_tilt", "pelvis_obliquity", "pelvis_rotation", "hip_flexion",
                 "hip_adduction", "hip_rotation", "knee_flexion", "ankle_dorsiflexion",
                 "foot_progression"]


def normal_means():
    n = pd.read_csv(NORMATIVE)
    value = [c for c in n.columns if c.startswith("mean")][0]
    n = n[n["speed"] == "Free"]
    return {v: (g["cycle_pct"].to_numpy(float), g[value].to_numpy(float))
            for v, g in n.groupby("variable") if v in GPS_VARIABLES}


def gps(leg, normal):
    """The leg's GPS: the mean over its cycles (trials) of each cycle's GPS (Baker et al.
    2009, as Visual3D reports it; docs/patient.md)."""
    out = []
    for trial in leg["trial_curves"]:
        gvs = []
        for v in GPS_VARIABLES:
            pct, mean = normal[v]
            x = np.interp(pct, ar.GRID, trial[v].to_numpy(float))
            gvs.append(math.sqrt(np.mean((x - mean) ** 2)))
        out.append(math.sqrt(np.mean(np.square(gvs))))
    return float(np.mean(out))


def spearman(x, y):
    r = st.spearmanr(x, y)
    return {"n": len(x), "rho": float(r.statistic), "p": float(r.pvalue)}


def student(a, b):
    r = st.ttest_ind(a, b, equal_var=True)
    return {"n_a": len(a), "n_b": len(b), "mean_a": float(np.mean(a)),
            "mean_b": float(np.mean(b)), "t": float(r.statistic), "df": float(r.df),
            "p": float(r.pvalue)}


def sample_part():
    legs = pd.read_csv(SAMPLE / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(SAMPLE / "kinematics.csv",
                      dtype={"patient_id": str, "side": str, "visit_date": str})
    curves = ar.leg_curves(kin)
    _, included = ar.apply_criteria(legs, curves)
    normal = normal_means()
    rows = []
    for r in included:
        leg = curves[(r["patient_id"], r["side"], r["visit_date"])]
        pf = ar.window_mean(ar.parameter_curve(leg, "ankle_plantarflexion"),
                            leg["foot_off"], "stance")
        rows.append((r["diagnosis"].strip().lower(), gps(leg, normal), pf))
    out = {"correlations": {}, "comparison": None}
    for g in ("hemiplegia", "diplegia"):
        sel = [(x, y) for grp, x, y in rows if grp == g]
        out["correlations"][g] = spearman([s[0] for s in sel], [s[1] for s in sel])
    a = [x for grp, x, _ in rows if grp == "hemiplegia"]
    b = [x for grp, x, _ in rows if grp == "diplegia"]
    out["comparison"] = student(a, b)
    # left_right (criteria none): hemiplegia, the involved leg's gps against the other
    # leg's at the same visit, scipy.stats.ttest_rel.
    pairs = {}
    for _, r in legs.iterrows():
        if r["diagnosis"].strip().lower() != "hemiplegia":
            continue
        leg = curves.get((r["patient_id"], r["side"], r["visit_date"]))
        if leg is None:
            continue
        slot = "a" if ar.boolean(r["involved"]) else "b"
        pairs.setdefault((r["patient_id"], r["visit_date"]), {})[slot] = gps(leg, normal)
    full = [(v["a"], v["b"]) for v in pairs.values() if "a" in v and "b" in v]
    x = np.array([p[0] for p in full])
    y = np.array([p[1] for p in full])
    r = st.ttest_rel(x, y)
    out["left_right_gps"] = {"n_pairs": len(full), "mean_a": float(x.mean()),
                             "mean_b": float(y.mean()), "t": float(r.statistic),
                             "p": float(r.pvalue)}
    return out


def fixture_part():
    kin = pd.read_csv(FIXTURE / "kinematics.csv",
                      dtype={"patient_id": str, "side": str, "visit_date": str})
    curves = ar.leg_curves(kin)
    sp = pd.read_csv(FIXTURE / "spatiotemporal.csv",
                     dtype={"patient_id": str, "side": str, "visit_date": str})
    speed = sp.groupby(["patient_id", "side", "visit_date"])["walking_speed_m_s"].mean()
    out = {}
    by_side = {"L": [], "R": []}
    for key, v in speed.items():
        by_side[key[1]].append(float(v))
    out["walking_speed"] = student(by_side["L"], by_side["R"])
    by_side = {"L": [], "R": []}
    for key, leg in curves.items():
        y = leg["curves"]["knee_rotation"].to_numpy(float)
        by_side[key[1]].append(ar.window_mean(y, leg["foot_off"], "stance"))
    out["knee_rotation@stance"] = student(by_side["L"], by_side["R"])
    return out


def main():
    result = {
        "source": "tests/reference/leg_params_reference.py",
        "versions": {"python": platform.python_version(), "numpy": np.__version__,
                     "pandas": pd.__version__, "scipy": scipy.__version__},
        "sample": sample_part(),
        "fixture": fixture_part(),
    }
    OUT.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
