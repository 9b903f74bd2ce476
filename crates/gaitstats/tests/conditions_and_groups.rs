//! Conditions, duplicate inputs, study groups and criteria presets at the library
//! level, each error naming file, row, column and value.
//! Fixtures are written into a temporary directory from `tests/data/cohort_small`.

use std::path::{Path, PathBuf};

use gaitstats::cohort::{GroupDef, Groups, Preset, GROUP_STEP};
use gaitstats::{Cohort, Criteria, Error, Kinematics, LegsTable};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/cohort_small")
        .join(name)
}

fn text(name: &str) -> String {
    std::fs::read_to_string(fixture(name)).unwrap()
}

/// `csv` with a `condition` column inserted after `visit_date`, every row `value`.
fn with_condition(csv: &str, value: &str) -> String {
    let mut out = String::new();
    let mut at = 0;
    for (i, line) in csv.lines().enumerate() {
        let mut cells: Vec<&str> = line.split(',').collect();
        if i == 0 {
            at = cells.iter().position(|c| *c == "visit_date").unwrap() + 1;
            cells.insert(at, "condition");
        } else {
            cells.insert(at, value);
        }
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

fn write(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

#[test]
fn the_same_kinematics_file_twice_is_an_error_naming_it() {
    let k = fixture("kinematics.csv");
    let err = Kinematics::read(&[k.clone(), k.clone()]).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("given twice"), "{msg}");
    assert!(msg.contains("kinematics.csv"), "{msg}");
}

#[test]
fn the_same_trial_in_two_files_names_both_places() {
    let dir = tempfile::tempdir().unwrap();
    let a = write(dir.path(), "a.csv", &text("kinematics.csv"));
    let b = write(dir.path(), "b.csv", &text("kinematics.csv"));
    let err = Kinematics::read(&[a, b]).unwrap_err();
    match &err {
        Error::Input {
            path, row, column, ..
        } => {
            assert!(path.ends_with("b.csv"));
            assert_eq!(*row, Some(2));
            assert_eq!(column.as_deref(), Some("trial"));
        }
        other => panic!("{other}"),
    }
    let msg = err.to_string();
    assert!(msg.contains("a.csv (row 2)"), "{msg}");
}

#[test]
fn conditions_are_never_averaged_together() {
    let dir = tempfile::tempdir().unwrap();
    let barefoot = with_condition(&text("kinematics.csv"), "barefoot");
    // The same trials again as `afo`, ankle dorsiflexion 10 deg higher everywhere.
    let afo_rows = with_condition(&text("kinematics.csv"), "afo");
    let header: Vec<&str> = afo_rows.lines().next().unwrap().split(',').collect();
    let ad = header
        .iter()
        .position(|c| *c == "ankle_dorsiflexion")
        .unwrap();
    let mut afo = String::new();
    for (i, line) in afo_rows.lines().enumerate() {
        let mut cells: Vec<String> = line.split(',').map(str::to_owned).collect();
        if i > 0 {
            let v: f64 = cells[ad].parse().unwrap();
            cells[ad] = format!("{}", v + 10.0);
        }
        afo.push_str(&cells.join(","));
        afo.push('\n');
    }
    let k1 = write(dir.path(), "barefoot.csv", &barefoot);
    let k2 = write(dir.path(), "afo.csv", &afo);
    let kin = Kinematics::read(&[k1, k2]).unwrap();
    assert!(kin.has_condition());
    let plain = Kinematics::read(&[fixture("kinematics.csv")]).unwrap();
    assert_eq!(kin.len(), 2 * plain.len(), "one leg per condition");
    for leg in plain.legs() {
        let key = leg.key().clone();
        let b = kin
            .get(&key.clone().with_condition(Some("barefoot".into())))
            .unwrap();
        let a = kin.get(&key.with_condition(Some("afo".into()))).unwrap();
        assert_eq!(b.trials(), leg.trials());
        for k in 0..gaitstats::GRID_LEN {
            let col = gaitstats::Column::AnkleDorsiflexion;
            assert!((b.column(col)[k] - leg.column(col)[k]).abs() < 1e-9);
            assert!((a.column(col)[k] - leg.column(col)[k] - 10.0).abs() < 1e-9);
        }
    }
}

#[test]
fn a_condition_column_in_one_table_only_names_the_file_without_it() {
    let dir = tempfile::tempdir().unwrap();
    let k = write(
        dir.path(),
        "kin.csv",
        &with_condition(&text("kinematics.csv"), "barefoot"),
    );
    let legs = LegsTable::read(&fixture("legs.csv")).unwrap();
    let kin = Kinematics::read(&[k]).unwrap();
    let err = Cohort::apply(&legs, &kin, &Criteria::default()).unwrap_err();
    match &err {
        Error::Input { path, column, .. } => {
            assert!(path.ends_with("legs.csv"), "{err}");
            assert_eq!(column.as_deref(), Some("condition"));
        }
        other => panic!("{other}"),
    }
    // And a condition column in one kinematics file but not the other.
    let plain = write(dir.path(), "plain.csv", &text("kinematics.csv"));
    let with = write(
        dir.path(),
        "with.csv",
        &with_condition(&text("kinematics.csv"), "afo"),
    );
    let err = Kinematics::read(&[with, plain]).unwrap_err().to_string();
    assert!(
        err.contains("plain.csv") && err.contains("with.csv"),
        "{err}"
    );
}

#[test]
fn apply_validates_its_criteria() {
    let legs = LegsTable::read(&fixture("legs.csv")).unwrap();
    let kin = Kinematics::read(&[fixture("kinematics.csv")]).unwrap();
    let mut c = Criteria::default();
    c.pf_at_initial_contact.min_deg = f64::NAN;
    let err = Cohort::apply(&legs, &kin, &c).unwrap_err().to_string();
    assert!(err.contains("min_deg must be a number"), "{err}");
}

#[test]
fn a_criteria_file_may_list_only_what_changes_and_presets_switch_all() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(dir.path(), "c.toml", "[botox]\nenabled = false\n");
    let c = Criteria::from_toml(&f).unwrap();
    assert!(!c.botox.enabled);
    assert_eq!(c.botox.months, 6);
    let f = write(dir.path(), "n.toml", "preset = \"none\"\n");
    assert!(Criteria::from_toml(&f).unwrap().active().is_empty());
    assert_eq!(Preset::None.criteria().active().len(), 0);
    let f = write(dir.path(), "bad.toml", "[botox]\nmonth = 3\n");
    let err = Criteria::from_toml(&f).unwrap_err().to_string();
    assert!(err.contains("no key `month`"), "{err}");
}

#[test]
fn groups_on_any_column_remove_legs_in_no_group_with_the_reason() {
    let legs = LegsTable::read(&fixture("legs.csv")).unwrap();
    let kin = Kinematics::read(&[fixture("kinematics.csv")]).unwrap();
    let only_hemi = Groups::Defined(vec![GroupDef {
        name: "unilateral".into(),
        column: "diagnosis".into(),
        values: vec!["HEMIPLEGIA".into()],
        involved_only: false,
    }]);
    let cohort = Cohort::apply_with(&legs, &kin, &Criteria::default(), &only_hemi).unwrap();
    assert!(cohort.included().iter().all(|i| i.group == "unilateral"));
    let report = cohort.report();
    let step = report
        .steps
        .iter()
        .find(|s| s.criterion == GROUP_STEP)
        .expect("the group step removes the diplegic legs");
    assert!(step.removed_legs > 0);
    assert!(report
        .removed
        .iter()
        .filter(|r| r.criterion == GROUP_STEP)
        .all(|r| r.reason.contains("puts the leg in no group")));
    assert_eq!(report.groups.keys().collect::<Vec<_>>(), ["unilateral"]);
    let missing = Groups::Defined(vec![GroupDef {
        name: "x".into(),
        column: "topography".into(),
        values: vec!["bilateral".into()],
        involved_only: false,
    }]);
    let err = Cohort::apply_with(&legs, &kin, &Criteria::default(), &missing)
        .unwrap_err()
        .to_string();
    assert!(err.contains("topography") && err.contains("lacks"), "{err}");
}
