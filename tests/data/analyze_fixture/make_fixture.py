"""Writes the analysis fixture used by `crates/gaitkit/tests/cli/analyze.rs` and `crates/gaitkit/tests/cli/curves.rs`
(legs.csv, kinematics.csv). SYNTHETIC — NOT PATIENT DATA.

Run once from this directory: python3 make_fixture.py (numpy, seeded; the CSVs are
committed, so the tests never run Python).

Design (what each statistic needs):
* hemiplegia: 18 patients H01..H18, one involved leg each (their other leg is
  uninvolved, without kinematics, and removed by `involved`). 18 legs, no patient with two legs.
* diplegia: 11 patients D01..D11. D01..D06 contribute both legs (6 patients with two
  legs); D07..D11 contribute one leg each, their other leg fails one criterion each
  (mg_terminal_swing false, plantarflexion at initial contact 2 deg, botulinum toxin
  3 months before, casting 8 months before, previous surgery). 17 legs.
* athetosis: A01, A02, one leg each, otherwise eligible: removed by `diagnosis` by
  default, a two-leg group for the not-computable tests (`--diagnoses`).
* X01: full_gait_analysis false and no kinematics (removed before any criterion that
  needs them).
* H05's leg has empty ankle_moment / ankle_power in every trial (left out of the
  kinetics tests); H06's leg has them empty in trial 2 only (averaged over trials 1
  and 3). D02 L trial 3 is sampled on a 2 % grid (resampled to 1 %).
* pelvis_obliquity is 2.0 deg everywhere (a constant variable for the zero-variance
  tests).
The groups differ by design in knee flexion around 72 % of the cycle and in
plantarflexion around 82 % (swing), so the pointwise curves have stretches.
Every included leg has three trials with toe-off between about 55 and 65 % (one
decimal, so stance ends at the whole percent below toe-off).
"""
import csv

import numpy as np

rng = np.random.default_rng(20080301)

HEADER = ["patient_id", "side", "diagnosis", "involved", "visit_date", "age_years", "body_mass_kg",
          "full_gait_analysis", "independent_walker", "mg_terminal_swing", "last_botox_date",
          "last_casting_date", "previous_surgery"]
KIN_HEADER = ["patient_id", "side", "visit_date", "trial", "cycle_pct", "foot_off_pct",
              "pelvis_tilt", "pelvis_obliquity", "pelvis_rotation", "hip_flexion", "hip_adduction",
              "hip_rotation", "knee_flexion", "ankle_dorsiflexion", "foot_progression",
              "ankle_moment", "ankle_power"]


def leg_row(pid, side, diagnosis, involved, visit, age, mass, full="yes", mg="yes", botox="",
            casting="", surgery="no"):
    return [pid, side, diagnosis, involved, visit, f"{age:.1f}", f"{mass:.1f}", full, "yes", mg,
            botox, casting, surgery]


def leg_design(group):
    """Leg-level parameters (deg), drawn per leg; the groups differ on average."""
    hemi = group == "hemiplegia"
    pf = max(7.0, rng.normal(12.0 if hemi else 9.0, 4.0))
    return {
        "pf": pf,
        "pf_shape": rng.normal(14.0, 2.0),
        "retraction": 0.5 * pf + rng.normal(0.0, 2.5),
        "hip_rot": 0.35 * pf + rng.normal(1.0 if hemi else 4.0, 3.0),
        "tilt": rng.normal(11.0 if hemi else 15.0, 3.0),
        "hip_flex": rng.normal(38.0 if hemi else 45.0, 4.0),
        "knee": rng.normal(10.0, 4.0),
        "knee_peak": rng.normal(35.0 if hemi else 48.0, 5.0),
        "swing_pf": rng.normal(8.0 if hemi else 2.0, 3.0),
        "fpa": rng.normal(-6.0 if hemi else 1.0, 5.0),
        "moment": rng.normal(1.25 if hemi else 1.05, 0.15),
        "power": rng.normal(2.4 if hemi else 1.8, 0.4),
        "foot_off": rng.uniform(57.0, 63.0),
    }


