#!/usr/bin/env python3
"""Reference values for the paired designs of `gaitkit curves --study`,
computed independently of gaitkit with pandas / numpy and spm1d 0.4.55.

Two shipped data sets (both SYNTHETIC — NOT PATIENT DATA):

* paired by condition: data/sample-paired with data/studies/orthosis-paired.toml —
  groups hemiplegia and diplegia by diagnosis, involved legs only, criteria none;
  pairs: the same leg and visit barefoot and with the AFO (barefoot − afo);
* left–right: data/sample with tests/data/spm_designs/sample-left-right.toml —
  groups hemiplegia and diplegia, criteria none (every leg of the group with
  kinematics); pairs: the involved and the other leg of one patient at one visit
  (involved − other); both legs involved, or neither, or the other leg missing:
  unmatched.

A leg is (patient_id, side, visit_date[, condition]); each trial is resampled linearly
onto 0, 1, ..., 100 % (numpy.interp) and a leg's curve is the sample-by-sample mean of
its trials (trials of different conditions never averaged together). Paper signs:
ankle_plantarflexion = -ankle_dorsiflexion, pelvic_retraction = -pelvis_rotation, the
others as in the table. Per group and curve variable:
spm1d.stats.ttest_paired(A, B).inference(0.05, two_tailed=True, interp=True).

Run from the workspace root:  pip install spm1d==0.4.55 pandas
                              python3 tests/reference/spm_designs_reference.py
Writes tests/reference/spm_designs_expected.json (repr precision; versions recorded).
Check: cargo test --release -p gaitkit --test cli spm_designs
CI never runs this script; it runs the Rust test against the committed JSON.
"""
import json
import pathlib
import platform
import sys
import warnings

import numpy as np
import pandas as pd
import scipy
import spm1d

warnings.simplefilter("ignore")

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "tests/reference/spm_designs_expected.json"
GRID = np.arange(101, dtype=float)
GROUPS = ["hemiplegia", "diplegia"]
# The default curve variables of `gaitkit curves`, with their column and sign.
SIGNS = {
    "hip_flexion": ("hip_flexion", 1.0),
    "knee_flexion": ("knee_flexion", 1.0),
    "ankle_plantarflexion": ("ankle_dorsiflexion", -1.0),
    "hip_internal_rotation": ("hip_rotation", 1.0),
    "pelvic_retraction": ("pelvis_rotation", -1.0),
    "foot_progression": ("foot_progression", 1.0),
}


def leg_curves(kin, key_cols):
    """Per leg: the trial-averaged curves (DataFrame on the grid)."""
    cols = sorted({c for c, _ in SIGNS.values()})
    out = {}
    trial_keys = [c for c in ("condition", "trial") if c in kin.columns]
    for key, leg in kin.groupby(key_cols, sort=False):
        trials = []
        for _, tr in leg.groupby(trial_keys, sort=False):
            tr = tr.sort_values("cycle_pct")
            x = tr["cycle_pct"].to_numpy(float)
            trials.append(pd.DataFrame({c: np.interp(GRID, x, tr[c].to_numpy(float)) for c in cols}))
        out[key] = pd.concat(trials, keys=range(len(trials))).groupby(level=1).mean()
    return out


