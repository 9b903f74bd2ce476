//! The CSV dialect of the two tables, read as labs save it: fields separated by `,`,
//! records ended by `\n`, `\r\n` or `\r` (one physical line is one record, so the row of
//! an error is the line a text editor or spreadsheet shows), blank lines skipped, a
//! UTF-8 byte-order mark ignored, RFC 4180 quoting (`"a,b"`, `""` for a quote) within
//! one line.
//!
//! Why a hand-written splitter rather than `csv`/`csv-core`: the tables never hold a
//! line break inside a field, so a record is a line; that gives exact row numbers for
//! CR-only files, an unclosed quote that is reported on its own row instead of
//! swallowing the rest of the file into one field, and lets the kinematics reader cut a
//! large file at any line end into pieces parsed in parallel.

use std::borrow::Cow;

/// A line splitter over a byte buffer; yields each line without its terminator.
pub(crate) struct Lines<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Lines<'a> {
    pub(crate) fn new(buf: &'a [u8]) -> Self {
        Lines { buf, pos: 0 }
    }

    /// Byte offset of the next line's start.
    pub(crate) fn offset(&self) -> usize {
        self.pos
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = &'a [u8];

    fn next(&mut self) -> Option<&'a [u8]> {
        if self.pos >= self.buf.len() {
            return None;
        }
        let rest = &self.buf[self.pos..];
        match memchr::memchr2(b'\n', b'\r', rest) {
            Some(i) => {
                let line = &rest[..i];
                let step = if rest[i] == b'\r' && rest.get(i + 1) == Some(&b'\n') {
                    2
                } else {
                    1
                };
                self.pos += i + step;
                Some(line)
            }
            None => {
                self.pos = self.buf.len();
                Some(rest)
            }
        }
    }
}

/// The end of the last complete line of `buf` (just past its terminator), when more
/// bytes may follow (a `\r` at the very end may be the first half of `\r\n`).
pub(crate) fn complete_prefix(buf: &[u8]) -> usize {
    if buf.len() < 2 {
        return 0;
    }
    match memchr::memrchr2(b'\n', b'\r', &buf[..buf.len() - 1]) {
        Some(p) if buf[p] == b'\r' && buf[p + 1] == b'\n' => p + 2,
        Some(p) => p + 1,
        None => 0,
    }
}

/// The start of the line that ends at `end` (`end` is just past a terminator, or the
/// buffer's end), and that line without its terminator.
pub(crate) fn line_before(buf: &[u8], end: usize) -> (usize, &[u8]) {
    let mut e = end;
    if e > 0 && buf[e - 1] == b'\n' {
        e -= 1;
        if e > 0 && buf[e - 1] == b'\r' {
            e -= 1;
        }
    } else if e > 0 && buf[e - 1] == b'\r' {
        e -= 1;
    }
    let start = memchr::memrchr2(b'\n', b'\r', &buf[..e]).map_or(0, |p| p + 1);
    (start, &buf[start..e])
}

/// Whether a line holds nothing but blanks (a blank line is skipped).
pub(crate) fn is_blank(line: &[u8]) -> bool {
    line.iter().all(|b| matches!(b, b' ' | b'\t'))
}

/// Why a line could not be split into fields; `field` is 0-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SplitError {
    /// A quoted field whose closing quote is not on the same line.
    UnclosedQuote { field: usize },
    /// Something other than `,` or the line end after a closing quote.
    AfterQuote { field: usize },
}

impl SplitError {
    /// The 0-based field it is in.
    pub(crate) fn field(self) -> usize {
        match self {
            SplitError::UnclosedQuote { field } | SplitError::AfterQuote { field } => field,
        }
    }

    /// What to tell the user (never the line's text).
    pub(crate) fn reason(self) -> &'static str {
        match self {
            SplitError::UnclosedQuote { .. } => {
                "a quote opened in this field is not closed on this row (quotes must close on the row they open; fields cannot span lines)"
            }
            SplitError::AfterQuote { .. } => {
                "text after the closing quote of this field (expected `,` or the end of the row)"
            }
        }
    }
}

