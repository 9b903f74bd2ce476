#!/usr/bin/env python3
"""Reference values for gaitstats::stats::spm, computed with spm1d 0.4.55.

Writes (next to this script):
  spm_expected.json  the input curves (numpy default_rng, fixed SEED below, values
                     rounded to 6 decimals so that both sides read the same numbers)
                     and what spm1d says about them, repr() precision

Run:   pip install spm1d==0.4.55 && python3 tests/reference/spm_reference.py
Check: cargo test --release -p gaitstats --test spm_reference
CI never runs this script; it runs the Rust test against the committed JSON.

Calls used (spm1d 0.4.55, defaults unless stated):
  two-sample     spm1d.stats.ttest2(YA, YB, equal_var=True)   (gaitkit's default)
  unequal var.   spm1d.stats.ttest2(YA, YB, equal_var=False)  (REML degrees of freedom)
  paired         spm1d.stats.ttest_paired(YA, YB)
  one-sample     spm1d.stats.ttest(Y, y0)                     (y0: a mean curve, or None)
  regression     spm1d.stats.regress(Y, x)
  RFT inference  spm.inference(alpha, two_tailed=..., interp=True)   (withBonf=True)
                 -> zstar, clusters: endpoints (node units), extent, P, csign, h
  permutation    spm1d.stats.nonparam.ttest2 / ttest / ttest_paired / regress
                 .inference(alpha, two_tailed=..., iterations=-1)    (every permutation)
                 -> zstar, clusters: endpoints, metric_value (MaxClusterIntegral), P
                 and one case above 10,000 permutations, enumerated with
                 force_iterations=True, against which gaitkit's seeded Monte-Carlo is checked.
"""
import json
import math
import pathlib
import platform
import sys
import warnings

import numpy as np
import scipy
from scipy.ndimage import gaussian_filter1d

import spm1d

warnings.simplefilter("ignore")

SEED = 20080301  # Brunner et al., Gait & Posture 2008
HERE = pathlib.Path(__file__).resolve().parent
Q = 101
rng = np.random.default_rng(SEED)


def smooth_noise(n, fwhm, q=Q):
    """n Gaussian random curves of about `fwhm` nodes smoothness, unit SD."""
    if fwhm <= 0:
        return rng.standard_normal((n, q))
    pad = int(3 * fwhm)
    z = rng.standard_normal((n, q + 2 * pad))
    sd = fwhm / math.sqrt(8 * math.log(2))
    y = gaussian_filter1d(z, sd, axis=1, mode="wrap")[:, pad : pad + q]
    return y / y.std()


def bump(center, width, q=Q):
    x = np.arange(q)
    return np.exp(-0.5 * ((x - center) / width) ** 2)


def gait_mean(q=Q):
    """A knee-flexion-like mean curve (deg), so the data look like gait curves."""
    x = np.linspace(0, 1, q)
    return 5 + 15 * np.sin(np.pi * x) ** 2 * (x < 0.4) + 55 * np.exp(-0.5 * ((x - 0.72) / 0.09) ** 2)


def r6(a):
    return np.round(np.asarray(a, dtype=float), 6)


def vec(a):
    return [float(v) for v in np.asarray(a).ravel()]


def clusters_rft(ti):
    out = []
    for c in ti.clusters:
        x0, x1 = c.endpoints
        out.append(
            dict(
                start=float(x0),
                end=float(x1),
                extent=float(c.extent),
                extent_resels=float(c.extentR),
                height=float(c.h),
                sign=int(c.csign),
                p=float(c.P),
                nodes=int(len(c._X) - (c._X % 1 != 0).sum()),
            )
        )
    return out


def clusters_np(ti):
    out = []
    for c in ti.clusters:
        x0, x1 = c.endpoints
        out.append(
            dict(
                start=float(x0),
                end=float(x1),
                extent=float(c.extent),
                sign=int(c.csign),
                metric=float(c.metric_value),
                p=float(c.P),
            )
        )
    return out


cases = []


