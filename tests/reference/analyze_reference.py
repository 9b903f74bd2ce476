"""Reference values for `gaitkit analyze` and `gaitkit curves` on the committed fixture
tests/data/analyze_fixture (SYNTHETIC — NOT PATIENT DATA), computed independently of
gaitkit with pandas / numpy / scipy.stats (and statsmodels for Holm).

Everything is recomputed from the two CSVs: the criteria (the paper's defaults), each
trial resampled linearly onto 0, 1, ..., 100 % (numpy.interp), the trials of a leg
averaged sample by sample (pandas mean, skipping empty kinetics), the leg's toe-off
the mean of its trials' foot_off_pct, windows with both ends included on the grid
(stance = [0, toe-off]: samples 0..floor(toe-off)), the paper's signs
(plantarflexion = -ankle_dorsiflexion, retraction = -pelvis_rotation). Then:
descriptives (numpy mean, std ddof=1, scipy.stats.sem), scipy.stats.spearmanr with the
95 % CI of pearsonr on the ranks (Fisher z), scipy.stats.ttest_ind (equal_var True and
False) with its confidence_interval(), Hedges' g = d (1 - 3/(4(na+nb) - 9)) with d the
difference over the pooled SD, statsmodels multipletests('holm'), and the pointwise
t-tests (ttest_ind at every sample).

Run from the workspace root: python3 tests/reference/analyze_reference.py
Writes tests/reference/analyze_expected.json (full precision; versions recorded).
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
import statsmodels
from statsmodels.stats.multitest import multipletests

ROOT = pathlib.Path(__file__).resolve().parents[2]
FIX = ROOT / "tests/data/analyze_fixture"
OUT = ROOT / "tests/reference/analyze_expected.json"
GRID = np.arange(101, dtype=float)

SIGNS = {  # parameter: (input column, sign) -- the paper's signs
    "ankle_plantarflexion": ("ankle_dorsiflexion", -1.0),
    "pelvic_retraction": ("pelvis_rotation", -1.0),
    "hip_internal_rotation": ("hip_rotation", 1.0),
    "pelvis_tilt": ("pelvis_tilt", 1.0),
    "pelvis_obliquity": ("pelvis_obliquity", 1.0),
    "hip_flexion": ("hip_flexion", 1.0),
    "knee_flexion": ("knee_flexion", 1.0),
    "foot_progression": ("foot_progression", 1.0),
    "ankle_moment": ("ankle_moment", 1.0),
    "ankle_power": ("ankle_power", 1.0),
}
WINDOWS = {  # name: (start, end) % of cycle; None = toe-off
    "stance": (0.0, None),
    "midstance": (10.0, 30.0),
    "initial_contact": (0.0, 0.0),
    "loading_response": (0.0, 10.0),
    "cycle_0_25": (0.0, 25.0),
}
CORRELATIONS = [(g, w, "ankle_plantarflexion", y)
                for g in ("hemiplegia", "diplegia")
                for w in ("stance", "midstance")
                for y in ("pelvic_retraction", "hip_internal_rotation")]
COMPARISONS = ([(p, w) for p in ("ankle_plantarflexion", "pelvic_retraction", "hip_internal_rotation")
                for w in ("stance", "midstance")]
               + [("knee_flexion", "initial_contact"), ("knee_flexion", "loading_response"),
                  ("hip_flexion", "stance"), ("pelvis_tilt", "cycle_0_25"),
                  ("foot_progression", "stance"), ("ankle_moment", "stance"),
                  ("ankle_power", "stance")])
CURVE_VARIABLES = ["hip_flexion", "knee_flexion", "ankle_plantarflexion",
                   "hip_internal_rotation", "pelvic_retraction", "foot_progression"]
ALPHA = 0.05


def boolean(s):
    return str(s).strip().lower() in ("true", "1", "yes")


def fnum(x):
    """A float, or None for NaN (JSON has no NaN)."""
    x = float(x)
    return None if math.isnan(x) else x


def leg_curves(kin):
    """Per leg: trial-averaged curves on the 0..100 grid and the mean toe-off."""
    value_cols = [c for c in kin.columns if c not in
                  ("patient_id", "side", "visit_date", "trial", "cycle_pct", "foot_off_pct")]
    out = {}
    for key, leg in kin.groupby(["patient_id", "side", "visit_date"], sort=False):
        trials = []
        foot_offs = []
        for _, tr in leg.groupby("trial", sort=False):
            tr = tr.sort_values("cycle_pct")
            x = tr["cycle_pct"].to_numpy(float)
            res = {}
            for c in value_cols:
                y = tr[c].to_numpy(float)
                res[c] = np.interp(GRID, x, y)
            trials.append(pd.DataFrame(res))
            foot_offs.append(float(tr["foot_off_pct"].iloc[0]))
        stacked = pd.concat(trials, keys=range(len(trials)))
        mean = stacked.groupby(level=1).mean()  # skips NaN; all-NaN stays NaN
        out[key] = {"curves": mean, "foot_off": float(np.mean(foot_offs)), "trials": len(trials),
                    "trial_curves": trials}
    return out


def window_mean(curve, foot_off, window):
    a, b = WINDOWS[window]
    b = foot_off if b is None else b
    idx = np.arange(math.ceil(a), math.floor(b) + 1)
    vals = curve[idx]
    if np.isnan(vals).any():
        return None
    return float(vals.mean())


def parameter_curve(leg, parameter):
    col, sign = SIGNS[parameter]
    return sign * leg["curves"][col].to_numpy(float)


def months_before(visit, months):
    return visit - pd.DateOffset(months=months)


def apply_criteria(legs, curves, include=("hemiplegia", "diplegia")):
    """The paper's criteria in order; returns (report, included rows)."""
    names = ["diagnosis", "involved", "full_gait_analysis", "pf_at_initial_contact",
             "mg_terminal_swing", "botox_6_months", "casting_12_months", "previous_surgery"]

    def fails(row):
        visit = pd.Timestamp(row["visit_date"])
        if str(row["diagnosis"]).strip().lower() not in include:
            return "diagnosis"
        if not boolean(row["involved"]):
            return "involved"
        if not boolean(row["full_gait_analysis"]):
            return "full_gait_analysis"
        leg = curves[(row["patient_id"], row["side"], row["visit_date"])]
        if -leg["curves"]["ankle_dorsiflexion"].iloc[0] < 5.0 - 1e-9:
            return "pf_at_initial_contact"
        if not boolean(row["mg_terminal_swing"]):
            return "mg_terminal_swing"
        for col, months, name in (("last_botox_date", 6, "botox_6_months"),
                                  ("last_casting_date", 12, "casting_12_months")):
            if isinstance(row[col], str) and row[col].strip():
                d = pd.Timestamp(row[col])
                if months_before(visit, months) < d <= visit:
                    return name
        if boolean(row["previous_surgery"]):
            return "previous_surgery"
        return None

    removed, included = [], []
    for _, row in legs.iterrows():
        f = fails(row)
        if f is None:
            included.append(row)
        else:
            removed.append({"patient_id": row["patient_id"], "side": row["side"],
                            "visit_date": row["visit_date"], "criterion": f})
    left = len(legs)
    steps = []
    for n in names:
        k = sum(r["criterion"] == n for r in removed)
        left -= k
        steps.append({"criterion": n, "removed_legs": k, "legs_left": left})
    groups = {}
    for g in include:
        rows = [r for r in included if r["diagnosis"].strip().lower() == g]
        groups[g] = {"patients": len({r["patient_id"] for r in rows}), "legs": len(rows)}
    report = {"legs_in": len(legs), "patients_in": int(legs["patient_id"].nunique()),
              "steps": steps, "groups": groups, "removed": removed}
    return report, included


