#!/usr/bin/env python3
"""Reference values for gaitstats::stats::spm::SpmT2 (Hotelling's T² over the cycle),
computed with spm1d 0.4.55.

Writes (next to this script):
  spm_hotelling_expected.json  per case: the input curves (rounded to 6 decimals so both
                               sides read the same numbers), spm1d's T² field, df, fwhm,
                               resels, the RFT threshold and clusters, and the permutation
                               threshold and clusters; repr() precision; versions recorded.

Run:   python3 -m venv /tmp/venv-hot1
       /tmp/venv-hot1/bin/pip install spm1d==0.4.55 "numpy<2" "scipy<1.14" "pandas<2.3"
       /tmp/venv-hot1/bin/python tests/reference/spm_hotelling_reference.py
       (numpy < 2: spm1d 0.4.55's non-parametric Hotelling code calls
       numpy.percentile(interpolation=...), which numpy 2.4 removed.)
Check: cargo test --release -p gaitstats --test spm_hotelling_reference
CI never runs this script; it runs the Rust test against the committed JSON.

Calls (spm1d 0.4.55):
  hotelling1        spm1d.stats.hotellings(Y, mu)               Y: legs x samples x variables
  hotelling_paired  spm1d.stats.hotellings_paired(YA, YB)
  hotelling2        spm1d.stats.hotellings2(YA, YB)             (equal_var=True)
  RFT               .inference(alpha, interp=True)              (one-tailed, withBonf=True)
  permutations      spm1d.stats.nonparam.hotellings / hotellings_paired / hotellings2
                    .inference(alpha, iterations=-1, force_iterations=True)   (every permutation)

Permutation scheme. spm1d 0.4.55's non-parametric Hotelling code (nonparam_old) flips the
sign of every variable of every leg independently (2^(n*p) "permutations"), which breaks
the correlation between the variables and is not exchangeable under H0, and for a
two-sample split it weights the covariances with the observed group sizes swapped when
the permuted groups are built (labels of size n_a mark group b). gaitkit flips a leg's
whole vector and weights each group by its own size. The `exchangeable` scheme below is
spm1d's own permuter and inference code with only those two points replaced (LegFlips,
SplitBySize); for two groups of equal size it is checked here to give exactly spm1d's
unmodified result (`spm1d_unmodified_equal`), which the JSON records.

Data sets:
  spm1d's own: spm1d.data.mv1d.hotellings2.Besier2009muscleforces (two-sample, 10 muscle
  forces), hotellings_paired.Neptune1999kneekin (paired, 3 knee angles),
  hotellings_paired.Pataky2014cop (paired, 2 centre-of-pressure coordinates), and the first
  condition of Pataky2014cop as a one-sample test against its mean.
  Shipped samples (SYNTHETIC — NOT PATIENT DATA): leg curves as in spm_designs_reference.py
  (trials resampled onto 0..100 % and averaged per leg), involved legs, variables
  hip_internal_rotation (= hip_rotation) and pelvic_retraction (= -pelvis_rotation):
  data/sample hemiplegia vs diplegia (hotelling2); data/sample-paired barefoot vs afo per
  group (hotelling_paired); data/sample hemiplegia against 0 (hotelling1).
  Small synthetic cases (numpy default_rng, SEED) for exhaustive permutations.
"""
import json
import math
import pathlib
import platform
import sys
import warnings

import numpy as np
import pandas as pd
import scipy
import spm1d
_hot = sys.modules["spm1d.stats.hotellings"]
from spm1d.stats.nonparam_old import permuters
from spm1d.stats.nonparam_old import stats as npstats

warnings.simplefilter("ignore")

SEED = 20080301
HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
GRID = np.arange(101, dtype=float)
rng = np.random.default_rng(SEED)
VARS = [("hip_internal_rotation", "hip_rotation", 1.0), ("pelvic_retraction", "pelvis_rotation", -1.0)]


def r6(a):
    return np.round(np.asarray(a, dtype=float), 6)


def vec(a):
    return [float(v) for v in np.asarray(a).ravel()]


def by_var(Y):
    """legs x samples x variables -> [variable][leg][sample] lists."""
    return [[vec(Y[j, :, k]) for j in range(Y.shape[0])] for k in range(Y.shape[2])]


class LegFlips(permuters.PermuterHotellings1D):
    """spm1d's one-sample Hotelling permuter with one sign per leg (the whole vector)."""

    def __init__(self, y, mu=None):
        super().__init__(y, mu)
        self.N = self.J
        self.labels0 = np.zeros(self.J, dtype=int)
        self.nPermTotal = 2 ** self.J

    def get_signs(self, labels):
        s = self._get_signs(labels)
        return np.broadcast_to(s[:, None, None], self.Y.shape)


