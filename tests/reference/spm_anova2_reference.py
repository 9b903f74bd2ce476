#!/usr/bin/env python3
"""Reference values for gaitkit's two-way SPM{F} (anova2, anova2onerm, anova2rm over
the gait cycle), computed with spm1d 0.4.55 on spm1d's own example datasets.

Writes tests/reference/spm_anova2_expected.json: per case the input curves (rounded
to 6 decimals before spm1d sees them, so both sides read the same numbers) laid out in
the row order gaitkit's constructors use, the integer labels, and what spm1d says.

Run:   python3 -m venv /tmp/venv && /tmp/venv/bin/pip install spm1d==0.4.55 "numpy<2" "scipy<1.14"
       /tmp/venv/bin/python tests/reference/spm_anova2_reference.py
Check: cargo test --release --workspace --test spm_anova2_reference
CI never runs this script; it runs the Rust test against the committed JSON.

Calls (spm1d 0.4.55, defaults unless stated):
  RFT           spm1d.stats.anova2(Y, A, B) / anova2onerm(Y, A, B, SUBJ) /
                anova2rm(Y, A, B, SUBJ), .inference(0.05)
                -> per effect (Main A, Main B, Interaction AB): z, df, fwhm, resels,
                   zstar, clusters (endpoints in node units, extent, P)
  permutations  spm1d.stats.nonparam.anova2*(...).inference(0.05, iterations=M)
                after np.random.seed(SEED); the M orderings spm1d draws
                (np.random.permutation(J), M times, from the same seed) are stored,
                so gaitkit replays exactly spm1d's permutations
                -> per effect: zstar, clusters (endpoints, metric_value, P)

Data (spm1d.data.uv1d): anova2.SPM1D_ANOVA2_{2x2,2x3,3x3,3x4,4x5}, Besier2009kneeflexion
and Dorn2012 (both unbalanced, which spm1d's anova2 refuses: their first 7 and 2
curves per cell), anova2onerm.SPM1D_ANOVA2ONERM_{2x2,2x3,3x3,3x4,4x5},
anova2rm.SPM1D_ANOVA2RM_{2x2,2x3,3x3,3x4,4x5}; the larger ones as subsets (the first
curves per cell or the first legs per group, stated per case) to keep the JSON small;
one anova2onerm case with unequal group sizes (spm1d allows them for this design).

The shipped samples (section `sample`, and two replay cases `sample_anova2_*`,
`sample_anova2rm_*` with 400 stored orderings): the study files
tests/data/spm_anova/sample-paired-anova2onerm.toml (group × condition),
sample-anova2.toml (data/sample, group × side between legs, the first 29 legs of each
cell as its balance = "first") and sample-paired-anova2rm.toml (data/sample-paired,
condition × side within the diplegic children), the legs chosen and the curves
rebuilt from the CSVs here, independently of gaitkit; per entry spm1d's RFT result
and its nonparam twin's F* and clusters (1,000 draws).

Row layout (gaitkit's): anova2 by A level, B level, then curve; anova2rm by A level,
B level, then leg (legs by label); anova2onerm by group, leg (by label within the
group), then B level. Labels are renumbered 0, 1, ... in sorted order, as spm1d's
factors sort them, so "the first level" and "the first leg" (spm1d's approximate
residuals of the repeated designs) are the same on both sides.
"""
import json
import pathlib
import platform
import sys
import warnings

import numpy as np
import scipy
import spm1d

warnings.simplefilter("ignore")

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "tests/reference/spm_anova2_expected.json"
ALPHA = 0.05
SEED = 20080301
PERMS = 1000
SAMPLE_PERMS = 400  # the shipped samples' replayed orderings (116 and 44 rows each)
U = spm1d.data.uv1d


def vec(a):
    return [float(v) for v in np.asarray(a, dtype=float).ravel()]


def renumber(x):
    _, inv = np.unique(x, return_inverse=True)
    return inv.astype(int)


def layout(design, Y, A, B, S=None, per_cell=None, legs=None):
    """Rows in gaitkit's order; `per_cell` keeps the first curves of each cell
    (anova2), `legs` the first legs (anova2rm) or first legs per group (onerm)."""
    A, B = renumber(A), renumber(B)
    idx = []
    if design == "anova2":
        for a in np.unique(A):
            for b in np.unique(B):
                rows = np.flatnonzero((A == a) & (B == b))
                idx.extend(rows[:per_cell] if per_cell else rows)
        S_out = None
    else:
        S = renumber(S)
        if design == "anova2rm":
            keep = np.unique(S)[:legs] if legs else np.unique(S)
            for a in np.unique(A):
                for b in np.unique(B):
                    for s in keep:
                        idx.extend(np.flatnonzero((A == a) & (B == b) & (S == s)))
        else:
            for g in np.unique(A):
                keep = np.unique(S[A == g])
                keep = keep[:legs[g]] if legs else keep
                for s in keep:
                    for b in np.unique(B):
                        idx.extend(np.flatnonzero((A == g) & (B == b) & (S == s)))
    idx = np.asarray(idx)
    Y = np.round(np.asarray(Y, dtype=float)[idx], 6)
    A, B = A[idx], B[idx]
    if design != "anova2":
        S_out = renumber(S[idx])
    return Y, A, B, S_out


