//! What a written cohort holds: one `legs.csv` row per leg, and the README beside it.

use chrono::NaiveDate;

use crate::format::push_fixed;
use crate::model::push_date;
use crate::{SynthCohort, SynthLeg, TrialLayout};

fn push_bool(out: &mut Vec<u8>, b: bool) {
    out.extend_from_slice(if b { b"true" } else { b"false" });
}

fn push_opt_date(out: &mut Vec<u8>, d: Option<NaiveDate>) {
    if let Some(d) = d {
        push_date(out, d);
    }
}

/// One `legs.csv` row, in [`crate::LEGS_COLUMNS`] order.
pub(crate) fn push_leg_row(out: &mut Vec<u8>, leg: &SynthLeg) {
    out.extend_from_slice(leg.patient_id.as_bytes());
    out.push(b',');
    out.extend_from_slice(leg.side.letter().as_bytes());
    out.push(b',');
    out.extend_from_slice(leg.diagnosis.as_bytes());
    out.push(b',');
    push_bool(out, leg.involved);
    out.push(b',');
    push_date(out, leg.visit_date);
    out.push(b',');
    push_fixed(out, leg.age_years, 1);
    out.push(b',');
    push_fixed(out, leg.body_mass_kg, 1);
    out.push(b',');
    push_bool(out, leg.full_gait_analysis);
    out.push(b',');
    push_bool(out, leg.independent_walker);
    out.push(b',');
    push_bool(out, leg.mg_terminal_swing);
    out.push(b',');
    push_opt_date(out, leg.last_botox_date);
    out.push(b',');
    push_opt_date(out, leg.last_casting_date);
    out.push(b',');
    push_bool(out, leg.previous_surgery);
    out.push(b',');
    out.extend_from_slice(leg.expected.label().as_bytes());
    out.push(b'\n');
}

/// The README that goes beside a written cohort.
pub(crate) fn readme(cohort: &SynthCohort) -> String {
    use std::fmt::Write;
    let cfg = cohort.config();
    let f = cohort.designed_flow();
    let mut s = String::new();
    let _ = writeln!(s, "{}", crate::README_MARK);
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "Every child, leg and curve in this directory was drawn from a statistical model by"
    );
    let _ = writeln!(
        s,
        "`gaitkit synth` (gaitkit version {}). No value comes from a person.",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        s,
        "The model, its parameters and the design are documented in docs/sample-cohort.md."
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "seed:   {}", cfg.seed());
    let _ = writeln!(s, "scale:  {}", cfg.scale());
    let layout = match cfg.layout() {
        TrialLayout::Varied => {
            "varied (3-5 trials per leg, some on a 2 % grid, some without kinetics)"
        }
        TrialLayout::Uniform => "uniform (5 trials x 101 samples per leg)",
    };
    let _ = writeln!(s, "trials: {layout}");
    let _ = writeln!(
        s,
        "regenerate: gaitkit synth --out DIR --seed {} --scale {}",
        cfg.seed(),
        cfg.scale()
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "files:");
    let _ = writeln!(
        s,
        "  legs.csv        one row per leg per visit ({} rows); the last column,",
        f.legs_in
    );
    let _ = writeln!(
        s,
        "                  synth_expected, is the design's intent, not an input field"
    );
    let _ = writeln!(
        s,
        "  kinematics.csv  Plug-in Gait angles (deg), ankle moment (N.m/kg), ankle power"
    );
    let _ = writeln!(
        s,
        "                  (W/kg) over the gait cycle ({} rows)",
        cohort.kinematics_rows()
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "designed cohort flow (the study's default criteria, in order):"
    );
    let _ = writeln!(s, "  start: {} legs, {} patients", f.legs_in, f.patients_in);
    for (c, removed, left) in &f.steps {
        let _ = writeln!(
            s,
            "  {:<34} removed {:>5}  left {:>6}",
            gaitstats::Criteria::default().name(*c),
            removed,
            left
        );
    }
    let _ = writeln!(
        s,
        "  left: hemiplegia {} patients / {} legs; diplegia {} patients / {} legs",
        f.hemiplegia.0, f.hemiplegia.1, f.diplegia.0, f.diplegia.1
    );
    s
}
