//! CSV as labs save it, and the plausibility limits: every
//! case asserts the file, row, column and value the error names. Expected values are
//! the fixture's own (tests/data/cohort_small): a file rewritten with other line ends,
//! blank lines or quotes must give the same legs and the same curves to the bit.

use std::path::{Path, PathBuf};

use gaitstats::{Column, Error, Kinematics, LegsTable, ReadOptions};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/cohort_small")
        .join(name)
}

/// The fixture's text with `\n` line ends (the committed files have `\r\n`).
fn text(name: &str) -> String {
    std::fs::read_to_string(fixture(name))
        .unwrap()
        .replace("\r\n", "\n")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `text` with line `line` (1-based) replaced by `f(line)`; `\n` line ends.
fn with_line(text: &str, line: usize, f: impl Fn(&str) -> String) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { f(l) } else { l.to_owned() })
        .map(|l| l + "\n")
        .collect()
}

fn set_field(line: &str, index: usize, value: &str) -> String {
    let mut f: Vec<String> = line.split(',').map(String::from).collect();
    f[index] = value.to_owned();
    f.join(",")
}

/// The error's file, row, column and value; panics unless it is an input error.
#[track_caller]
fn parts(err: &Error) -> (PathBuf, Option<usize>, Option<String>, Option<String>) {
    match err {
        Error::Input {
            path,
            row,
            column,
            value,
            ..
        } => (path.clone(), *row, column.clone(), value.clone()),
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[track_caller]
fn assert_cell(err: &Error, path: &Path, row: usize, column: Option<&str>, value: Option<&str>) {
    let (p, r, c, v) = parts(err);
    let msg = err.to_string();
    assert_eq!(p, path, "{msg}");
    assert_eq!(r, Some(row), "{msg}");
    assert_eq!(c.as_deref(), column, "{msg}");
    assert_eq!(v.as_deref(), value, "{msg}");
    assert!(msg.contains(&path.display().to_string()), "{msg}");
    assert!(msg.contains(&format!("row {row}")), "{msg}");
}

fn kin(path: &Path) -> Result<Kinematics, Error> {
    Kinematics::read(&[path.to_path_buf()])
}

/// Every leg's curves, SDs and toe-off equal to the bit (NaN = NaN).
#[track_caller]
fn assert_same(a: &Kinematics, b: &Kinematics) {
    assert_eq!(a.len(), b.len());
    let same = |x: f64, y: f64| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
    for leg in a.legs() {
        let other = b.get(leg.key()).expect("same legs");
        assert_eq!(leg.trials(), other.trials());
        assert!(same(leg.foot_off_pct(), other.foot_off_pct()));
        assert!(same(leg.foot_off_sd(), other.foot_off_sd()));
        assert_eq!(leg.source().row, other.source().row, "{}", leg.key());
        for c in Column::ALL {
            for (x, y) in leg.column(c).iter().zip(other.column(c)) {
                assert!(same(*x, *y), "{} {c:?}", leg.key());
            }
            if let (Some(s), Some(t)) = (leg.column_sd(c), other.column_sd(c)) {
                for (x, y) in s.iter().zip(t) {
                    assert!(same(*x, *y), "{} {c:?} SD", leg.key());
                }
            }
        }
    }
}

// ------------------------------------------------------------------ line ends, blanks

#[test]
fn crlf_cr_only_trailing_blank_lines_and_a_bom_read_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let k = text("kinematics.csv");
    let l = text("legs.csv");
    let want_k = kin(&fixture("kinematics.csv")).unwrap();
    let want_l = LegsTable::read(&fixture("legs.csv")).unwrap();
    let variants = [
        ("lf", k.clone(), l.clone()),
        ("crlf", k.replace('\n', "\r\n"), l.replace('\n', "\r\n")),
        ("cr", k.replace('\n', "\r"), l.replace('\n', "\r")),
        ("blank", format!("{k}\n\n  \n"), format!("{l}\r\n\r\n")),
        ("bom", format!("\u{feff}{k}"), format!("\u{feff}{l}")),
        (
            "no_final_newline",
            k.trim_end().to_owned(),
            l.trim_end().to_owned(),
        ),
    ];
    for (name, kt, lt) in variants {
        let kp = write(dir.path(), &format!("k_{name}.csv"), &kt);
        let lp = write(dir.path(), &format!("l_{name}.csv"), &lt);
        let got = kin(&kp).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_same(&want_k, &got);
        let legs = LegsTable::read(&lp).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(legs.legs().len(), want_l.legs().len(), "{name}");
        for (a, b) in legs.legs().iter().zip(want_l.legs()) {
            assert_eq!(a.key, b.key, "{name}");
            assert_eq!(a.row, b.row, "{name}");
            assert_eq!(a.age_years, b.age_years, "{name}");
            assert_eq!(a.cells, b.cells, "{name}");
        }
    }
}

#[test]
fn row_numbers_count_blank_lines_and_every_line_end() {
    let dir = tempfile::tempdir().unwrap();
    // A blank line after the header: the first data row is row 3. Break row 5 (the
    // fourth data line) with a value out of range, in a CR-only file.
    let k = text("kinematics.csv");
    let mut lines: Vec<String> = k.lines().map(String::from).collect();
    lines.insert(1, String::new());
    lines[4] = set_field(&lines[4], 12, "1e400");
    let p = write(dir.path(), "k.csv", &(lines.join("\r") + "\r"));
    let err = kin(&p).unwrap_err();
    assert_cell(&err, &p, 5, Some("knee_flexion"), Some("1e400"));
    assert!(err.to_string().contains("not a finite number"), "{err}");
}

#[test]
fn quoted_cells_are_unquoted() {
    let dir = tempfile::tempdir().unwrap();
    let k = text("kinematics.csv");
    let quoted: String = k
        .lines()
        .map(|l| {
            let f: Vec<String> = l.split(',').map(|c| format!("\"{c}\"")).collect();
            f.join(",") + "\n"
        })
        .collect();
    let p = write(dir.path(), "k.csv", &quoted);
    assert_same(&kin(&fixture("kinematics.csv")).unwrap(), &kin(&p).unwrap());
    // A quoted text cell with a comma and an escaped quote in the legs table.
    let l = with_line(&text("legs.csv"), 2, |line| {
        set_field(line, 2, "\"hemiplegia, \"\"left\"\"\"")
    });
    let p = write(dir.path(), "legs.csv", &l);
    let legs = LegsTable::read(&p).unwrap();
    assert_eq!(
        legs.legs()[0].diagnosis.as_deref(),
        Some("hemiplegia, \"left\"")
    );
}

/// The one-pass reader of plain rows and the general reader agree to the bit. Expected
/// values: the fixture as it is (every row plain, so read by the one-pass reader);
/// against it, the fixture with every other row written so that only the general
/// reader takes it (blanks around cells, a `+` sign, more than 15 digits, an exponent,
/// the side in lower case, a quoted key), and the fixture with an extra column the
/// reader does not use (plain, empty, and quoted with a comma).
#[test]
fn rows_the_one_pass_reader_declines_read_the_same_as_plain_rows() {
    let dir = tempfile::tempdir().unwrap();
    let k = text("kinematics.csv");
    let want = kin(&fixture("kinematics.csv")).unwrap();
    let mut mixed = String::new();
    let mut extra = String::new();
    for (i, line) in k.lines().enumerate() {
        extra += line;
        extra += match (i, i % 3) {
            (0, _) => ",note\n",
            (_, 0) => ",walked barefoot\n",
            (_, 1) => ",\n",
            _ => ",\"a, \"\"quoted\"\" note\"\n",
        };
        if i == 0 || i % 2 == 0 {
            mixed += line;
            mixed += "\n";
            continue;
        }
        let cells: Vec<String> = line
            .split(',')
            .enumerate()
            .map(|(j, c)| match (i / 2 % 6, j) {
                (0, _) => format!(" {c} "),
                (1, j) if j >= 4 && !c.is_empty() && !c.starts_with('-') => format!("+{c}"),
                (2, j) if j >= 4 && c.contains('.') => format!("{c}0000000000000000"),
                (3, j) if j >= 4 && !c.is_empty() => format!("{c}e0"),
                (4, 1) => c.to_lowercase(),
                (5, 0) => format!("\"{c}\""),
                _ => c.to_owned(),
            })
            .collect();
        mixed += &cells.join(",");
        mixed += "\n";
    }
    assert_ne!(mixed, k);
    for (name, t) in [("mixed", &mixed), ("extra_column", &extra)] {
        let p = write(dir.path(), &format!("{name}.csv"), t);
        for threads in [1, 2] {
            let opts = ReadOptions::default().threads(threads).block_bytes(4096);
            let got = Kinematics::read_with(std::slice::from_ref(&p), &opts)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_same(&want, &got);
        }
    }
}

// ------------------------------------------------------------------ field counts

#[test]
fn a_row_with_too_few_or_too_many_fields_is_an_error_naming_file_and_row() {
    let dir = tempfile::tempdir().unwrap();
    let k = text("kinematics.csv");
    // Too few: row 40 loses its kinetics columns (previously padded silently).
    let short = with_line(&k, 40, |l| {
        let f: Vec<&str> = l.split(',').collect();
        f[..15].join(",")
    });
    let p = write(dir.path(), "short.csv", &short);
    let err = kin(&p).unwrap_err();
    assert_cell(&err, &p, 40, None, None);
    let msg = err.to_string();
    assert!(
        msg.contains("15 fields") && msg.contains("17 columns"),
        "{msg}"
    );
    // Too many: an unquoted decimal comma on row 41.
    let long = with_line(&k, 41, |l| set_field(l, 12, "12,5"));
    let p = write(dir.path(), "long.csv", &long);
    let err = kin(&p).unwrap_err();
    assert_cell(&err, &p, 41, None, None);
    assert!(err.to_string().contains("18 fields"), "{err}");
    // The legs table too.
    let l = with_line(&text("legs.csv"), 6, |l| format!("{l},extra"));
    let p = write(dir.path(), "legs.csv", &l);
    let err = LegsTable::read(&p).unwrap_err();
    assert_cell(&err, &p, 6, None, None);
    let l = with_line(&text("legs.csv"), 7, |l| {
        l.rsplit_once(',').unwrap().0.to_owned()
    });
    let p = write(dir.path(), "legs2.csv", &l);
    assert_cell(&LegsTable::read(&p).unwrap_err(), &p, 7, None, None);
}

#[test]
fn an_unclosed_quote_names_its_row_and_never_echoes_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let k = with_line(&text("kinematics.csv"), 9, |l| set_field(l, 0, "\"H1"));
    let p = write(dir.path(), "k.csv", &k);
    let err = kin(&p).unwrap_err();
    assert_cell(&err, &p, 9, Some("patient_id"), None);
    let msg = err.to_string();
    assert!(msg.contains("quote"), "{msg}");
    // Nothing of the following rows (or of this one) in the message.
    assert!(!msg.contains("2005-03-10"), "{msg}");
    assert!(msg.len() < 400, "{msg}");

    let l = with_line(&text("legs.csv"), 3, |l| set_field(l, 2, "\"hemiplegia"));
    let p = write(dir.path(), "legs.csv", &l);
    let err = LegsTable::read(&p).unwrap_err();
    assert_cell(&err, &p, 3, Some("diagnosis"), None);
    assert!(!err.to_string().contains("Hemiplegia"), "{err}");
}