def call(design, Y, A, B, S, nonparam=False):
    mod = spm1d.stats.nonparam if nonparam else spm1d.stats
    f = getattr(mod, design)
    return f(Y, A, B) if design == "anova2" else f(Y, A, B, S)


def rft(FF):
    out = []
    for F in FF.inference(ALPHA):
        out.append(dict(
            z=vec(F.z), df=vec(F.df), fwhm=float(F.fwhm), resels=vec(F.resels),
            zstar=float(F.zstar),
            clusters=[dict(start=float(c.endpoints[0]), end=float(c.endpoints[1]),
                           extent=float(c.extent), p=float(c.P)) for c in F.clusters]))
    return out


def perm(design, Y, A, B, S, iterations=PERMS, store=True):
    """spm1d's permutation inference after np.random.seed(SEED); with `store` the
    orderings it drew (to replay), else only its thresholds and clusters."""
    FF = call(design, Y, A, B, S, nonparam=True)
    np.random.seed(SEED)
    FFi = FF.inference(ALPHA, iterations=iterations)
    eff = [dict(zstar=float(F.zstar),
                clusters=[dict(start=float(c.endpoints[0]), end=float(c.endpoints[1]),
                               metric=float(c.metric_value), p=float(c.P)) for c in F.clusters])
           for F in FFi]
    out = dict(seed=SEED, iterations=iterations, effects=eff)
    if store:
        np.random.seed(SEED)
        out["orderings"] = [[int(i) for i in np.random.permutation(Y.shape[0])] for _ in range(iterations)]
    return out


CASES = [
    ("anova2", U.anova2.SPM1D_ANOVA2_2x2, dict()),
    ("anova2", U.anova2.SPM1D_ANOVA2_2x3, dict()),
    ("anova2", U.anova2.SPM1D_ANOVA2_3x3, dict()),
    ("anova2", U.anova2.SPM1D_ANOVA2_3x4, dict(per_cell=4)),
    ("anova2", U.anova2.SPM1D_ANOVA2_4x5, dict(per_cell=3)),
    ("anova2", U.anova2.Besier2009kneeflexion, dict(per_cell=7)),
    ("anova2", U.anova2.Dorn2012, dict(per_cell=2)),
    ("anova2onerm", U.anova2onerm.SPM1D_ANOVA2ONERM_2x2, dict()),
    ("anova2onerm", U.anova2onerm.SPM1D_ANOVA2ONERM_2x3, dict()),
    ("anova2onerm", U.anova2onerm.SPM1D_ANOVA2ONERM_3x3, dict()),
    ("anova2onerm", U.anova2onerm.SPM1D_ANOVA2ONERM_3x4, dict()),
    ("anova2onerm", U.anova2onerm.SPM1D_ANOVA2ONERM_4x5, dict(legs=[4, 4, 4, 4])),
    ("anova2onerm", U.anova2onerm.SPM1D_ANOVA2ONERM_2x3, dict(legs=[9, 5])),
    ("anova2rm", U.anova2rm.SPM1D_ANOVA2RM_2x2, dict()),
    ("anova2rm", U.anova2rm.SPM1D_ANOVA2RM_2x3, dict()),
    ("anova2rm", U.anova2rm.SPM1D_ANOVA2RM_3x3, dict()),
    ("anova2rm", U.anova2rm.SPM1D_ANOVA2RM_3x4, dict(legs=5)),
    ("anova2rm", U.anova2rm.SPM1D_ANOVA2RM_4x5, dict(legs=4)),
]
# Permutations replayed on these (small) cases.
PERM_CASES = {"SPM1D_ANOVA2_2x3", "SPM1D_ANOVA2ONERM_2x3", "SPM1D_ANOVA2RM_2x3"}

