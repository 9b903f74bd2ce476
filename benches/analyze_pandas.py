"""The computation of `gaitkit analyze` in pandas + numpy + scipy, timed end to end:
the baseline of the criterion benchmark crates/gaitstats/benches/analyze.rs.

Read legs.csv and kinematics.csv (pandas.read_csv), apply the paper's criteria in
order (diagnosis, involved, full gait analysis, plantarflexion at initial contact
>= 5 deg, MG activity in terminal swing, botulinum toxin within 6 months, casting
within 12 months, previous surgery), resample trials not on the 0..100 % grid
(numpy.interp), average each leg's trials sample by sample (groupby mean), take the
window means (stance = [0, mean toe-off], midstance 10-30 %, initial contact 0 %,
loading response 0-10 %, 0-25 %), then per group n / mean / SD / SEM, the eight
Spearman correlations (scipy.stats.spearmanr + Fisher-z CI) and the thirteen
hemiplegia-vs-diplegia Student t-tests (scipy.stats.ttest_ind with its CI and
Hedges' g). Vectorised throughout (no Python loop over legs or samples).

Usage (same cohort as the Rust benchmark):
    gaitkit synth --out /tmp/synth45 --seed 11 --scale 45
    python3 benches/analyze_pandas.py /tmp/synth45 [--runs 3]
Prints each run's wall time, the median, and a few results to cross-check with
`gaitkit analyze --legs /tmp/synth45/legs.csv --kinematics /tmp/synth45/kinematics.csv`.
"""
import argparse
import math
import pathlib
import statistics
import time

import numpy as np
import pandas as pd
import scipy.stats as st

KEY = ["patient_id", "side", "visit_date"]
ANGLES = ["pelvis_tilt", "pelvis_obliquity", "pelvis_rotation", "hip_flexion", "hip_adduction",
          "hip_rotation", "knee_flexion", "ankle_dorsiflexion", "foot_progression"]
SIGNS = {
    "ankle_plantarflexion": ("ankle_dorsiflexion", -1.0),
    "pelvic_retraction": ("pelvis_rotation", -1.0),
    "hip_internal_rotation": ("hip_rotation", 1.0),
    "pelvis_tilt": ("pelvis_tilt", 1.0),
    "hip_flexion": ("hip_flexion", 1.0),
    "knee_flexion": ("knee_flexion", 1.0),
    "foot_progression": ("foot_progression", 1.0),
    "ankle_moment": ("ankle_moment", 1.0),
    "ankle_power": ("ankle_power", 1.0),
}
FIXED = {"midstance": (10, 30), "initial_contact": (0, 0), "loading_response": (0, 10),
         "cycle_0_25": (0, 25)}
GROUPS = ("hemiplegia", "diplegia")
CORRELATIONS = [(g, w, "ankle_plantarflexion", y) for g in GROUPS for w in ("stance", "midstance")
                for y in ("pelvic_retraction", "hip_internal_rotation")]
COMPARISONS = ([(p, w) for p in ("ankle_plantarflexion", "pelvic_retraction", "hip_internal_rotation")
                for w in ("stance", "midstance")]
               + [("knee_flexion", "initial_contact"), ("knee_flexion", "loading_response"),
                  ("hip_flexion", "stance"), ("pelvis_tilt", "cycle_0_25"),
                  ("foot_progression", "stance"), ("ankle_moment", "stance"),
                  ("ankle_power", "stance")])
TRUE = {"true", "1", "yes"}


def boolean(s):
    return s.str.strip().str.lower().isin(TRUE)


def trial_average(kin):
    """Per leg: the (legs, 101, columns) trial-averaged curves and the mean toe-off."""
    cols = [c for c in ANGLES + ["ankle_moment", "ankle_power"] if c in kin.columns]
    tkey = KEY + ["trial"]
    on_grid = kin["cycle_pct"].eq(kin["cycle_pct"].round()) & kin["cycle_pct"].between(0, 100)
    sizes = kin.groupby(tkey, sort=False)["cycle_pct"].transform("size")
    regular = on_grid & sizes.eq(101)
    if not regular.all():  # resample the trials that are not on 0, 1, ..., 100
        parts = [kin[regular]]
        grid = np.arange(101.0)
        for k, tr in kin[~regular].groupby(tkey, sort=False):
            tr = tr.sort_values("cycle_pct")
            res = {c: np.interp(grid, tr["cycle_pct"].to_numpy(), tr[c].to_numpy()) for c in cols}
            res.update(dict(zip(tkey, k)), cycle_pct=grid, foot_off_pct=tr["foot_off_pct"].iloc[0])
            parts.append(pd.DataFrame(res))
        kin = pd.concat(parts, ignore_index=True)
    foot_off = kin.groupby(tkey, sort=False)["foot_off_pct"].first().groupby(level=[0, 1, 2]).mean()
    avg = kin.groupby(KEY + ["cycle_pct"])[cols].mean()  # skips empty kinetics
    legs_index = avg.index.droplevel("cycle_pct").unique()
    cube = avg.to_numpy().reshape(len(legs_index), 101, len(cols))
    return legs_index, cube, cols, foot_off.reindex(legs_index).to_numpy()