#[test]
fn values_are_shown_as_written() {
    let dir = tempfile::tempdir().unwrap();
    let k = text("kinematics.csv");
    for (row, field, column, value, reason) in [
        (12, 9, "hip_flexion", "1e400", "not a finite number"),
        (13, 9, "hip_flexion", "-1E400", "not a finite number"),
        (14, 15, "ankle_moment", "inf", "not a finite number"),
        (15, 6, "pelvis_tilt", "12.5.1", "not a number"),
        (16, 4, "cycle_pct", "1.5e2", "cycle_pct must lie in 0–100"),
    ] {
        let p = write(
            dir.path(),
            "k.csv",
            &with_line(&k, row, |l| set_field(l, field, value)),
        );
        let err = kin(&p).unwrap_err();
        assert_cell(&err, &p, row, Some(column), Some(value));
        assert!(err.to_string().contains(reason), "{err}");
    }
    let l = with_line(&text("legs.csv"), 4, |l| set_field(l, 6, "1e999"));
    let p = write(dir.path(), "legs.csv", &l);
    assert_cell(
        &LegsTable::read(&p).unwrap_err(),
        &p,
        4,
        Some("body_mass_kg"),
        Some("1e999"),
    );
}

// ------------------------------------------------------------------ the same twice

#[test]
fn the_same_file_or_the_same_trial_twice_names_both_places() {
    let dir = tempfile::tempdir().unwrap();
    let k = text("kinematics.csv");
    let a = write(dir.path(), "a.csv", &k);
    // The same file twice, once through another spelling of its path.
    let again = dir.path().join(".").join("a.csv");
    let err = Kinematics::read(&[a.clone(), again.clone()]).unwrap_err();
    let (p, row, _, _) = parts(&err);
    assert_eq!(p, again);
    assert_eq!(row, None);
    assert!(err.to_string().contains(&a.display().to_string()), "{err}");

    // The first trial (rows 2–102) copied into a second file, as its row 2.
    let header = k.lines().next().unwrap();
    let trial: String = k
        .lines()
        .skip(1)
        .take(101)
        .map(|l| l.to_owned() + "\n")
        .collect();
    let b = write(dir.path(), "b.csv", &format!("{header}\n{trial}"));
    let err = Kinematics::read(&[a.clone(), b.clone()]).unwrap_err();
    assert_cell(&err, &b, 2, Some("trial"), Some("1"));
    let msg = err.to_string();
    assert!(msg.contains(&a.display().to_string()), "{msg}");
    assert!(msg.contains("row 2"), "{msg}");

    // The same trial again further down one file (appended after every other row).
    let rows = k.lines().count();
    let c = write(dir.path(), "c.csv", &format!("{k}{trial}"));
    let err = kin(&c).unwrap_err();
    assert_cell(&err, &c, rows + 1, Some("trial"), Some("1"));
    assert!(err.to_string().contains("began on row 2"), "{err}");
}

