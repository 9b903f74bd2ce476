//! The per-cycle spatiotemporal table's columns (`gaitkit import-c3d
//! --spatiotemporal-out` writes it; the analysis averages it per leg).

/// The leg key columns every spatiotemporal table must have (and `condition` when the
/// legs table has one).
pub const KEY_COLUMNS: [&str; 3] = ["patient_id", "side", "visit_date"];

/// The columns naming the cycle: its kinematics trial, its file and its frames.
pub const CYCLE_COLUMNS: [&str; 4] = ["trial", "file", "start_frame", "end_frame"];

/// The parameter columns, one per spatiotemporal parameter (stride time, cadence,
/// foot off, opposite foot off and contact, step time, single and double support,
/// stride and step length, walking speed, step width), each named with its unit.
pub const PARAMETER_COLUMNS: [&str; 12] = [
    "stride_time_s",
    "cadence_steps_per_min",
    "foot_off_pct",
    "opposite_foot_off_pct",
    "opposite_foot_contact_pct",
    "step_time_s",
    "single_support_s",
    "double_support_s",
    "stride_length_m",
    "step_length_m",
    "walking_speed_m_s",
    "step_width_m",
];

/// The whole header, as written: [`KEY_COLUMNS`], [`CYCLE_COLUMNS`],
/// [`PARAMETER_COLUMNS`].
pub const HEADER: [&str; 19] = {
    let mut out = [""; 19];
    let mut i = 0;
    while i < 19 {
        out[i] = if i < 3 {
            KEY_COLUMNS[i]
        } else if i < 7 {
            CYCLE_COLUMNS[i - 3]
        } else {
            PARAMETER_COLUMNS[i - 7]
        };
        i += 1;
    }
    out
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_keys_cycle_parameters() {
        assert_eq!(HEADER[..3], KEY_COLUMNS);
        assert_eq!(HEADER[3..7], CYCLE_COLUMNS);
        assert_eq!(HEADER[7..], PARAMETER_COLUMNS);
    }
}