class SplitBySize(permuters.PermuterHotellings21D):
    """spm1d's two-sample Hotelling permuter, each group's covariance weighted by its size."""

    def get_test_stat(self, labels):
        yA, yB = self.Y[labels == 0], self.Y[labels == 1]
        return np.array([_hot._T2_twosample_singlenode(yA[:, i, :], yB[:, i, :]) for i in range(yA.shape[1])])


def rft_clusters(ti):
    return [
        dict(
            start=float(c.endpoints[0]),
            end=float(c.endpoints[1]),
            extent=float(c.extent),
            extent_resels=float(c.extentR),
            height=float(c.h),
            p=float(c.P),
        )
        for c in ti.clusters
    ]


def np_result(snpm, alpha, iterations):
    ti = snpm.inference(alpha, iterations=iterations, force_iterations=True)
    return dict(
        alpha=alpha,
        threshold=float(ti.zstar),
        permutations=int(snpm.permuter.Z.size),
        exhaustive=iterations == -1,
        clusters=[
            dict(start=float(c.endpoints[0]), end=float(c.endpoints[1]), metric=float(c.metric_value), p=float(c.P))
            for c in ti.clusters
        ],
    )


cases = []


def add(name, design, source, data, alpha=0.05, perm=True):
    if design == "hotelling1":
        spm = spm1d.stats.hotellings(data["y"], data.get("mu"))
    elif design == "hotelling_paired":
        spm = spm1d.stats.hotellings_paired(data["a"], data["b"])
    else:
        spm = spm1d.stats.hotellings2(data["a"], data["b"])
    ti = spm.inference(alpha, interp=True)
    case = dict(
        name=name,
        design=design,
        source=source,
        inputs={k: by_var(v) if np.ndim(v) == 3 else [vec(v[:, k]) for k in range(v.shape[1])] for k, v in data.items()},
        z=vec(spm.z),
        df=[float(spm.df[0]), float(spm.df[1])],
        fwhm=float(spm.fwhm),
        resels=[float(spm.resels[0]), float(spm.resels[1])],
        rft=dict(alpha=alpha, threshold=float(ti.zstar), clusters=rft_clusters(ti)),
    )
    if perm:
        if design == "hotelling2":
            n = data["a"].shape[0] + data["b"].shape[0]
            total = math.comb(n, data["a"].shape[0])
            permuter = SplitBySize(data["a"], data["b"])
        else:
            y = data["y"] - (0 if data.get("mu") is None else data["mu"]) if design == "hotelling1" else data["a"] - data["b"]
            total = 2 ** y.shape[0]
            permuter = LegFlips(y)
        if total > 10_000:
            # Monte-Carlo only: spm1d draws from numpy's global generator, so only the
            # distribution compares; not stored (gaitkit's seeded sample is checked
            # for stability in the Rust tests instead).
            cases.append(case)
            print(f"{name}: RFT only ({total} permutations)", file=sys.stderr, flush=True)
            return
        iterations = -1
        res = np_result(npstats._get_snpm("T2", permuter), alpha, iterations)
        res["scheme"] = "exchangeable"
        if design == "hotelling2" and data["a"].shape[0] == data["b"].shape[0] and iterations == -1:
            plain = np_result(spm1d.stats.nonparam.hotellings2(data["a"], data["b"]), alpha, -1)
            assert plain["threshold"] == res["threshold"], (plain, res)
            assert [c["p"] for c in plain["clusters"]] == [c["p"] for c in res["clusters"]]
            res["spm1d_unmodified_equal"] = True
        case["permutation"] = res
    cases.append(case)
    print(f"{name}: T2* = {ti.zstar:.4f}, {len(ti.clusters)} clusters", file=sys.stderr, flush=True)


# ------------------------------------------------------------------ spm1d's own data sets
np.random.seed(0)
D = spm1d.data.mv1d.hotellings2.Besier2009muscleforces()
add("besier2009_muscleforces", "hotelling2", "spm1d.data.mv1d.hotellings2.Besier2009muscleforces",
    dict(a=r6(D.YA), b=r6(D.YB)), perm=False)
D = spm1d.data.mv1d.hotellings_paired.Neptune1999kneekin()
add("neptune1999_kneekin", "hotelling_paired", "spm1d.data.mv1d.hotellings_paired.Neptune1999kneekin",
    dict(a=r6(D.YA), b=r6(D.YB)))
D = spm1d.data.mv1d.hotellings_paired.Pataky2014cop()
add("pataky2014_cop", "hotelling_paired", "spm1d.data.mv1d.hotellings_paired.Pataky2014cop",
    dict(a=r6(D.YA), b=r6(D.YB)))
add("pataky2014_cop_onesample_mu", "hotelling1", "Pataky2014cop condition A against the mean of condition B",
    dict(y=r6(D.YA), mu=r6(D.YB.mean(axis=0))))


