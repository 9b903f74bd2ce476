#!/usr/bin/env python3
"""Reference values for gaitstats::stats, computed with scipy / numpy / statsmodels.

Writes (next to this script):
  stats_inputs.json    the input vectors (numpy default_rng, fixed SEED below)
  stats_expected.json  what scipy.stats / statsmodels say about them, repr() precision

Run:   pip install scipy numpy statsmodels && python3 tests/reference/stats_reference.py
Check: cargo test --release -p gaitstats --test stats_reference
CI never runs this script; it runs the Rust test against the committed JSON.

Calls used (see each block):
  descriptives  numpy.mean, numpy.std(ddof=1), scipy.stats.sem
  spearman      scipy.stats.spearmanr (rho, two-sided p by the t-approximation, n-2 df)
                Fisher-z CI: scipy.stats.pearsonr(rankdata(x), rankdata(y)).confidence_interval(0.95)
                and the same formula written out with numpy (tanh(atanh(r) -/+ z975/sqrt(n-3)))
                exact p: full enumeration of all n! permutations of y (itertools.permutations)
  t-tests       scipy.stats.ttest_ind(equal_var=True / False): t, p, df, confidence_interval(0.95)
                scipy.stats.f_oneway (pooled t^2 == F cross-check)
                Hedges' g: numpy, d = (mean_a - mean_b) / pooled SD, g = d (1 - 3 / (4 (na + nb) - 9))
  adjustment    statsmodels.stats.multitest.multipletests(method='holm' / 'fdr_bh')
  pointwise     scipy.stats.ttest_ind(axis=0) per sample of legs x 101 curves
"""
import itertools
import json
import math
import pathlib
import platform
import sys
import warnings

import numpy as np
import scipy
import scipy.stats as st
import statsmodels
from statsmodels.stats.multitest import multipletests

SEED = 20080301  # Brunner et al., Gait & Posture 2008
HERE = pathlib.Path(__file__).resolve().parent
rng = np.random.default_rng(SEED)


def f(x):
    """A float for JSON: None for NaN (scipy's 'not computable'), +-inf kept as strings."""
    x = float(x)
    if math.isnan(x):
        return None
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def vec(a):
    return [float(v) for v in a]


# ---------------------------------------------------------------- inputs
spearman_inputs = []


def add_sp(name, x, y, exact=False):
    spearman_inputs.append({"name": name, "x": vec(x), "y": vec(y), "exact": exact})


add_sp("n3_no_ties", [1.2, 3.4, 2.2], [0.5, 2.0, 2.5])
add_sp("n3_perfect_positive", [1.0, 2.0, 3.0], [10.0, 20.0, 35.0], exact=True)
add_sp("n4_perfect_negative", [4.0, 1.0, 3.0, 2.0], [-4.0, -1.0, -3.0, -2.0], exact=True)
add_sp("n2_too_few", [1.0, 2.0], [2.0, 1.0])
add_sp("constant_x", [5.0] * 8, rng.normal(size=8))
add_sp("constant_y", rng.normal(size=8), [-1.25] * 8)
add_sp("n1_too_few", [1.0], [2.0])
for n in (4, 5, 6, 7, 8, 9, 10):
    x = rng.normal(size=n)
    y = 0.6 * x + rng.normal(size=n)
    add_sp(f"n{n}_no_ties", x, y, exact=True)
for n in (5, 6, 7, 8, 9, 10):
    x = np.round(rng.normal(size=n) * 1.5)
    y = np.round(0.5 * x + rng.normal(size=n))
    add_sp(f"n{n}_ties", x, y, exact=True)
add_sp("n6_ties_both_heavy", [1, 1, 1, 2, 2, 3], [2, 1, 2, 2, 1, 1], exact=True)
for n in (12, 20, 30, 50, 100, 200, 500):
    x = rng.normal(size=n) * 10.0
    y = 0.3 * x + rng.normal(size=n) * 10.0
    add_sp(f"n{n}_moderate", x, y)
