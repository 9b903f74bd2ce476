"""Reference values for the summary's conclusions: the smallest Spearman |rho| that n
observations detect with 80 % power at alpha 0.05, two-sided,

    tanh((z_0.975 + z_0.8) * sqrt(1.06 / (n - 3))),

Fisher's z with Fieller, Hartley & Pearson's (1957) variance 1.06 / (n - 3) for
Spearman's rho. The normal quantiles come from scipy.stats.norm.ppf, tanh from numpy:
independent of gaitkit's constants.

Run from the workspace root: python3 tests/reference/summary_power.py
Writes tests/reference/summary_power.json (full precision; versions recorded).
"""
import json
import pathlib

import numpy as np
import scipy
import scipy.stats as st

z = st.norm.ppf(0.975) + st.norm.ppf(0.8)
rows = [
    {"n": n, "detectable_rho": float(np.tanh(z * np.sqrt(1.06 / (n - 3))))}
    for n in (4, 5, 10, 20, 49, 80, 200)
]
out = {
    "script": "tests/reference/summary_power.py",
    "scipy": scipy.__version__,
    "numpy": np.__version__,
    "rows": rows,
}
path = pathlib.Path(__file__).with_name("summary_power.json")
path.write_text(json.dumps(out, indent=2) + "\n")
print(path, rows)
