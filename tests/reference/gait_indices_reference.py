"""Reference values of the gait indices of Baker et al. (2009) — Gait Variable Score,
Gait Profile Score per leg, overall GPS, Movement Analysis Profile — on the shipped
sample data/sample/ (SYNTHETIC — NOT PATIENT DATA), computed independently of gaitkit
with numpy only (the csv module of the standard library reads the files).

Baker R, McGinley JL, Schwartz MH, Beynon S, Rozumalski A, Graham HK, Tirosh O.
The Gait Profile Score and Movement Analysis Profile. Gait Posture 30 (2009) 265-269:

  GVS_i = sqrt( mean_t (x_i,t - xref_i,t)^2 )    over the normative samples t, per
                                                  gait cycle (trial) x
  GPS   = sqrt( mean_i GVS_i^2 )                  over the nine variables of a cycle
  a leg's GVS_i and GPS: the means over its cycles (Baker et al.: "the RMS difference
  between a specific gait trial and the averaged data"; Visual3D reports the same mean),
  and gps_ln the mean of ln GPS (as Visual3D prints beside it)
  overall GPS = the mean of every cycle's GPS of both legs (Visual3D's Overall_GPS)

  and, for continuity, the same scores of the leg's trial-averaged curve ("mean curve"):
  overall GPS of the mean curves = sqrt( mean of the 15 GVS^2 ), left pelvis (3) + both
  legs' hip, knee, ankle and foot progression (6+6)

Here: every trial of data/sample/kinematics.csv resampled linearly onto 0, 1, ..., 100 %
of the cycle (numpy.interp), a leg's curve the sample-by-sample mean of its trials, the
normal mean the Free-speed rows of the shipped Schwartz et al. (2008) table
(crates/gaitstats/data/normative/schwartz2008.csv), whose samples are 0, 2, ..., 100 %:
the leg's curve is taken at those samples (numpy.interp, exact there) - T = 51.

Also the SD over a leg's trials (ddof 1) at 50 % of the cycle and of its toe-off,
which the patient page draws as the mean +/- SD band.

Run from the workspace root: python3 tests/reference/gait_indices_reference.py
Writes tests/reference/gait_indices_expected.json (full precision; versions recorded).
"""
import csv
import json
import pathlib
import platform
from collections import defaultdict

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
KINEMATICS = ROOT / "data/sample/kinematics.csv"
NORMATIVE = ROOT / "crates/gaitstats/data/normative/schwartz2008.csv"
OUT = ROOT / "tests/reference/gait_indices_expected.json"
SPEED = "Free"

VARIABLES = [
    "pelvis_tilt",
    "pelvis_obliquity",
    "pelvis_rotation",
    "hip_flexion",
    "hip_adduction",
    "hip_rotation",
    "knee_flexion",
    "ankle_dorsiflexion",
    "foot_progression",
]
PELVIC = VARIABLES[:3]


def normal_means():
    knots = defaultdict(list)
    with open(NORMATIVE, newline="") as f:
        for row in csv.DictReader(f):
            if row["speed"] == SPEED and row["variable"] in VARIABLES:
                knots[row["variable"]].append(
                    (float(row["cycle_pct"]), float(row["mean_deg_or_unit"]))
                )
    out = {}
    for v in VARIABLES:
        k = np.array(sorted(knots[v]))
        out[v] = (k[:, 0], k[:, 1])
    return out


