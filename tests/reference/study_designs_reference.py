"""Reference values for `gaitkit analyze --study` on the committed study-design fixture
tests/data/study_designs (SYNTHETIC — NOT PATIENT DATA; its make_fixture.py says what
each leg is for), computed independently of gaitkit with pandas / numpy / scipy.stats.

From the two CSVs: a leg is (patient_id, side, visit_date, condition) — trials of
different conditions are never averaged together; each trial is resampled linearly
onto 0, 1, ..., 100 % (numpy.interp), a leg's curve is the sample-by-sample mean of its
trials (pandas mean, skipping empty kinetics), its toe-off the mean of its trials'
foot_off_pct; a window mean includes both ends on the grid (stance = samples
0..floor(toe-off), midstance 10..30, initial_contact 0); paper signs
(plantarflexion = -ankle_dorsiflexion, pelvic retraction = -pelvis_rotation). Criteria
`none`: every leg is in its diagnosis's group. Then, per study file
(tests/data/study_designs/unpaired.toml and paired.toml, expanded in the order
docs/study.md gives):

* unpaired: scipy.stats.ttest_ind (equal_var True / False), mannwhitneyu (defaults:
  method auto, continuity correction; statistic U of group a), within each condition;
* paired by condition (same leg and visit, barefoot − afo), by visit (the leg's first
  against its last visit, within one condition), left_right (involved − other leg of
  one patient at one visit, within one condition): scipy.stats.ttest_rel and
  wilcoxon (defaults; statistic min(W+, W-)); the legs without a pair, with the kind
  of reason; pairs with a missing value left out;
* correlations per group and condition: scipy.stats.spearmanr (t-approximation p, as
  the studies' spearman_p = "t") and pearsonr;
* descriptives per group and condition (numpy mean, std ddof=1), and — to prove the
  analysis pools nothing — the same group means if a leg's trials of both conditions
  were averaged into one curve (what gaitkit must NOT report).

Run from the workspace root: python3 tests/reference/study_designs_reference.py
Writes tests/reference/study_designs_expected.json (full precision; versions recorded).
"""
import json
import math
import pathlib
import platform

import numpy as np
import pandas as pd
import scipy
import scipy.stats as st

ROOT = pathlib.Path(__file__).resolve().parents[2]
FIX = ROOT / "tests/data/study_designs"
OUT = ROOT / "tests/reference/study_designs_expected.json"
GRID = np.arange(101, dtype=float)
CONDITIONS = ["barefoot", "afo"]
GROUPS = ["hemiplegia", "diplegia"]

SIGNS = {
    "ankle_plantarflexion": ("ankle_dorsiflexion", -1.0),
    "pelvic_retraction": ("pelvis_rotation", -1.0),
    "hip_internal_rotation": ("hip_rotation", 1.0),
    "knee_flexion": ("knee_flexion", 1.0),
    "ankle_moment": ("ankle_moment", 1.0),
}
WINDOWS = {"stance": (0.0, None), "midstance": (10.0, 30.0), "initial_contact": (0.0, 0.0)}


def fnum(x):
    return None if x is None or (isinstance(x, float) and math.isnan(x)) else float(x)


def curves(kin, key_cols):
    """Per leg (key_cols): the trial-averaged curves and the mean toe-off."""
    value_cols = list(SIGNS_COLS)
    out = {}
    for key, leg in kin.groupby(key_cols, sort=False):
        trials, foot_offs = [], []
        for _, tr in leg.groupby(["condition", "trial"], sort=False):
            tr = tr.sort_values("cycle_pct")
            x = tr["cycle_pct"].to_numpy(float)
            trials.append(pd.DataFrame({c: np.interp(GRID, x, tr[c].to_numpy(float))
                                        for c in value_cols}))
            foot_offs.append(float(tr["foot_off_pct"].iloc[0]))
        mean = pd.concat(trials, keys=range(len(trials))).groupby(level=1).mean()
        out[key] = (mean, float(np.mean(foot_offs)))
    return out


