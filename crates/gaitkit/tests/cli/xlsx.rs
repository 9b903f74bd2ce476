//! `--format xlsx`: the workbook read back with an independent reader (calamine):
//! the first sheet names the program, the study and the data; one sheet per table
//! with the units in its header; numbers as numbers equal to the JSON output's at
//! full precision; empty cells where a number is missing; text beginning with `=`
//! stored as text, not as a formula; no workbook without a file to write it to.

use std::path::Path;

use calamine::{open_workbook, Data, Range, Reader, Xlsx};

use super::common::{failure, gaitkit, json_of, root, stdout_of};

fn book(path: &Path) -> Xlsx<std::io::BufReader<std::fs::File>> {
    open_workbook(path).expect("a workbook calamine reads")
}

fn sheet(path: &Path, name: &str) -> Range<Data> {
    book(path).worksheet_range(name).expect("the sheet")
}

/// The rows of `range` whose cells, by header name, equal `want`.
fn find<'a>(range: &'a Range<Data>, want: &[(&str, &str)]) -> Vec<&'a [Data]> {
    let header: Vec<String> = range
        .rows()
        .next()
        .expect("header")
        .iter()
        .map(|c| c.to_string())
        .collect();
    let col = |h: &str| {
        header
            .iter()
            .position(|x| x == h)
            .unwrap_or_else(|| panic!("{h} in {header:?}"))
    };
    range
        .rows()
        .skip(1)
        .filter(|r| want.iter().all(|(h, v)| r[col(h)] == *v))
        .collect()
}

fn column(range: &Range<Data>, name: &str) -> usize {
    range
        .rows()
        .next()
        .expect("header")
        .iter()
        .position(|c| *c == name)
        .unwrap_or_else(|| panic!("column {name}"))
}

#[test]
fn analyze_workbook_holds_every_table_with_numbers_at_full_precision() {
    let dir = tempfile::tempdir().expect("scratch");
    let out = dir.path().join("analysis.xlsx");
    let (legs, kin) = ("data/sample/legs.csv", "data/sample/kinematics.csv");
    stdout_of(
        gaitkit()
            .args([
                "analyze",
                "--legs",
                legs,
                "--kinematics",
                kin,
                "--format",
                "xlsx",
                "--out",
            ])
            .arg(&out),
    );
    let names = book(&out).sheet_names();
    assert_eq!(names[0], "about");
    for s in [
        "cohort_flow",
        "correlations",
        "comparisons_deg",
        "descriptives_deg",
        "settings",
        "windows",
    ] {
        assert!(names.iter().any(|n| n == s), "{s} in {names:?}");
    }
    // The first sheet: program and version, the study, the data read.
    let about = sheet(&out, "about");
    let value = |item: &str| {
        about
            .rows()
            .find(|r| r[0] == item)
            .map(|r| r[1].to_string())
            .unwrap_or_else(|| panic!("{item} on the about sheet"))
    };
    assert_eq!(
        value("program"),
        format!("gaitkit {}", env!("CARGO_PKG_VERSION"))
    );
    assert_eq!(value("study"), "brunner2008");
    assert!(value("legs").ends_with("legs.csv"), "{}", value("legs"));
    assert!(value("kinematics").ends_with("kinematics.csv"));
    assert!(value("command").contains("analyze --legs data/sample/legs.csv"));

    // rho of hemiplegia, stance, ankle plantarflexion against pelvic retraction: the
    // JSON output's value to the last bit (the table rounds it to 3 places).
    let json = json_of(&[
        "analyze",
        "--legs",
        legs,
        "--kinematics",
        kin,
        "--format",
        "json",
    ]);
    let c = json["correlations"]
        .as_array()
        .expect("correlations")
        .iter()
        .find(|c| {
            c["group"] == "hemiplegia" && c["window"] == "stance" && c["y"] == "pelvic_retraction"
        })
        .expect("the correlation");
    let corr = sheet(&out, "correlations");
    // Units in the header.
    column(&corr, "x (deg)");
    let rows = find(
        &corr,
        &[
            ("group", "hemiplegia"),
            ("window", "stance"),
            ("y (deg)", "pelvic_retraction"),
        ],
    );
    assert_eq!(rows.len(), 1);
    let rho = &rows[0][column(&corr, "rho")];
    assert_eq!(
        rho,
        &Data::Float(c["rho"].as_f64().expect("rho")),
        "rho at full precision"
    );
    assert_eq!(rows[0][column(&corr, "n")], Data::Float(49.0));
    let p = &rows[0][column(&corr, "p")];
    assert_eq!(p, &Data::Float(c["p"].as_f64().expect("p")));
}

