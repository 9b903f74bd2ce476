"""gaitkit sensitivity's indices recomputed outside gaitkit, from its --samples-out
tables (run once; the JSON beside this script is committed and read by
crates/triceps-sim/tests/sensitivity_reference.rs):

1. PRCC of the default study (Latin hypercube, N = 80, seed 1, the shipped
   data/sensitivity.toml, 45 factors) with NumPy, as docs/sensitivity.md defines it:
   average ranks (ties share their mean rank), the Pearson correlation matrix C of
   the ranks of every varying factor and of the output, its inverse P,
   PRCC_j = -P_jy / sqrt(P_jj P_yy), and the 95 % interval
   tanh(atanh(r) -+ z_0.975 / sqrt(n - 3 - (p - 1))) (Fisher's z; p the varying
   factors, n the samples with that output). A discrete factor (ankle_set) enters as
   the index of its category in the ranges file (equinus 0, perry 1), as gaitkit
   codes it.
2. Sobol first- and total-order indices of a small Saltelli study
   (sensitivity_samples/sobol_ranges.toml: 5 factors, equinus, N = 16, seed 1) with
   SALib's sobol.analyze (calc_second_order=False) on the same outputs, reordered
   from gaitkit's rows A, B, A_B^(1) .. A_B^(k) of each base sample to SALib's
   A, A_B^(1) .. A_B^(k), B, and with NumPy by the estimators docs/sensitivity.md
   states on the outputs as they are. SALib centres the outputs on their mean before
   estimating (total order is unmoved by that, first order is not: the term
   mean(f_B (f_ABi - f_A)) gains c * mean(f_ABi - f_A) for an offset c), so the
   first-order indices are checked against NumPy and the total-order ones against
   both. Only the point estimates are compared: SALib's interval
   is a normal approximation over its own resamples, gaitkit's a percentile
   bootstrap over ChaCha8 resamples.

The fixtures in sensitivity_samples/ are gaitkit's outputs, made with
    gaitkit sensitivity --samples 80 --seed 1 --format json --out lhs80.json \
        --samples-out tests/reference/sensitivity_samples/lhs80_samples.csv
    gaitkit sensitivity --design sobol --samples 16 --seed 1 \
        --ranges tests/reference/sensitivity_samples/sobol_ranges.toml \
        --format json --out sobol16.json \
        --samples-out tests/reference/sensitivity_samples/sobol16_samples.csv
    python3 tests/reference/sensitivity_samples_reference.py trim lhs80.json \
        tests/reference/sensitivity_samples/lhs80_indices.json
    python3 tests/reference/sensitivity_samples_reference.py trim sobol16.json \
        tests/reference/sensitivity_samples/sobol16_indices.json
(`trim` keeps a report's samples, seed, design, indices and indices_reason.)

Then, in a venv with numpy and SALib (python3 -m venv /tmp/salib-venv &&
/tmp/salib-venv/bin/pip install SALib numpy):
    /tmp/salib-venv/bin/python tests/reference/sensitivity_samples_reference.py
"""
import csv
import json
import math
import os
import sys
import tomllib
from statistics import NormalDist

here = os.path.dirname(os.path.abspath(__file__))
fixtures = os.path.join(here, "sensitivity_samples")
root = os.path.dirname(os.path.dirname(here))


def trim(src, dst):
    with open(src) as f:
        r = json.load(f)
    keep = {k: r[k] for k in ("samples", "seed", "design", "indices", "indices_reason")}
    with open(dst, "w") as f:
        json.dump(keep, f, indent=1)
        f.write("\n")


def read_table(path, ranges_path):
    """The samples table: factor names, output names, factor matrix, output columns
    (None where empty)."""
    with open(ranges_path, "rb") as f:
        ranges = tomllib.load(f)["parameter"]
    categories = {p["name"]: p["values"] for p in ranges if p["distribution"] == "discrete"}
    factors = [p["name"] for p in ranges]
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert header[0] == "sample" and header[1 : 1 + len(factors)] == factors, header[:5]
    outputs = [h for h in header[1 + len(factors) :] if not h.startswith("swing_lift.")]
    col = {h: i for i, h in enumerate(header)}
    samples = [int(r[0]) for r in body]
    assert samples == list(range(len(body))), "rows in sample order"

    def factor_value(name, text):
        return float(categories[name].index(text)) if name in categories else float(text)

    x = [[factor_value(n, r[col[n]]) for n in factors] for r in body]
    y = {o: [float(r[col[o]]) if r[col[o]] != "" else None for r in body] for o in outputs}
    return factors, outputs, x, y