def leg_curves():
    """(patient, side, visit) -> {variable: curve on 0..100 %}."""
    trials = defaultdict(list)
    foot_off = {}
    with open(KINEMATICS, newline="") as f:
        for row in csv.DictReader(f):
            key = (row["patient_id"], row["side"], row["visit_date"], row["trial"])
            trials[key].append([float(row["cycle_pct"])] + [float(row[v]) for v in VARIABLES])
            foot_off[key] = float(row["foot_off_pct"])
    grid = np.arange(101, dtype=float)
    legs = defaultdict(list)
    toe = defaultdict(list)
    for (p, s, d, t), rows in trials.items():
        a = np.array(sorted(rows))
        legs[(p, s, d)].append(
            np.array([np.interp(grid, a[:, 0], a[:, 1 + i]) for i in range(len(VARIABLES))])
        )
        toe[(p, s, d)].append(foot_off[(p, s, d, t)])
    out = {}
    for k, v in legs.items():
        v = np.array(v)
        sd = np.std(v, axis=0, ddof=1) if len(v) > 1 else None
        toe_sd = float(np.std(toe[k], ddof=1)) if len(v) > 1 else None
        out[k] = (np.mean(v, axis=0), sd, toe_sd, v)
    return out


def scores(normal, curves):
    """The nine GVS of one set of curves (9 x 101) against the normal means."""
    gvs = []
    for i, v in enumerate(VARIABLES):
        pct, mean = normal[v]
        x = np.interp(pct, np.arange(101, dtype=float), curves[i])
        gvs.append(float(np.sqrt(np.mean((x - mean) ** 2))))
    return gvs


def main():
    normal = normal_means()
    legs = []
    gvs_by_leg = {}
    cycle_gps_by_leg = {}
    for (p, s, d), (curves, sd, toe_sd, trials) in sorted(leg_curves().items()):
        gvs = scores(normal, curves)
        gps = float(np.sqrt(np.mean(np.array(gvs) ** 2)))
        per_cycle = np.array([scores(normal, t) for t in trials])
        cycle_gps = np.sqrt(np.mean(per_cycle**2, axis=1))
        gvs_by_leg[(p, s, d)] = gvs
        cycle_gps_by_leg[(p, s, d)] = cycle_gps
        legs.append(
            {
                "patient_id": p,
                "side": s,
                "visit_date": d,
                "cycles": int(len(trials)),
                "gvs_deg": dict(zip(VARIABLES, map(float, per_cycle.mean(axis=0)))),
                "gps_deg": float(cycle_gps.mean()),
                "gps_ln_deg": float(np.log(cycle_gps).mean()),
                "gvs_mean_curve_deg": dict(zip(VARIABLES, gvs)),
                "gps_mean_curve_deg": gps,
                # SD over trials (ddof 1) at 50 % of the cycle, and of the toe-off:
                # what the patient page draws as the ± SD band.
                "sd_at_50pct_deg": None if sd is None else dict(zip(VARIABLES, map(float, sd[:, 50]))),
                "foot_off_sd_pct": toe_sd,
            }
        )
    visits = []
    for (p, s, d), left in sorted(gvs_by_leg.items()):
        if s != "L" or (p, "R", d) not in gvs_by_leg:
            continue
        right = gvs_by_leg[(p, "R", d)]
        fifteen = np.array(left + right[len(PELVIC):])
        both = np.concatenate([cycle_gps_by_leg[(p, "L", d)], cycle_gps_by_leg[(p, "R", d)]])
        visits.append(
            {
                "patient_id": p,
                "visit_date": d,
                "overall_gps_deg": float(both.mean()),
                "overall_gps_mean_curve_deg": float(np.sqrt(np.mean(fifteen**2))),
                "n_gvs": int(fifteen.size),
            }
        )
    OUT.write_text(
        json.dumps(
            {
                "source": "tests/reference/gait_indices_reference.py",
                "python": platform.python_version(),
                "numpy": np.__version__,
                "normative": f"{NORMATIVE.relative_to(ROOT)} speed {SPEED}",
                "kinematics": str(KINEMATICS.relative_to(ROOT)),
                "variables": VARIABLES,
                "legs": legs,
                "visits": visits,
            },
            indent=1,
        )
        + "\n"
    )
    print(f"wrote {OUT.relative_to(ROOT)}: {len(legs)} legs, {len(visits)} visits")


if __name__ == "__main__":
    main()