/// Splits one line into its fields (quotes removed, `""` unescaped), appending to `out`
/// (cleared first).
#[inline]
pub(crate) fn split<'a>(line: &'a [u8], out: &mut Vec<Cow<'a, [u8]>>) -> Result<(), SplitError> {
    out.clear();
    // Fast path: a line without quotes, searched eight bytes at a time for `,` and
    // `"` (cells are a few bytes long, too short for a vectorised search per cell).
    let mut start = 0;
    let mut quoted = false;
    let mut i = 0;
    while i + 8 <= line.len() {
        let word = u64::from_le_bytes(line[i..i + 8].try_into().expect("8 bytes"));
        let quotes = bytes_equal(word, b'"');
        if quotes != 0 {
            quoted = true;
            break;
        }
        let mut commas = bytes_equal(word, b',');
        while commas != 0 {
            let at = i + (commas.trailing_zeros() / 8) as usize;
            out.push(Cow::Borrowed(&line[start..at]));
            start = at + 1;
            commas &= commas - 1;
        }
        i += 8;
    }
    if !quoted {
        for (j, &b) in line[i..].iter().enumerate() {
            if b == b',' {
                out.push(Cow::Borrowed(&line[start..i + j]));
                start = i + j + 1;
            } else if b == b'"' {
                quoted = true;
                break;
            }
        }
    }
    if !quoted {
        out.push(Cow::Borrowed(&line[start..]));
        return Ok(());
    }
    out.clear();
    let mut pos = 0;
    loop {
        let field = out.len();
        let rest = &line[pos..];
        let lead = rest
            .iter()
            .take_while(|b| matches!(b, b' ' | b'\t'))
            .count();
        if rest.get(lead) == Some(&b'"') {
            // Quoted: up to the closing quote, `""` being one quote.
            let body = &rest[lead + 1..];
            let mut owned: Option<Vec<u8>> = None;
            let mut i = 0;
            let close = loop {
                match memchr::memchr(b'"', &body[i..]) {
                    None => return Err(SplitError::UnclosedQuote { field }),
                    Some(j) => {
                        let q = i + j;
                        if body.get(q + 1) == Some(&b'"') {
                            owned
                                .get_or_insert_with(Vec::new)
                                .extend_from_slice(&body[i..=q]);
                            i = q + 2;
                        } else {
                            break q;
                        }
                    }
                }
            };
            let value = match owned {
                Some(mut v) => {
                    v.extend_from_slice(&body[i..close]);
                    Cow::Owned(v)
                }
                None => Cow::Borrowed(&body[..close]),
            };
            out.push(value);
            let after = &body[close + 1..];
            let blanks = after
                .iter()
                .take_while(|b| matches!(b, b' ' | b'\t'))
                .count();
            match after.get(blanks) {
                None => return Ok(()),
                Some(b',') => pos += lead + 1 + close + 1 + blanks + 1,
                Some(_) => return Err(SplitError::AfterQuote { field }),
            }
        } else {
            match memchr::memchr(b',', rest) {
                Some(j) => {
                    out.push(Cow::Borrowed(&rest[..j]));
                    pos += j + 1;
                }
                None => {
                    out.push(Cow::Borrowed(rest));
                    return Ok(());
                }
            }
        }
    }
}

/// The high bit of every byte of `word` equal to `b` (exact: no carries between bytes).
#[inline]
fn bytes_equal(word: u64, b: u8) -> u64 {
    const LOW7: u64 = 0x7f7f_7f7f_7f7f_7f7f;
    let x = word ^ (0x0101_0101_0101_0101 * u64::from(b));
    !(((x & LOW7) + LOW7) | x) & !LOW7
}

/// `b` without leading and trailing blanks.
#[inline]
pub(crate) fn trim(b: &[u8]) -> &[u8] {
    let start = b
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .unwrap_or(b.len());
    let end = b
        .iter()
        .rposition(|c| !c.is_ascii_whitespace())
        .map_or(start, |e| e + 1);
    &b[start..end]
}

/// The cell as text for a message: as written (lossy UTF-8), at most 60 characters.
pub(crate) fn shown(b: &[u8]) -> String {
    let s = String::from_utf8_lossy(b);
    if s.chars().count() > 60 {
        let cut: String = s.chars().take(60).collect();
        format!("{cut}…")
    } else {
        s.into_owned()
    }
}

/// Powers of ten exactly representable as `f64`.
pub(crate) const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parses a number as Rust's `f64::from_str` does (surrounding blanks ignored), `None`
/// when it is not one. Plain decimals of at most 15 digits (what every gait export
/// writes) take Clinger's fast path: the digits and the power of ten are exact `f64`s,
/// so one IEEE division gives the correctly rounded value, the same bits as
/// `from_str`; anything else goes to `from_str`.
#[inline]
pub(crate) fn parse_f64(b: &[u8]) -> Option<f64> {
    let (negative, mut i) = match b.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let start = i;
    let mut mantissa: u64 = 0;
    while i < b.len() && b[i].is_ascii_digit() {
        mantissa = mantissa
            .wrapping_mul(10)
            .wrapping_add(u64::from(b[i] - b'0'));
        i += 1;
    }
    let mut digits = i - start;
    let mut decimals = 0;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let frac = i;
        while i < b.len() && b[i].is_ascii_digit() {
            mantissa = mantissa
                .wrapping_mul(10)
                .wrapping_add(u64::from(b[i] - b'0'));
            i += 1;
        }
        decimals = i - frac;
        digits += decimals;
    }
    if i == b.len() && digits > 0 && digits <= 15 {
        // mantissa < 10^15 < 2^53 and 10^decimals (≤ 10^15) are exact.
        let v = mantissa as f64 / POW10[decimals];
        return Some(if negative { -v } else { v });
    }
    std::str::from_utf8(trim(b)).ok()?.parse::<f64>().ok()
}