// ------------------------------------------------------------------ plausibility

#[test]
fn implausible_kinematics_name_file_row_column_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let k = text("kinematics.csv");
    for (row, field, column, value, reason) in [
        (20, 12, "knee_flexion", "180.5", "-180…180 deg"),
        (21, 8, "pelvis_rotation", "-181", "-180…180 deg"),
        (22, 14, "foot_progression", "720", "-180…180 deg"),
        (23, 4, "cycle_pct", "-0.01", "0–100"),
        (24, 4, "cycle_pct", "100.001", "0–100"),
        (2, 5, "foot_off_pct", "0", "strictly between 0 and 100"),
        (3, 5, "foot_off_pct", "100", "strictly between 0 and 100"),
        (4, 2, "visit_date", "1899-12-31", "before 1900"),
        (5, 2, "visit_date", "2999-01-01", "after today"),
    ] {
        let p = write(
            dir.path(),
            "k.csv",
            &with_line(&k, row, |l| set_field(l, field, value)),
        );
        let err = kin(&p).unwrap_err();
        assert_cell(&err, &p, row, Some(column), Some(value));
        assert!(err.to_string().contains(reason), "{column}: {err}");
    }
    // The limits themselves are plausible: ±180 deg (an on-grid row of the first trial).
    let p = write(
        dir.path(),
        "k.csv",
        &with_line(&k, 20, |l| set_field(&set_field(l, 12, "180"), 8, "-180")),
    );
    kin(&p).unwrap();
}