# ------------------------------------------------------------------ small synthetic cases
def smooth(n, q, p, fwhm):
    from scipy.ndimage import gaussian_filter1d
    pad = int(3 * fwhm)
    z = rng.standard_normal((n, q + 2 * pad, p))
    y = gaussian_filter1d(z, fwhm / math.sqrt(8 * math.log(2)), axis=1, mode="wrap")[:, pad:pad + q, :]
    return y / y.std()


def bump(c, w, q=101):
    return np.exp(-0.5 * ((np.arange(q) - c) / w) ** 2)


mix = np.array([[1.0, 0.6], [0.0, 0.8]])  # correlated variables
e = np.stack([30 * bump(40, 8), 20 * bump(40, 8)], axis=1)
add("synthetic_two_equal_6_6", "hotelling2", "numpy default_rng(SEED)",
    dict(a=r6(5 * smooth(6, 101, 2, 12) @ mix + e), b=r6(5 * smooth(6, 101, 2, 12) @ mix)))
add("synthetic_two_unequal_5_8", "hotelling2", "numpy default_rng(SEED)",
    dict(a=r6(5 * smooth(5, 101, 2, 10) @ mix + 0.8 * e), b=r6(5 * smooth(8, 101, 2, 10) @ mix)))
e3 = np.stack([25 * bump(70, 6), -15 * bump(70, 6), 10 * bump(20, 5)], axis=1)
add("synthetic_one_12_p3", "hotelling1", "numpy default_rng(SEED)",
    dict(y=r6(4 * smooth(12, 101, 3, 8) + 0.25 * e3)))
add("synthetic_paired_9_rough", "hotelling_paired", "numpy default_rng(SEED)",
    dict(a=r6(3 * smooth(9, 101, 2, 3) @ mix + 0.2 * e), b=r6(3 * smooth(9, 101, 2, 3) @ mix)))


# ------------------------------------------------------------------ shipped samples
def leg_curves(kin, key_cols):
    out = {}
    trial_keys = [c for c in ("condition", "trial") if c in kin.columns]
    for key, leg in kin.groupby(key_cols, sort=False):
        trials = []
        for _, tr in leg.groupby(trial_keys, sort=False):
            tr = tr.sort_values("cycle_pct")
            x = tr["cycle_pct"].to_numpy(float)
            trials.append(np.stack([s * np.interp(GRID, x, tr[c].to_numpy(float)) for _, c, s in VARS], axis=1))
        out[key] = np.mean(trials, axis=0)
    return out


def load(folder):
    legs = pd.read_csv(folder / "legs.csv", dtype=str, keep_default_na=False)
    kin = pd.read_csv(folder / "kinematics.csv", dtype={"patient_id": str, "side": str, "visit_date": str, "condition": str})
    key_cols = ["patient_id", "side", "visit_date"] + (["condition"] if "condition" in kin.columns else [])
    curves = leg_curves(kin, key_cols)
    out = []
    for _, r in legs.iterrows():
        key = tuple(r[c] for c in key_cols)
        if key in curves and r["involved"].strip().lower() == "true":
            out.append(dict(key=key, group=r["diagnosis"].strip().lower(), curves=curves[key]))
    return out


legs = load(ROOT / "data/sample")
A = r6([l["curves"] for l in legs if l["group"] == "hemiplegia"])
B = r6([l["curves"] for l in legs if l["group"] == "diplegia"])
add("sample_hemiplegia_vs_diplegia", "hotelling2", "data/sample, involved legs, hip_internal_rotation + pelvic_retraction",
    dict(a=A, b=B))
add("sample_hemiplegia_onesample", "hotelling1", "data/sample, involved hemiplegic legs against 0", dict(y=A))
paired = load(ROOT / "data/sample-paired")
for g in ("hemiplegia", "diplegia"):
    by = {}
    for l in paired:
        if l["group"] == g:
            by.setdefault(l["key"][:3], {})[l["key"][3]] = l["curves"]
    pairs = [(d["barefoot"], d["afo"]) for d in by.values() if "barefoot" in d and "afo" in d]
    add(f"sample_paired_{g}_barefoot_afo", "hotelling_paired",
        f"data/sample-paired, involved {g} legs, barefoot vs afo",
        dict(a=r6([p[0] for p in pairs]), b=r6([p[1] for p in pairs])))

out = dict(
    generator="tests/reference/spm_hotelling_reference.py",
    versions=dict(python=platform.python_version(), numpy=np.__version__, scipy=scipy.__version__, spm1d="0.4.55",
                  pandas=pd.__version__),
    seed=SEED,
    cases=cases,
)
(HERE / "spm_hotelling_expected.json").write_text(json.dumps(out, separators=(",", ":")) + "\n")
print(f"wrote {len(cases)} cases", file=sys.stderr)
