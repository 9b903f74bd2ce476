#!/usr/bin/env python3
"""Independent check of a synthetic cohort written by `gaitkit synth` (SYNTHETIC data).

Reads legs.csv and kinematics.csv with pandas, applies the study's criteria in order
(data-and-stats.md: calendar months via dateutil.relativedelta, day clamped to the
month's end), computes per-leg parameters exactly as the spec defines them (each trial
resampled linearly onto 0..100, trials averaged sample by sample, stance = [0, mean
foot_off_pct], midstance = [10, 30], initial contact = the 0 % sample), and prints the
flow, descriptives and scipy.stats.spearmanr per group and window.

usage: python3 tests/reference/synth_check.py data/sample > tests/reference/synth_check.out
"""
import sys
import numpy as np
import pandas as pd
import scipy
from scipy.stats import spearmanr, pearsonr
from dateutil.relativedelta import relativedelta

d = sys.argv[1] if len(sys.argv) > 1 else "data/sample"
legs = pd.read_csv(f"{d}/legs.csv", dtype={"patient_id": str}, keep_default_na=False)
kin = pd.read_csv(f"{d}/kinematics.csv", dtype={"patient_id": str})
print(f"# scipy {scipy.__version__}, pandas {pd.__version__}; cohort {d}")

key = ["patient_id", "side", "visit_date"]
grid = np.arange(101)
params = {}
for k, g in kin.groupby(key, sort=False):
    curves = {}
    fos = []
    for _, tr in g.groupby("trial"):
        x = tr["cycle_pct"].to_numpy(float)
        fos.append(tr["foot_off_pct"].iloc[0])
        for col in ["ankle_dorsiflexion", "pelvis_rotation", "hip_rotation", "hip_flexion", "knee_flexion"]:
            curves.setdefault(col, []).append(np.interp(grid, x, tr[col].to_numpy(float)))
    fo = float(np.mean(fos))
    avg = {c: np.mean(v, axis=0) for c, v in curves.items()}
    pf = -avg["ankle_dorsiflexion"]
    retr = -avg["pelvis_rotation"]
    hir = avg["hip_rotation"]
    st = grid <= fo
    ms = (grid >= 10) & (grid <= 30)
    params[k] = dict(
        pf_ic=pf[0], fo=fo, n_trials=len(fos),
        pf_stance=pf[st].mean(), retr_stance=retr[st].mean(), hir_stance=hir[st].mean(),
        pf_mid=pf[ms].mean(), retr_mid=retr[ms].mean(), hir_mid=hir[ms].mean(),
        hip_flex_stance=avg["hip_flexion"][st].mean(), knee_flex_stance=avg["knee_flexion"][st].mean(),
    )

def truthy(s):
    return str(s).strip().lower() in ("true", "1", "yes")

def within(treat, visit, months):
    if treat == "":
        return False
    t = pd.Timestamp(treat).date()
    v = pd.Timestamp(visit).date()
    return (v - relativedelta(months=months)) < t <= v

def first_failure(r):
    p = params[(r.patient_id, r.side, r.visit_date)]
    if r.diagnosis.lower() not in ("hemiplegia", "diplegia"):
        return "diagnosis"
    if not truthy(r.involved):
        return "involved"
    if not truthy(r.full_gait_analysis):
        return "full_gait_analysis"
    if not p["pf_ic"] >= 5.0:
        return "pf_at_initial_contact"
    if not truthy(r.mg_terminal_swing):
        return "mg_terminal_swing"
    if within(r.last_botox_date, r.visit_date, 6):
        return "botox_6_months"
    if within(r.last_casting_date, r.visit_date, 12):
        return "casting_12_months"
    if truthy(r.previous_surgery):
        return "previous_surgery"
    return "included"

legs["outcome"] = [first_failure(r) for r in legs.itertuples()]
agree = (legs["outcome"] == legs["synth_expected"]).all()
print(f"legs {len(legs)}, patients {legs.patient_id.nunique()}; outcome == synth_expected for every leg: {agree}")
left = len(legs)
for c in ["diagnosis", "involved", "full_gait_analysis", "pf_at_initial_contact",
          "mg_terminal_swing", "botox_6_months", "casting_12_months", "previous_surgery"]:
    n = int((legs.outcome == c).sum())
    left -= n
    print(f"  {c:<34} removed {n:>5}  left {left:>6}")
inc = legs[legs.outcome == "included"].copy()
inc["group"] = inc.diagnosis.str.lower()
for c in ["pf_ic", "fo", "pf_stance", "retr_stance", "hir_stance", "pf_mid", "retr_mid", "hir_mid",
          "hip_flex_stance", "knee_flex_stance"]:
    inc[c] = [params[(r.patient_id, r.side, r.visit_date)][c] for r in inc.itertuples()]
print(f"min plantarflexion at initial contact of included legs: {inc.pf_ic.min():.3f} deg")
fail_pf = legs[legs.outcome == "pf_at_initial_contact"]
print(f"max plantarflexion at initial contact of legs failing it: "
      f"{max(params[(r.patient_id, r.side, r.visit_date)]['pf_ic'] for r in fail_pf.itertuples()):.3f} deg")
for g in ["hemiplegia", "diplegia"]:
    s = inc[inc.group == g]
    kids = s.drop_duplicates("patient_id")
    print(f"{g}: patients {s.patient_id.nunique()}, legs {len(s)}; age {kids.age_years.mean():.2f} ± "
          f"{kids.age_years.std():.2f} y, mass {kids.body_mass_kg.mean():.2f} ± {kids.body_mass_kg.std():.2f} kg")
    print(f"  stance hip flexion {s.hip_flex_stance.mean():.2f} ± {s.hip_flex_stance.std():.2f} deg, "
          f"knee flexion {s.knee_flex_stance.mean():.2f} ± {s.knee_flex_stance.std():.2f} deg; "
          f"foot off {s.fo.mean():.2f} %")
    for w in ["stance", "mid"]:
        for y, name in [("retr", "pelvic_retraction"), ("hir", "hip_internal_rotation")]:
            rho, p = spearmanr(s[f"pf_{w}"], s[f"{y}_{w}"])
            r, _ = pearsonr(s[f"pf_{w}"], s[f"{y}_{w}"])
            wn = "stance" if w == "stance" else "midstance"
            print(f"  {wn:<9} ankle_plantarflexion vs {name:<21} n {len(s):>5}  spearman rho {rho:+.4f}  p {p:.3g}  (pearson {r:+.4f})")
