#!/usr/bin/env python3
"""Reference values for gaitkit's SPM{F} (ANOVA over the gait cycle), computed
with spm1d 0.4.55.

Writes tests/reference/spm_anova_expected.json: per case the input curves and
labels (as spm1d's example datasets and the shipped samples give them, repr
precision) and what spm1d says about them.

Run:   python3 -m venv /tmp/venv && /tmp/venv/bin/pip install spm1d==0.4.55 "numpy<2" "scipy<1.14" pandas
       /tmp/venv/bin/python tests/reference/spm_anova_reference.py
Check: cargo test --release -p gaitstats --test spm_anova_reference
       cargo test --release -p gaitkit --test cli spm_anova
CI never runs this script; it runs the Rust tests against the committed JSON.

numpy < 2: spm1d 0.4.55's `nonparam.anova1rm` (its former permutation code,
`nonparam_old`) calls `np.percentile(..., interpolation=)` and `float()` of a
one-element array, which numpy 2.4 rejects; with numpy 1.26 it runs unchanged.

Calls (spm1d 0.4.55, defaults unless stated):
  anova1        spm1d.stats.anova1(Y, A, equal_var=True).inference(alpha)
  anova1rm      spm1d.stats.anova1rm(Y, A, SUBJ).inference(alpha)
                -> z, df, fwhm, resels, zstar, clusters: endpoints (node units),
                   extent, P
  permutations  spm1d.stats.nonparam.anova1(Y, A) / nonparam.anova1rm(Y, A, SUBJ)
                .inference(alpha, iterations=-1)   (every permutation)
                -> zstar, nPermUnique, clusters: endpoints, metric_value, P

Data: spm1d.data.uv1d.anova1.SpeedGRFcategorical (3 speeds × 20 curves),
anova1.Weather (4 regions of 15, 5, 12, 3 curves over 365 days: unequal sizes),
anova1rm.SpeedGRFcategoricalRM (10 subjects × 3 speeds), small subsets of these
for the exhaustive permutations, and the shipped SYNTHETIC samples (section
`sample`, built as tests/reference/spm_designs_reference.py builds a leg's curve).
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
OUT = ROOT / "tests/reference/spm_anova_expected.json"
ALPHA = 0.05
GRID = np.arange(101, dtype=float)


def vec(a):
    return [float(v) for v in np.asarray(a, dtype=float).ravel()]


def rft(F):
    Fi = F.inference(ALPHA)
    return dict(
        z=vec(F.z), df=vec(F.df), fwhm=float(F.fwhm), resels=vec(F.resels), zstar=float(Fi.zstar),
        clusters=[dict(start=float(c.endpoints[0]), end=float(c.endpoints[1]),
                       extent=float(c.extent), p=float(c.P)) for c in Fi.clusters],
    )


def perm(F):
    Fi = F.inference(ALPHA, iterations=-1)
    return dict(
        z=vec(F.z), zstar=float(Fi.zstar), permutations=int(F.nPermUnique),
        clusters=[dict(start=float(c.endpoints[0]), end=float(c.endpoints[1]),
                       metric=float(c.metric_value), p=float(c.P)) for c in Fi.clusters],
    )


def case(name, Y, A, S=None, expected=None):
    d = dict(name=name, Y=[vec(r) for r in Y], A=[int(a) for a in A])
    if S is not None:
        d["S"] = [int(s) for s in S]
    d["expected"] = expected
    return d


out = dict(anova1=[], anova1_perm=[], anova1rm=[], anova1rm_perm=[])

# --- anova1 -------------------------------------------------------------------
d = spm1d.data.uv1d.anova1.SpeedGRFcategorical()
# Inputs rounded to 6 decimals before spm1d sees them, so both sides read the same numbers.
Y, A = np.round(d.Y, 6), d.A
out["anova1"].append(case("SpeedGRFcategorical", Y, A, expected=rft(spm1d.stats.anova1(Y, A, equal_var=True))))
w = spm1d.data.uv1d.anova1.Weather()
w.Y = np.round(w.Y, 6)
out["anova1"].append(case("Weather", w.Y, w.A, expected=rft(spm1d.stats.anova1(w.Y, w.A, equal_var=True))))
# Exhaustive permutations: 4 + 3 + 3 curves of SpeedGRFcategorical (10!/(4!3!3!) = 4200).
idx = np.hstack([np.flatnonzero(A == a)[:n] for a, n in zip(np.unique(A), (4, 3, 3))])
out["anova1_perm"].append(case("SpeedGRFcategorical_4_3_3", Y[idx], A[idx],
                               expected=perm(spm1d.stats.nonparam.anova1(Y[idx], A[idx]))))
# 3 + 2 + 2 of Weather: 210 permutations.
idx = np.hstack([np.flatnonzero(w.A == a)[:n] for a, n in zip(np.unique(w.A)[:3], (3, 2, 2))])
out["anova1_perm"].append(case("Weather_3_2_2", w.Y[idx], w.A[idx],
                               expected=perm(spm1d.stats.nonparam.anova1(w.Y[idx], w.A[idx]))))

# --- anova1rm -----------------------------------------------------------------
d = spm1d.data.uv1d.anova1rm.SpeedGRFcategoricalRM()
Y, A, S = np.round(d.Y, 6), d.A, d.SUBJ
out["anova1rm"].append(case("SpeedGRFcategoricalRM", Y, A, S, rft(spm1d.stats.anova1rm(Y, A, S))))
m = S < 5
out["anova1rm"].append(case("SpeedGRFcategoricalRM_5subjects", Y[m], A[m], S[m],
                            rft(spm1d.stats.anova1rm(Y[m], A[m], S[m]))))
# Exhaustive: 3 subjects × 2 speeds = 6 curves, 6! = 720 orderings.
m = (S < 3) & (A < 2)
out["anova1rm_perm"].append(case("SpeedGRFcategoricalRM_3x2", Y[m], A[m], S[m],
                                 perm(spm1d.stats.nonparam.anova1rm(Y[m], A[m], S[m]))))
m = (S >= 5) & (S < 8) & (A > 0)
out["anova1rm_perm"].append(case("SpeedGRFcategoricalRM_3x2_b", Y[m], A[m], S[m],
                                 perm(spm1d.stats.nonparam.anova1rm(Y[m], A[m], S[m]))))

# --- the shipped samples (as `gaitkit curves --study` reads them) ----------------
# A leg is (patient_id, side, visit_date[, condition]); each trial is resampled
# linearly onto 0, 1, ..., 100 % (numpy.interp) and a leg's curve is the mean of its
# trials (as tests/reference/spm_designs_reference.py). Paper signs:
# ankle_plantarflexion = -ankle_dorsiflexion, pelvic_retraction = -pelvis_rotation.
SIGNS = {
    "hip_flexion": ("hip_flexion", 1.0),
    "knee_flexion": ("knee_flexion", 1.0),
    "ankle_plantarflexion": ("ankle_dorsiflexion", -1.0),
    "pelvic_retraction": ("pelvis_rotation", -1.0),
}


def leg_curves(kin, key_cols):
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


def load(folder):
    legs = pd.read_csv(folder / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(folder / "kinematics.csv", dtype={"patient_id": str, "side": str,
                                                        "visit_date": str, "condition": str})
    key_cols = ["patient_id", "side", "visit_date"] + (["condition"] if "condition" in kin.columns else [])
    curves = leg_curves(kin, key_cols)
    rows = []
    for _, r in legs.iterrows():
        key = tuple(r[c] for c in key_cols)
        if key in curves:
            rows.append(dict(key=key, diagnosis=r["diagnosis"].strip().lower(),
                             involved=r["involved"].strip().lower() == "true", curves=curves[key]))
    return rows


sample = []
GROUPS3 = {"hemiplegia": ["hemiplegia"], "diplegia": ["diplegia"],
           "other": ["hereditary spastic paraplegia", "idiopathic toe walking"]}
legs = load(ROOT / "data/sample")
for var, (col, sign) in SIGNS.items():
    Y, A = [], []
    for g, (name, values) in enumerate(GROUPS3.items()):
        for leg in legs:
            if leg["diagnosis"] in values:
                Y.append(sign * leg["curves"][col].to_numpy(float))
                A.append(g)
    Y, A = np.array(Y), np.array(A)
    sample.append(dict(study="tests/data/spm_anova/sample-anova1.toml", design="anova1", variable=var,
                       n=int(len(A)), expected=rft(spm1d.stats.anova1(Y, A, equal_var=True))))
legs = load(ROOT / "data/sample-paired")
for var, (col, sign) in SIGNS.items():
    by = {}
    for leg in legs:
        if leg["involved"] and leg["key"][3] in ("barefoot", "afo"):
            by.setdefault(leg["key"][:3], {})[leg["key"][3]] = leg
    both = [d for d in by.values() if "barefoot" in d and "afo" in d]
    Y = np.array([sign * d[c]["curves"][col].to_numpy(float) for c in ("barefoot", "afo") for d in both])
    A = np.repeat([0, 1], len(both))
    S = np.tile(np.arange(len(both)), 2)
    row = dict(study="tests/data/spm_anova/sample-paired-anova1rm.toml", design="anova1rm",
               variable=var, n=len(both))
    diff = Y[A == 0] - Y[A == 1]
    if np.any(np.all(diff == 0.0, axis=0)):
        # The synthetic AFO leaves this curve unchanged: every leg's two curves are
        # equal at some sample, where F is 0/0 (spm1d returns rounding noise there).
        row["error"] = "zero variance"
    else:
        row["expected"] = rft(spm1d.stats.anova1rm(Y, A, S))
    sample.append(row)
out["sample"] = sample

out["versions"] = dict(spm1d=spm1d.__version__, numpy=np.__version__, scipy=scipy.__version__,
                       pandas=pd.__version__, python=platform.python_version())

if __name__ == "__main__":
    OUT.write_text(json.dumps(out, indent=None, separators=(",", ":")) + "\n")
    print(f"wrote {OUT}", file=sys.stderr)
    for k in ("anova1", "anova1rm", "anova1_perm", "anova1rm_perm"):
        for c in out[k]:
            e = c["expected"]
            print(f"{k:14s} {c['name']:34s} F*={e['zstar']:.4f} "
                  f"clusters={[(round(x['start'], 2), round(x['end'], 2), round(x['p'], 5)) for x in e['clusters']]}",
                  file=sys.stderr)
    for c in out["sample"]:
        if "error" in c:
            print(f"sample {c['design']:9s} {c['variable']:22s} n={c['n']:3d} {c['error']}", file=sys.stderr)
            continue
        e = c["expected"]
        print(f"sample {c['design']:9s} {c['variable']:22s} n={c['n']:3d} F*={e['zstar']:.4f} df={e['df']} "
              f"clusters={[(round(x['start'], 2), round(x['end'], 2), round(x['p'], 5)) for x in e['clusters']]}",
              file=sys.stderr)