def load(folder, involved_only):
    legs = pd.read_csv(folder / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(folder / "kinematics.csv", dtype={"patient_id": str, "side": str,
                                                        "visit_date": str, "condition": str})
    key_cols = ["patient_id", "side", "visit_date"] + (["condition"] if "condition" in kin.columns else [])
    curves = leg_curves(kin, key_cols)
    out = []
    for _, r in legs.iterrows():
        key = tuple(r[c] for c in key_cols)
        group = r["diagnosis"].strip().lower()
        involved = r["involved"].strip().lower() == "true"
        if group not in GROUPS or key not in curves:
            continue
        if involved_only and not involved:
            continue
        out.append({"key": key, "group": group, "involved": involved, "curves": curves[key]})
    return out, key_cols


def key_json(k, key_cols):
    d = dict(zip(key_cols, k))
    return {"patient_id": d["patient_id"], "side": d["side"], "visit_date": d["visit_date"],
            "condition": d.get("condition")}


def pairs_by_condition(legs, group, a, b):
    by, out, unmatched = {}, [], []
    for leg in legs:
        if leg["group"] == group:
            by.setdefault(leg["key"][:3], {})[leg["key"][3]] = leg
    for d in by.values():
        if a in d and b in d:
            out.append((d[a], d[b]))
        elif a in d:
            unmatched.append((d[a]["key"], f"no `{b}`"))
        elif b in d:
            unmatched.append((d[b]["key"], f"no `{a}`"))
    return out, unmatched


def pairs_left_right(legs, group):
    by, out, unmatched = {}, [], []
    for leg in legs:
        if leg["group"] == group:
            by.setdefault((leg["key"][0], leg["key"][2]), {})[leg["key"][1]] = leg
    for d in by.values():
        if "L" in d and "R" in d:
            inv = [s for s in "LR" if d[s]["involved"]]
            if len(inv) == 1:
                other = "R" if inv[0] == "L" else "L"
                out.append((d[inv[0]], d[other]))
            elif len(inv) == 2:
                unmatched += [(d[s]["key"], "both legs are involved") for s in "LR"]
            else:
                unmatched += [(d[s]["key"], "neither leg is involved") for s in "LR"]
        else:
            (only,) = d.values()
            unmatched.append((only["key"], "the other leg"))
    return out, unmatched


def vec(a):
    return [float(v) for v in np.asarray(a).ravel()]


def clusters_rft(ti):
    return [dict(start=float(c.endpoints[0]), end=float(c.endpoints[1]), extent=float(c.extent),
                 sign=int(c.csign), p=float(c.P)) for c in ti.clusters]


def design(legs, key_cols, pairs, unmatched, group, a, b, by):
    rows = []
    for var, (col, sign) in SIGNS.items():
        A = np.array([sign * p[0]["curves"][col].to_numpy(float) for p in pairs])
        B = np.array([sign * p[1]["curves"][col].to_numpy(float) for p in pairs])
        row = dict(by=by, group=group, a=a, b=b, variable=var, n_pairs=len(pairs),
                   unmatched=[dict(key_json(k, key_cols), reason=r) for k, r in unmatched])
        try:
            spm = spm1d.stats.ttest_paired(A, B)
        except spm1d.stats._datachecks.SPM1DError as e:
            # e.g. a variable the condition does not change: every difference 0.
            row["error"] = " ".join(str(e).split())[:60]
            rows.append(row)
            continue
        ti = spm.inference(0.05, two_tailed=True, interp=True)
        row.update(t=vec(spm.z), df=float(spm.df[1]), fwhm=float(spm.fwhm), threshold=float(ti.zstar),
                   clusters=clusters_rft(ti))
        rows.append(row)
    return rows


paired_legs, paired_cols = load(ROOT / "data/sample-paired", involved_only=True)
paired = []
for g in GROUPS:
    pairs, unmatched = pairs_by_condition(paired_legs, g, "barefoot", "afo")
    paired += design(paired_legs, paired_cols, pairs, unmatched, g, "barefoot", "afo", "condition")

lr_legs, lr_cols = load(ROOT / "data/sample", involved_only=False)
left_right = []
for g in GROUPS:
    pairs, unmatched = pairs_left_right(lr_legs, g)
    left_right += design(lr_legs, lr_cols, pairs, unmatched, g, "involved", "other", "left_right")

out = dict(
    paired_condition=paired,
    left_right=left_right,
    versions=dict(spm1d=spm1d.__version__, numpy=np.__version__, scipy=scipy.__version__,
                  pandas=pd.__version__, python=platform.python_version()),
)
OUT.write_text(json.dumps(out, indent=None, separators=(",", ":")) + "\n")
print(f"wrote {OUT}", file=sys.stderr)
for name, rows in (("paired", paired), ("left_right", left_right)):
    for r in rows:
        if "error" in r:
            print(f"{name:10s} {r['group']:10s} {r['variable']:22s} n={r['n_pairs']:3d} spm1d: {r['error']}", file=sys.stderr)
            continue
        print(f"{name:10s} {r['group']:10s} {r['variable']:22s} n={r['n_pairs']:3d} unmatched={len(r['unmatched']):2d} "
              f"t*={r['threshold']:.3f} clusters={[(round(c['start'], 1), round(c['end'], 1), c['sign'], round(c['p'], 4)) for c in r['clusters']]}",
              file=sys.stderr)
