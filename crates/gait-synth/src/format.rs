//! Fast, deterministic fixed-decimal formatting for the kinematics CSV.
//!
//! `write!("{:.4}")` goes through the general float formatter; at 5 M rows × 17 columns
//! that dominates the run. A value is instead rounded once to an integer count of
//! 10⁻ᵈ units (`f64::round`, exact and portable) and printed with `itoa`, so the same
//! value always gives the same bytes on every platform.

/// Append `value` with exactly `decimals` digits after the point (`decimals` ≤ 9).
///
/// Negative zero after rounding prints as `0.0000`, never `-0.0000`. `value` must be
/// finite and below 9·10¹⁸ / 10^`decimals` in magnitude (gait angles and kinetics are).
pub(crate) fn push_fixed(out: &mut Vec<u8>, value: f64, decimals: u32) {
    debug_assert!(value.is_finite());
    debug_assert!(decimals <= 9);
    let scale = 10_i64.pow(decimals);
    let units = (value * scale as f64).round() as i64;
    if units < 0 {
        out.push(b'-');
    }
    let units = units.unsigned_abs();
    let int = units / scale as u64;
    let frac = units % scale as u64;
    let mut buf = itoa::Buffer::new();
    out.extend_from_slice(buf.format(int).as_bytes());
    if decimals > 0 {
        out.push(b'.');
        let digits = buf.format(frac).as_bytes();
        for _ in digits.len()..decimals as usize {
            out.push(b'0');
        }
        out.extend_from_slice(digits);
    }
}

/// The value [`push_fixed`] prints, as an `f64` (what a reader parses back).
pub(crate) fn rounded(value: f64, decimals: u32) -> f64 {
    let scale = 10_i64.pow(decimals) as f64;
    (value * scale).round() / scale
}

/// Append an unsigned integer.
pub(crate) fn push_uint(out: &mut Vec<u8>, value: u64) {
    let mut buf = itoa::Buffer::new();
    out.extend_from_slice(buf.format(value).as_bytes());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixed(v: f64, d: u32) -> String {
        let mut out = Vec::new();
        push_fixed(&mut out, v, d);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn matches_std_formatting_away_from_ties() {
        // Expected strings: Rust's own `format!("{:.4}")` / `{:.2}` of the same values.
        for v in [
            0.0, 1.5, -1.5, 12.34567, -0.00004, -0.00006, 123.0001, -59.99999, 7.25,
        ] {
            assert_eq!(
                fixed(v, 4),
                format!("{v:.4}").replace("-0.0000", "0.0000"),
                "{v}"
            );
        }
        assert_eq!(fixed(60.456, 2), "60.46");
        assert_eq!(fixed(3.0, 0), "3");
    }

    #[test]
    fn negative_zero_is_plain_zero() {
        assert_eq!(fixed(-0.0, 4), "0.0000");
        assert_eq!(fixed(-0.00001, 4), "0.0000");
    }

    #[test]
    fn rounded_is_what_is_printed() {
        for v in [1.23456789, -7.77777, 0.00005, 59.995] {
            let printed: f64 = fixed(v, 4).parse().unwrap();
            assert!((printed - rounded(v, 4)).abs() < 1e-12, "{v}");
        }
    }
}
