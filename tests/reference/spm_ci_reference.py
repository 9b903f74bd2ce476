#!/usr/bin/env python3
"""Reference values for gaitstats::stats::spm::{ci_onesample, ci_pairedsample,
ci_twosample} (simultaneous confidence bands over the cycle), computed with spm1d 0.4.55.

Writes (next to this script):
  spm_ci_expected.json  per case: the input curves (rounded to 6 decimals), spm1d's
                        zstar, df, fwhm, resels, hstar, the band(s) and h0reject;
                        repr() precision; versions recorded.

Run:   /tmp/venv-hot1/bin/python tests/reference/spm_ci_reference.py
       (the venv of spm_hotelling_reference.py; spm1d's parametric CIs also run on numpy 2)
Check: cargo test --release -p gaitstats --test spm_ci_reference
CI never runs this script; it runs the Rust test against the committed JSON.

Calls (spm1d 0.4.55, alpha = 0.05):
  ci_onesample     spm1d.stats.ci_onesample(y, alpha, mu)          mu: None or a curve
  ci_pairedsample  spm1d.stats.ci_pairedsample(yA, yB, alpha, datum='difference')
                   ... datum='meanA', mu='meanB'  and  datum='meanA', mu='tailB'
  ci_twosample     spm1d.stats.ci_twosample(yA, yB, alpha, datum=..., mu=...)  (the same three)

Data: spm1d's own example data sets (spm1d.data.uv1d.t1.SimulatedPataky2015a,
tpaired.PlantarArchAngle, t2.PlantarArchAngle) and the shipped samples (SYNTHETIC — NOT
PATIENT DATA; leg curves as in spm_designs_reference.py, involved legs): data/sample knee
flexion hemiplegia vs diplegia (two-sample), hemiplegia alone (one-sample, against 0 and
against the diplegic mean), data/sample-paired ankle dorsiflexion barefoot vs afo for the
diplegic legs (paired).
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

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
GRID = np.arange(101, dtype=float)


def r6(a):
    return np.round(np.asarray(a, dtype=float), 6)


def vec(a):
    return [float(v) for v in np.asarray(a).ravel()]


def rows(a):
    return [vec(r) for r in a]


cases = []


def record(ci):
    out = dict(
        threshold=float(ci.zstar),
        df=[float(ci.df[0]), float(ci.df[1])],
        fwhm=float(ci.fwhm),
        resels=[float(ci.resels[0]), float(ci.resels[1])],
        hstar=vec(ci.hstar),
        h0reject=bool(ci.h0reject),
    )
    if getattr(ci, "ciA", None) is not None:
        out["ci"] = dict(lower=vec(ci.ciA[0]), upper=vec(ci.ciA[1]), centre=vec(ci.meanA))
        if getattr(ci, "ciB", None) is not None:
            out["ci_b"] = dict(lower=vec(ci.ciB[0]), upper=vec(ci.ciB[1]), centre=vec(ci.meanB))
    else:
        out["ci"] = dict(lower=vec(ci.ci[0]), upper=vec(ci.ci[1]), centre=vec(ci.mean))
    return out


def add(name, kind, source, inputs, alpha=0.05):
    if kind == "one_sample":
        ci = spm1d.stats.ci_onesample(inputs["y"], alpha, mu=inputs.get("mu"))
        case = dict(name=name, kind=kind, datum="difference", source=source,
                    inputs={k: (rows(v) if np.ndim(v) == 2 else vec(v)) for k, v in inputs.items()},
                    alpha=alpha, **record(ci))
        cases.append(case)
        return
    f = spm1d.stats.ci_pairedsample if kind == "paired_sample" else spm1d.stats.ci_twosample
    for datum, mu in (("difference", None), ("mean_a", "meanB"), ("tail_b", "tailB")):
        ci = f(inputs["a"], inputs["b"], alpha, datum="difference" if datum == "difference" else "meanA", mu=mu)
        cases.append(dict(name=f"{name}_{datum}", kind=kind, datum=datum, source=source,
                          inputs={k: rows(v) for k, v in inputs.items()}, alpha=alpha, **record(ci)))


D = spm1d.data.uv1d.t1.SimulatedPataky2015a()
add("spm1d_simulated_pataky2015a", "one_sample", "spm1d.data.uv1d.t1.SimulatedPataky2015a", dict(y=r6(D.Y)))
add("spm1d_simulated_pataky2015a_mu", "one_sample", "SimulatedPataky2015a against mu = 0.3 at every node",
    dict(y=r6(D.Y), mu=np.full(D.Y.shape[1], 0.3)))
D = spm1d.data.uv1d.tpaired.PlantarArchAngle()
add("spm1d_plantar_arch_paired", "paired_sample", "spm1d.data.uv1d.tpaired.PlantarArchAngle",
    dict(a=r6(D.YA), b=r6(D.YB)))
D = spm1d.data.uv1d.t2.PlantarArchAngle()
add("spm1d_plantar_arch_two", "two_sample", "spm1d.data.uv1d.t2.PlantarArchAngle",
    dict(a=r6(D.YA), b=r6(D.YB)))


def leg_curves(kin, key_cols, col, sign):
    out = {}
    trial_keys = [c for c in ("condition", "trial") if c in kin.columns]
    for key, leg in kin.groupby(key_cols, sort=False):
        trials = []
        for _, tr in leg.groupby(trial_keys, sort=False):
            tr = tr.sort_values("cycle_pct")
            trials.append(sign * np.interp(GRID, tr["cycle_pct"].to_numpy(float), tr[col].to_numpy(float)))
        out[key] = np.mean(trials, axis=0)
    return out


def load(folder, col, sign=1.0):
    legs = pd.read_csv(folder / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(folder / "kinematics.csv", dtype={"patient_id": str, "side": str, "visit_date": str, "condition": str})
    key_cols = ["patient_id", "side", "visit_date"] + (["condition"] if "condition" in kin.columns else [])
    curves = leg_curves(kin, key_cols, col, sign)
    out = []
    for _, r in legs.iterrows():
        key = tuple(r[c] for c in key_cols)
        if key in curves and r["involved"].strip().lower() == "true":
            out.append(dict(key=key, group=r["diagnosis"].strip().lower(), curve=curves[key]))
    return out


legs = load(ROOT / "data/sample", "knee_flexion")
A = r6([l["curve"] for l in legs if l["group"] == "hemiplegia"])
B = r6([l["curve"] for l in legs if l["group"] == "diplegia"])
add("sample_knee_hemiplegia_vs_diplegia", "two_sample", "data/sample, involved legs, knee_flexion", dict(a=A, b=B))
add("sample_knee_hemiplegia", "one_sample", "data/sample, involved hemiplegic legs, knee_flexion", dict(y=A))
add("sample_knee_hemiplegia_mu_diplegia", "one_sample", "... against the diplegic mean curve",
    dict(y=A, mu=r6(B.mean(axis=0))))
paired = load(ROOT / "data/sample-paired", "ankle_dorsiflexion")
by = {}
for l in paired:
    if l["group"] == "diplegia":
        by.setdefault(l["key"][:3], {})[l["key"][3]] = l["curve"]
pairs = [(d["barefoot"], d["afo"]) for d in by.values() if "barefoot" in d and "afo" in d]
add("sample_paired_ankle_diplegia", "paired_sample", "data/sample-paired, involved diplegic legs, ankle_dorsiflexion, barefoot vs afo",
    dict(a=r6([p[0] for p in pairs]), b=r6([p[1] for p in pairs])))

out = dict(
    generator="tests/reference/spm_ci_reference.py",
    versions=dict(python=platform.python_version(), numpy=np.__version__, scipy=scipy.__version__, spm1d="0.4.55",
                  pandas=pd.__version__),
    cases=cases,
)
(HERE / "spm_ci_expected.json").write_text(json.dumps(out, separators=(",", ":")) + "\n")
print(f"wrote {len(cases)} cases", file=sys.stderr)