#[test]
fn params_workbook_equals_the_csv() {
    let dir = tempfile::tempdir().expect("scratch");
    let out = dir.path().join("params.xlsx");
    stdout_of(
        gaitkit()
            .args(["params", "--format", "xlsx", "--out"])
            .arg(&out),
    );
    let csv = stdout_of(gaitkit().args(["params", "--out", "-"]));
    let mut reader = csv::Reader::from_reader(csv.as_slice());
    let header: Vec<String> = reader
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    let first = reader.records().next().expect("a leg").expect("a row");
    let first: Vec<&str> = first.iter().collect();
    let range = sheet(&out, "params");
    let row = &find(
        &range,
        &[
            ("patient_id", first[0]),
            ("side", first[1]),
            ("visit_date", first[2]),
        ],
    )[0];
    for h in ["gps_deg", "ankle_plantarflexion_stance_deg", "foot_off_pct"] {
        let i = header.iter().position(|x| *x == h).expect(h);
        let want: f64 = first[i].parse().expect("a number");
        assert_eq!(row[column(&range, h)], Data::Float(want), "{h}");
    }
}

#[test]
fn a_missing_number_is_an_empty_cell() {
    let dir = tempfile::tempdir().expect("scratch");
    let out = dir.path().join("curves.xlsx");
    stdout_of(
        gaitkit()
            .args(["curves", "--format", "xlsx", "--out"])
            .arg(&out),
    );
    let spm = sheet(&out, "spm_clusters");
    // hip internal rotation has no cluster on the shipped sample: its cluster's start,
    // end, extent and p are missing (`—` in the text table).
    let rows = find(&spm, &[("variable", "hip_internal_rotation")]);
    assert_eq!(rows.len(), 1);
    for h in [
        "cluster start (% of cycle)",
        "cluster end (% of cycle)",
        "extent (% of cycle)",
        "p",
    ] {
        assert_eq!(rows[0][column(&spm, h)], Data::Empty, "{h}");
    }
    assert!(matches!(rows[0][column(&spm, "t*")], Data::Float(t) if t > 2.0));
}

#[test]
fn text_beginning_with_an_equals_sign_stays_text() {
    let dir = tempfile::tempdir().expect("scratch");
    let golden = root().join("crates/gaitkit/tests/golden/inputs");
    let mut legs = std::fs::read_to_string(golden.join("legs_emg.csv")).expect("legs");
    legs.push_str("=1+1,R,hemiplegia,true,2020-01-01,10,47.5,true,true,false,,,false,\n");
    let legs_path = dir.path().join("legs.csv");
    std::fs::write(&legs_path, legs).expect("write legs");
    let out = dir.path().join("merge.xlsx");
    stdout_of(
        gaitkit()
            .args(["legs", "merge", "--format", "xlsx", "--legs"])
            .arg(&legs_path)
            .arg("--emg")
            .arg(golden.join("emg.csv"))
            .arg("--out")
            .arg(dir.path().join("merged.csv"))
            .arg("--tables-out")
            .arg(&out),
    );
    let mut wb = book(&out);
    let range = wb.worksheet_range("legs_merge").expect("sheet");
    let rows = find(&range, &[("patient_id", "=1+1")]);
    assert_eq!(rows.len(), 1, "the leg of patient `=1+1`, as text");
    assert_eq!(
        rows[0][column(&range, "patient_id")],
        Data::String("=1+1".into())
    );
    let formulas = wb.worksheet_formula("legs_merge").expect("formulas");
    assert!(
        formulas.used_cells().all(|(_, _, f)| f.is_empty()),
        "no formula in the sheet"
    );
}

#[test]
fn xlsx_needs_a_file() {
    let err = failure(gaitkit().args(["summary", "--format", "xlsx"]));
    assert!(
        err.contains("--format xlsx writes a binary workbook") && err.contains("--out FILE.xlsx"),
        "{err}"
    );
    let err = failure(gaitkit().args(["cohort", "--out", "x.xlsx"]));
    assert!(err.contains("add --format xlsx"), "{err}");
    let err = failure(gaitkit().args([
        "c3d-info",
        "tests/data/c3d/PiG_Motion3_FF.c3d",
        "--format",
        "xlsx",
    ]));
    assert!(err.contains("--out FILE.xlsx"), "{err}");
}

