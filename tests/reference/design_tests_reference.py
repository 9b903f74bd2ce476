#!/usr/bin/env python3
"""Reference values for the tests of the study designs in gaitstats::stats.

Writes (next to this script) design_tests_expected.json: every input set (numpy
default_rng, fixed SEED below, plus hand-written edge cases) with what scipy says
about it, floats at repr() precision.

Run:   pip install scipy numpy && python3 tests/reference/design_tests_reference.py
Check: cargo test --release -p gaitstats --test design_tests_reference
CI never runs this script; it runs the Rust test against the committed JSON.

Calls used (scipy's defaults throughout):
  ttest_rel     scipy.stats.ttest_rel(a, b): t, p, df, confidence_interval(0.95);
                mean and SD (ddof=1) of a - b with numpy
  wilcoxon      scipy.stats.wilcoxon(a, b) (zero_method='wilcox', correction=False,
                two-sided, method='auto'): statistic = min(W+, W-), p.
                W+ = wilcoxon(a, b, alternative='greater').statistic.
                The method 'auto' chose is identified by re-running with
                method='exact' / 'asymptotic' / PermutationMethod() and finding the
                one that gives the same p (and checked against the rule in scipy's
                _wilcoxon.py: n > 50 -> asymptotic; no ties and no zeros -> exact;
                n <= 13 -> permutation_test over all 2^n sign flips; else asymptotic).
                z: wilcoxon(a, b, method='asymptotic').zstatistic (= -|z|).
  mannwhitneyu  scipy.stats.mannwhitneyu(a, b) (use_continuity=True, two-sided,
                method='auto'): statistic = U of a, p; the method identified as above
                (rule in _mannwhitneyu.py: both n > 8 or ties -> asymptotic, else exact);
                U of b from mannwhitneyu(b, a).statistic (U_a + U_b = n_a n_b checked).
  pearsonr      scipy.stats.pearsonr(x, y): r, p, confidence_interval(0.95)
  spearman auto scipy.stats.spearmanr (t-approximation p) and the exact p by full
                enumeration of the n! orderings of y (itertools.permutations) for
                n <= 10; cross-checked against scipy.stats.permutation_test
                (permutation_type='pairings', n_resamples=inf) without ties, n <= 8.
null = scipy returned NaN or refused the input (not computable).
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

SEED = 20100101
HERE = pathlib.Path(__file__).resolve().parent
rng = np.random.default_rng(SEED)
warnings.simplefilter("ignore")  # constant-input / small-sample warnings: the NaN is the point


def f(x):
    """A float for JSON: None for NaN, +-inf as strings."""
    x = float(x)
    if math.isnan(x):
        return None
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def vec(a):
    return [float(v) for v in a]


def rnd(x, step):
    """Round to a multiple of `step` (makes ties), as exact binary fractions."""
    return np.round(np.asarray(x) / step) * step


# ------------------------------------------------------------------ paired t-test
paired_inputs = []


def add_paired(name, a, b):
    paired_inputs.append({"name": name, "a": vec(a), "b": vec(b)})


add_paired("n2_minimum", [10.0, 12.5], [9.0, 12.0])
add_paired("n3", [12.1, 9.4, 15.0], [10.0, 9.9, 12.2])
for n in (4, 5, 6, 7, 8, 9, 10, 11, 12):
    a = rng.normal(10, 4, n)
    add_paired(f"n{n}", a, a - rng.normal(1.5, 2, n))
a = rng.normal(0, 5, 8)
add_paired("n8_negative_differences", a, a + rng.normal(3, 1, 8))  # b > a
a = rng.normal(20, 6, 30)
add_paired("n30_no_effect_large_p", a, a + rng.normal(0, 2, 30))
a = rng.normal(20, 6, 100)
add_paired("n100", a, a - rng.normal(0.4, 2, 100))
a = rng.normal(0, 1, 500)
add_paired("n500_tiny_p", a, a - rng.normal(0.6, 1, 500))  # p ~ 1e-30
a = 1e4 + rng.normal(0, 1, 15)
add_paired("n15_large_offset", a, a - rng.normal(0.3, 0.5, 15))
a = rnd(rng.normal(10, 3, 10), 0.5)
add_paired("n10_ties_and_zeros", a, a - rnd(rng.normal(0.5, 1, 10), 0.5))
add_paired("constant_differences", [1.0, 2.0, 3.0, 4.0], [0.0, 1.0, 2.0, 3.0])
add_paired("identical_samples", [1.0, 5.0, 2.0, 7.0, 3.0], [1.0, 5.0, 2.0, 7.0, 3.0])
add_paired("n1_too_few", [3.0], [1.0])
add_paired("empty", [], [])

exp_paired = []
for case in paired_inputs:
    a, b = np.array(case["a"]), np.array(case["b"])
    d = a - b
    e = dict(case)
    if len(a) >= 2:
        r = st.ttest_rel(a, b)
        ci = r.confidence_interval(0.95)
        e.update(t=f(r.statistic), p=f(r.pvalue), df=f(r.df), ci_low=f(ci.low), ci_high=f(ci.high),
                 mean_diff=f(np.mean(d)), sd_diff=f(np.std(d, ddof=1)))
    else:
        e.update(t=None, p=None, df=None, ci_low=None, ci_high=None,
                 mean_diff=f(np.mean(d)) if len(d) else None, sd_diff=None)
    exp_paired.append(e)
    print("ttest_rel", case["name"], e["t"], e["p"], file=sys.stderr)

# ------------------------------------------------------------------ Wilcoxon
wilcoxon_inputs = []


def add_w(name, a, b):
    wilcoxon_inputs.append({"name": name, "a": vec(a), "b": vec(b)})


for n in (3, 4, 5, 6, 7, 8, 9, 10, 11, 12):
    a = rng.normal(10, 4, n)
    add_w(f"n{n}_exact", a, a - rng.normal(1.0, 2, n))
add_w("n7_all_negative", [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0], [2.5, 2.25, 5.0, 4.5, 9.0, 7.75, 7.125])
a = rng.normal(0, 3, 20)
add_w("n20_exact", a, a - rng.normal(0.8, 2, 20))
a = rng.normal(0, 3, 50)
add_w("n50_exact_boundary", a, a - rng.normal(0.5, 2, 50))
a = rng.normal(0, 3, 51)
add_w("n51_normal_boundary", a, a - rng.normal(0.5, 2, 51))
a = rng.normal(0, 3, 200)
add_w("n200_normal_tiny_p", a, a - rng.normal(1.5, 2, 200))
# ties among |d| (not zeros): conditional exact for n <= 13
add_w("n6_ties", [12.0, 15.5, 9.0, 14.0, 11.0, 13.2], [8.0, 11.0, 8.5, 9.0, 10.0, 13.7])
a = rnd(rng.normal(10, 3, 10), 0.5)
add_w("n10_ties", a, a - rnd(rng.normal(1.0, 1.5, 10), 0.5) + 0.25)  # |d| multiples of 0.5 + 0.25: ties, no zeros
a = rnd(rng.normal(10, 3, 13), 1.0)
add_w("n13_ties_and_zeros_conditional_boundary", a, a - rnd(rng.normal(0.8, 1.2, 13), 1.0))
add_w("n8_zeros_no_ties", [5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0],
      [5.0, 5.5, 9.0, 8.0, 7.75, 9.0, 12.5, 5.0])  # d = 0, .5, -2, 0, 1.25, 1, -1.5, 7
add_w("n8_all_abs_tied", [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0], [0.0, 0.0, 0.0, 4.0, 0.0, 0.0, 4.0, 0.0])
a = rnd(rng.normal(10, 3, 14), 1.0)
add_w("n14_ties_normal", a, a - rnd(rng.normal(0.8, 1.5, 14), 1.0))
a = rnd(rng.normal(10, 3, 40), 0.5)
add_w("n40_ties_zeros_normal", a, a - rnd(rng.normal(0.3, 1.0, 40), 0.5))
a = rnd(rng.normal(10, 3, 120), 1.0)
add_w("n120_heavy_ties_normal", a, a - rnd(rng.normal(0.4, 1.2, 120), 1.0))
add_w("identical_samples", [1.0, 5.0, 2.0, 7.0, 3.0], [1.0, 5.0, 2.0, 7.0, 3.0])
add_w("n2_minimum", [3.0, 1.0], [1.0, 2.5])
add_w("n1_too_few", [3.0], [1.0])


def wilcoxon_method(a, b, p_auto):
    """Which method 'auto' used: the explicit one giving the same p."""
    n = len(a)
    d = a - b
    zeros = bool(np.any(d == 0))
    nz = np.abs(d[d != 0])
    ties = len(np.unique(nz)) < len(nz)
    rule = ("asymptotic" if n > 50 else "exact" if not (ties or zeros)
            else "permutation" if n <= 13 else "asymptotic")
    candidates = {
        "exact": lambda: st.wilcoxon(a, b, method="exact").pvalue,
        "asymptotic": lambda: st.wilcoxon(a, b, method="asymptotic").pvalue,
        "permutation": lambda: st.wilcoxon(a, b, method=st.PermutationMethod()).pvalue,
    }
    p_rule = candidates[rule]()
    assert p_rule == p_auto, (rule, p_rule, p_auto)
    return {"exact": "exact", "asymptotic": "normal_approx",
            "permutation": "exact_conditional"}[rule]


exp_wilcoxon = []
for case in wilcoxon_inputs:
    a, b = np.array(case["a"]), np.array(case["b"])
    d = a - b
    e = dict(case)
    e["n_zero"] = int(np.sum(d == 0))
    if len(a) >= 2 and np.any(d != 0):
        r = st.wilcoxon(a, b)
        e["statistic"] = f(r.statistic)
        e["p"] = f(r.pvalue)
        e["w_plus"] = f(st.wilcoxon(a, b, alternative="greater").statistic)
        e["method"] = wilcoxon_method(a, b, r.pvalue)
        if e["method"] == "normal_approx":
            e["z_abs"] = f(-st.wilcoxon(a, b, method="asymptotic").zstatistic)
    else:
        # scipy: n = 1 is accepted (p = 1); all-zero differences give NaN or p = 1.
        r = st.wilcoxon(a, b) if len(a) else None
        e["scipy_statistic"] = f(r.statistic) if r is not None else None
        e["scipy_p"] = f(r.pvalue) if r is not None else None
        e["statistic"] = None
        e["p"] = None
    exp_wilcoxon.append(e)
    print("wilcoxon", case["name"], e["statistic"], e["p"], e.get("method"), file=sys.stderr)

# ------------------------------------------------------------------ Mann-Whitney U
mwu_inputs = []


def add_u(name, a, b):
    mwu_inputs.append({"name": name, "a": vec(a), "b": vec(b)})


add_u("n1_n1", [2.0], [1.0])
add_u("n1_n6", [3.5], rng.normal(0, 2, 6))
add_u("n3_n3", rng.normal(1, 1, 3), rng.normal(0, 1, 3))
add_u("n3_n5", rng.normal(1, 1, 3), rng.normal(0, 1, 5))
add_u("n4_n4_separated", [10.0, 11.0, 12.0, 13.0], [1.0, 2.0, 3.0, 4.0])
add_u("n5_n7", rng.normal(1, 1, 5), rng.normal(0, 1, 5 + 2))
add_u("n6_n6", rng.normal(0.5, 1, 6), rng.normal(0, 1, 6))
add_u("n8_n8_exact_boundary", rng.normal(0.8, 1, 8), rng.normal(0, 1, 8))
add_u("n8_n20_exact_one_small", rng.normal(0.8, 1, 8), rng.normal(0, 1, 20))
add_u("n2_n50_exact", rng.normal(1.5, 1, 2), rng.normal(0, 1, 50))
add_u("n9_n9_normal_boundary", rng.normal(0.8, 1, 9), rng.normal(0, 1, 9))
add_u("n12_n10", rng.normal(0.5, 1, 12), rng.normal(0, 1, 10))
add_u("n30_n25", rng.normal(0.4, 1, 30), rng.normal(0, 1.5, 25))
add_u("n100_n120_tiny_p", rng.normal(1.2, 1, 100), rng.normal(0, 1, 120))
add_u("n5_n6_ties_normal", rnd(rng.normal(1, 1, 5), 0.5), rnd(rng.normal(0, 1, 6), 0.5))
add_u("n40_n35_three_levels", rng.integers(1, 4, 40), rng.integers(1, 4, 35))
add_u("identical_samples", [1.0, 5.0, 2.0, 7.0, 3.0], [1.0, 5.0, 2.0, 7.0, 3.0])
add_u("b_greater", rng.normal(0, 1, 7), rng.normal(2, 1, 6))
add_u("all_values_equal", [2.0, 2.0, 2.0], [2.0, 2.0, 2.0, 2.0])
add_u("empty_b", [1.0, 2.0, 3.0], [])


def mwu_method(a, b, p_auto):
    ties = len(np.unique(np.concatenate([a, b]))) < len(a) + len(b)
    rule = "asymptotic" if (len(a) > 8 and len(b) > 8) or ties else "exact"
    p_rule = st.mannwhitneyu(a, b, method=rule).pvalue
    assert p_rule == p_auto, (rule, p_rule, p_auto)
    return {"exact": "exact", "asymptotic": "normal_approx"}[rule]


exp_mwu = []
for case in mwu_inputs:
    a, b = np.array(case["a"]), np.array(case["b"])
    e = dict(case)
    pooled = np.concatenate([a, b])
    if len(a) and len(b) and len(np.unique(pooled)) > 1:
        r = st.mannwhitneyu(a, b)
        e["statistic"] = f(r.statistic)
        e["u_b"] = f(st.mannwhitneyu(b, a).statistic)
        assert e["statistic"] + e["u_b"] == len(a) * len(b)
        e["p"] = f(r.pvalue)
        e["method"] = mwu_method(a, b, r.pvalue)
    else:
        r = st.mannwhitneyu(a, b) if len(a) and len(b) else None
        e["scipy_statistic"] = f(r.statistic) if r is not None else None
        e["scipy_p"] = f(r.pvalue) if r is not None else None
        e["statistic"] = None
        e["p"] = None
    exp_mwu.append(e)
    print("mannwhitneyu", case["name"], e["statistic"], e["p"], e.get("method"), file=sys.stderr)

# ------------------------------------------------------------------ Pearson
pearson_inputs = []


def add_r(name, x, y):
    pearson_inputs.append({"name": name, "x": vec(x), "y": vec(y)})


add_r("n3", [1.2, 3.4, 2.2], [0.5, 2.0, 2.5])
for n in (4, 5, 6, 7, 8, 9, 10, 11, 12):
    x = rng.normal(0, 1, n)
    add_r(f"n{n}", x, 0.6 * x + rng.normal(0, 1, n))
x = rng.normal(0, 1, 9)
add_r("n9_negative", x, -0.8 * x + rng.normal(0, 0.5, 9))
add_r("n5_perfect_linear", [1.0, 2.0, 3.0, 4.0, 5.0], [3.0, 5.0, 7.0, 9.0, 11.0])
x = rng.normal(0, 1, 30)
add_r("n30_independent_large_p", x, rng.normal(0, 1, 30))
x = rng.normal(0, 10, 100)
add_r("n100", x, 0.3 * x + rng.normal(0, 10, 100))
x = rng.normal(0, 1, 500)
add_r("n500_tiny_p", x, 0.55 * x + rng.normal(0, 1, 500))
x = rnd(rng.normal(0, 2, 20), 1.0)
add_r("n20_ties", x, rnd(0.5 * x + rng.normal(0, 1, 20), 1.0))
# Offset 1e4, spread 1: well conditioned (ulp(1e4) ~ 2e-12). A spread far below the
# offset would measure JSON parsing, not the statistic: serde_json's default float
# parser may be 1 ulp off, which at offset 1e6 and spread 1e-3 moves r by 3e-8.
x = 1e4 + rng.normal(0, 1, 25)
add_r("n25_large_offset", x, 2e4 - x + rng.normal(0, 1, 25))
add_r("constant_y", rng.normal(0, 1, 8), [2.5] * 8)
add_r("n2_too_few", [1.0, 2.0], [2.0, 1.0])

exp_pearson = []
for case in pearson_inputs:
    x, y = np.array(case["x"]), np.array(case["y"])
    e = dict(case)
    r = st.pearsonr(x, y)
    e["r"] = f(r.statistic)
    e["p"] = f(r.pvalue)
    if len(x) >= 4 and e["r"] is not None:
        ci = r.confidence_interval(0.95)
        e["ci_low"] = f(ci.low)
        e["ci_high"] = f(ci.high)
    exp_pearson.append(e)
    print("pearsonr", case["name"], e["r"], e["p"], file=sys.stderr)

# ------------------------------------------------------------------ Spearman auto
spearman_inputs = []


def add_s(name, x, y):
    spearman_inputs.append({"name": name, "x": vec(x), "y": vec(y)})


for n in (3, 4, 5, 6, 7, 8, 9, 10):
    x = rng.normal(0, 1, n)
    add_s(f"n{n}_no_ties", x, 0.6 * x + rng.normal(0, 1, n))
for n in (4, 6, 9, 10):
    x = rnd(rng.normal(0, 1.5, n), 1.0)
    add_s(f"n{n}_ties", x, rnd(0.5 * x + rng.normal(0, 1, n), 1.0))
for n in (11, 12, 20, 40):
    x = rng.normal(0, 1, n)
    add_s(f"n{n}_no_ties_t", x, 0.5 * x + rng.normal(0, 1, n))
add_s("n5_perfect", [1.0, 2.0, 3.0, 4.0, 5.0], [2.0, 4.0, 8.0, 16.0, 32.0])


def exact_spearman(x, y):
    """Two-sided exact p: share of the n! orderings of y with |rho| >= |rho_obs|,
    compared on doubled centred ranks (integers)."""
    cx = np.round(2 * st.rankdata(x) - (len(x) + 1)).astype(np.int64)
    cy = np.round(2 * st.rankdata(y) - (len(y) + 1)).astype(np.int64)
    s_obs = abs(int(cx @ cy))
    n = len(x)
    perms = np.fromiter(itertools.chain.from_iterable(itertools.permutations(range(n))),
                        dtype=np.int8, count=math.factorial(n) * n).reshape(-1, n)
    count = 0
    for lo in range(0, len(perms), 400_000):
        s = (cy[perms[lo:lo + 400_000]] * cx).sum(axis=1)
        count += int((np.abs(s) >= s_obs).sum())
    return count, math.factorial(n)


exp_spearman = []
for case in spearman_inputs:
    x, y = np.array(case["x"]), np.array(case["y"])
    n = len(x)
    e = dict(case)
    r = st.spearmanr(x, y)
    e["rho"] = f(r.statistic)
    e["p_t_approx"] = f(r.pvalue)
    ties = len(np.unique(x)) < n or len(np.unique(y)) < n
    e["ties"] = ties
    if n <= 10:
        count, total = exact_spearman(x, y)
        e["exact_count"] = count
        e["exact_total"] = total
        e["exact_p"] = count / total
        if not ties and n <= 8:
            pt = st.permutation_test((x,), lambda a: st.spearmanr(a, y).statistic,
                                     permutation_type="pairings", n_resamples=np.inf,
                                     vectorized=False)
            e["exact_p_permutation_test"] = float(pt.pvalue)
            assert abs(pt.pvalue - e["exact_p"]) < 1e-12, (case["name"], pt.pvalue, e["exact_p"])
    e["auto_method"] = "enumeration" if n <= 10 and not ties else "t_approx"
    exp_spearman.append(e)
    print("spearman", case["name"], e["rho"], e["p_t_approx"], e.get("exact_p"), file=sys.stderr)

expected = {
    "generated_by": "tests/reference/design_tests_reference.py",
    "versions": {"python": platform.python_version(), "numpy": np.__version__,
                 "scipy": scipy.__version__},
    "generator": f"numpy.random.default_rng({SEED})",
    "note": "null = scipy returned NaN or refused the input (not computable); "
            "floats are Python repr (17 significant digits)",
    "ttest_rel": exp_paired,
    "wilcoxon": exp_wilcoxon,
    "mannwhitneyu": exp_mwu,
    "pearsonr": exp_pearson,
    "spearman_auto": exp_spearman,
}
(HERE / "design_tests_expected.json").write_text(json.dumps(expected, indent=1) + "\n")
print("wrote", HERE / "design_tests_expected.json", file=sys.stderr)