SIGNS_COLS = sorted({c for c, _ in SIGNS.values()})


def window_mean(leg, parameter, window):
    mean, foot_off = leg
    col, sign = SIGNS[parameter]
    a, b = WINDOWS[window]
    b = foot_off if b is None else b
    vals = sign * mean[col].to_numpy(float)[int(math.ceil(a)):int(math.floor(b)) + 1]
    return None if np.isnan(vals).any() else float(vals.mean())


legs = pd.read_csv(FIX / "legs.csv", dtype=str)
kin = pd.read_csv(FIX / "kinematics.csv", dtype={"patient_id": str, "side": str,
                                                 "visit_date": str, "condition": str})
KEY = ["patient_id", "side", "visit_date", "condition"]
leg_curves = curves(kin, KEY)
LEGS = []  # every leg of the fixture (criteria none: all included)
for _, r in legs.iterrows():
    k = tuple(r[c] for c in KEY)
    LEGS.append({"key": k, "group": r["diagnosis"].lower(), "involved": r["involved"] == "true",
                 "curve": leg_curves[k]})


def value(leg, pw):
    p, w = pw.split("@")
    return window_mean(leg["curve"], p, w)


def key_json(k):
    return {"patient_id": k[0], "side": k[1], "visit_date": k[2], "condition": k[3]}


def unpaired(test, a, b):
    if test == "mann_whitney":
        r = st.mannwhitneyu(a, b)
        return float(r.statistic), float(r.pvalue)
    r = st.ttest_ind(a, b, equal_var=(test == "student"))
    return float(r.statistic), float(r.pvalue)


def paired_test(test, a, b):
    if test == "wilcoxon":
        r = st.wilcoxon(np.subtract(a, b))
    else:
        r = st.ttest_rel(a, b)
    return float(r.statistic), float(r.pvalue)


def unpaired_row(pw, ga, gb, cond, test):
    p, w = pw.split("@")
    va, vb, left_out = [], [], []
    for g, vals in ((ga, va), (gb, vb)):
        for leg in LEGS:
            if leg["group"] == g and leg["key"][3] == cond:
                v = value(leg, pw)
                if v is None:
                    left_out.append(key_json(leg["key"]))
                else:
                    vals.append(v)
    stat, pv = unpaired(test, va, vb)
    return {"design": "unpaired", "test": test, "parameter": p, "window": w,
            "group_a": ga, "group_b": gb, "group": None, "condition_a": cond, "condition_b": cond,
            "n_a": len(va), "n_b": len(vb), "n_pairs": None, "statistic": stat, "p": pv,
            "mean_a": float(np.mean(va)), "mean_b": float(np.mean(vb)),
            "mean_difference": float(np.mean(va) - np.mean(vb)),
            "left_out": left_out, "unmatched": []}


def pairs_by_condition(group, a, b):
    out, unmatched = [], []
    by = {}
    for leg in LEGS:
        if leg["group"] == group:
            by.setdefault(leg["key"][:3], {})[leg["key"][3]] = leg
    for k, d in by.items():
        if a in d and b in d:
            out.append((d[a], d[b]))
        elif a in d:
            unmatched.append((d[a]["key"], f"no_{b}"))
        elif b in d:
            unmatched.append((d[b]["key"], f"no_{a}"))
    return out, unmatched


def pairs_by_visit(group, cond):
    out, unmatched = [], []
    by = {}
    for leg in LEGS:
        if leg["group"] == group and leg["key"][3] == cond:
            by.setdefault((leg["key"][0], leg["key"][1]), []).append(leg)
    for k, ls in by.items():
        ls = sorted(ls, key=lambda l: l["key"][2])
        if len(ls) == 1:
            unmatched.append((ls[0]["key"], "one_visit"))
        else:
            out.append((ls[0], ls[-1]))
            unmatched += [(m["key"], "middle_visit") for m in ls[1:-1]]
    return out, unmatched


