//! The legs table's columns: one row per leg and visit (the clinic's export, the
//! synthesiser's `legs.csv`).

/// Every column of a legs table, in the order the tools write them: the leg's key,
/// its demographics, then the columns of the study's inclusion criteria.
pub const COLUMNS: [&str; 13] = [
    "patient_id",
    "side",
    "diagnosis",
    "involved",
    "visit_date",
    "age_years",
    "body_mass_kg",
    "full_gait_analysis",
    "independent_walker",
    "mg_terminal_swing",
    "last_botox_date",
    "last_casting_date",
    "previous_surgery",
];

/// Columns every legs table must have. The criterion columns are required only while
/// their criterion is on (checked by the cohort), the descriptive ones never.
pub const REQUIRED_COLUMNS: [&str; 4] = ["patient_id", "side", "diagnosis", "visit_date"];

/// [`COLUMNS`] followed by one more column (a writer's own, such as the
/// synthesiser's `synth_expected`).
pub const fn columns_with(extra: &'static str) -> [&'static str; 14] {
    let mut out = [extra; 14];
    let mut i = 0;
    while i < COLUMNS.len() {
        out[i] = COLUMNS[i];
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn required_columns_are_columns() {
        for c in REQUIRED_COLUMNS {
            assert!(COLUMNS.contains(&c), "{c}");
        }
        assert_eq!(columns_with("x")[..13], COLUMNS);
        assert_eq!(columns_with("x")[13], "x");
    }
}
