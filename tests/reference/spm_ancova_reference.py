#!/usr/bin/env python3
"""Reference values for gaitkit's ANCOVA over the gait cycle (SpmAncova) and for the
normality of a design's residuals (SpmK2), from an independent construction.

Writes tests/reference/spm_ancova_expected.json: per case the input curves, labels
and covariates (repr precision) and the expected values.

Run:   python3 -m venv /tmp/venv-ancova
       /tmp/venv-ancova/bin/pip install spm1d==0.4.55 statsmodels scipy numpy
       /tmp/venv-ancova/bin/python tests/reference/spm_ancova_reference.py
Check: cargo test --release --workspace --test spm_ancova_reference
CI never runs this script; it runs the Rust tests against the committed JSON.

ANCOVA (spm1d has none, so the pointwise model is statsmodels'):
  at every node i, statsmodels OLS of y[:, i] on the full design
    between groups:  [1, covariates, indicators of the groups after the first]
    within legs:     [one indicator per leg, indicators of the conditions after
                      the first, covariates]
  and the reduced design without the factor's indicators;
  `full.compare_f_test(reduced)` -> F, its df (df_diff, full.df_resid).
  FWHM: spm1d.rft1d.geom.estimate_fwhm of the full model's residuals (J x Q);
  resels: rft1d.geom.resel_counts(residuals, fwhm, element_based=False);
  RFT: spm1d.stats._spm.SPM_F(F, df, fwhm, resels).inference(alpha) (spm1d's F-field
  random field theory: rft1d.f.isf_resels and rft1d.prob.rft with its Bonferroni
  comparison) -> zstar, clusters (endpoints in node units, extent, P).
  Constant covariate: spm1d.stats.anova1(Y, A, equal_var=True).inference(alpha).

Normality: spm1d.stats.normality.k2.{ttest, ttest_paired, ttest2, regress, anova1,
  anova1rm}(...) -> SPM_X2; .inference(alpha) -> z (K2), df, fwhm, resels, zstar,
  clusters.

Data: spm1d.data.uv1d.anova1.SpeedGRFcategorical (3 speeds x 20 curves) and
anova1rm.SpeedGRFcategoricalRM (10 subjects x 3 speeds) with covariates drawn once
from numpy's default_rng(2016) (stored); smaller synthetic sets for the t designs
with a skewed error on part of the cycle (so the normality test has a cluster).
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
import statsmodels
import statsmodels.api as sm
from spm1d import rft1d
from spm1d.stats._spm import SPM_F
from spm1d.stats.normality import k2 as normality

warnings.simplefilter("ignore")

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "tests/reference/spm_ancova_expected.json"
ALPHA = 0.05


def vec(a):
    return [float(v) for v in np.asarray(a, dtype=float).ravel()]


def rows(a):
    return [vec(r) for r in np.asarray(a, dtype=float)]


def inference(spm):
    si = spm.inference(ALPHA)
    return dict(
        z=vec(spm.z), df=vec(spm.df), fwhm=float(spm.fwhm), resels=vec(spm.resels),
        zstar=float(si.zstar),
        clusters=[dict(start=float(c.endpoints[0]), end=float(c.endpoints[1]),
                       extent=float(c.extent), p=float(c.P)) for c in si.clusters],
    )


def ols_f(Y, X_full, X_red):
    """statsmodels' F of the columns X_full has beyond X_red, node by node."""
    F, dfs, resid = [], None, np.empty_like(Y)
    for i in range(Y.shape[1]):
        full = sm.OLS(Y[:, i], X_full).fit()
        red = sm.OLS(Y[:, i], X_red).fit()
        f, p, df_diff = full.compare_f_test(red)
        F.append(f)
        dfs = (float(df_diff), float(full.df_resid))
        resid[:, i] = full.resid
    F = np.array(F)
    fwhm = rft1d.geom.estimate_fwhm(resid)
    resels = rft1d.geom.resel_counts(resid, fwhm, element_based=False)
    return inference(SPM_F(F, dfs, fwhm, resels))


def indicators(labels):
    levels = sorted(set(labels))
    return np.column_stack([(labels == l).astype(float) for l in levels[1:]])


def ancova_between(Y, A, covs):
    n = Y.shape[0]
    C = np.column_stack(covs) if covs else np.empty((n, 0))
    X_red = np.column_stack([np.ones(n), C])
    X_full = np.column_stack([X_red, indicators(A)])
    return ols_f(Y, X_full, X_red)


def ancova_within(Y, A, S, covs):
    n = Y.shape[0]
    C = np.column_stack(covs)
    subj = np.column_stack([(S == s).astype(float) for s in sorted(set(S))])
    X_red = np.column_stack([subj, C])
    X_full = np.column_stack([X_red, indicators(A)])
    return ols_f(Y, X_full, X_red)