def pairs_left_right(group, cond):
    out, unmatched = [], []
    by = {}
    for leg in LEGS:
        if leg["group"] == group and leg["key"][3] == cond:
            by.setdefault((leg["key"][0], leg["key"][2]), {})[leg["key"][1]] = leg
    for k, d in by.items():
        if "L" in d and "R" in d:
            inv = [s for s in "LR" if d[s]["involved"]]
            if len(inv) == 1:
                other = "R" if inv[0] == "L" else "L"
                out.append((d[inv[0]], d[other]))
            elif len(inv) == 2:
                unmatched += [(d[s]["key"], "both_involved") for s in "LR"]
            else:
                unmatched += [(d[s]["key"], "neither_involved") for s in "LR"]
        else:
            (only,) = d.values()
            unmatched.append((only["key"], "other_leg_missing"))
    return out, unmatched


def paired_row(design, pw, group, pairs_unmatched, test, conds):
    p, w = pw.split("@")
    pairs, unmatched = pairs_unmatched
    va, vb, left_out = [], [], []
    for x, y in pairs:
        vx, vy = value(x, pw), value(y, pw)
        if vx is None:
            left_out.append(key_json(x["key"]))
        elif vy is None:
            left_out.append(key_json(y["key"]))
        else:
            va.append(vx)
            vb.append(vy)
    row = {"design": design, "test": test, "parameter": p, "window": w, "group": group,
           "condition_a": conds[0], "condition_b": conds[1], "n_a": len(va), "n_b": len(vb),
           "n_pairs": len(va), "left_out": left_out,
           "unmatched": [dict(key_json(k), kind=kind) for k, kind in unmatched]}
    if len(va) >= 2:
        stat, pv = paired_test(test, va, vb)
        row.update(statistic=stat, p=pv, mean_a=float(np.mean(va)), mean_b=float(np.mean(vb)),
                   mean_difference=float(np.mean(np.subtract(va, vb))))
    else:
        row.update(statistic=None, p=None, mean_a=None, mean_b=None, mean_difference=None)
    return row


def correlation_row(method, group, cond, window, x, y):
    xs, ys = [], []
    for leg in LEGS:
        if leg["group"] == group and leg["key"][3] == cond:
            vx, vy = value(leg, f"{x}@{window}"), value(leg, f"{y}@{window}")
            if vx is not None and vy is not None:
                xs.append(vx)
                ys.append(vy)
    r = st.spearmanr(xs, ys) if method == "spearman" else st.pearsonr(xs, ys)
    return {"method": method, "group": group, "condition": cond, "window": window, "x": x, "y": y,
            "n": len(xs), "rho": float(r.statistic), "p": float(r.pvalue)}


def descriptives(params, key_of):
    """Per group and condition (or per group, pooled, with key_of dropping the
    condition): n and mean (sd) of each parameter."""
    rows = []
    for g in GROUPS:
        for cond in (CONDITIONS if key_of is None else [None]):
            for pw in params:
                vals = []
                if key_of is None:
                    for leg in LEGS:
                        if leg["group"] == g and leg["key"][3] == cond:
                            v = value(leg, pw)
                            if v is not None:
                                vals.append(v)
                else:
                    for k, c in POOLED.items():
                        if GROUP_OF[k] == g:
                            pr, wn = pw.split("@")
                            v = window_mean(c, pr, wn)
                            if v is not None:
                                vals.append(v)
                p, w = pw.split("@")
                row = {"group": g, "parameter": p, "window": w, "n": len(vals),
                       "mean": float(np.mean(vals)), "sd": float(np.std(vals, ddof=1))}
                if key_of is None:
                    row["condition"] = cond
                rows.append(row)
    return rows


# What gaitkit must not do: a leg's trials of both conditions averaged into one curve.
POOLED = curves(kin, ["patient_id", "side", "visit_date"])
GROUP_OF = {tuple(r[c] for c in ["patient_id", "side", "visit_date"]): r["diagnosis"].lower()
            for _, r in legs.iterrows()}