def add(name, design, data, alphas_tails, note, **opts):
    """Run spm1d on `data` (already rounded) and store the case."""
    if design == "two_sample":
        ya, yb = data["a"], data["b"]
        spm = spm1d.stats.ttest2(ya, yb, equal_var=not opts.get("welch", False))
    elif design == "paired":
        ya, yb = data["a"], data["b"]
        spm = spm1d.stats.ttest_paired(ya, yb)
    elif design == "one_sample":
        spm = spm1d.stats.ttest(data["y"], data.get("mu"))
    elif design == "regression":
        spm = spm1d.stats.regress(data["y"], data["x"])
    inferences = []
    for alpha, two_tailed in alphas_tails:
        ti = spm.inference(alpha, two_tailed=two_tailed, interp=True)
        inferences.append(
            dict(
                alpha=alpha,
                two_tailed=two_tailed,
                threshold=float(ti.zstar),
                clusters=clusters_rft(ti),
            )
        )
    case = dict(
        name=name,
        note=note,
        design=design,
        welch=bool(opts.get("welch", False)),
        inputs={k: (vec(v) if np.ndim(v) == 1 else [vec(r) for r in v]) for k, v in data.items() if v is not None},
        t=vec(spm.z),
        df=[float(spm.df[0]), float(spm.df[1])],
        fwhm=float(spm.fwhm),
        resels=[float(spm.resels[0]), float(spm.resels[1])],
        rft=inferences,
    )
    cases.append(case)
    return case


def two(na, nb, fwhm, effect, sd_b=1.0, scale=5.0):
    a = gait_mean() + scale * smooth_noise(na, fwhm) + effect
    b = gait_mean() + scale * sd_b * smooth_noise(nb, fwhm)
    return dict(a=r6(a), b=r6(b))


BOTH = [(0.05, True), (0.05, False), (0.01, True)]

# --------------------------------------------------------------- two-sample (pooled)
add("ts_n3_smooth", "two_sample", two(3, 3, 25, 45 * bump(50, 12)), BOTH, "n = 3 per group, smooth")
add("ts_n5_6", "two_sample", two(5, 6, 12, 20 * bump(30, 8)), BOTH, "n = 5 and 6, as the shipped sample's smallest groups")
add("ts_n12_10_rough", "two_sample", two(12, 10, 3, 6 * bump(60, 6)), BOTH, "rough curves (FWHM about 3 nodes)")
add("ts_n500", "two_sample", two(500, 480, 15, 1.2 * bump(70, 10)), BOTH, "n = 500 and 480")
add("ts_none", "two_sample", two(8, 8, 10, 0.0), BOTH, "no effect: nothing significant")
add("ts_touch_start", "two_sample", two(10, 9, 10, 9 * bump(0, 10)), BOTH, "a cluster touching 0 %")
add("ts_touch_end", "two_sample", two(9, 11, 10, -9 * bump(100, 10)), BOTH, "a negative cluster touching 100 %")
add(
    "ts_touch_both",
    "two_sample",
    two(14, 12, 8, 13 * bump(0, 8) - 13 * bump(100, 8)),
    BOTH,
    "clusters touching each end, opposite signs",
)
add("ts_whole_field", "two_sample", two(10, 10, 30, 12.0), BOTH, "every node above threshold: a cluster touching both ends")
add("ts_three_clusters", "two_sample", two(20, 20, 6, 6 * bump(20, 4) - 6 * bump(50, 4) + 6 * bump(80, 4)), BOTH, "three clusters")

# a single-node cluster: search the effect size until the cluster is one node wide
base = dict(a=gait_mean() + 4 * smooth_noise(10, 2.0), b=gait_mean() + 4 * smooth_noise(10, 2.0))
single = None
for amp in np.linspace(0.5, 12, 400):
    d = dict(a=r6(base["a"] + amp * bump(40, 0.6)), b=r6(base["b"]))
    ti = spm1d.stats.ttest2(d["a"], d["b"], equal_var=True).inference(0.05, two_tailed=True)
    if len(ti.clusters) == 1:
        c = ti.clusters[0]
        nodes = int(len(c._X) - (c._X % 1 != 0).sum())
        if nodes == 1:
            single = d
            break
assert single is not None, "no single-node cluster found"
add("ts_single_node", "two_sample", single, BOTH, "a cluster of a single node (interpolated both sides)")

# --------------------------------------------------------------- unequal variances
add("welch_n8_15", "two_sample", two(8, 15, 10, 18 * bump(45, 10), sd_b=2.5), BOTH, "equal_var=False, SD ratio 2.5", welch=True)
add("welch_n4_20_rough", "two_sample", two(4, 20, 4, 7 * bump(75, 6), sd_b=0.5), BOTH, "equal_var=False, rough", welch=True)
add("welch_n60_50", "two_sample", two(60, 50, 15, 10 * bump(10, 10), sd_b=1.7), BOTH, "equal_var=False, larger groups", welch=True)

# --------------------------------------------------------------- paired
def paired(n, fwhm, effect):
    subj = gait_mean() + 6 * smooth_noise(n, fwhm)
    a = subj + 2 * smooth_noise(n, fwhm) + effect
    b = subj + 2 * smooth_noise(n, fwhm)
    return dict(a=r6(a), b=r6(b))


