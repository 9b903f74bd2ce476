"""Writes the study-design fixture used by `crates/gaitkit/tests/cli/study.rs` (legs.csv,
kinematics.csv). SYNTHETIC — NOT PATIENT DATA.

Run once from this directory: python3 make_fixture.py (numpy, seeded; the CSVs are
committed, so the tests never run Python). What each leg is for:

* hemiplegia H01–H08: the involved leg (R, involved = true) and the other leg (L,
  involved = false), each barefoot and with an ankle-foot orthosis (afo) at the first
  visit: condition pairs, and left–right pairs in each condition.
* diplegia D01–D06: both legs involved (left_right lists them as unmatched), barefoot
  and afo at the first visit.
* The afo trials differ strongly from the barefoot ones (ankle +12° dorsiflexion,
  knee −6°, hip rotation −5°, pelvic rotation +4°): pooling the two conditions would
  change every number.
* Only one condition: H07 L (barefoot only), D06 R (afo only) — unmatched in the
  condition pairs.
* Second visit (both conditions): H01 R, H02 R, H03 R, H04 R, H05 R, D01 L, D02 L,
  D03 L, D04 L, D05 L; H06 R a second visit barefoot only (its afo leg has one
  visit; its second-visit barefoot leg has no afo pair); H05 R a third visit
  barefoot only (the middle visit is neither first nor last).
* Empty kinetics: H08 L afo has no ankle_moment over 30–40 % in every trial (its
  ankle_moment@stance is missing: left out).
* Trials: two per leg, one on a 5 % grid, one on a 4 % grid, with different toe-off
  (the leg's toe-off is their mean; trials are resampled onto 0..100 %).
"""
import numpy as np

rng = np.random.default_rng(20261216)
V1, V2, V3 = "2024-03-05", "2025-03-11", "2026-02-17"

legs = []  # (patient, side, diagnosis, involved, visit, condition, age, mass)


def add(p, side, dx, inv, visit, conds, age, mass):
    for c in conds:
        legs.append((p, side, dx, inv, visit, c, age, mass))


both = ("barefoot", "afo")
for i in range(1, 9):
    p = f"H{i:02d}"
    age, mass = round(6 + 0.9 * i, 1), round(20 + 3.1 * i, 1)
    add(p, "R", "hemiplegia", "true", V1, both, age, mass)
    add(p, "L", "hemiplegia", "false", V1, ("barefoot",) if p == "H07" else both, age, mass)
for p in ("H01", "H02", "H03", "H04", "H05"):
    add(p, "R", "hemiplegia", "true", V2, both, 99.0, 99.0)
add("H06", "R", "hemiplegia", "true", V2, ("barefoot",), 99.0, 99.0)
add("H05", "R", "hemiplegia", "true", V3, ("barefoot",), 99.0, 99.0)
for i in range(1, 7):
    p = f"D{i:02d}"
    age, mass = round(7 + 1.1 * i, 1), round(22 + 2.7 * i, 1)
    add(p, "L", "diplegia", "true", V1, both, age, mass)
    add(p, "R", "diplegia", "true", V1, ("afo",) if p == "D06" else both, age, mass)
for p in ("D01", "D02", "D03", "D04", "D05"):
    add(p, "L", "diplegia", "true", V2, both, 99.0, 99.0)
# second-visit ages/masses: one year older
legs = [(p, s, dx, inv, v, c,
         *( (a, m) if v == V1 else (round(next(x[6] for x in legs if x[0] == p and x[4] == V1) + (1.0 if v == V2 else 2.0), 1),
                                      round(next(x[7] for x in legs if x[0] == p and x[4] == V1) + (2.0 if v == V2 else 4.0), 1))))
        for (p, s, dx, inv, v, c, a, m) in legs]

SHIFT = {  # afo − barefoot, Plug-in Gait signs
    "ankle_dorsiflexion": 12.0, "knee_flexion": -6.0, "hip_rotation": -5.0,
    "pelvis_rotation": 4.0, "ankle_moment": -0.25,
}