def sample(d, trial_offset, c, foot_off):
    """Plug-in Gait signs; c = cycle %."""
    s = np.sin(2 * np.pi * c / 100)
    h = np.sin(np.pi * c / 100)
    st = np.sin(np.pi * min(c, foot_off) / foot_off) if c <= foot_off else 0.0
    return {
        "pelvis_tilt": d["tilt"] + 2.0 * np.sin(4 * np.pi * c / 100) + trial_offset,
        "pelvis_obliquity": 2.0,
        "pelvis_rotation": -d["retraction"] + 4.0 * np.cos(2 * np.pi * c / 100) + trial_offset,
        "hip_flexion": d["hip_flex"] - 45.0 * c / 100 + 10.0 * h * h + trial_offset,
        "hip_adduction": 5.0 * s,
        "hip_rotation": d["hip_rot"] + 3.0 * np.cos(2 * np.pi * c / 100) - trial_offset,
        "knee_flexion": d["knee"] + d["knee_peak"] * np.exp(-(((c - 72.0) / 12.0) ** 2))
        + 8.0 * s * s + trial_offset,
        "ankle_dorsiflexion": -d["pf"] + d["pf_shape"] * h * h - 3.0 * s
        - d["swing_pf"] * np.exp(-(((c - 82.0) / 8.0) ** 2)) + trial_offset,
        "foot_progression": d["fpa"] + 2.0 * s + trial_offset,
        "ankle_moment": d["moment"] * st,
        "ankle_power": d["power"] * st * np.cos(np.pi * min(c, foot_off) / foot_off),
    }


def main():
    legs = []
    kin = []
    day = 0

    def visit():
        nonlocal day
        day += 9
        return str(np.datetime64("2004-01-05") + np.timedelta64(day, "D"))

    def add_kinematics(pid, side, v, group, d, empty_kinetics=(), coarse_trial=None):
        for trial in (1, 2, 3):
            offset = rng.normal(0.0, 0.6)
            foot_off = round(d["foot_off"] + rng.normal(0.0, 1.0), 1)
            step = 2 if trial == coarse_trial else 1
            for c in range(0, 101, step):
                vals = sample(d, offset, c, foot_off)
                row = [pid, side, v, trial, c, f"{foot_off:.1f}"]
                for col in KIN_HEADER[6:]:
                    if col in ("ankle_moment", "ankle_power") and trial in empty_kinetics:
                        row.append("")
                    else:
                        row.append(repr(round(float(vals[col]), 6)))
                kin.append(row)

    for i in range(1, 19):
        pid = f"H{i:02d}"
        v = visit()
        age, mass = rng.uniform(5, 16), rng.uniform(18, 60)
        inv = "R" if i % 3 else "L"
        other = "L" if inv == "R" else "R"
        d = leg_design("hemiplegia")
        empty = (1, 2, 3) if i == 5 else (2,) if i == 6 else ()
        legs.append(leg_row(pid, inv, "hemiplegia", "true", v, age, mass))
        add_kinematics(pid, inv, v, "hemiplegia", d, empty_kinetics=empty)
        # The uninvolved leg has no kinematics: it is removed (involved) before any
        # criterion that needs them.
        legs.append(leg_row(pid, other, "hemiplegia", "false", v, age, mass))

    failing = {
        7: dict(mg="no"),
        8: dict(pf=2.0),
        9: dict(botox="months:3"),
        10: dict(casting="months:8"),
        11: dict(surgery="yes"),
    }
    for i in range(1, 12):
        pid = f"D{i:02d}"
        v = visit()
        age, mass = rng.uniform(5, 16), rng.uniform(18, 60)
        vd = np.datetime64(v)
        for side in ("L", "R"):
            d = leg_design("diplegia")
            kw = {}
            if side == "R" and i in failing:
                f = failing[i]
                if "pf" in f:
                    d["pf"] = f["pf"]
                if "mg" in f:
                    kw["mg"] = f["mg"]
                if "surgery" in f:
                    kw["surgery"] = f["surgery"]
                if "botox" in f:
                    kw["botox"] = str(vd - np.timedelta64(91, "D"))
                if "casting" in f:
                    kw["casting"] = str(vd - np.timedelta64(243, "D"))
            legs.append(leg_row(pid, side, "diplegia", "yes", v, age, mass, **kw))
            coarse = 3 if (i, side) == (2, "L") else None
            add_kinematics(pid, side, v, "diplegia", d, coarse_trial=coarse)

    for i in (1, 2):
        pid = f"A{i:02d}"
        v = visit()
        age, mass = rng.uniform(5, 16), rng.uniform(18, 60)
        legs.append(leg_row(pid, "R", "Athetosis", "1", v, age, mass))
        add_kinematics(pid, "R", v, "athetosis", leg_design("diplegia"))

    legs.append(leg_row("X01", "L", "diplegia", "yes", visit(), 9.0, 30.0, full="no"))

    with open("legs.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(HEADER)
        w.writerows(legs)
    with open("kinematics.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(KIN_HEADER)
        w.writerows(kin)


if __name__ == "__main__":
    main()