x = rng.normal(size=30)
add_sp("n30_independent_large_p", x, rng.normal(size=30))
x = rng.normal(size=500)
add_sp("n500_tiny_p", x, 0.55 * x + rng.normal(size=500))  # p ~ 1e-30
x = rng.normal(size=300)
add_sp("n300_very_tiny_p", x, x + 0.2 * rng.normal(size=300))  # p underflows scipy-side to ~1e-150
add_sp("n40_three_levels", rng.integers(1, 4, size=40), rng.integers(1, 4, size=40))
x = rng.integers(0, 6, size=60)
add_sp("n60_ties_correlated", x, x + rng.integers(0, 4, size=60))
x = 1.0e6 + rng.normal(size=25) * 1e-3
add_sp("n25_large_offset", x, -x + rng.normal(size=25) * 1e-3)
# Monte-Carlo check: n = 11 (> 10, so gaitstats samples), exact p by enumeration below.
x = rng.normal(size=11)
add_sp("n11_no_ties_mc", x, 0.5 * x + rng.normal(size=11), exact=True)
x = np.round(rng.normal(size=11) * 1.2)
add_sp("n11_ties_mc", x, np.round(0.4 * x + rng.normal(size=11)), exact=True)

ttest_inputs = []


def add_tt(name, a, b):
    ttest_inputs.append({"name": name, "a": vec(a), "b": vec(b)})


add_tt("n2_n2_minimum", [1.0, 2.5], [3.0, 4.75])
add_tt("n3_n5", rng.normal(10, 2, 3), rng.normal(12, 2, 5))
add_tt("n10_n12", rng.normal(-5, 3, 10), rng.normal(-3, 3, 12))
add_tt("n30_n25_unequal_var", rng.normal(0, 1, 30), rng.normal(0.8, 4, 25))
add_tt("n7_n40_unequal_var", rng.normal(3, 6, 7), rng.normal(0, 1, 40))
add_tt("n49_n47_like_paper", rng.normal(12, 5, 49), rng.normal(8, 6, 47))
add_tt("n500_n480", rng.normal(0, 1, 500), rng.normal(0.05, 1.1, 480))
add_tt("n500_n500_tiny_p", rng.normal(0.75, 1, 500), rng.normal(0, 1, 500))  # p ~ 1e-30
add_tt("n200_n200_very_tiny_p", rng.normal(3, 1, 200), rng.normal(0, 1, 200))
a = rng.normal(0, 1, 20)
add_tt("n20_n20_same_mean_large_p", a, a[::-1] + 1e-3)
add_tt("a_constant", [2.5] * 6, rng.normal(2, 1, 9))
add_tt("b_constant", rng.normal(2, 1, 9), [-0.5] * 4)
add_tt("both_constant_not_computable", [1.0] * 5, [2.0] * 5)
add_tt("n1_too_few", [1.0], [2.0, 3.0, 4.0])
add_tt("empty_b", [1.0, 2.0, 3.0], [])
# Offset 1e4, spread 1: the difference of means stays well conditioned (ulp(1e4) ~ 2e-12).
add_tt("large_offset", 1e4 + rng.normal(0, 1, 15), 1e4 + rng.normal(0.5, 1, 18))

adjust_inputs = [
    {"name": "ten_uniform", "p": vec(rng.uniform(0, 0.2, 10))},
    {"name": "with_ties_and_ones", "p": [0.01, 0.04, 0.04, 0.03, 1.0, 0.5, 0.04, 0.001]},
    {"name": "single", "p": [0.03]},
    {"name": "tiny_and_large", "p": [1e-30, 2e-12, 0.049, 0.051, 0.9, 0.2]},
    {"name": "eight_like_paper", "p": vec(rng.uniform(0, 0.5, 8))},
]

# Pointwise: legs x 101 curves; group a has an extra bump in mid-stance.
pct = np.arange(101.0)
base = 10 * np.sin(2 * np.pi * pct / 100)
bump = 6 * np.exp(-0.5 * ((pct - 30) / 8) ** 2)


def curves(n, extra):
    out = []
    for _ in range(n):
        c = base + extra + rng.normal(0, 1.5) + rng.normal(0, 2.0, 101)
        c[0] = 0.0  # every leg identical at 0 %: zero variance there -> not computable
        out.append(c)
    return np.array(out)


pw_a = curves(9, bump)
pw_b = curves(7, 0.0)
pointwise_inputs = [{"name": "bump_mid_stance", "a": [vec(r) for r in pw_a],
                     "b": [vec(r) for r in pw_b], "alpha": 0.05}]

