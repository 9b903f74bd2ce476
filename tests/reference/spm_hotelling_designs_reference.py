#!/usr/bin/env python3
"""Reference values for the Hotelling designs and the confidence bands of
`gaitkit curves --study`, computed independently of gaitkit with pandas / numpy and
spm1d 0.4.55.

Two shipped data sets (both SYNTHETIC — NOT PATIENT DATA), the legs and their
trial-averaged curves rebuilt from the CSVs by spm_designs_reference.py's `load`:

* data/sample with tests/data/spm_hotelling/sample-hotelling.toml (criteria none):
  hip_internal_rotation and pelvic_retraction (paper signs) tested together,
  spm1d.stats.hotellings2(hemiplegia, diplegia) and hotellings(hemiplegia) (against
  0), .inference(0.05); the band of the unpaired comparison's mean difference per
  curve variable, spm1d.stats.ci_twosample(A, B, 0.05, datum="difference").
* data/sample-paired with tests/data/spm_hotelling/sample-paired-hotelling.toml
  (involved legs, criteria none): per group the pairs barefoot/afo of one leg and
  visit, hip_internal_rotation, pelvic_retraction and ankle_plantarflexion together,
  spm1d.stats.hotellings_paired(barefoot, afo).inference(0.05); and the paired band
  spm1d.stats.ci_pairedsample(barefoot, afo, 0.05, datum="difference") per curve
  variable where spm1d computes one.

Y arrays are (legs, 101, variables), as spm1d's multivariate tests take them.

Run from the workspace root:  pip install spm1d==0.4.55 pandas
                              python3 tests/reference/spm_hotelling_designs_reference.py
Writes tests/reference/spm_hotelling_designs_expected.json (repr precision; versions
recorded). Check: cargo test --release --workspace --test cli hotelling_designs
CI never runs this script; it runs the Rust test against the committed JSON.
"""
import importlib.util
import json
import pathlib
import platform
import sys
import warnings

import numpy as np
import pandas as pd
import scipy
import spm1d

warnings.simplefilter("ignore")

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "tests/reference/spm_hotelling_designs_expected.json"

# The paired designs' script carries the leg loading (one rule, not copied); it
# writes its own JSON when run, so only its functions are borrowed here.
_src = (ROOT / "tests/reference/spm_designs_reference.py").read_text()
_src = _src.split("\npaired_legs, paired_cols = load(")[0]
ref = type(sys)("spm_designs_reference")
ref.__file__ = str(ROOT / "tests/reference/spm_designs_reference.py")
exec(compile(_src, "spm_designs_reference.py", "exec"), ref.__dict__)

GROUPS = ref.GROUPS
SIGNS = ref.SIGNS


def vec(a):
    return [float(v) for v in np.asarray(a).ravel()]


def stack(legs, variables):
    return np.stack([np.stack([SIGNS[v][1] * leg["curves"][SIGNS[v][0]].to_numpy(float)
                               for v in variables], axis=1) for leg in legs])


def field(spm, ti):
    return dict(z=vec(spm.z), df=[float(spm.df[0]), float(spm.df[1])], fwhm=float(spm.fwhm),
                resels=[float(r) for r in spm.resels], threshold=float(ti.zstar),
                clusters=[dict(start=float(c.endpoints[0]), end=float(c.endpoints[1]),
                               extent=float(c.extent), p=float(c.P)) for c in ti.clusters])


def band(ci):
    return dict(threshold=float(ci.zstar), mean_difference=vec(ci.mean),
                lower=vec(ci.mean - ci.hstar), upper=vec(ci.mean + ci.hstar),
                h0reject=bool(ci.h0reject))


HOTELLING_VARS = ["hip_internal_rotation", "pelvic_retraction"]
legs, _ = ref.load(ROOT / "data/sample", involved_only=False)
by_group = {g: [l for l in legs if l["group"] == g] for g in GROUPS}
ya, yb = stack(by_group["hemiplegia"], HOTELLING_VARS), stack(by_group["diplegia"], HOTELLING_VARS)
spm2 = spm1d.stats.hotellings2(ya, yb)
spm1 = spm1d.stats.hotellings(ya)
sample = dict(
    hotelling2=dict(variables=HOTELLING_VARS, n=len(ya) + len(yb), **field(spm2, spm2.inference(0.05))),
    hotelling1=dict(variables=HOTELLING_VARS, n=len(ya), **field(spm1, spm1.inference(0.05))),
    ci_twosample={},
)
for var, (col, sign) in SIGNS.items():
    A = np.array([sign * l["curves"][col].to_numpy(float) for l in by_group["hemiplegia"]])
    B = np.array([sign * l["curves"][col].to_numpy(float) for l in by_group["diplegia"]])
    sample["ci_twosample"][var] = band(spm1d.stats.ci_twosample(A, B, 0.05, datum="difference"))

PAIRED_VARS = ["hip_internal_rotation", "pelvic_retraction", "ankle_plantarflexion"]
plegs, _ = ref.load(ROOT / "data/sample-paired", involved_only=True)
paired = {}
for g in GROUPS:
    pairs, _ = ref.pairs_by_condition(plegs, g, "barefoot", "afo")
    A = stack([p[0] for p in pairs], PAIRED_VARS)
    B = stack([p[1] for p in pairs], PAIRED_VARS)
    spm = spm1d.stats.hotellings_paired(A, B)
    row = dict(variables=PAIRED_VARS, n=len(pairs), **field(spm, spm.inference(0.05)), ci_pairedsample={})
    for var, (col, sign) in SIGNS.items():
        a = np.array([sign * p[0]["curves"][col].to_numpy(float) for p in pairs])
        b = np.array([sign * p[1]["curves"][col].to_numpy(float) for p in pairs])
        try:
            row["ci_pairedsample"][var] = band(spm1d.stats.ci_pairedsample(a, b, 0.05, datum="difference"))
        except Exception as e:  # spm1d refuses a zero-variance difference
            row["ci_pairedsample"][var] = dict(error=" ".join(str(e).split())[:60])
    paired[g] = row

out = dict(
    sample=sample,
    paired=paired,
    versions=dict(spm1d=spm1d.__version__, numpy=np.__version__, scipy=scipy.__version__,
                  pandas=pd.__version__, python=platform.python_version()),
)
OUT.write_text(json.dumps(out, indent=None, separators=(",", ":")) + "\n")
print(f"wrote {OUT}", file=sys.stderr)
for name, r in (("hotelling2", sample["hotelling2"]), ("hotelling1", sample["hotelling1"])) + tuple(
        (f"paired {g}", paired[g]) for g in GROUPS):
    print(f"{name:18s} n={r['n']:3d} df={r['df']} fwhm={r['fwhm']:.3f} T2*={r['threshold']:.4f} "
          f"clusters={[(round(c['start'], 1), round(c['end'], 1), c['p']) for c in r['clusters']]}", file=sys.stderr)