SPREAD = {  # leg-to-leg spread of the afo effect (fraction of it): some pairs cross zero
    "ankle_dorsiflexion": 0.3, "knee_flexion": 0.9, "hip_rotation": 0.8,
    "pelvis_rotation": 0.6, "ankle_moment": 0.5,
}

with open("legs.csv", "w") as f:
    f.write("patient_id,side,diagnosis,involved,visit_date,condition,age_years,body_mass_kg\n")
    for p, s, dx, inv, v, c, a, m in legs:
        f.write(f"{p},{s},{dx},{inv},{v},{c},{a},{m}\n")

rows = []
# per-leg (patient, side, visit) personal offsets, shared by both conditions
person = {}
for p, s, dx, inv, v, c, a, m in legs:
    key = (p, s, v)
    if key not in person:
        person[key] = {
            "ankle_dorsiflexion": rng.normal(-8 if dx == "hemiplegia" else -3, 4),
            "knee_flexion": rng.normal(10 if dx == "hemiplegia" else 22, 5),
            "hip_rotation": rng.normal(2 if inv == "true" else -2, 4),
            "pelvis_rotation": rng.normal(-3 if inv == "true" else 3, 3),
            "ankle_moment": rng.normal(0.9, 0.15),
            "foot_off": rng.uniform(56, 64),
        }
for p, s, dx, inv, v, c, a, m in legs:
    base = person[(p, s, v)]
    # condition effect: large, with a leg-specific part so the paired tests vary
    eff = {k: (SHIFT[k] + rng.normal(0, abs(SHIFT[k]) * SPREAD[k])) if c == "afo" else 0.0
           for k in SHIFT}
    for trial, step in ((1, 5), (2, 4)):
        foot_off = round(base["foot_off"] + (-0.6 if trial == 1 else 0.8) + (1.5 if c == "afo" else 0.0), 1)
        pct = np.arange(0, 101, step, dtype=float)
        ph = 2 * np.pi * pct / 100
        noise = lambda sd: rng.normal(0, sd, pct.size)
        cols = {
            "ankle_dorsiflexion": base["ankle_dorsiflexion"] + eff["ankle_dorsiflexion"] + 6 * np.sin(ph) + noise(0.8),
            "knee_flexion": base["knee_flexion"] + eff["knee_flexion"] + 25 * (1 - np.cos(ph)) / 2 + noise(0.8),
            "hip_rotation": base["hip_rotation"] + eff["hip_rotation"] + 3 * np.cos(ph) + noise(0.8),
            "pelvis_rotation": base["pelvis_rotation"] + eff["pelvis_rotation"] + 4 * np.sin(ph) + noise(0.6),
            "ankle_moment": np.where(pct <= foot_off,
                                     (base["ankle_moment"] + eff["ankle_moment"]) * np.sin(np.pi * pct / foot_off).clip(0),
                                     0.0) + noise(0.02),
        }
        for j, x in enumerate(pct):
            moment = f"{cols['ankle_moment'][j]:.6f}"
            if (p, s, v, c) == ("H08", "L", V1, "afo") and 30 <= x <= 40:
                moment = ""
            rows.append(f"{p},{s},{v},{c},{trial},{x:g},{foot_off},"
                        f"{cols['ankle_dorsiflexion'][j]:.6f},{cols['knee_flexion'][j]:.6f},"
                        f"{cols['hip_rotation'][j]:.6f},{cols['pelvis_rotation'][j]:.6f},{moment}")

with open("kinematics.csv", "w") as f:
    f.write("patient_id,side,visit_date,condition,trial,cycle_pct,foot_off_pct,"
            "ankle_dorsiflexion,knee_flexion,hip_rotation,pelvis_rotation,ankle_moment\n")
    for r in rows:
        f.write(r + "\n")
print(len(legs), "leg-condition rows,", len(rows), "kinematics rows")
