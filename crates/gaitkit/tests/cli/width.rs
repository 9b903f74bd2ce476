//! Text tables fit the terminal: every command that prints text tables, at
//! `COLUMNS=80` and `120`, prints no line wider than that unless one word or number of
//! the line is wider than the width by itself, and breaks no cell inside a word or a
//! number: every word of its full-width output (`--wide`) is a word of the fitted
//! output and the other way round.

use std::collections::BTreeSet;
use std::path::Path;

use super::common::gaitkit;

/// The commands that print text tables, by name, with their arguments (paths from the
/// workspace root; `$T` is a scratch directory for the files they write).
fn commands() -> Vec<(&'static str, Vec<String>)> {
    let golden = "crates/gaitkit/tests/golden/inputs";
    let c3d = "tests/data/c3d";
    let cases: Vec<(&str, String)> = vec![
        ("summary", "summary".into()),
        (
            "summary --sensitivity",
            format!("summary --sensitivity {golden}/sensitivity.json"),
        ),
        (
            "summary (paired study)",
            "summary --study data/studies/orthosis-paired.toml".into(),
        ),
        ("cohort", "cohort".into()),
        ("analyze", "analyze".into()),
        (
            "analyze --study (paired)",
            "analyze --study data/studies/orthosis-paired.toml".into(),
        ),
        ("curves", "curves".into()),
        (
            "curves --study (paired)",
            "curves --study data/studies/orthosis-paired.toml".into(),
        ),
        ("simulate", "simulate".into()),
        (
            "sensitivity (merge of a 12-sample run)",
            format!("sensitivity merge {golden}/slice1.json {golden}/slice2.json {golden}/slice3.json"),
        ),
        (
            "c3d-info",
            format!(
                "c3d-info {c3d}/PiG_Motion-FlatFoot-Full.c3d {c3d}/PiG_Motion3_FF.c3d {c3d}/PlugInC3D.c3d {c3d}/Empty.c3d {c3d}/badParameterOffset.c3d"
            ),
        ),
        (
            "legs merge",
            format!("legs merge --legs {golden}/legs_emg.csv --emg {golden}/emg.csv --out $T/merged.csv"),
        ),
        (
            "import-c3d",
            format!("import-c3d {c3d}/PiG_Motion-FlatFoot-Full.c3d {c3d}/PiG_Motion3_FF.c3d --visit-date 2020-01-01 --emg-gastrocnemius R=R_GL,L=L_GL --emg-out $T/emg.csv --out $T/k.csv --spatiotemporal-out $T/st.csv"),
        ),
        ("synth", "synth --out $T/lab --seed 7 --scale 1".into()),
    ];
    cases
        .into_iter()
        .map(|(name, args)| (name, args.split_whitespace().map(str::to_owned).collect()))
        .collect()
}

fn run(args: &[String], columns: Option<usize>, scratch: &Path) -> String {
    let args: Vec<String> = args
        .iter()
        .map(|a| a.replace("$T", &scratch.to_string_lossy()))
        .collect();
    let mut cmd = gaitkit();
    match columns {
        Some(c) => cmd.env("COLUMNS", c.to_string()),
        None => cmd.arg("--wide"),
    };
    let out = cmd.args(&args).output().expect("run gaitkit");
    // c3d-info exits 1 when a file could not be read, and still prints its tables.
    assert!(
        out.status.code().is_some_and(|c| c <= 1),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

fn width(line: &str) -> usize {
    line.chars().count()
}

/// The words of a text output, without the tables' borders (nor `synth`'s time to
/// write, the one measured quantity).
fn words(text: &str) -> BTreeSet<&str> {
    text.lines()
        .filter(|l| !l.contains("written in"))
        .flat_map(str::split_whitespace)
        .filter(|w| !w.chars().all(|c| matches!(c, '+' | '-' | '=' | '|')))
        .collect()
}

#[test]
fn every_command_s_tables_fit_80_and_120_columns_without_breaking_a_word() {
    let scratch = tempfile::tempdir().expect("scratch");
    let mut report = Vec::new();
    for (name, args) in commands() {
        let wide = run(&args, None, scratch.path());
        assert!(
            wide.contains("+="),
            "{name}: no text table printed:\n{wide}"
        );
        let mut widest = Vec::new();
        for columns in [80, 120] {
            let text = run(&args, Some(columns), scratch.path());
            for line in text.lines().filter(|l| width(l) > columns) {
                // Only a word or number wider than the width by itself (with the
                // table's border, `| ` and ` |`) may widen a line.
                let longest = line.split_whitespace().map(width).max().unwrap_or(0);
                assert!(
                    longest + 4 > columns,
                    "{name} at {columns} columns: a line of {} characters:\n{line}",
                    width(line)
                );
            }
            let (fitted, full) = (words(&text), words(&wide));
            let broken: Vec<_> = fitted.difference(&full).take(5).collect();
            let lost: Vec<_> = full.difference(&fitted).take(5).collect();
            assert!(
                broken.is_empty() && lost.is_empty(),
                "{name} at {columns} columns: words not in the full-width output {broken:?}, \
                 words of it missing {lost:?}"
            );
            widest.push(text.lines().map(width).max().unwrap_or(0));
        }
        let full = wide.lines().map(width).max().unwrap_or(0);
        report.push(format!(
            "{name:<40} widest line at 80: {:>3}, at 120: {:>3}, --wide: {full}",
            widest[0], widest[1]
        ));
    }
    // The widest lines, for the record (`cargo test -- --nocapture`).
    println!("{}", report.join("\n"));
}