#[test]
fn implausible_legs_name_file_row_column_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let l = text("legs.csv");
    for (row, field, column, value, reason) in [
        (2, 5, "age_years", "-1", "0–120"),
        (3, 5, "age_years", "130", "0–120"),
        (4, 6, "body_mass_kg", "-30", "above 0"),
        (5, 6, "body_mass_kg", "0", "above 0"),
        (6, 6, "body_mass_kg", "300.5", "at most 300"),
        (7, 4, "visit_date", "1899-12-31", "before 1900"),
        (8, 4, "visit_date", "2999-01-01", "after today"),
    ] {
        let p = write(
            dir.path(),
            "legs.csv",
            &with_line(&l, row, |x| set_field(x, field, value)),
        );
        let err = LegsTable::read(&p).unwrap_err();
        assert_cell(&err, &p, row, Some(column), Some(value));
        assert!(err.to_string().contains(reason), "{column}: {err}");
    }
    // At the limits: 0 years, 300 kg, 1900-01-01 are accepted.
    let ok = with_line(&l, 2, |x| set_field(&set_field(x, 5, "0"), 6, "300"));
    let ok = with_line(&ok, 3, |x| set_field(x, 4, "1900-01-01"));
    LegsTable::read(&write(dir.path(), "ok.csv", &ok)).unwrap();
}