/// The ASCII digits at `b[p..]` appended to `mantissa` (wrapping: the caller bounds the
/// count); returns the position after them.
#[inline(always)]
fn accumulate_digits(b: &[u8], mut p: usize, mantissa: &mut u64) -> usize {
    while let Some(&c) = b.get(p) {
        let d = c.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        *mantissa = mantissa.wrapping_mul(10).wrapping_add(u64::from(d));
        p += 1;
    }
    p
}

/// A number written `-?d*.d*` (1 to 15 digits in all) at `b[p..]`, as the two exact
/// `f64`s whose IEEE quotient is its value: the signed digits (< 10^15 < 2^53) and
/// the power of ten of its decimals (≤ 10^15). One division then rounds correctly,
/// to the bits of `str::parse::<f64>` (Clinger's fast path; `-d / 10^k` is `-(d /
/// 10^k)` exactly, -0 included). Returns them and the position after the number;
/// `Some((None, p))` for an empty field (whether `,` or the line's end follows is the
/// caller's check); `None` for anything else (the general parser's business).
#[inline(always)]
pub(crate) fn plain_digits(b: &[u8], mut p: usize) -> Option<(Option<(f64, f64)>, usize)> {
    let negative = b.get(p) == Some(&b'-');
    p += usize::from(negative);
    let start = p;
    let mut mantissa: u64 = 0;
    p = accumulate_digits(b, p, &mut mantissa);
    let mut digits = p - start;
    let mut decimals = 0;
    if b.get(p) == Some(&b'.') {
        p += 1;
        let frac = p;
        p = accumulate_digits(b, p, &mut mantissa);
        decimals = p - frac;
        digits += decimals;
    }
    if digits == 0 {
        // Empty (nothing consumed) or a lone sign or point: not plain.
        return (p == start && !negative).then_some((None, p));
    }
    if digits > 15 {
        return None;
    }
    // Exact through i64 (one instruction, where u64 → f64 takes several).
    let m = mantissa as i64 as f64;
    Some((Some((if negative { -m } else { m }, POW10[decimals])), p))
}