# --- unpaired.toml -------------------------------------------------------------------
u_comp = []
for cond in CONDITIONS:
    for pw in ["ankle_plantarflexion@stance", "knee_flexion@initial_contact", "ankle_moment@stance"]:
        for t in ["student", "welch", "mann_whitney"]:
            u_comp.append(unpaired_row(pw, "hemiplegia", "diplegia", cond, t))
u_comp.append(unpaired_row("hip_internal_rotation@stance", "hemiplegia", "diplegia", "afo", "welch"))
u_params = ["ankle_plantarflexion@stance", "knee_flexion@initial_contact", "ankle_moment@stance",
            "hip_internal_rotation@stance"]

# --- paired.toml ---------------------------------------------------------------------
p_comp = []
by_cond_params = ["ankle_plantarflexion@stance", "knee_flexion@initial_contact",
                  "hip_internal_rotation@stance", "pelvic_retraction@stance", "ankle_moment@stance"]
for g in GROUPS:
    for pw in by_cond_params:
        for t in ["paired_t", "wilcoxon"]:
            p_comp.append(paired_row("paired", pw, g, pairs_by_condition(g, "barefoot", "afo"), t,
                                     ("barefoot", "afo")))
for cond in CONDITIONS:
    for g in GROUPS:
        for pw in ["ankle_plantarflexion@stance", "knee_flexion@initial_contact"]:
            for t in ["paired_t", "wilcoxon"]:
                p_comp.append(paired_row("paired", pw, g, pairs_by_visit(g, cond), t, (cond, cond)))
for cond in CONDITIONS:
    for g in GROUPS:
        for pw in ["hip_internal_rotation@stance", "pelvic_retraction@stance"]:
            for t in ["paired_t", "wilcoxon"]:
                p_comp.append(paired_row("left_right", pw, g, pairs_left_right(g, cond), t,
                                         (cond, cond)))
p_corr = []
for g in GROUPS:
    for cond in CONDITIONS:
        for y in ["pelvic_retraction", "hip_internal_rotation"]:
            p_corr.append(correlation_row("spearman", g, cond, "stance", "ankle_plantarflexion", y))
for w in ["stance", "midstance"]:
    for y in ["pelvic_retraction", "knee_flexion"]:
        p_corr.append(correlation_row("pearson", "hemiplegia", "afo", w, "ankle_plantarflexion", y))
p_params = ["ankle_plantarflexion@stance", "pelvic_retraction@stance",
            "hip_internal_rotation@stance", "knee_flexion@stance",
            "ankle_plantarflexion@midstance", "pelvic_retraction@midstance",
            "knee_flexion@midstance", "knee_flexion@initial_contact", "ankle_moment@stance"]

out = {
    "source": "tests/reference/study_designs_reference.py",
    "fixture": "tests/data/study_designs (SYNTHETIC)",
    "versions": {"python": platform.python_version(), "numpy": np.__version__,
                 "pandas": pd.__version__, "scipy": scipy.__version__},
    "studies": {
        "unpaired": {"file": "tests/data/study_designs/unpaired.toml", "comparisons": u_comp,
                     "correlations": [], "descriptives": descriptives(u_params, None),
                     "pooled_descriptives": descriptives(u_params, "pooled")},
        "paired": {"file": "tests/data/study_designs/paired.toml", "comparisons": p_comp,
                   "correlations": p_corr, "descriptives": descriptives(p_params, None),
                   "pooled_descriptives": descriptives(p_params, "pooled")},
    },
}
OUT.write_text(json.dumps(out, indent=1, allow_nan=False) + "\n")
print(f"wrote {OUT.relative_to(ROOT)}: {len(u_comp)} + {len(p_comp)} comparisons, "
      f"{len(p_corr)} correlations (scipy {scipy.__version__})")