out = dict(cases=[])
for design, cls, kw in CASES:
    d = cls()
    Y, A, B, S = layout(design, d.Y, d.A, d.B, getattr(d, "SUBJ", None), **kw)
    name = cls.__name__ + "".join(f"_{k}{v}" for k, v in kw.items()).replace(" ", "")
    case = dict(name=name, design=design, Y=[vec(r) for r in Y], A=[int(a) for a in A],
                B=[int(b) for b in B], rft=rft(call(design, Y, A, B, S)))
    if S is not None:
        case["S"] = [int(s) for s in S]
    if cls.__name__ in PERM_CASES and not kw:
        case["perm"] = perm(design, Y, A, B, S)
    out["cases"].append(case)

# --- the shipped paired sample (as `gaitkit curves --study` reads it) ------------
# tests/data/spm_anova/sample-paired-anova2onerm.toml: data/sample-paired's involved
# legs of hemiplegia and diplegia (diagnosis matched case-insensitively), barefoot and
# with AFO. A leg is (patient_id, side, visit_date); each trial is resampled linearly
# onto 0, 1, ..., 100 % (numpy.interp), a leg's curve is the mean of its trials (as
# tests/reference/spm_anova_reference.py). Legs are numbered in the order of the legs
# table, so the first leg of each group is the same on both sides.
import pandas as pd  # noqa: E402

GRID = np.arange(101, dtype=float)
SIGNS = {"knee_flexion": ("knee_flexion", 1.0), "ankle_plantarflexion": ("ankle_dorsiflexion", -1.0)}
folder = ROOT / "data/sample-paired"
legs = pd.read_csv(folder / "legs.csv", dtype=str, keep_default_na=False)
kin = pd.read_csv(folder / "kinematics.csv", dtype={"patient_id": str, "side": str,
                                                    "visit_date": str, "condition": str})
curves = {}
for key, leg in kin.groupby(["patient_id", "side", "visit_date", "condition"], sort=False):
    trials = []
    for _, tr in leg.groupby("trial", sort=False):
        tr = tr.sort_values("cycle_pct")
        x = tr["cycle_pct"].to_numpy(float)
        trials.append({v: sign * np.interp(GRID, x, tr[c].to_numpy(float)) for v, (c, sign) in SIGNS.items()})
    curves[key] = {v: np.mean([t[v] for t in trials], axis=0) for v in SIGNS}
GROUPS, CONDS = ["hemiplegia", "diplegia"], ["barefoot", "afo"]
ids = []
for _, r in legs.iterrows():
    ident = (r["patient_id"], r["side"], r["visit_date"])
    g = r["diagnosis"].strip().lower()
    if r["involved"].strip().lower() == "true" and g in GROUPS and ident not in [i for i, _ in ids]:
        ids.append((ident, GROUPS.index(g)))
sample = []
for var in SIGNS:
    Y, A, B, S = [], [], [], []
    for g in range(len(GROUPS)):
        for s, (ident, gg) in enumerate(ids):
            if gg != g or not all(ident + (c,) in curves for c in CONDS):
                continue
            for b, c in enumerate(CONDS):
                Y.append(curves[ident + (c,)][var])
                A.append(g)
                B.append(b)
                S.append(s)
    Y, A, B, S = np.array(Y), np.array(A), np.array(B), np.array(S)
    sample.append(dict(study="tests/data/spm_anova/sample-paired-anova2onerm.toml", design="anova2onerm",
                       variable=var, n=int(len(np.unique(S))),
                       rft=rft(spm1d.stats.anova2onerm(Y, A, B, S))))

# data/sample (no conditions): tests/data/spm_anova/sample-anova2.toml, the involved
# legs of hemiplegia and diplegia × side (L, R), both between legs (spm1d's anova2).
# spm1d's anova2 needs equal cells: as the study's balance = "first", each cell keeps
# its first n legs in the legs table's order (n the smallest cell).
def leg_curves(folder, keys):
    kin = pd.read_csv(folder / "kinematics.csv", dtype={k: str for k in keys})
    out = {}
    for key, leg in kin.groupby(keys, sort=False):
        trials = []
        for _, tr in leg.groupby("trial", sort=False):
            tr = tr.sort_values("cycle_pct")
            x = tr["cycle_pct"].to_numpy(float)
            trials.append({v: sign * np.interp(GRID, x, tr[c].to_numpy(float)) for v, (c, sign) in SIGNS.items()})
        out[key] = {v: np.mean([t[v] for t in trials], axis=0) for v in SIGNS}
    return out


SIDES = ["L", "R"]
folder1 = ROOT / "data/sample"
legs1 = pd.read_csv(folder1 / "legs.csv", dtype=str, keep_default_na=False)
curves1 = leg_curves(folder1, ["patient_id", "side", "visit_date"])
cells1 = [[[] for _ in SIDES] for _ in GROUPS]
for _, r in legs1.iterrows():
    ident = (r["patient_id"], r["side"], r["visit_date"])
    g = r["diagnosis"].strip().lower()
    if r["involved"].strip().lower() == "true" and g in GROUPS and ident in curves1:
        cells1[GROUPS.index(g)][SIDES.index(r["side"])].append(ident)