inputs = {
    "generator": f"numpy.random.default_rng({SEED}), numpy {np.__version__}",
    "spearman": spearman_inputs,
    "ttest": ttest_inputs,
    "adjust": adjust_inputs,
    "pointwise": pointwise_inputs,
}

# ---------------------------------------------------------------- expected
warnings.simplefilter("ignore")  # constant-input / precision warnings: the NaN is the point


def exact_spearman_p(x, y):
    """Two-sided exact permutation p: share of all n! pairings with |rho| >= |rho_obs|.

    Every permutation of y's positions is counted (tied ranks are permuted like any
    others). rho is Pearson on average ranks; compared on doubled ranks (integers),
    so 'as extreme' is decided exactly.
    """
    rx = 2 * st.rankdata(x)
    ry = 2 * st.rankdata(y)
    cx = (rx - rx.mean()).round().astype(np.int64)  # 2r - (n + 1): integers
    cy = (ry - ry.mean()).round().astype(np.int64)
    n = len(cx)
    s_obs = abs(int(cx @ cy))
    count = 0
    total = 0
    chunk = 400_000

    def perms_of(k):
        # all k! permutations of range(k), streamed from itertools into an int8 array
        flat = itertools.chain.from_iterable(itertools.permutations(range(k)))
        return np.fromiter(flat, dtype=np.int8, count=math.factorial(k) * k).reshape(-1, k)

    if n <= 10:
        perms = perms_of(n)
        for lo in range(0, len(perms), chunk):
            s = (cy[perms[lo:lo + chunk]] * cx).sum(axis=1)
            count += int((np.abs(s) >= s_obs).sum())
            total += len(s)
    else:
        # n = 11: fix which y goes to position 0, enumerate the other 10! orders.
        perms10 = perms_of(n - 1)
        for first in range(n):
            rest = np.array([i for i in range(n) if i != first])
            for lo in range(0, len(perms10), chunk):
                s = cx[0] * cy[first] + (cy[rest][perms10[lo:lo + chunk]] * cx[1:]).sum(axis=1)
                count += int((np.abs(s) >= s_obs).sum())
                total += len(s)
    assert total == math.factorial(n)
    return count, total


exp_spearman = []
for case in spearman_inputs:
    x = np.array(case["x"])
    y = np.array(case["y"])
    n = len(x)
    e = {"name": case["name"], "n": n}
    if n >= 2:
        res = st.spearmanr(x, y)
        e["rho"] = f(res.statistic)
        e["p"] = f(res.pvalue)
    else:
        e["rho"] = None
        e["p"] = None
    if e["rho"] is not None and n >= 3:
        rx, ry = st.rankdata(x), st.rankdata(y)
        pr = st.pearsonr(rx, ry)
        if n > 3:
            ci = pr.confidence_interval(0.95)
            e["ci_low"] = f(ci.low)
            e["ci_high"] = f(ci.high)
            r = float(res.statistic)
            z975 = st.norm.ppf(0.975)
            with np.errstate(divide="ignore"):
                z = np.arctanh(r)
            se = 1 / np.sqrt(n - 3)
            e["ci_low_numpy"] = f(np.tanh(z - z975 * se))
            e["ci_high_numpy"] = f(np.tanh(z + z975 * se))
        r = np.float64(res.statistic)
        with np.errstate(divide="ignore"):
            e["t"] = f(r * np.sqrt((n - 2) / ((r + 1.0) * (1.0 - r))))
    if case["exact"] and e["rho"] is not None:
        count, total = exact_spearman_p(x, y)
        e["exact_count"] = count
        e["exact_total"] = total
        e["exact_p"] = count / total
        if len(np.unique(x)) == n and len(np.unique(y)) == n and n <= 8:
            # Without ties the null is symmetric, so scipy's permutation_test
            # (2 * min(one-sided)) gives the same number: an independent check.
            # 'pairings' with one sample permutes x against the fixed y: n! pairings.
            pt = st.permutation_test(
                (x,), lambda a: st.spearmanr(a, y).statistic,
                permutation_type="pairings", n_resamples=np.inf, vectorized=False)
            e["exact_p_permutation_test"] = float(pt.pvalue)
    exp_spearman.append(e)
    print("spearman", case["name"], e.get("rho"), e.get("p"), e.get("exact_p"), file=sys.stderr)