def parameter_table(included, curves):
    """One record per included leg: group, patient, every parameter x window, age, mass."""
    rows = []
    for r in included:
        leg = curves[(r["patient_id"], r["side"], r["visit_date"])]
        rec = {"group": r["diagnosis"].strip().lower(), "patient_id": r["patient_id"],
               "side": r["side"], "visit_date": r["visit_date"], "foot_off": leg["foot_off"],
               "age_years": float(r["age_years"]), "body_mass_kg": float(r["body_mass_kg"])}
        for p in SIGNS:
            y = parameter_curve(leg, p)
            for w in WINDOWS:
                rec[(p, w)] = window_mean(y, leg["foot_off"], w)
        rec["curves"] = {p: parameter_curve(leg, p) for p in CURVE_VARIABLES}
        rows.append(rec)
    return rows


def values(rows, group, fields, unit):
    """Values of `fields` for the legs of `group` with all of them present; with
    unit == 'patient', averaged per patient. Returns (arrays, patients with >1 leg)."""
    sel = [r for r in rows if r["group"] == group and all(r[f] is not None for f in fields)]
    by_patient = {}
    for r in sel:
        by_patient.setdefault(r["patient_id"], []).append(r)
    two = sum(len(v) > 1 for v in by_patient.values())
    if unit == "leg":
        return [np.array([r[f] for r in sel]) for f in fields], two
    return [np.array([np.mean([r[f] for r in legs]) for legs in by_patient.values()])
            for f in fields], 0


def describe(x):
    n = len(x)
    return {"n": n, "mean": float(np.mean(x)), "sd": float(np.std(x, ddof=1)),
            "sem": float(st.sem(x))}


def correlate(x, y):
    r = st.spearmanr(x, y)
    ci = st.pearsonr(st.rankdata(x), st.rankdata(y)).confidence_interval(0.95)
    return {"n": len(x), "rho": float(r.statistic), "p": float(r.pvalue),
            "ci_low": float(ci.low), "ci_high": float(ci.high)}


