//! Inputs that used to give an unclear error or none (docs/safety.md, "Errors a user
//! can act on"): names that are not UTF-8, a subject name with a line break, a header
//! or cell of megabytes echoed whole (the normative reader's quotes are tested in
//! gaitstats::normative), a study's description missing from its report.

use std::os::unix::ffi::OsStrExt;

use super::common::{failure, gaitkit, root};

/// A real Plug-in Gait trial (its subject is `flatFoot`).
fn trial() -> std::path::PathBuf {
    root().join("tests/data/c3d/PiG_Motion3_FF.c3d")
}

#[test]
fn names_that_are_not_utf8_are_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join(std::ffi::OsStr::from_bytes(b"bad\xff"));
    std::fs::create_dir(&bad).unwrap();
    std::fs::copy(trial(), bad.join("a.c3d")).unwrap();
    let ok = dir.path().join("ok");
    std::fs::create_dir(&ok).unwrap();
    std::fs::copy(trial(), ok.join(std::ffi::OsStr::from_bytes(b"x\xfe.c3d"))).unwrap();
    for (input, folder, name) in [
        (&bad, dir.path(), "bad\u{FFFD}"),
        (&ok, ok.as_path(), "x\u{FFFD}.c3d"),
    ] {
        let out = dir.path().join("k.csv");
        let err = failure(
            gaitkit()
                .arg("import-c3d")
                .arg(input)
                .args([
                    "--patient",
                    "P1",
                    "--visit-date",
                    "2020-01-01",
                    "--format",
                    "json",
                    "--out",
                ])
                .arg(&out),
        );
        assert!(
            err.contains(&format!("folder {}", folder.display()))
                && err.contains(&format!("{name:?}"))
                && err.contains("not valid UTF-8"),
            "{err}"
        );
        assert!(!out.exists(), "nothing is written");
    }
}

#[test]
fn a_subject_name_with_a_line_break_is_refused_at_import() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = std::fs::read(trial()).unwrap();
    let at = bytes
        .windows(8)
        .position(|w| w == b"flatFoot")
        .expect("the subject's name in SUBJECTS:NAMES");
    bytes[at..at + 8].copy_from_slice(b"flat\nFoo");
    let file = dir.path().join("nl.c3d");
    std::fs::write(&file, bytes).unwrap();
    let out = dir.path().join("k.csv");
    let err = failure(
        gaitkit()
            .arg("import-c3d")
            .arg(&file)
            .args(["--visit-date", "2020-01-01", "--out"])
            .arg(&out),
    );
    assert!(
        err.contains(r#"patient id "flat\nFoo""#)
            && err.contains("SUBJECTS:NAMES")
            && err.contains("--patient"),
        "{err}"
    );
    assert!(!out.exists());
    // With the id given, the file imports.
    gaitkit()
        .arg("import-c3d")
        .arg(&file)
        .args(["--patient", "P1", "--visit-date", "2020-01-01", "--out"])
        .arg(&out)
        .assert()
        .success();
}

/// The error's text holds at most 200 characters of a 5 MB header name or cell.
fn assert_capped(err: &str, what: &str) {
    assert!(err.contains(" bytes in all)"), "{what}: {err:.400}");
    assert!(
        !err.contains(&"x".repeat(201)),
        "{what}: more than 200 characters echoed"
    );
    assert!(err.len() < 2_000, "{what}: {} bytes of error", err.len());
}

#[test]
fn a_megabyte_header_or_cell_is_not_echoed_whole() {
    let dir = tempfile::tempdir().unwrap();
    let big = "x".repeat(5_000_000);
    let write = |name: &str, text: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let kin = root().join("data/sample/kinematics.csv");
    let legs = root().join("data/sample/legs.csv");
    let wide_legs = write("legs.csv", format!("patient_id,side,{big}\nP,L,1\n"));
    let err = failure(
        gaitkit()
            .arg("cohort")
            .arg("--legs")
            .arg(&wide_legs)
            .arg("--kinematics")
            .arg(&kin),
    );
    assert_capped(&err, "legs header");
    let cell_legs = write(
        "legs_cell.csv",
        format!("patient_id,side,visit_date,diagnosis\nP,{big},2020-01-01,hemiplegia\n"),
    );
    let err = failure(
        gaitkit()
            .arg("cohort")
            .arg("--legs")
            .arg(&cell_legs)
            .arg("--kinematics")
            .arg(&kin),
    );
    assert_capped(&err, "legs cell");
    let wide_kin = write(
        "kin.csv",
        format!("patient_id,side,visit_date,trial,{big}\n"),
    );
    let err = failure(
        gaitkit()
            .arg("cohort")
            .arg("--legs")
            .arg(&legs)
            .arg("--kinematics")
            .arg(&wide_kin),
    );
    assert_capped(&err, "kinematics header");
    let norm = write(
        "norm.csv",
        format!("speed,variable,cycle_pct,mean,sd\nFree,knee_flexion,{big},1,1\n"),
    );
    let err = failure(
        gaitkit()
            .args(["analyze", "--normative"])
            .arg(&norm)
            .args(["--speed", "Free"]),
    );
    assert_capped(&err, "normative cell");
    let manifest = write("manifest.csv", format!("{big}\n"));
    let err = failure(
        gaitkit()
            .args(["import-c3d", "--manifest"])
            .arg(&manifest)
            .arg("--out")
            .arg(dir.path().join("k.csv")),
    );
    assert_capped(&err, "manifest header");
}

#[test]
fn the_report_shows_the_study_description() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.html");
    gaitkit()
        .current_dir(root())
        .args([
            "report",
            "--study",
            "data/studies/afo-onegroup.toml",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(
        html.contains(
            "<p class=\"description\">Barefoot against AFO within each involved leg, one group"
        ),
        "no description"
    );
}

#[test]
fn a_megabyte_study_name_or_toml_line_is_not_echoed_whole() {
    let dir = tempfile::tempdir().unwrap();
    let big = "x".repeat(5_000_000);
    let named = dir.path().join("named.toml");
    std::fs::write(
        &named,
        format!("name = \"{big}\"\n[[groups]]\nname = \"a\"\nvalues = [\"hemiplegia\"]\n"),
    )
    .unwrap();
    let err = failure(gaitkit().args(["analyze", "--study"]).arg(&named));
    assert!(
        err.contains("the study's name `xxxxxxxxxx")
            && err.contains("has 5000000 characters; at most 100"),
        "{err:.400}"
    );
    assert!(err.len() < 2_000, "{} bytes", err.len());
    let broken = dir.path().join("broken.toml");
    std::fs::write(&broken, format!("name = \"a\"\nfoo = {big}\n")).unwrap();
    let err = failure(gaitkit().args(["analyze", "--study"]).arg(&broken));
    assert_capped(&err, "TOML line");
}
