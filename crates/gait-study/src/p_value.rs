//! How a p-value is written for reading: one function for every output (tables,
//! verdicts, the summary's explanation and the figures' panels).

/// The way [`format_p`] writes a p below 0.001 (at and above 0.001 every style
/// writes three decimals).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PStyle {
    /// `<0.001`: the tables, the verdicts and the summary's text.
    Threshold,
    /// Three significant digits in scientific notation (`1.23e-4`): the figures.
    Scientific,
}

/// `p` for reading in `style`: three decimals (`0.046`), or below 0.001 `<0.001`
/// ([`PStyle::Threshold`]) or `1.23e-4` ([`PStyle::Scientific`]). A NaN is written
/// `NaN` in both.
///
/// ```
/// use gait_study::p_value::{format_p, PStyle};
///
/// assert_eq!(format_p(0.04567, PStyle::Threshold), "0.046");
/// assert_eq!(format_p(0.0004, PStyle::Threshold), "<0.001");
/// assert_eq!(format_p(0.00012345, PStyle::Scientific), "1.23e-4");
/// ```
pub fn format_p(p: f64, style: PStyle) -> String {
    match style {
        PStyle::Threshold => {
            if p < 0.001 {
                "<0.001".into()
            } else {
                format!("{p:.3}")
            }
        }
        PStyle::Scientific => {
            if p >= 0.001 {
                format!("{p:.3}")
            } else {
                format!("{p:.2e}")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_styles_agree_from_a_thousandth_up() {
        for p in [0.001, 0.0123, 0.5, 1.0] {
            assert_eq!(
                format_p(p, PStyle::Threshold),
                format_p(p, PStyle::Scientific)
            );
        }
        assert_eq!(format_p(0.0123, PStyle::Threshold), "0.012");
        // The figures' style keeps the digits below a thousandth.
        assert_eq!(format_p(0.04567, PStyle::Scientific), "0.046");
        assert_eq!(format_p(0.001, PStyle::Scientific), "0.001");
        assert_eq!(format_p(0.00012345, PStyle::Scientific), "1.23e-4");
        assert_eq!(format_p(0.0, PStyle::Scientific), "0.00e0");
        assert_eq!(format_p(f64::NAN, PStyle::Threshold), "NaN");
        assert_eq!(format_p(f64::NAN, PStyle::Scientific), "NaN");
    }
}
