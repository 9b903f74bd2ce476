"""Reference values of the per-trial measures (`PARAMETER@WINDOW:MEASURE`) and of the
event-bounded windows, computed independently of gaitkit with numpy from the raw rows
of the shipped sample data/sample/kinematics.csv (SYNTHETIC - NOT PATIENT DATA).

Definitions (docs/parameters.md):
- each trial is resampled onto 0, 1, ..., 100 % of the cycle (np.interp on its
  cycle_pct; the sample has trials on a 1 % and on a 2 % grid); paper signs
  (ankle_plantarflexion = -ankle_dorsiflexion);
- a window placed at a foot off f: stance [0, f], swing [f, 100],
  early_swing [f, f + 0.5 (100 - f)], late_stance [0.5 f, f]; its samples are the whole
  percents ceil(start) .. floor(end);
- max, min, range (max - min), argmax, argmin (% of cycle of the first extreme) on each
  trial over the window at the trial's own foot off; foot_off: the trial's curve
  interpolated linearly at its foot off; a trial with a missing sample in its window
  gives no value; the leg's value is the mean over the trials that have one;
- mean (the default): the mean over the window at the leg's mean foot off of the
  trial-averaged curve (NaN-skipping mean over the trials at each sample).

Run from the workspace root with numpy installed:
    python3 tests/reference/measures_reference.py
Writes tests/reference/measures_expected.json (full precision; numpy version recorded).
"""
import csv
import json
import math
import pathlib
import platform
import warnings

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
KINEMATICS = ROOT / "data/sample/kinematics.csv"
OUT = HERE / "measures_expected.json"
GRID = np.arange(101, dtype=float)

# parameter -> (input column, sign)
PARAMETERS = {
    "knee_flexion": ("knee_flexion", 1.0),
    "ankle_plantarflexion": ("ankle_dorsiflexion", -1.0),
    "hip_flexion": ("hip_flexion", 1.0),
    "ankle_power": ("ankle_power", 1.0),
}


def window(name, f):
    if name == "stance":
        return 0.0, f
    if name == "swing":
        return f, 100.0
    if name == "early_swing":
        return f, f + 0.5 * (100.0 - f)
    if name == "late_stance":
        return 0.5 * f, f
    if name == "midstance":
        return 10.0, 30.0
    raise ValueError(name)


def samples(name, f):
    a, b = window(name, f)
    return np.arange(math.ceil(a), math.floor(b) + 1)


def trial_measure(curve, f, name, measure):
    if measure == "value":
        return float(np.interp(f, GRID, curve)) if np.isfinite(
            curve[[math.floor(f), math.ceil(f)]]).all() else None
    idx = samples(name, f)
    vals = curve[idx]
    if len(vals) == 0 or np.isnan(vals).any():
        return None
    return {
        "max": float(vals.max()),
        "min": float(vals.min()),
        "range": float(vals.max() - vals.min()),
        "argmax": float(idx[int(np.argmax(vals))]),
        "argmin": float(idx[int(np.argmin(vals))]),
    }[measure]


def read_trials():
    legs = {}
    with open(KINEMATICS, newline="") as fh:
        for row in csv.DictReader(fh):
            key = (row["patient_id"], row["side"], row["visit_date"])
            leg = legs.setdefault(key, {})
            tr = leg.setdefault(row["trial"], {"pct": [], "foot_off": float(row["foot_off_pct"]),
                                               "cols": {}})
            tr["pct"].append(float(row["cycle_pct"]))
            for col, _ in PARAMETERS.values():
                v = row[col]
                tr["cols"].setdefault(col, []).append(float(v) if v != "" else math.nan)
    return legs


def resample(tr, col):
    x = np.array(tr["pct"])
    y = np.array(tr["cols"][col])
    order = np.argsort(x)
    return np.interp(GRID, x[order], y[order])


def main():
    legs = read_trials()
    # The first twelve legs of the file (both grids, legs with empty kinetics) and
    # every fifteenth after.
    keys = list(legs)
    chosen = keys[:12] + keys[12::15]
    specs = [(w, m) for w in ("swing", "stance", "early_swing", "late_stance")
             for m in ("max", "min", "range", "argmax", "argmin")]
    specs.append(("foot_off", "value"))
    out = []
    for key in chosen:
        trials = list(legs[key].values())
        rec = {"patient_id": key[0], "side": key[1], "visit_date": key[2],
               "trials": len(trials), "values": {}}
        mean_f = float(np.mean([t["foot_off"] for t in trials]))
        for p, (col, sign) in PARAMETERS.items():
            curves = [sign * resample(t, col) for t in trials]
            for w, m in specs:
                vals = [trial_measure(c, t["foot_off"], w, m) for c, t in zip(curves, trials)]
                vals = [v for v in vals if v is not None]
                k = f"{p}@{w}" if m == "value" else f"{p}@{w}:{m}"
                rec["values"][k] = float(np.mean(vals)) if vals else None
            # mean: the trial-averaged curve over the window at the leg's mean foot off
            stacked = np.vstack(curves)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN samples stay NaN
                avg = np.nanmean(stacked, axis=0)
            for w in ("swing", "early_swing", "late_stance"):
                vals = avg[samples(w, mean_f)]
                rec["values"][f"{p}@{w}"] = None if np.isnan(vals).any() else float(vals.mean())
        out.append(rec)
    OUT.write_text(json.dumps({
        "source": "tests/reference/measures_reference.py",
        "numpy": np.__version__,
        "python": platform.python_version(),
        "legs": out,
    }, indent=1) + "\n")
    print(f"wrote {OUT} ({len(out)} legs)")


if __name__ == "__main__":
    main()