/// [`plain_digits`] with the division done: the value, bit for bit `str::parse`'s.
#[cfg(test)]
pub(crate) fn plain_number(b: &[u8], p: usize) -> Option<(Option<f64>, usize)> {
    let (v, end) = plain_digits(b, p)?;
    Some((v.map(|(m, pow)| m / pow), end))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(line: &str) -> Result<Vec<String>, SplitError> {
        let mut out = Vec::new();
        split(line.as_bytes(), &mut out)?;
        Ok(out
            .iter()
            .map(|f| String::from_utf8(f.to_vec()).unwrap())
            .collect())
    }

    #[test]
    fn lines_with_every_terminator_and_blank_lines() {
        let text = b"a\r\nb\rc\nd\n\n";
        let lines: Vec<&[u8]> = Lines::new(text).collect();
        assert_eq!(
            lines,
            vec![&b"a"[..], &b"b"[..], &b"c"[..], &b"d"[..], &b""[..]]
        );
        assert_eq!(complete_prefix(b"a\nb\r"), 2);
        assert_eq!(complete_prefix(b"a\r\nb"), 3);
        assert_eq!(complete_prefix(b"a\nb\n"), 2);
        assert_eq!(line_before(b"a\r\nbc\r\n", 7), (3, &b"bc"[..]));
        assert_eq!(line_before(b"abc", 3), (0, &b"abc"[..]));
    }

    #[test]
    fn quoting_within_a_line() {
        assert_eq!(fields("a,b,,c").unwrap(), ["a", "b", "", "c"]);
        // Across the eight-byte words of the fast path, and at their edges.
        let long = "H01,R,2004-01-14,1,0,60.25,-2.9292,41.2884,,0.0004,x";
        assert_eq!(fields(long).unwrap(), long.split(',').collect::<Vec<_>>());
        assert_eq!(fields(",,,,,,,,,").unwrap(), vec![""; 10]);
        assert_eq!(fields("abcdefgh,").unwrap(), ["abcdefgh", ""]);
        // A quote inside an unquoted cell is kept as written (the slow path).
        assert_eq!(
            fields("abcdefghij\"k,l\"").unwrap(),
            ["abcdefghij\"k", "l\""]
        );
        assert_eq!(fields("\"a,b\",c").unwrap(), ["a,b", "c"]);
        assert_eq!(fields(" \"x\"\"y\" ,z").unwrap(), ["x\"y", "z"]);
        assert_eq!(fields("a,\"\"").unwrap(), ["a", ""]);
        assert_eq!(
            fields("a,\"open,b,c"),
            Err(SplitError::UnclosedQuote { field: 1 })
        );
        assert_eq!(fields("\"a\"b,c"), Err(SplitError::AfterQuote { field: 0 }));
    }

    /// Expected values: Rust's own `f64::from_str`, bit for bit.
    #[test]
    fn numbers_parse_to_the_bits_of_from_str() {
        for s in [
            "0",
            "-0",
            "12.4769",
            "-0.0341",
            "10.1255810391",
            "99.99999999999",
            "123456789012345",
            "0.000000000000001",
            "1e400",
            "-1.5e-3",
            ".5",
            "5.",
            "+7.25",
            "1234567890123456789",
            "0.1234567890123456789",
            "inf",
            "NaN",
        ] {
            let want: f64 = s.parse().unwrap();
            let got = parse_f64(s.as_bytes()).unwrap();
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "{s}: {got} vs {want}"
            );
        }
        assert_eq!(parse_f64(b" 1.5 "), Some(1.5));
        for bad in ["", "-", ".", "1.2.3", "12,5", "1e", "abc", "1 2"] {
            assert_eq!(parse_f64(bad.as_bytes()), None, "{bad}");
        }
    }

    /// Expected values: Rust's own `f64::from_str`, bit for bit, on the numbers the
    /// one-pass reader takes (`-?d*.d*`, 1 to 15 digits); everything else it must
    /// decline (`None`), leaving it to `parse_f64`. Exhaustive on the shapes gait
    /// exports write, random (proptest) beyond them.
    #[test]
    fn plain_numbers_parse_to_the_bits_of_from_str() {
        let check = |s: &str| {
            let want: Option<f64> = s.parse().ok();
            let plain = {
                let b = s.strip_prefix('-').unwrap_or(s);
                let digits = b.bytes().filter(u8::is_ascii_digit).count();
                !b.is_empty()
                    && b.bytes().all(|c| c.is_ascii_digit() || c == b'.')
                    && b.bytes().filter(|&c| c == b'.').count() <= 1
                    && (1..=15).contains(&digits)
            };
            // Followed by a separator, as in a row.
            let row = format!("{s},x");
            // Taken: a number that ends where the field does (the row reader
            // declines a row whose number is followed by anything but a separator).
            match plain_number(row.as_bytes(), 0) {
                Some((Some(v), end)) if end == s.len() => {
                    assert!(plain, "{s}: taken but not plain");
                    let w = want.expect("std parses it");
                    assert_eq!(v.to_bits(), w.to_bits(), "{s}: {v} vs {w}");
                }
                Some((None, 0)) if s.is_empty() => {}
                _ => assert!(!plain, "{s}: plain but declined"),
            }
        };
        for s in [
            "",
            "0",
            "-0",
            "-0.0",
            "0.0000",
            "100",
            "62.35",
            "-10.5936",
            "179.9999",
            "999999999999999",
            "99999999.9999999",
            "0.000000000000001",
            "-.5",
            "5.",
            "1234567890123456",
            "1.234567890123456",
            "+1",
            "1e5",
            "-",
            ".",
            "-.",
            "1.2.3",
            " 1",
            "1 ",
            "0x10",
            "inf",
            "NaN",
        ] {
            check(s);
        }
        for int in 0..=400 {
            for frac in [
                0u64,
                1,
                5,
                9,
                10,
                99,
                1234,
                5000,
                9999,
                12345678,
                99999999999,
            ] {
                check(&format!("{int}.{frac}"));
                check(&format!("-{int}.{frac:04}"));
            }
        }
        proptest::proptest!(|(
            neg in proptest::bool::ANY,
            int in "[0-9]{0,12}",
            point in proptest::bool::ANY,
            frac in "[0-9]{0,12}",
            tail in "[0-9e.+ -]{0,2}",
        )| {
            let s = format!(
                "{}{int}{}{frac}{tail}",
                if neg { "-" } else { "" },
                if point { "." } else { "" }
            );
            check(&s);
        });
    }
}