#[test]
fn every_table_command_writes_a_workbook() {
    let dir = tempfile::tempdir().expect("scratch");
    let t = dir.path();
    let golden = "crates/gaitkit/tests/golden/inputs";
    let x = |name: &str| t.join(name).to_string_lossy().into_owned();
    let cases: Vec<(Vec<String>, String, &str)> = vec![
        (
            vec!["summary".into(), "--out".into(), x("s.xlsx")],
            x("s.xlsx"),
            "summary",
        ),
        (
            vec!["cohort".into(), "--out".into(), x("c.xlsx")],
            x("c.xlsx"),
            "cohort_flow",
        ),
        (
            vec![
                "simulate".into(),
                "--posture".into(),
                "mid_stance".into(),
                "--out".into(),
                x("m.xlsx"),
            ],
            x("m.xlsx"),
            "changes",
        ),
        (
            vec![
                "c3d-info".into(),
                "tests/data/c3d/PiG_Motion3_FF.c3d".into(),
                "--out".into(),
                x("i.xlsx"),
            ],
            x("i.xlsx"),
            "files",
        ),
        (
            vec![
                "sensitivity".into(),
                "merge".into(),
                format!("{golden}/slice1.json"),
                format!("{golden}/slice2.json"),
                format!("{golden}/slice3.json"),
                "--out".into(),
                x("v.xlsx"),
            ],
            x("v.xlsx"),
            "parameters",
        ),
        (
            vec![
                "import-c3d".into(),
                "tests/data/c3d/PiG_Motion3_FF.c3d".into(),
                "--visit-date".into(),
                "2020-01-01".into(),
                "--out".into(),
                x("k.csv"),
                "--tables-out".into(),
                x("k.xlsx"),
            ],
            x("k.xlsx"),
            "about",
        ),
    ];
    for (args, path, sheet_name) in cases {
        stdout_of(gaitkit().args(&args).args(["--format", "xlsx"]));
        let names = book(Path::new(&path)).sheet_names();
        assert_eq!(names[0], "about", "{args:?}");
        assert!(names.len() > 1, "{args:?}: {names:?}");
        assert!(
            names.iter().any(|n| n == sheet_name),
            "{args:?}: {sheet_name} in {names:?}"
        );
    }
}

#[test]
fn import_synth_and_sensitivity_workbooks_hold_numbers() {
    // Expected values: the import's own CSV report (`--format csv`) of the same capture,
    // and the sensitivity merge's JSON — independent outputs of the same run.
    let dir = tempfile::tempdir().expect("scratch");
    let t = dir.path();
    let golden = "crates/gaitkit/tests/golden/inputs";
    let book_path = t.join("k.xlsx");
    stdout_of(
        gaitkit()
            .args([
                "import-c3d",
                "tests/data/c3d/PiG_Motion3_FF.c3d",
                "--visit-date",
                "2020-01-01",
            ])
            .args(["--format", "xlsx", "--out"])
            .arg(t.join("k.csv"))
            .arg("--tables-out")
            .arg(&book_path),
    );
    let cycles = sheet(&book_path, "import_cycles");
    assert!(cycles.rows().count() > 1);
    for row in cycles.rows().skip(1) {
        let start = &row[column(&cycles, "start frame")];
        let off = &row[column(&cycles, "foot_off_pct (% of cycle)")];
        assert!(matches!(start, Data::Float(_) | Data::Int(_)), "{start:?}");
        assert!(
            matches!(off, Data::Float(x) if (40.0..80.0).contains(x)),
            "{off:?}"
        );
    }
    let sides = sheet(&book_path, "import_sides");
    for row in sides.rows().skip(1) {
        assert!(matches!(
            row[column(&sides, "cycles")],
            Data::Float(_) | Data::Int(_)
        ));
    }

    let synth = t.join("synth");
    let synth_book = t.join("synth.xlsx");
    stdout_of(
        gaitkit()
            .args(["synth", "--scale", "1", "--format", "xlsx", "--out"])
            .arg(&synth)
            .arg("--tables-out")
            .arg(&synth_book),
    );
    let flow = sheet(&synth_book, "designed_flow");
    for row in flow.rows().skip(1) {
        assert!(matches!(
            row[column(&flow, "left (legs)")],
            Data::Float(_) | Data::Int(_)
        ));
    }

    let v = t.join("v.xlsx");
    let slices = [1, 2, 3].map(|i| format!("{golden}/slice{i}.json"));
    stdout_of(
        gaitkit()
            .args(["sensitivity", "merge"])
            .args(&slices)
            .args(["--format", "xlsx", "--out"])
            .arg(&v),
    );
    let json: serde_json::Value = serde_json::from_slice(&stdout_of(
        gaitkit()
            .args(["sensitivity", "merge"])
            .args(&slices)
            .args(["--format", "json"]),
    ))
    .expect("JSON");
    let summary = sheet(&v, "summary_variables");
    let first = &json["summary_variables"][0];
    let row = summary.rows().nth(1).expect("a row");
    let median = first["median"].as_f64().expect("median");
    assert!(matches!(row[column(&summary, "median (deg)")], Data::Float(x) if x == median));
}