def ranks(v):
    import numpy as np

    vals, inv, counts = np.unique(np.asarray(v), return_inverse=True, return_counts=True)
    first = np.cumsum(counts) - counts  # 0-based position of each value's first
    return (first + (counts + 1) / 2.0)[inv]


def prcc(x, y):
    import numpy as np

    x = np.asarray(x)
    y = np.asarray(y)
    n, k = x.shape
    varying = [j for j in range(k) if np.any(x[:, j] != x[0, j])]
    p = len(varying)
    z = np.column_stack([ranks(x[:, j]) for j in varying] + [ranks(y)])
    c = np.corrcoef(z, rowvar=False)
    pinv = np.linalg.inv(c)
    zq = NormalDist().inv_cdf(0.975)
    se = 1.0 / math.sqrt(n - 3 - (p - 1))
    out = {}
    for c_i, j in enumerate(varying):
        r = float(-pinv[c_i, p] / math.sqrt(pinv[c_i, c_i] * pinv[p, p]))
        fz = math.atanh(r)
        out[j] = {
            "value": r,
            "ci_low": math.tanh(fz - zq * se),
            "ci_high": math.tanh(fz + zq * se),
        }
    return out


def main():
    import numpy as np
    from importlib.metadata import version

    from SALib.analyze import sobol

    result = {
        "numpy": np.__version__,
        "salib": version("SALib"),
        "prcc_lhs80": {},
        "sobol16": {},
    }

    factors, outputs, x, y = read_table(
        os.path.join(fixtures, "lhs80_samples.csv"),
        os.path.join(root, "data", "sensitivity.toml"),
    )
    for o in outputs:
        keep = [i for i, v in enumerate(y[o]) if v is not None]
        est = prcc([x[i] for i in keep], [y[o][i] for i in keep])
        result["prcc_lhs80"][o] = {
            "n": len(keep),
            "indices": {factors[j]: e for j, e in est.items()},
        }

    factors, outputs, x, y = read_table(
        os.path.join(fixtures, "sobol16_samples.csv"),
        os.path.join(fixtures, "sobol_ranges.toml"),
    )
    k = len(factors)
    problem = {"num_vars": k, "names": factors, "bounds": [[0.0, 1.0]] * k}
    for o in outputs:
        ys = y[o]
        groups = [ys[j : j + k + 2] for j in range(0, len(ys), k + 2)]
        groups = [g for g in groups if all(v is not None for v in g)]
        # gaitkit: A, B, AB_1..AB_k; SALib: A, AB_1..AB_k, B.
        salib_y = np.array([v for g in groups for v in [g[0]] + g[2:] + [g[1]]])
        si = sobol.analyze(problem, salib_y, calc_second_order=False, num_resamples=100, seed=1)
        # docs/sensitivity.md's estimators on the outputs as they are (SALib centres
        # them on their mean first, which moves the first-order estimate, not the
        # total-order one): S_i = mean(f_B (f_ABi - f_A)) / V,
        # S_Ti = mean((f_A - f_ABi)^2) / (2V), V = var(f_A, f_B pooled, ddof 0).
        g = np.array(groups)
        a, b, ab = g[:, 0], g[:, 1], g[:, 2:]
        v = np.var(np.r_[a, b])
        s1 = np.mean(b[:, None] * (ab - a[:, None]), axis=0) / v
        st = 0.5 * np.mean((a[:, None] - ab) ** 2, axis=0) / v
        result["sobol16"][o] = {
            "base_samples": len(groups),
            "salib_first_order": dict(zip(factors, map(float, si["S1"]))),
            "salib_total_order": dict(zip(factors, map(float, si["ST"]))),
            "numpy_first_order": dict(zip(factors, map(float, s1))),
            "numpy_total_order": dict(zip(factors, map(float, st))),
        }

    out = os.path.join(here, "sensitivity_samples_expected.json")
    with open(out, "w") as f:
        json.dump(result, f, indent=1, sort_keys=True)
        f.write("\n")
    print("wrote", out)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "trim":
        trim(sys.argv[2], sys.argv[3])
    else:
        main()
