"""Writes the small cohort fixture used by the CLI tests (legs.csv, kinematics.csv).

Each leg is designed to sit at one criterion's boundary; see the comments per row.
Run once: python3 make_fixture.py  (values are analytic, no randomness).
"""
import csv
import math

LEGS = [
    # patient, side, diagnosis, involved, visit, age, mass, full, walker, mg, botox, casting, surgery
    ("H1", "R", "hemiplegia", "true", "2005-03-10", 12.1, 40.2, "yes", "yes", "true", "", "", "false"),   # in
    ("H1", "L", "hemiplegia", "false", "2005-03-10", 12.1, 40.2, "yes", "yes", "false", "", "", "false"),  # out: involved
    ("H2", "L", "Hemiplegia", "1", "2005-04-01", 9.5, 30.0, "1", "1", "1", "", "", "0"),                  # out: pf 4.9 at IC
    ("H2", "R", "Hemiplegia", "0", "2005-04-01", 9.5, 30.0, "1", "1", "0", "", "", "0"),                  # out: involved
    ("H3", "R", "HEMIPLEGIA", "TRUE", "2005-05-20", 14.0, 50.5, "TRUE", "TRUE", "TRUE", "", "", "FALSE"),  # in: pf exactly 5.0
    ("H3", "L", "HEMIPLEGIA", "FALSE", "2005-05-20", 14.0, 50.5, "TRUE", "TRUE", "FALSE", "", "", "FALSE"),  # out: involved
    ("D1", "L", "diplegia", "yes", "2005-06-15", 10.0, 32.0, "yes", "yes", "yes", "", "", "no"),  # in (one trial on a 2 % grid)
    ("D1", "R", "diplegia", "yes", "2005-06-15", 10.0, 32.0, "yes", "yes", "yes", "", "", "no"),  # in
    ("D2", "L", "diplegia", "yes", "2005-06-15", 11.0, 35.0, "yes", "yes", "yes", "2004-12-15", "", "no"),  # in: botox exactly 6 months before
    ("D2", "R", "diplegia", "yes", "2005-06-15", 11.0, 35.0, "yes", "yes", "yes", "2004-12-16", "", "no"),  # out: botox one day later
    ("D3", "R", "diplegia", "yes", "2005-07-01", 13.0, 45.0, "yes", "yes", "yes", "", "2005-01-01", "yes"),  # out: casting (and surgery): counted once, under casting
    ("D3", "L", "diplegia", "yes", "2005-07-01", 13.0, 45.0, "yes", "yes", "yes", "", "", "yes"),  # out: previous surgery
    ("D4", "R", "diplegia", "yes", "2005-07-02", 8.0, 25.0, "no", "yes", "yes", "", "", "no"),  # out: no full gait analysis (no kinematics)
    ("D4", "L", "diplegia", "yes", "2005-07-02", 8.0, 25.0, "no", "yes", "yes", "", "", "no"),  # out: no full gait analysis
    ("X1", "R", "idiopathic toe walking", "yes", "2005-07-03", 7.0, 22.0, "yes", "yes", "yes", "", "", "no"),  # out: diagnosis
    ("X1", "L", "idiopathic toe walking", "yes", "2005-07-03", 7.0, 22.0, "yes", "yes", "yes", "", "", "no"),  # out: diagnosis
    ("D5", "L", "diplegia", "yes", "2005-08-01", 12.0, 38.0, "yes", "yes", "no", "", "", "no"),  # out: no MG activity in terminal swing
    ("D5", "R", "diplegia", "yes", "2005-08-01", 12.0, 38.0, "yes", "yes", "yes", "2005-09-01", "", "no"),  # in: botox after the visit
    ("D6", "R", "diplegia", "yes", "2005-08-31", 15.0, 55.0, "yes", "yes", "yes", "2005-02-28", "", "no"),  # in: month-end clamping
    ("D6", "L", "diplegia", "no", "2005-08-31", 15.0, 55.0, "yes", "yes", "yes", "", "", "no"),  # out: involved
]

HEADER = ["patient_id", "side", "diagnosis", "involved", "visit_date", "age_years", "body_mass_kg",
          "full_gait_analysis", "independent_walker", "mg_terminal_swing", "last_botox_date",
          "last_casting_date", "previous_surgery"]

# Plantarflexion at initial contact (deg) per trial, for the legs that have kinematics.
PF_IC = {
    ("H1", "R"): (12.0, 14.0),
    ("H2", "L"): (4.9, 4.9),
    ("H3", "R"): (4.8, 5.2),   # mean exactly 5.0 up to rounding: in
    ("D1", "L"): (8.0, 10.0),
    ("D1", "R"): (9.0, 9.0),
    ("D2", "L"): (6.0, 7.0),
    ("D2", "R"): (6.0, 7.0),
    ("D3", "R"): (10.0, 11.0),
    ("D3", "L"): (10.0, 11.0),
    ("D5", "L"): (7.0, 7.0),
    ("D5", "R"): (7.0, 9.0),
    ("D6", "R"): (20.0, 22.0),
}

ANGLES = ["pelvis_tilt", "pelvis_obliquity", "pelvis_rotation", "hip_flexion", "hip_adduction",
          "hip_rotation", "knee_flexion", "ankle_dorsiflexion", "foot_progression"]


def curves(i, trial, pf0, c):
    """Smooth curves of cycle percentage c (Plug-in Gait signs)."""
    s = math.sin(2 * math.pi * c / 100)
    h = math.sin(math.pi * c / 100)
    return {
        "pelvis_tilt": 10 + i * 0.5 + 2 * s,
        "pelvis_obliquity": 3 * s,
        "pelvis_rotation": -2 - 0.7 * i + 5 * s + trial,
        "hip_flexion": 35 - 40 * c / 100 + i,
        "hip_adduction": 4 * s,
        "hip_rotation": 3 + 0.9 * i + 4 * s - trial,
        "knee_flexion": 15 + 40 * h * h + i,
        "ankle_dorsiflexion": -pf0 + 12 * h,
        "foot_progression": -5 + 0.3 * i + s,
        "ankle_moment": 1.2 * h,
        "ankle_power": 2.5 * s,
    }


def main():
    with open("legs.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(HEADER)
        w.writerows(LEGS)
    visits = {(p, s): v for p, s, _, _, v, *_ in LEGS}
    with open("kinematics.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["patient_id", "side", "visit_date", "trial", "cycle_pct", "foot_off_pct"]
                   + ANGLES + ["ankle_moment", "ankle_power"])
        for i, ((p, s), pfs) in enumerate(PF_IC.items()):
            for trial, pf0 in enumerate(pfs, start=1):
                step = 2 if (p, s, trial) == ("D1", "L", 2) else 1
                foot_off = 60 if trial == 1 else 62
                for c in range(0, 101, step):
                    v = curves(i, trial, pf0, c)
                    row = [p, s, visits[(p, s)], trial, c, foot_off] + [repr(round(v[a], 10)) for a in ANGLES]
                    # D3 L has no kinetics in trial 2: empty cells are allowed there.
                    if (p, s, trial) == ("D3", "L", 2):
                        row += ["", ""]
                    else:
                        row += [repr(round(v["ankle_moment"], 10)), repr(round(v["ankle_power"], 10))]
                    w.writerow(row)


if __name__ == "__main__":
    main()
