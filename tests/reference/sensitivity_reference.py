"""Reference values for triceps_sim::sensitivity's statistics, computed with numpy
and scipy independently of the Rust code (run once; the JSON is committed and read by
crates/triceps-sim/tests/sensitivity.rs):

1. PRCC on a linear model y = 2 x1 - x2 + 0.5 x3 + 0 x4 + noise (n = 200): the
   Pearson correlation of the residuals of rank(x_j) and rank(y) after least-squares
   regression (with intercept) on the ranks of the other inputs, and the Fisher-z
   95 % interval with se = 1/sqrt(n - 3 - (k - 1)). The inputs are stored so the
   Rust test uses the same numbers.
2. Ishigami function f = sin x1 + a sin^2 x2 + b x3^4 sin x1 on U(-pi, pi)^3,
   a = 7, b = 0.1: the closed-form first- and total-order Sobol indices
   (Ishigami & Homma 1990; Saltelli et al. 2008, Global Sensitivity Analysis, 4.8).
3. Quantiles of type 7 (numpy's default linear method) and the standard normal
   quantile (scipy.stats.norm.ppf).

python3 tests/reference/sensitivity_reference.py
"""
import json
import math
import os

import numpy as np
from scipy import stats

here = os.path.dirname(os.path.abspath(__file__))
rng = np.random.default_rng(20081305)

# 1. PRCC on a linear model.
n, k = 200, 4
x = rng.uniform(0.0, 1.0, size=(n, k))
y = 2.0 * x[:, 0] - 1.0 * x[:, 1] + 0.5 * x[:, 2] + 0.0 * x[:, 3] + rng.normal(0.0, 0.3, size=n)
rx = np.column_stack([stats.rankdata(x[:, j]) for j in range(k)])
ry = stats.rankdata(y)
prcc = []
z975 = stats.norm.ppf(0.975)
for j in range(k):
    others = np.column_stack([np.ones(n)] + [rx[:, i] for i in range(k) if i != j])
    res_x = rx[:, j] - others @ np.linalg.lstsq(others, rx[:, j], rcond=None)[0]
    res_y = ry - others @ np.linalg.lstsq(others, ry, rcond=None)[0]
    r = float(stats.pearsonr(res_x, res_y)[0])
    se = 1.0 / math.sqrt(n - 3 - (k - 1))
    fz = math.atanh(r)
    prcc.append({"value": r, "ci_low": math.tanh(fz - z975 * se), "ci_high": math.tanh(fz + z975 * se)})

# 2. Ishigami closed form.
a, b = 7.0, 0.1
pi = math.pi
v1 = 0.5 * (1.0 + b * pi**4 / 5.0) ** 2
v2 = a**2 / 8.0
v13 = b**2 * pi**8 * (1.0 / 18.0 - 1.0 / 50.0)
var = a**2 / 8.0 + b * pi**4 / 5.0 + b**2 * pi**8 / 18.0 + 0.5
ishigami = {
    "a": a,
    "b": b,
    "variance": var,
    "first_order": [v1 / var, v2 / var, 0.0],
    "total_order": [(v1 + v13) / var, v2 / var, v13 / var],
}

# 3. Quantiles and the normal quantile.
data = [float(v) for v in rng.normal(0.0, 1.0, size=37)]
qs = [0.05, 0.5, 0.95]
quantiles = {"data": data, "q": qs, "values": [float(np.quantile(data, q)) for q in qs]}
ppf = {"p": [0.001, 0.025, 0.3, 0.5, 0.975, 0.999999], "values": [float(stats.norm.ppf(p)) for p in [0.001, 0.025, 0.3, 0.5, 0.975, 0.999999]]}

out = {
    "source": "tests/reference/sensitivity_reference.py (numpy %s, scipy %s)" % (np.__version__, __import__("scipy").__version__),
    "prcc_linear": {"x": x.tolist(), "y": y.tolist(), "prcc": prcc},
    "ishigami": ishigami,
    "quantiles": quantiles,
    "normal_quantile": ppf,
}
with open(os.path.join(here, "sensitivity_expected.json"), "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")
print(json.dumps({"prcc": prcc, "ishigami": ishigami}, indent=1))
