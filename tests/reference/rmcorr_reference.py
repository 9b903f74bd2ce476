"""Reference values of gaitkit's repeated-measures correlation (pingouin.rm_corr) and
of the cluster-bootstrap percentile interval of Spearman's rho (scipy + numpy),
generated once and stored beside this script.

    gaitkit params --out /tmp/lmm-params.csv
    gaitkit params --study data/studies/orthosis-paired.toml --out /tmp/lmm-params-paired.csv
    python tests/reference/rmcorr_reference.py /tmp/lmm-params.csv /tmp/lmm-params-paired.csv

pingouin 0.7.0, scipy 1.17, numpy 2.4 (a venv: pip install pingouin).

rmcorr_cases.csv holds the observations (case, patient, x, y); rmcorr_reference.json
pingouin's r, dof, p and its CI. pingouin rounds the CI to 2 decimals: the unrounded
interval is pingouin's own compute_esci (n = dof + 2, SE = 1/sqrt(n - 3)) with 15
decimals, stored as ci_low / ci_high; its rounded CI95 as ci95_rounded.

Cases: sample_diplegia (data/sample, diplegic legs, ankle_plantarflexion over stance
against pelvic_retraction over stance), paired_diplegia (data/sample-paired,
diplegia, both conditions: each leg twice), synthetic (seeded, 1-5 observations per
patient).

bootstrap_reference.json: the cluster bootstrap of Spearman's rho on sample_diplegia:
500 draws of the patients (numpy default_rng(20251224), patients numbered in order of
their first observation... sorted by patient id), each draw's rho with
scipy.stats.spearmanr on the pooled observations of the patients drawn, and the 2.5 /
97.5 % numpy.percentile (linear) of the rhos.
"""
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pingouin as pg
import scipy.stats as st

here = Path(__file__).parent
params = pd.read_csv(sys.argv[1])
paired = pd.read_csv(sys.argv[2])

cases = {}
d = params[params.group == "diplegia"]
cases["sample_diplegia"] = pd.DataFrame({
    "patient": d.patient_id, "x": d.ankle_plantarflexion_stance_deg,
    "y": d.pelvic_retraction_stance_deg})
d = paired[paired.group == "diplegia"]
cases["paired_diplegia"] = pd.DataFrame({
    "patient": d.patient_id, "x": d.ankle_plantarflexion_stance_deg,
    "y": d.pelvic_retraction_stance_deg})
rng = np.random.default_rng(7)
rows = []
for i in range(15):
    u = rng.normal(0, 5)
    for _ in range(rng.integers(1, 6)):
        x = rng.normal(10, 3)
        rows.append((f"Q{i:02d}", x + u, 0.4 * x + 2 * u + rng.normal(0, 1)))
cases["synthetic"] = pd.DataFrame(rows, columns=["patient", "x", "y"])

out = {"source": f"pingouin {pg.__version__}.rm_corr; tests/reference/rmcorr_reference.py", "cases": {}}
all_rows = []
for name, c in cases.items():
    c = c.reset_index(drop=True)
    r = pg.rm_corr(data=c, x="x", y="y", subject="patient")
    rr = float(r["r"].iloc[0])
    dof = int(r["dof"].iloc[0])
    ci = pg.compute_esci(stat=rr, nx=dof + 2, eftype="pearson", decimals=15)
    out["cases"][name] = {
        "r": rr, "dof": dof, "p": float(r["pval"].iloc[0]),
        "ci_low": float(ci[0]), "ci_high": float(ci[1]),
        "ci95_rounded": [float(v) for v in r["CI95"].iloc[0]],
        "n": len(c), "n_patients": int(c.patient.nunique()),
    }
    for _, row in c.iterrows():
        all_rows.append(f"{name},{row.patient},{row.x!r},{row.y!r}")
(here / "rmcorr_cases.csv").write_text("case,patient,x,y\n" + "\n".join(all_rows) + "\n")
(here / "rmcorr_reference.json").write_text(json.dumps(out, indent=2) + "\n")

# The cluster bootstrap on sample_diplegia, patients numbered by sorted id.
c = cases["sample_diplegia"].reset_index(drop=True)
ids = sorted(c.patient.unique())
groups = [np.flatnonzero(c.patient.values == p) for p in ids]
rng = np.random.default_rng(20251224)
draws, rhos = [], []
for _ in range(500):
    k = rng.integers(0, len(ids), len(ids))
    idx = np.concatenate([groups[j] for j in k])
    rho = st.spearmanr(c.x.values[idx], c.y.values[idx]).statistic
    draws.append([int(j) for j in k])
    if np.isfinite(rho):
        rhos.append(rho)
(here / "bootstrap_reference.json").write_text(json.dumps({
    "source": "numpy draws, scipy.stats.spearmanr, numpy.percentile; tests/reference/rmcorr_reference.py",
    "case": "sample_diplegia", "patients": ids, "draws": draws,
    "valid": len(rhos),
    "ci_low": float(np.percentile(rhos, 2.5)), "ci_high": float(np.percentile(rhos, 97.5)),
}) + "\n")
print(json.dumps(out, indent=1))