add("paired_n6", "paired", paired(6, 12, 3 * bump(55, 10)), BOTH, "paired, n = 6")
add("paired_n25_end", "paired", paired(25, 8, 7 * bump(100, 8)), BOTH, "paired, cluster touching 100 %")

# --------------------------------------------------------------- one-sample
mu = r6(gait_mean())
add("one_n4_mu", "one_sample", dict(y=r6(gait_mean() + 3 * smooth_noise(4, 15) + 45 * bump(25, 10)), mu=mu), BOTH, "one-sample against a mean curve, n = 4")
add("one_n30", "one_sample", dict(y=r6(2 * smooth_noise(30, 10) + 1.5 * bump(80, 8))), BOTH, "one-sample against 0, n = 30")
add("one_n200_rough", "one_sample", dict(y=r6(2 * smooth_noise(200, 4) - 0.6 * bump(15, 5)), mu=None), BOTH, "one-sample, n = 200, rough")

# --------------------------------------------------------------- regression
def regression(n, fwhm, slope_curve, noise=4.0):
    x = rng.uniform(0, 20, n)
    y = gait_mean() + noise * smooth_noise(n, fwhm) + np.outer(x - 10, slope_curve)
    return dict(y=r6(y), x=r6(x))


add("reg_n10", "regression", regression(10, 12, 0.6 * bump(50, 10)), BOTH, "regression on a scalar, n = 10")
add("reg_n40_start", "regression", regression(40, 10, -0.4 * bump(0, 12)), BOTH, "regression, negative cluster touching 0 %")
add("reg_n6_none", "regression", regression(6, 10, 0 * bump(50, 10)), BOTH, "regression, nothing significant")
add("reg_n120_rough", "regression", regression(120, 3, 0.4 * bump(65, 5)), BOTH, "regression, n = 120, rough")

# --------------------------------------------------------------- permutation (every permutation)
perm_cases = []


def add_perm(name, design, data, alphas_tails, note):
    if design == "two_sample":
        snpm = spm1d.stats.nonparam.ttest2(data["a"], data["b"])
    elif design == "paired":
        snpm = spm1d.stats.nonparam.ttest_paired(data["a"], data["b"])
    elif design == "one_sample":
        snpm = spm1d.stats.nonparam.ttest(data["y"], data.get("mu"))
    elif design == "regression":
        snpm = spm1d.stats.nonparam.regress(data["y"], data["x"])
    inferences = []
    for alpha, two_tailed, force in alphas_tails:
        ti = snpm.inference(alpha, two_tailed=two_tailed, iterations=-1, force_iterations=force)
        inferences.append(
            dict(
                alpha=alpha,
                two_tailed=two_tailed,
                permutations=int(snpm.nPermUnique),
                threshold=float(ti.zstar),
                clusters=clusters_np(ti),
            )
        )
    perm_cases.append(
        dict(
            name=name,
            note=note,
            design=design,
            inputs={k: (vec(v) if np.ndim(v) == 1 else [vec(r) for r in v]) for k, v in data.items() if v is not None},
            t=vec(snpm.z),
            inference=inferences,
        )
    )


PB = [(0.05, True, False), (0.05, False, False)]
add_perm("perm_ts_5_5", "two_sample", two(5, 5, 10, 12 * bump(40, 8)), PB, "252 relabellings")
add_perm("perm_ts_4_7", "two_sample", two(4, 7, 8, -16 * bump(90, 8)), PB, "330 relabellings, cluster near 100 %")
add_perm("perm_ts_6_6_end", "two_sample", two(6, 6, 12, 10 * bump(100, 10)), PB, "924 relabellings, cluster touching 100 %")
add_perm("perm_ts_7_7", "two_sample", two(7, 7, 6, 7 * bump(20, 6) - 7 * bump(70, 6)), PB, "3432 relabellings, two clusters")
add_perm("perm_one_8", "one_sample", dict(y=r6(3 * smooth_noise(8, 10) + 7 * bump(0, 10)), mu=None), PB, "256 sign flips, cluster touching 0 %")
add_perm("perm_one_9_mu", "one_sample", dict(y=r6(gait_mean() + 3 * smooth_noise(9, 10) + 7 * bump(60, 10)), mu=mu), PB, "512 sign flips, against a mean curve")
add_perm("perm_paired_10", "paired", paired(10, 10, 4.5 * bump(30, 8)), PB, "1024 sign flips of the differences")
add_perm("perm_reg_6", "regression", regression(6, 10, 2.5 * bump(50, 10)), PB, "720 orderings")
add_perm("perm_reg_7", "regression", regression(7, 10, -2.0 * bump(85, 10)), PB, "5040 orderings")