def apply_criteria(legs, legs_index, cube, cols):
    visit = pd.to_datetime(legs["visit_date"])
    diag = legs["diagnosis"].str.strip().str.lower()
    pos = pd.Series(np.arange(len(legs_index)), index=legs_index)
    leg_pos = pos.reindex(pd.MultiIndex.from_frame(legs[KEY])).to_numpy()
    pf_ic = np.full(len(legs), np.nan)
    has = ~np.isnan(leg_pos)
    pf_ic[has] = -cube[leg_pos[has].astype(int), 0, cols.index("ankle_dorsiflexion")]

    def within(col, months):
        d = pd.to_datetime(legs[col].replace("", None))
        return (d > visit - pd.DateOffset(months=months)) & (d <= visit)

    fails = [
        ("diagnosis", ~diag.isin(GROUPS)),
        ("involved", ~boolean(legs["involved"])),
        ("full_gait_analysis", ~boolean(legs["full_gait_analysis"])),
        ("pf_at_initial_contact", ~(pf_ic >= 5.0 - 1e-9)),
        ("mg_terminal_swing", ~boolean(legs["mg_terminal_swing"])),
        ("botox_6_months", within("last_botox_date", 6)),
        ("casting_12_months", within("last_casting_date", 12)),
        ("previous_surgery", boolean(legs["previous_surgery"])),
    ]
    left = pd.Series(True, index=legs.index)
    flow = []
    for name, f in fails:
        removed = left & f
        left &= ~removed
        flow.append((name, int(removed.sum()), int(left.sum())))
    inc = legs[left]
    return inc, leg_pos[left.to_numpy()].astype(int), diag[left].to_numpy(), flow


def window_means(cube, cols, foot_off):
    """{(parameter, window): per-leg means}; NaN where a sample in the window is empty."""
    k = np.arange(101)
    masks = {"stance": k[None, :] <= np.floor(foot_off)[:, None]}
    for w, (a, b) in FIXED.items():
        masks[w] = np.broadcast_to((k >= a) & (k <= b), (len(foot_off), 101))
    out = {}
    for p, (col, sign) in SIGNS.items():
        if col not in cols:
            continue
        y = sign * cube[:, :, cols.index(col)]
        for w, m in masks.items():
            vals = np.where(m, y, 0.0)
            sums = vals.sum(axis=1)
            bad = np.isnan(vals).any(axis=1)
            mean = sums / m.sum(axis=1)
            mean[bad] = np.nan
            out[(p, w)] = mean
    return out


def describe(x):
    x = x[~np.isnan(x)]
    return len(x), float(np.mean(x)), float(np.std(x, ddof=1)), float(st.sem(x))


def run(root, split):
    legs = pd.read_csv(root / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(root / "kinematics.csv", dtype={"patient_id": str, "side": str,
                                                      "visit_date": str})
    split.append(time.perf_counter())
    legs_index, cube, cols, foot_off = trial_average(kin)
    inc, pos, group, flow = apply_criteria(legs, legs_index, cube, cols)
    params = window_means(cube[pos], cols, foot_off[pos])
    age = inc["age_years"].astype(float).to_numpy()
    mass = inc["body_mass_kg"].astype(float).to_numpy()
    z = st.norm.ppf(0.975)
    desc, corr, comp = [], [], []
    used = []
    for g, w, x, y in CORRELATIONS:
        used += [f for f in ((x, w), (y, w)) if f not in used]
    used += [f for f in COMPARISONS if f not in used and f in params]
    for g in GROUPS:
        sel = group == g
        for f in used:
            desc.append((g, f, describe(params[f][sel])))
        desc.append((g, "age_years", describe(age[sel])))
        desc.append((g, "body_mass_kg", describe(mass[sel])))
    for g, w, x, y in CORRELATIONS:
        sel = group == g
        xv, yv = params[(x, w)][sel], params[(y, w)][sel]
        ok = ~(np.isnan(xv) | np.isnan(yv))
        r = st.spearmanr(xv[ok], yv[ok])
        n = int(ok.sum())
        zr, se = math.atanh(r.statistic), 1 / math.sqrt(n - 3)
        corr.append((g, w, x, y, n, r.statistic, r.pvalue, math.tanh(zr - z * se), math.tanh(zr + z * se)))
    for p, w in COMPARISONS:
        if (p, w) not in params:
            continue
        a = params[(p, w)][group == GROUPS[0]]
        b = params[(p, w)][group == GROUPS[1]]
        a, b = a[~np.isnan(a)], b[~np.isnan(b)]
        res = st.ttest_ind(a, b, equal_var=True)
        ci = res.confidence_interval(0.95)
        na, nb = len(a), len(b)
        sp = math.sqrt(((na - 1) * a.var(ddof=1) + (nb - 1) * b.var(ddof=1)) / (na + nb - 2))
        g_ = (a.mean() - b.mean()) / sp * (1 - 3 / (4 * (na + nb) - 9))
        comp.append((p, w, na, nb, res.statistic, res.df, res.pvalue, ci.low, ci.high, g_))
    return flow, desc, corr, comp


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", type=pathlib.Path)
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    times, reads = [], []
    for i in range(args.runs):
        t0 = time.perf_counter()
        split = []
        flow, desc, corr, comp = run(args.dir, split)
        times.append(time.perf_counter() - t0)
        reads.append(split[0] - t0)
        print(f"run {i + 1}: {times[-1]:.3f} s (read_csv {reads[-1]:.3f} s, "
              f"the rest {times[-1] - reads[-1]:.3f} s)")
    import scipy
    print(f"median {statistics.median(times):.3f} s over {args.runs} runs "
          f"(min {min(times):.3f} s; median read_csv {statistics.median(reads):.3f} s); "
          f"pandas {pd.__version__}, numpy {np.__version__}, scipy {scipy.__version__}")
    print("flow:", flow)
    for c in corr:
        print("corr", c[0], c[1], c[3], "n", c[4], f"rho {c[5]:.15g} p {c[6]:.15g}")
    for c in comp:
        print("comp", c[0], c[1], "n", c[2], c[3], f"t {c[4]:.15g} p {c[6]:.15g}")


if __name__ == "__main__":
    main()