def desc(v):
    v = np.asarray(v)
    if len(v) == 0:
        return {"n": 0, "mean": None, "sd": None, "sem": None}
    return {"n": len(v), "mean": f(np.mean(v)),
            "sd": f(np.std(v, ddof=1)) if len(v) > 1 else None,
            "sem": f(st.sem(v)) if len(v) > 1 else None}


exp_ttest = []
for case in ttest_inputs:
    a = np.array(case["a"])
    b = np.array(case["b"])
    e = {"name": case["name"], "a": desc(a), "b": desc(b)}
    for key, equal_var in (("student", True), ("welch", False)):
        if len(a) >= 2 and len(b) >= 2:
            res = st.ttest_ind(a, b, equal_var=equal_var)
            ci = res.confidence_interval(0.95)
            e[key] = {"t": f(res.statistic), "p": f(res.pvalue), "df": f(res.df),
                      "mean_diff": f(np.mean(a) - np.mean(b)),
                      "ci_low": f(ci.low), "ci_high": f(ci.high)}
        else:
            e[key] = None
    if len(a) >= 2 and len(b) >= 2:
        na, nb = len(a), len(b)
        sp = np.sqrt(((na - 1) * np.var(a, ddof=1) + (nb - 1) * np.var(b, ddof=1)) / (na + nb - 2))
        d = (np.mean(a) - np.mean(b)) / sp
        e["hedges_g"] = f(d * (1 - 3 / (4 * (na + nb) - 9)))
        fo = st.f_oneway(a, b)
        e["f_oneway_f"] = f(fo.statistic)
        e["f_oneway_p"] = f(fo.pvalue)
    exp_ttest.append(e)
    print("ttest", case["name"], e["student"] and e["student"]["p"], file=sys.stderr)

exp_adjust = []
for case in adjust_inputs:
    p = np.array(case["p"])
    exp_adjust.append({
        "name": case["name"],
        "holm": vec(multipletests(p, method="holm")[1]),
        "bh": vec(multipletests(p, method="fdr_bh")[1]),
    })


def stretches(pv, alpha):
    out, start = [], None
    for i, p in enumerate(list(pv) + [np.nan]):
        sig = (not np.isnan(p)) and p < alpha
        if sig and start is None:
            start = i
        if not sig and start is not None:
            out.append({"start_index": start, "end_index": i - 1})
            start = None
    return out


exp_pointwise = []
for case in pointwise_inputs:
    a = np.array(case["a"])
    b = np.array(case["b"])
    e = {"name": case["name"],
         "mean_a": vec(a.mean(axis=0)), "sem_a": vec(st.sem(a, axis=0)),
         "mean_b": vec(b.mean(axis=0)), "sem_b": vec(st.sem(b, axis=0))}
    for key, equal_var in (("student", True), ("welch", False)):
        res = st.ttest_ind(a, b, axis=0, equal_var=equal_var)
        e[key] = {"t": [f(v) for v in res.statistic], "p": [f(v) for v in res.pvalue],
                  "df": [f(v) for v in np.broadcast_to(res.df, res.statistic.shape)],
                  "stretches": stretches(res.pvalue, case["alpha"])}
    exp_pointwise.append(e)

expected = {
    "generated_by": "tests/reference/stats_reference.py",
    "versions": {"python": platform.python_version(), "numpy": np.__version__,
                 "scipy": scipy.__version__, "statsmodels": statsmodels.__version__},
    "note": "null = scipy returned NaN (not computable); floats are Python repr (17 significant digits)",
    "spearman": exp_spearman,
    "ttest": exp_ttest,
    "adjust": exp_adjust,
    "pointwise": exp_pointwise,
}

(HERE / "stats_inputs.json").write_text(json.dumps(inputs, indent=1) + "\n")
(HERE / "stats_expected.json").write_text(json.dumps(expected, indent=1) + "\n")
print("wrote", HERE / "stats_inputs.json", HERE / "stats_expected.json", file=sys.stderr)