def compare(a, b, equal_var):
    res = st.ttest_ind(a, b, equal_var=equal_var)
    ci = res.confidence_interval(0.95)
    na, nb = len(a), len(b)
    sp = math.sqrt(((na - 1) * np.var(a, ddof=1) + (nb - 1) * np.var(b, ddof=1)) / (na + nb - 2))
    d = (np.mean(a) - np.mean(b)) / sp
    return {"test": "student" if equal_var else "welch", "n_a": na, "n_b": nb,
            "mean_a": float(np.mean(a)), "mean_b": float(np.mean(b)),
            "mean_diff": float(np.mean(a) - np.mean(b)), "ci_low": float(ci.low),
            "ci_high": float(ci.high), "t": float(res.statistic), "df": float(res.df),
            "p": float(res.pvalue), "hedges_g": float(d * (1 - 3 / (4 * (na + nb) - 9)))}


def analysis(rows, unit, equal_var, groups=("hemiplegia", "diplegia")):
    desc, corr, comp = [], [], []
    used = []
    for g, w, x, y in CORRELATIONS:
        for f in ((x, w), (y, w)):
            if f not in used:
                used.append(f)
    for f in COMPARISONS:
        if f not in used:
            used.append(f)
    for g in groups:
        for p, w in used:
            (v,), two = values(rows, g, [(p, w)], unit)
            desc.append({"group": g, "parameter": p, "window": w, **describe(v)})
        for p in ("age_years", "body_mass_kg"):
            (v,), two = values(rows, g, [p], unit)
            desc.append({"group": g, "parameter": p, "window": None, **describe(v)})
    for g, w, x, y in CORRELATIONS:
        if g not in groups:
            continue
        (xv, yv), two = values(rows, g, [(x, w), (y, w)], unit)
        corr.append({"group": g, "window": w, "x": x, "y": y, **correlate(xv, yv),
                     "patients_with_two_legs": two})
    ga, gb = groups
    for p, w in COMPARISONS:
        (a,), two_a = values(rows, ga, [(p, w)], unit)
        (b,), two_b = values(rows, gb, [(p, w)], unit)
        comp.append({"parameter": p, "window": w, "group_a": ga, "group_b": gb,
                     **compare(a, b, equal_var), "patients_with_two_legs": two_a + two_b})
    return {"descriptives": desc, "correlations": corr, "comparisons": comp}


def curves_reference(rows, ga="hemiplegia", gb="diplegia"):
    out = {}
    for var in CURVE_VARIABLES:
        A = np.array([r["curves"][var] for r in rows if r["group"] == ga])
        B = np.array([r["curves"][var] for r in rows if r["group"] == gb])
        res = st.ttest_ind(A, B, axis=0, equal_var=True)
        samples = []
        for i in range(101):
            samples.append({"pct": float(i), "n_a": len(A), "mean_a": float(A[:, i].mean()),
                            "sem_a": float(st.sem(A[:, i])), "n_b": len(B),
                            "mean_b": float(B[:, i].mean()), "sem_b": float(st.sem(B[:, i])),
                            "t": float(res.statistic[i]), "df": float(res.df[i]),
                            "p": float(res.pvalue[i])})
        sig = res.pvalue < ALPHA
        stretches, start = [], None
        for i in range(102):
            s = i < 101 and bool(sig[i])
            if s and start is None:
                start = i
            elif not s and start is not None:
                stretches.append([float(start), float(i - 1)])
                start = None
        out[var] = {"samples": samples, "stretches": stretches}
    toe = {g: float(np.mean([r["foot_off"] for r in rows if r["group"] == g])) for g in (ga, gb)}
    return {"alpha": ALPHA, "variables": out, "toe_off_pct": toe}


def main():
    legs = pd.read_csv(FIX / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(FIX / "kinematics.csv", dtype={"patient_id": str, "side": str,
                                                     "visit_date": str})
    curves = leg_curves(kin)
    report, included = apply_criteria(legs, curves)
    rows = parameter_table(included, curves)

    leg = analysis(rows, "leg", True)
    # Holm across all the report's computable tests (correlations then comparisons).
    ps = [r["p"] for r in leg["correlations"]] + [r["p"] for r in leg["comparisons"]]
    holm = multipletests(ps, method="holm")[1]
    for r, q in zip(leg["correlations"] + leg["comparisons"], holm):
        r["p_holm"] = float(q)

    _, included_ath = apply_criteria(legs, curves, include=("hemiplegia", "athetosis"))
    rows_ath = parameter_table(included_ath, curves)
    athetosis = analysis(rows_ath, "leg", True, groups=("hemiplegia", "athetosis"))

    out = {
        "generated_by": "tests/reference/analyze_reference.py",
        "versions": {"python": platform.python_version(), "numpy": np.__version__,
                     "pandas": pd.__version__, "scipy": scipy.__version__,
                     "statsmodels": statsmodels.__version__},
        "cohort": report,
        "unit_leg": leg,
        "unit_leg_welch": {"comparisons": analysis(rows, "leg", False)["comparisons"]},
        "unit_patient": analysis(rows, "patient", True),
        "hemiplegia_vs_athetosis": {"comparisons": athetosis["comparisons"]},
        "curves": curves_reference(rows),
    }
    OUT.write_text(json.dumps(out, indent=1, allow_nan=False) + "\n")
    print(f"wrote {OUT.relative_to(ROOT)}", file=sys.stderr)


if __name__ == "__main__":
    main()