// ------------------------------------------------------------------ streaming

/// Small blocks and several threads cut the file at many trial boundaries; the legs,
/// their curves, SDs and first rows must not depend on where.
#[test]
fn block_and_thread_boundaries_do_not_change_a_bit() {
    let files = [fixture("kinematics.csv")];
    let whole = Kinematics::read_with(&files, &ReadOptions::default().threads(1)).unwrap();
    for (threads, block) in [(1, 64), (2, 4096), (3, 10_000), (4, 1 << 20)] {
        let cut = Kinematics::read_with(
            &files,
            &ReadOptions::default().threads(threads).block_bytes(block),
        )
        .unwrap();
        assert_same(&whole, &cut);
    }
    // And an error deep in the file is the same error whatever the cut.
    let dir = tempfile::tempdir().unwrap();
    let k = with_line(&text("kinematics.csv"), 2000, |l| set_field(l, 10, "x"));
    let p = write(dir.path(), "k.csv", &k);
    for (threads, block) in [(1, 1 << 20), (3, 4096)] {
        let err = Kinematics::read_with(
            std::slice::from_ref(&p),
            &ReadOptions::default().threads(threads).block_bytes(block),
        )
        .unwrap_err();
        assert_cell(&err, &p, 2000, Some("hip_adduction"), Some("x"));
    }
    // The first trial's rows again at the end of the file: the error names the row
    // where they appear again and the row where they began, however the file is cut
    // (rows of pieces after the first are counted only once the pieces before them are
    // read).
    let k = text("kinematics.csv");
    let lines: Vec<&str> = k.lines().collect();
    let first_trial: Vec<&str> = lines[1..]
        .iter()
        .take_while(|l| l.split(',').take(4).eq(lines[1].split(',').take(4)))
        .copied()
        .collect();
    let again = lines.len() + 1;
    let p = write(
        dir.path(),
        "again.csv",
        &format!("{k}{}\n", first_trial.join("\n")),
    );
    for (threads, block) in [(1, 1 << 20), (2, 4096), (3, 10_000)] {
        let err = Kinematics::read_with(
            std::slice::from_ref(&p),
            &ReadOptions::default().threads(threads).block_bytes(block),
        )
        .unwrap_err();
        assert_cell(
            &err,
            &p,
            again,
            Some("trial"),
            Some(lines[1].split(',').nth(3).unwrap()),
        );
        assert!(err.to_string().contains("its rows began on row 2"), "{err}");
    }
}

/// A read whose flag is set stops with an error naming the file (the CLI sets it when
/// the legs table, read beside the kinematics, fails); unset, it changes nothing.
#[test]
fn a_cancelled_read_stops_with_an_error() {
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;
    let files = [fixture("kinematics.csv")];
    let flag = Arc::new(AtomicBool::new(false));
    let whole =
        Kinematics::read_with(&files, &ReadOptions::default().cancelled_by(flag.clone())).unwrap();
    assert_same(&Kinematics::read(&files).unwrap(), &whole);
    flag.store(true, std::sync::atomic::Ordering::Relaxed);
    let err =
        Kinematics::read_with(&files, &ReadOptions::default().cancelled_by(flag)).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("cancelled") && msg.contains("kinematics.csv"),
        "{msg}"
    );
}

#[test]
fn without_trial_sd_the_means_are_the_same_and_the_sd_is_absent() {
    let files = [fixture("kinematics.csv")];
    let with = Kinematics::read(&files).unwrap();
    let without =
        Kinematics::read_with(&files, &ReadOptions::default().without_trial_sd()).unwrap();
    assert_same(&with, &without);
    for leg in without.legs() {
        assert!(leg.column_sd(Column::KneeFlexion).is_none());
    }
    assert!(with
        .legs()
        .all(|l| l.column_sd(Column::KneeFlexion).is_some()));
}