SIGNS = {
    "hip_flexion": ("hip_flexion", 1.0),
    "knee_flexion": ("knee_flexion", 1.0),
    "ankle_plantarflexion": ("ankle_dorsiflexion", -1.0),
    "pelvic_retraction": ("pelvis_rotation", -1.0),
}
GRID = np.arange(101, dtype=float)


def leg_curves(kin, key_cols):
    """Each leg's curve: every trial resampled onto 0-100 %, the mean of its trials
    (as tests/reference/spm_anova_reference.py builds them)."""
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


def cli_cases():
    """`curves --study` on the shipped sample (age) and on the C3D-derived legs of
    tests/data/leg_params (walking speed from its spatiotemporal table)."""
    key_cols = ["patient_id", "side", "visit_date"]
    cases = []
    # data/sample: three diagnosis groups, covariate age_years.
    folder = ROOT / "data/sample"
    legs = pd.read_csv(folder / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(folder / "kinematics.csv", dtype={"patient_id": str, "side": str, "visit_date": str})
    curves = leg_curves(kin, key_cols)
    groups = {"hemiplegia": ["hemiplegia"], "diplegia": ["diplegia"],
              "other": ["hereditary spastic paraplegia", "idiopathic toe walking"]}
    for var, (col, sign) in SIGNS.items():
        Y, A, age = [], [], []
        for g, values in enumerate(groups.values()):
            for _, r in legs.iterrows():
                key = tuple(r[c] for c in key_cols)
                if r["diagnosis"].strip().lower() in values and key in curves:
                    Y.append(sign * curves[key][col].to_numpy(float))
                    A.append(g)
                    age.append(float(r["age_years"]))
        Y, A, age = np.array(Y), np.array(A), np.array(age)
        e = ancova_between(Y, A, [age])
        n = len(A)
        X = np.column_stack([np.ones(n), age, indicators(A)])
        resid = Y - X @ np.linalg.lstsq(X, Y, rcond=None)[0]
        cases.append(dict(study="tests/data/spm_ancova/sample-ancova-age.toml", variable=var, n=n,
                          expected=e, normality=inference(normality.residuals(resid))))
    # tests/data/leg_params: left against right legs, covariate walking_speed.
    folder = ROOT / "tests/data/leg_params"
    legs = pd.read_csv(folder / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(folder / "kinematics.csv", dtype={"patient_id": str, "side": str, "visit_date": str})
    st = pd.read_csv(folder / "spatiotemporal.csv", dtype={"patient_id": str, "side": str, "visit_date": str})
    speed = st.groupby(key_cols)["walking_speed_m_s"].mean()
    curves = leg_curves(kin, key_cols)
    for var in ("knee_flexion", "hip_flexion"):
        col, sign = SIGNS[var]
        Y, A, x = [], [], []
        for g, side in enumerate(["L", "R"]):
            for _, r in legs.iterrows():
                key = tuple(r[c] for c in key_cols)
                if r["side"] == side and key in curves:
                    Y.append(sign * curves[key][col].to_numpy(float))
                    A.append(g)
                    x.append(float(speed[key]))
        Y, A, x = np.array(Y), np.array(A), np.array(x)
        cases.append(dict(study="tests/data/leg_params/ancova.toml", variable=var, n=len(A),
                          expected=ancova_between(Y, A, [x])))
    return cases


def main():
    rng = np.random.default_rng(2016)
    out = dict(
        generator="tests/reference/spm_ancova_reference.py",
        versions=dict(python=platform.python_version(), numpy=np.__version__,
                      scipy=scipy.__version__, spm1d=spm1d.__version__,
                      statsmodels=statsmodels.__version__, pandas=pd.__version__),
        alpha=ALPHA, ancova=[], normality=[],
    )

    # Between groups: three speeds, a covariate related to the curves (body mass).
    d = spm1d.data.uv1d.anova1.SpeedGRFcategorical()
    Y, A = d.get_data()
    Y = np.asarray(Y, float)
    A = np.asarray(A)
    order = np.argsort(A, kind="stable")
    Y, A = Y[order], A[order]
    mass = 60 + 10 * rng.standard_normal(len(A)) + 0.02 * Y[:, 30]
    speed = 1.2 + 0.2 * rng.standard_normal(len(A))
    for name, covs in [("speed_grf_mass", [("body_mass_kg", mass)]),
                       ("speed_grf_mass_speed", [("body_mass_kg", mass), ("walking_speed", speed)])]:
        e = ancova_between(Y, A, [c for _, c in covs])
        out["ancova"].append(dict(name=name, design="anova1", y=rows(Y),
                                  labels=[int(a) for a in A],
                                  covariates=[dict(name=n, values=vec(c)) for n, c in covs],
                                  expected=e))
    # Two groups of unequal size (the two-sample design as an ANCOVA: F = t^2 adjusted).
    keep = A <= 2
    Y2, A2 = Y[keep][3:], A[keep][3:]
    s2 = speed[keep][3:]
    e = ancova_between(Y2, A2, [s2])
    out["ancova"].append(dict(name="two_groups_speed", design="anova1", y=rows(Y2),
                              labels=[int(a) for a in A2],
                              covariates=[dict(name="walking_speed", values=vec(s2))],
                              expected=e))
    # Constant covariate: spm1d's anova1 itself.
    F = spm1d.stats.anova1(Y, A, equal_var=True)
    out["ancova"].append(dict(name="constant_covariate", design="anova1", y=rows(Y),
                              labels=[int(a) for a in A],
                              covariates=[dict(name="walking_speed", values=[1.25] * len(A))],
                              expected=inference(F)))

    # Within legs: 10 subjects x 3 speeds, the walking speed measured per condition.
    d = spm1d.data.uv1d.anova1rm.SpeedGRFcategoricalRM()
    Y, A, S = d.get_data()
    Y, A, S = np.asarray(Y, float), np.asarray(A), np.asarray(S)
    order = np.lexsort((S, A))  # condition after condition, subjects in order
    Y, A, S = Y[order], A[order], S[order]
    wspeed = 0.9 + 0.25 * A + 0.1 * rng.standard_normal(len(A))
    e = ancova_within(Y, A, S, [wspeed])
    out["ancova"].append(dict(name="speed_grf_rm_speed", design="anova1rm", y=rows(Y),
                              labels=[int(a) for a in A], subjects=[int(s) for s in S],
                              covariates=[dict(name="walking_speed", values=vec(wspeed))],
                              expected=e))

    # Normality of the residuals of the designs.
    Q = 101
    t = np.linspace(0, 1, Q)

    def smooth_noise(J, fwhm):
        return rft1d.randn1d(J, Q, fwhm, pad=True, )

    def skewed(J):
        # A smooth Gaussian error plus an exponential (skewed) error in 40-70 %.
        e = rng.standard_exponential(J)[:, None] * np.exp(-((t - 0.55) / 0.08) ** 2)[None, :]
        return e * 3.0

    np.random.seed(2016)
    J = 12
    base = 10 * np.sin(np.pi * t)
    y1 = base + smooth_noise(J, 15) + skewed(J)
    yb = base + 1.0 + smooth_noise(J, 15)
    x = np.linspace(0.8, 1.6, J) + 0.05 * rng.standard_normal(J)
    yr = base + 4 * x[:, None] * t[None, :] + smooth_noise(J, 12) + skewed(J)
    cases = [
        ("one_sample", dict(y=rows(y1)), normality.ttest(y1)),
        ("paired", dict(a=rows(y1), b=rows(yb)), normality.ttest_paired(y1, yb)),
        ("two_sample", dict(a=rows(y1), b=rows(yb[:10])), normality.ttest2(y1, yb[:10])),
        ("regression", dict(y=rows(yr), x=vec(x)), normality.regress(yr, x)),
    ]
    d = spm1d.data.uv1d.anova1.SpeedGRFcategorical()
    Ya, Aa = d.get_data()
    Ya, Aa = np.asarray(Ya, float), np.asarray(Aa)
    o = np.argsort(Aa, kind="stable")
    Ya, Aa = Ya[o], Aa[o]
    cases.append(("anova1", dict(y=rows(Ya), labels=[int(a) for a in Aa]),
                  normality.anova1(Ya, Aa)))
    d = spm1d.data.uv1d.anova1rm.SpeedGRFcategoricalRM()
    Yr, Ar, Sr = (np.asarray(v) for v in d.get_data())
    o = np.lexsort((Sr, Ar))
    Yr, Ar, Sr = Yr[o].astype(float), Ar[o], Sr[o]
    cases.append(("anova1rm", dict(y=rows(Yr), labels=[int(a) for a in Ar],
                                   subjects=[int(s) for s in Sr]),
                  normality.anova1rm(Yr, Ar, Sr)))
    for name, data, spm in cases:
        out["normality"].append(dict(name=name, data=data, expected=inference(spm)))

    out["cli"] = cli_cases()
    OUT.write_text(json.dumps(out, indent=1) + "\n")
    for c in out["ancova"] + out["normality"] + out["cli"]:
        e = c["expected"]
        print(f"{c.get('name', c.get('study'))} {c.get('variable', '')}: df={e['df']} fwhm={e['fwhm']:.4f} zstar={e['zstar']:.4f} "
              f"max z={max(e['z']):.3f} clusters={[(round(x['start'], 2), round(x['end'], 2), round(x['p'], 5)) for x in e['clusters']]}",
              file=sys.stderr)


if __name__ == "__main__":
    main()
