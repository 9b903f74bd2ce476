"""Reference values of the Gait Deviation Index (Schwartz MH, Rozumalski A. Gait
Posture 28 (2008) 351-357), implemented independently of gaitkit with numpy from the
definition:

- a trial's gait vector: the nine GPS angles (pelvis tilt, obliquity, rotation; hip
  flexion, adduction, rotation; knee flexion; ankle dorsiflexion; foot progression;
  Plug-in Gait signs) at 0, 2, ..., 100 % of the cycle, variable after variable (459);
  each trial resampled onto 0..100 % with np.interp on its cycle_pct first;
- the feature basis: the first 15 right singular vectors (np.linalg.svd) of the
  uncentred matrix of every control trial's and every cohort trial's vector;
- features = projections; distance = Euclidean distance of the features to the mean of
  the control trials' features; mu, sigma (ddof 1) of the control trials' ln distances;
- GDI = 100 - 10 (ln distance - mu) / sigma; a leg's GDI = the mean over its trials.

Controls: tests/data/gdi/controls.csv (SYNTHETIC - NOT PATIENT DATA, written by
gait_synth::write_controls). Cohort: every leg of data/sample/kinematics.csv that has a
row in data/sample/legs.csv (the criteria off; SYNTHETIC - NOT PATIENT DATA).

A lab-supplied basis (--gdi-basis): the script also writes
tests/data/gdi/basis_controls.csv, a basis gaitkit does not compute (the first 15 right
singular vectors of the controls' matrix alone, in the basis file format: header
`variable,pct,feature_1..feature_15`, 459 rows, values with 17 significant digits),
and the GDI of every sample leg with the features taken as projections on it (the rest
of the definition unchanged): "basis_file" in the JSON.

Run from the workspace root with numpy installed:
    python3 tests/reference/gdi_reference.py
Writes tests/reference/gdi_expected.json (full precision; numpy version recorded).
"""
import csv
import json
import pathlib
import platform

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CONTROLS = ROOT / "tests/data/gdi/controls.csv"
KINEMATICS = ROOT / "data/sample/kinematics.csv"
LEGS = ROOT / "data/sample/legs.csv"
OUT = HERE / "gdi_expected.json"
BASIS_FILE = ROOT / "tests/data/gdi/basis_controls.csv"
GPS = ["pelvis_tilt", "pelvis_obliquity", "pelvis_rotation", "hip_flexion", "hip_adduction",
       "hip_rotation", "knee_flexion", "ankle_dorsiflexion", "foot_progression"]
GRID = np.arange(101, dtype=float)
FEATURES = 15


def trials(path, keep=None):
    """{(patient, side, visit): [gait vector per trial, in file order]}"""
    raw = {}
    with open(path, newline="") as fh:
        for row in csv.DictReader(fh):
            key = (row["patient_id"], row["side"], row["visit_date"])
            if keep is not None and key not in keep:
                continue
            tr = raw.setdefault(key, {}).setdefault(row["trial"], {"pct": [], **{v: [] for v in GPS}})
            tr["pct"].append(float(row["cycle_pct"]))
            for v in GPS:
                tr[v].append(float(row[v]) if row[v] != "" else np.nan)
    out = {}
    for key, ts in raw.items():
        vectors = []
        for tr in ts.values():
            x = np.array(tr["pct"])
            o = np.argsort(x)
            vec = np.concatenate([np.interp(GRID, x[o], np.array(tr[v])[o])[::2] for v in GPS])
            if np.isfinite(vec).all():
                vectors.append(vec)
        out[key] = vectors
    return out


def main():
    with open(LEGS, newline="") as fh:
        keep = {(r["patient_id"], r["side"], r["visit_date"]) for r in csv.DictReader(fh)}
    controls = trials(CONTROLS)
    cohort = trials(KINEMATICS, keep)
    c = np.array([v for vs in controls.values() for v in vs])
    k = np.array([v for vs in cohort.values() for v in vs])
    m = np.vstack([c, k])
    _, s, vt = np.linalg.svd(m, full_matrices=False)
    basis = vt[:FEATURES].T  # 459 x 15
    fc = c @ basis
    mean = fc.mean(axis=0)
    ln_d = np.log(np.linalg.norm(fc - mean, axis=1))
    mu, sigma = ln_d.mean(), ln_d.std(ddof=1)

    def scorer(b):
        f = c @ b
        m_ = f.mean(axis=0)
        l_ = np.log(np.linalg.norm(f - m_, axis=1))
        mu_, sg_ = l_.mean(), l_.std(ddof=1)

        def score(vectors):
            if not vectors:
                return None
            d = np.linalg.norm(np.array(vectors) @ b - m_, axis=1)
            return float(np.mean(100 - 10 * (np.log(d) - mu_) / sg_))
        return score, float(mu_), float(sg_)

    gdi, _, _ = scorer(basis)

    # A lab's basis: the controls' own first 15 right singular vectors.
    _, _, vt_c = np.linalg.svd(c, full_matrices=False)
    lab = vt_c[:FEATURES].T
    with open(BASIS_FILE, "w", newline="") as fh:
        fh.write("variable,pct," + ",".join(f"feature_{j + 1}" for j in range(FEATURES)) + "\n")
        for i in range(lab.shape[0]):
            fh.write(f"{GPS[i // 51]},{2 * (i % 51)}," + ",".join(f"{x:.17g}" for x in lab[i]) + "\n")
    lab_gdi, lab_mu, lab_sigma = scorer(lab)
    basis_file = {
        "file": "tests/data/gdi/basis_controls.csv",
        "orthonormality_max_deviation": float(np.abs(lab.T @ lab - np.eye(FEATURES)).max()),
        "ln_distance_mean": lab_mu,
        "ln_distance_sd": lab_sigma,
        "legs": [{"patient_id": p, "side": sd, "visit_date": vd, "gdi": lab_gdi(vs)}
                 for (p, sd, vd), vs in cohort.items()],
    }

    legs = [{"patient_id": p, "side": sd, "visit_date": vd, "trials": len(vs), "gdi": gdi(vs)}
            for (p, sd, vd), vs in cohort.items()]
    control_legs = [{"patient_id": p, "side": sd, "gdi": gdi(vs)}
                    for (p, sd, _), vs in controls.items()]
    control_trial_gdi = 100 - 10 * (ln_d - mu) / sigma
    OUT.write_text(json.dumps({
        "source": "tests/reference/gdi_reference.py",
        "numpy": np.__version__,
        "python": platform.python_version(),
        "control_trials": int(len(c)),
        "cohort_trials": int(len(k)),
        "ln_distance_mean": float(mu),
        "ln_distance_sd": float(sigma),
        "singular_values_15_16": [float(s[FEATURES - 1]), float(s[FEATURES])],
        "control_trial_gdi_mean": float(control_trial_gdi.mean()),
        "control_trial_gdi_sd": float(control_trial_gdi.std(ddof=1)),
        "control_legs": control_legs,
        "legs": legs,
        "basis_file": basis_file,
    }, indent=1) + "\n")
    print(f"wrote {OUT}: {len(c)} control trials, {len(k)} cohort trials, {len(legs)} legs")


if __name__ == "__main__":
    main()