# above 10,000: spm1d enumerates with force_iterations; gaitkit draws a seeded Monte-Carlo
monte_carlo = two(8, 8, 10, 8 * bump(50, 8))
add_perm("mc_ts_8_8", "two_sample", monte_carlo, [(0.05, True, True)], "12,870 relabellings: spm1d enumerates (force_iterations), gaitkit samples")

# --------------------------------------------------------------- end to end
# The per-leg curves `gaitkit curves` compares, rebuilt from the CSVs by
# analyze_reference.py's pipeline (trial averaging, the paper's criteria, signs),
# then spm1d on them: the fixture of the CLI tests and the shipped sample.
sys.path.insert(0, str(HERE))
import pandas as pd  # noqa: E402

import analyze_reference as ar  # noqa: E402


def end_to_end(folder):
    legs = pd.read_csv(folder / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(folder / "kinematics.csv", dtype={"patient_id": str, "side": str, "visit_date": str})
    curves = ar.leg_curves(kin)
    _, included = ar.apply_criteria(legs, curves)
    rows = ar.parameter_table(included, curves)
    out = dict(variables={}, regressions=[])
    for var in ar.CURVE_VARIABLES:
        A = np.array([r["curves"][var] for r in rows if r["group"] == "hemiplegia"])
        B = np.array([r["curves"][var] for r in rows if r["group"] == "diplegia"])
        entry = {}
        for label, eq in (("pooled", True), ("welch", False)):
            spm = spm1d.stats.ttest2(A, B, equal_var=eq)
            ti = spm.inference(0.05, two_tailed=True, interp=True)
            entry[label] = dict(
                t=vec(spm.z), df=float(spm.df[1]), fwhm=float(spm.fwhm), threshold=float(ti.zstar),
                clusters=clusters_rft(ti),
            )
        entry["n"] = [len(A), len(B)]
        out["variables"][var] = entry
    for group in ("hemiplegia", "diplegia"):
        for var in ("pelvic_retraction", "hip_internal_rotation"):
            sel = [r for r in rows if r["group"] == group and r[("ankle_plantarflexion", "stance")] is not None]
            Y = np.array([r["curves"][var] for r in sel])
            x = np.array([r[("ankle_plantarflexion", "stance")] for r in sel])
            spm = spm1d.stats.regress(Y, x)
            ti = spm.inference(0.05, two_tailed=True, interp=True)
            out["regressions"].append(
                dict(group=group, variable=var, x="ankle_plantarflexion@stance", n=len(x),
                     t=vec(spm.z), df=float(spm.df[1]), fwhm=float(spm.fwhm),
                     threshold=float(ti.zstar), clusters=clusters_rft(ti)))
    return out


ROOT = HERE.parent.parent
end = dict(fixture=end_to_end(ROOT / "tests/data/analyze_fixture"), sample=end_to_end(ROOT / "data/sample"))

out = dict(
    end_to_end=end,
    versions=dict(
        spm1d=spm1d.__version__,
        numpy=np.__version__,
        scipy=scipy.__version__,
        pandas=pd.__version__,
        python=platform.python_version(),
    ),
    seed=SEED,
    cases=cases,
    permutation=perm_cases,
)
path = HERE / "spm_expected.json"
path.write_text(json.dumps(out, indent=None, separators=(",", ":")) + "\n")
print(f"wrote {path} ({len(cases)} RFT cases, {len(perm_cases)} permutation cases)", file=sys.stderr)
for c in cases:
    inf = c["rft"][0]
    print(f"{c['name']:22s} df={c['df'][1]:9.4f} fwhm={c['fwhm']:8.4f} t*={inf['threshold']:.4f} "
          f"clusters={[(round(k['start'],2), round(k['end'],2), round(k['p'],4)) for k in inf['clusters']]}", file=sys.stderr)
for c in perm_cases:
    inf = c["inference"][0]
    print(f"{c['name']:22s} n={inf['permutations']} t*={inf['threshold']:.4f} "
          f"clusters={[(round(k['start'],2), round(k['end'],2), k['p']) for k in inf['clusters']]}", file=sys.stderr)
for k, e in end.items():
    for var, v in e["variables"].items():
        print(f"{k:8s} {var:24s} n={v['n']} t*={v['pooled']['threshold']:.3f} "
              f"clusters={[(round(c['start'],1), round(c['end'],1), round(c['p'],4)) for c in v['pooled']['clusters']]}", file=sys.stderr)
    for r in e["regressions"]:
        print(f"{k:8s} {r['group']} {r['variable']} n={r['n']} clusters={[(round(c['start'],1), round(c['end'],1), round(c['p'],4)) for c in r['clusters']]}", file=sys.stderr)