n_cell = min(len(c) for row in cells1 for c in row)
replay = {}
for var in SIGNS:
    Y, A, B = [], [], []
    for g in range(len(GROUPS)):
        for b in range(len(SIDES)):
            for ident in cells1[g][b][:n_cell]:
                Y.append(curves1[ident][var])
                A.append(g)
                B.append(b)
    Y, A, B = np.array(Y), np.array(A), np.array(B)
    sample.append(dict(study="tests/data/spm_anova/sample-anova2.toml", design="anova2",
                       variable=var, n=int(len(Y)), rft=rft(spm1d.stats.anova2(Y, A, B)),
                       perm=perm("anova2", Y, A, B, None, store=False)))
    replay[("anova2", var)] = (Y, A, B, None)

# data/sample-paired: tests/data/spm_anova/sample-paired-anova2rm.toml, condition
# (barefoot, AFO) × side (L, R), both repeated within each diplegic child (spm1d's
# anova2rm; the subject a patient at one visit with both legs involved and a curve of
# each in every condition), subjects numbered in the legs table's order.
subjects, legs_of = [], {}
for _, r in legs.iterrows():
    g = r["diagnosis"].strip().lower()
    if r["involved"].strip().lower() != "true" or g != "diplegia":
        continue
    subj = (r["patient_id"], r["visit_date"])
    if subj not in legs_of:
        subjects.append(subj)
        legs_of[subj] = set()
    legs_of[subj].add((r["side"], r["condition"]))
complete = [s for s in subjects if all((sd, c) in legs_of[s] for sd in SIDES for c in CONDS)]
for var in SIGNS:
    Y, A, B, S = [], [], [], []
    for a, c in enumerate(CONDS):
        for b, sd in enumerate(SIDES):
            for s, (pid, visit) in enumerate(complete):
                Y.append(curves[(pid, sd, visit, c)][var])
                A.append(a)
                B.append(b)
                S.append(s)
    Y, A, B, S = np.array(Y), np.array(A), np.array(B), np.array(S)
    sample.append(dict(study="tests/data/spm_anova/sample-paired-anova2rm.toml", design="anova2rm",
                       variable=var, n=len(complete), rft=rft(spm1d.stats.anova2rm(Y, A, B, S)),
                       perm=perm("anova2rm", Y, A, B, S, store=False)))
    replay[("anova2rm", var)] = (Y, A, B, S)
out["sample"] = sample

# The shipped samples' knee flexion as cases too (rows, labels, RFT and spm1d's own
# orderings), so the library tests replay spm1d's permutations on the study's data.
for (design, var), (Y, A, B, S) in replay.items():
    if var != "knee_flexion":
        continue
    case = dict(name=f"sample_{design}_{var}", design=design, Y=[vec(np.round(r, 6)) for r in Y],
                A=[int(a) for a in A], B=[int(b) for b in B])
    Yr = np.round(Y, 6)
    case["rft"] = rft(call(design, Yr, A, B, S))
    if S is not None:
        case["S"] = [int(s) for s in S]
    case["perm"] = perm(design, Yr, A, B, S, iterations=SAMPLE_PERMS)
    out["cases"].append(case)

out["versions"] = dict(spm1d=spm1d.__version__, numpy=np.__version__, scipy=scipy.__version__,
                       pandas=pd.__version__, python=platform.python_version())

if __name__ == "__main__":
    OUT.write_text(json.dumps(out, indent=None, separators=(",", ":")) + "\n")
    print(f"wrote {OUT} ({OUT.stat().st_size} bytes)", file=sys.stderr)
    for c in out["cases"] + out["sample"]:
        c.setdefault("name", c.get("variable"))
        for e, r in zip(("A", "B", "AB"), c["rft"]):
            print(f"{c['design']:12s} {c['name']:44s} {e:2s} df={r['df']} fwhm={r['fwhm']:.3f} "
                  f"F*={r['zstar']:.4f} clusters={[(round(x['start'], 2), round(x['end'], 2), round(x['p'], 5)) for x in r['clusters']]}",
                  file=sys.stderr)
        if "perm" in c:  # noqa
            for e, r in zip(("A", "B", "AB"), c["perm"]["effects"]):
                print(f"   perm {e:2s} F*={r['zstar']:.4f} clusters={[(round(x['start'], 2), round(x['end'], 2), round(x['p'], 5)) for x in r['clusters']]}",
                      file=sys.stderr)
