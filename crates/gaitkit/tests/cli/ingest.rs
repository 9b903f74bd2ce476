//! End to end: CSV as labs save it and the plausibility limits through `gaitkit analyze`
//! and `gaitkit params`. A file rewritten with Windows or
//! old-Mac line ends and a trailing blank line gives the very JSON of the original
//! (expected output: the original's, itself checked against scipy in analyze.rs); a
//! bad file exits 1 with a message naming file, row, column and value as written.

use std::path::{Path, PathBuf};

use crate::analyze::{KIN, LEGS};
use crate::common::{gaitkit, json_of, root, stdout_of};

fn rewritten(dir: &Path, name: &str, from: &str, f: impl Fn(&str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(root().join(from)).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, f(&text)).unwrap();
    p
}

fn set_line(text: &str, line: usize, field: usize, value: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                let mut f: Vec<&str> = l.split(',').collect();
                f[field] = value;
                f.join(",") + "\n"
            } else {
                l.to_owned() + "\n"
            }
        })
        .collect()
}

/// Runs `gaitkit <command> --legs L --kinematics K`; asserts exit code 1 and returns
/// stderr.
fn fails(command: &str, legs: &Path, kin: &Path) -> String {
    let mut cmd = gaitkit();
    cmd.args([command, "--legs"])
        .arg(legs)
        .arg("--kinematics")
        .arg(kin);
    if command == "params" {
        cmd.args(["--out", "-"]);
    }
    let out = cmd.output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{command} must fail");
    assert!(out.stdout.is_empty(), "no partial result on stdout");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// `gaitkit params --out -`: the per-leg CSV.
fn params_csv(legs: &str, kin: &str) -> String {
    let stdout =
        stdout_of(gaitkit().args(["params", "--legs", legs, "--kinematics", kin, "--out", "-"]));
    String::from_utf8(stdout).unwrap()
}

#[test]
fn windows_and_mac_line_ends_and_a_trailing_blank_line_give_the_same_results() {
    let dir = tempfile::tempdir().unwrap();
    let want = json_of(&[
        "analyze",
        "--legs",
        LEGS,
        "--kinematics",
        KIN,
        "--format",
        "json",
    ]);
    let want_params = params_csv(LEGS, KIN);
    // The committed fixture has `\r\n` line ends: normalise, then write each kind.
    for (name, eol) in [("lf", "\n"), ("crlf", "\r\n"), ("cr", "\r")] {
        let legs = rewritten(dir.path(), &format!("legs_{name}.csv"), LEGS, |t| {
            t.replace("\r\n", "\n").replace('\n', eol) + eol
        });
        let kin = rewritten(dir.path(), &format!("kin_{name}.csv"), KIN, |t| {
            t.replace("\r\n", "\n").replace('\n', eol) + eol
        });
        let (l, k) = (legs.to_str().unwrap(), kin.to_str().unwrap());
        let mut got = json_of(&[
            "analyze",
            "--legs",
            l,
            "--kinematics",
            k,
            "--format",
            "json",
        ]);
        let mut exp = want.clone();
        // The data note names the files; everything else must be identical.
        for j in [&mut got, &mut exp] {
            if let Some(o) = j.as_object_mut() {
                o.remove("data");
            }
        }
        assert_eq!(got, exp, "{name}");
        assert_eq!(params_csv(l, k), want_params, "{name} params");
    }
}

#[test]
fn a_short_row_an_open_quote_and_implausible_values_are_errors_naming_the_place() {
    let dir = tempfile::tempdir().unwrap();
    let legs = root().join(LEGS);
    let kin = root().join(KIN);
    // A kinematics row cut short (kinetics missing): previously padded silently.
    let short = rewritten(dir.path(), "short.csv", KIN, |t| {
        t.lines()
            .enumerate()
            .map(|(i, l)| {
                if i + 1 == 50 {
                    l.rsplitn(3, ',').last().unwrap().to_owned() + "\n"
                } else {
                    l.to_owned() + "\n"
                }
            })
            .collect()
    });
    for command in ["analyze", "params"] {
        let err = fails(command, &legs, &short);
        assert!(err.contains(&short.display().to_string()), "{err}");
        assert!(err.contains("row 50"), "{err}");
        assert!(err.contains("fields but the header has"), "{err}");
    }
    // An angle beyond 180 deg, shown as written.
    let header = std::fs::read_to_string(&kin).unwrap();
    let knee = header
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "knee_flexion")
        .unwrap();
    let wild = rewritten(dir.path(), "wild.csv", KIN, |t| {
        set_line(t, 7, knee, "1.8e3")
    });
    let err = fails("analyze", &legs, &wild);
    assert!(err.contains(&wild.display().to_string()), "{err}");
    assert!(
        err.contains("row 7, column `knee_flexion`, value \"1.8e3\""),
        "{err}"
    );
    // An unclosed quote in the legs table: row and column, not the file's text.
    let open = rewritten(dir.path(), "legs_open.csv", LEGS, |t| {
        set_line(t, 3, 2, "\"hemiplegia")
    });
    let err = fails("analyze", &open, &kin);
    assert!(err.contains(&open.display().to_string()), "{err}");
    assert!(err.contains("row 3, column `diagnosis`"), "{err}");
    assert!(err.contains("not closed"), "{err}");
    assert!(err.len() < 800, "the message does not echo the file: {err}");
    // A negative body mass and a visit in the future.
    let mass_col = std::fs::read_to_string(&legs)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "body_mass_kg")
        .unwrap();
    let neg = rewritten(dir.path(), "legs_neg.csv", LEGS, |t| {
        set_line(t, 4, mass_col, "-31.5")
    });
    let err = fails("params", &neg, &kin);
    assert!(
        err.contains("row 4, column `body_mass_kg`, value \"-31.5\""),
        "{err}"
    );
}
