//! Every table reader reads bytes as it reads a file: the same table gives the same
//! result, and the same bad input the same error, with the caller's name where the
//! error from a file gives the file's path.

use std::path::{Path, PathBuf};

use gaitstats::normative::NormativeTable;
use gaitstats::{Kinematics, LegsTable, ReadOptions, Source, SpatiotemporalTable};

/// `bytes` written to `dir/name`; the file's path.
fn file(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// The error text of a read from a file, with the file's path written as `name`.
fn from_file<T, E: ToString>(path: &Path, name: &str, r: Result<T, E>) -> String {
    let text = match r {
        Ok(_) => panic!("{} should not read", path.display()),
        Err(e) => e.to_string(),
    };
    assert!(text.contains(&path.display().to_string()), "{text}");
    text.replace(&path.display().to_string(), name)
}

fn err<T, E: ToString>(r: Result<T, E>) -> String {
    match r {
        Ok(_) => panic!("should not read"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn legs_from_bytes_errors_as_from_a_file() {
    let dir = tempfile::tempdir().unwrap();
    for bad in [
        &b""[..],
        b"patient_id,side,visit_date\nP1,L,2020-01-01\n",
        b"patient_id,side,diagnosis,visit_date\nP1,X,hemiplegia,2020-01-01\n",
        b"patient_id,side,diagnosis,visit_date\nP1,L,hemiplegia,2020-13-01\n",
        b"patient_id,side,diagnosis,visit_date\nP1,L,hemiplegia\n",
    ] {
        let path = file(dir.path(), "legs_bad.csv", bad);
        let want = from_file(&path, "legs.csv", LegsTable::read(&path));
        assert_eq!(
            err(LegsTable::read_source(Source::bytes("legs.csv", bad))),
            want
        );
        assert_eq!(err(LegsTable::read_from(bad, "legs.csv")), want);
    }
}

#[test]
fn legs_from_bytes_read_as_from_a_file() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/sample/legs.csv");
    let bytes = std::fs::read(&path).unwrap();
    let a = LegsTable::read(&path).unwrap();
    let b = LegsTable::read_from(&bytes[..], "legs.csv").unwrap();
    assert_eq!(a.legs().len(), b.legs().len());
    for (x, y) in a.legs().iter().zip(b.legs()) {
        assert_eq!(format!("{x:?}"), format!("{y:?}"));
    }
    assert_eq!(b.path(), Path::new("legs.csv"));
}

#[test]
fn spatiotemporal_from_bytes_errors_as_from_a_file() {
    let dir = tempfile::tempdir().unwrap();
    for bad in [
        &b""[..],
        b"patient_id,side,trial\nP1,L,1\n",
        b"patient_id,side,visit_date,file,start_frame,cadence_steps_per_min\nP1,L,2020-01-01,a.c3d,1,fast\n",
    ] {
        let path = file(dir.path(), "st_bad.csv", bad);
        let want = from_file(&path, "st.csv", SpatiotemporalTable::read(&path));
        assert_eq!(
            err(SpatiotemporalTable::read_source(Source::bytes("st.csv", bad))),
            want
        );
        assert_eq!(err(SpatiotemporalTable::read_from(bad, "st.csv")), want);
    }
}

#[test]
fn normative_from_bytes_errors_as_from_a_file() {
    let dir = tempfile::tempdir().unwrap();
    for bad in [
        &b""[..],
        b"variable,speed\nknee_flexion,free\n",
        b"\xff\xfe",
    ] {
        let path = file(dir.path(), "norm_bad.csv", bad);
        let want = from_file(&path, "norm.csv", NormativeTable::read(&path));
        assert_eq!(
            err(NormativeTable::read_source(Source::bytes("norm.csv", bad))),
            want
        );
        assert_eq!(err(NormativeTable::read_from(bad, "norm.csv")), want);
    }
    // A good table is named by its given name, as a file by its file name.
    let shipped = gaitstats::normative::SCHWARTZ_2008_CSV.as_bytes();
    let t = NormativeTable::read_from(shipped, "lab.csv").unwrap();
    let path = file(dir.path(), "lab.csv", shipped);
    let f = NormativeTable::read(&path).unwrap();
    assert_eq!((t.name(), f.name()), ("lab.csv", "lab.csv"));
}

#[test]
fn kinematics_from_bytes_errors_as_from_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let head = "patient_id,side,visit_date,trial,cycle_pct,foot_off_pct,knee_flexion";
    for bad in [
        String::new(),
        format!("{head}\n"),
        format!("{head}\nP1,L,2020-01-01,1,0,60,abc\n"),
        format!("{head}\nP1,L,2020-01-01,1,0,60\n"),
    ] {
        let path = file(dir.path(), "kin_bad.csv", bad.as_bytes());
        let want = from_file(
            &path,
            "kin.csv",
            Kinematics::read(std::slice::from_ref(&path)),
        );
        let got = Kinematics::read_sources(
            &[Source::bytes("kin.csv", bad.as_bytes())],
            &ReadOptions::default(),
        );
        assert_eq!(err(got), want);
    }
}

#[test]
fn kinematics_from_bytes_read_as_from_a_file() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/sample/kinematics.csv");
    let bytes = std::fs::read(&path).unwrap();
    let a = Kinematics::read(std::slice::from_ref(&path)).unwrap();
    // Small blocks: the bytes are read a window at a time, as a file is.
    let opts = ReadOptions::default().block_bytes(1 << 16);
    let b = Kinematics::read_sources(&[Source::bytes("kinematics.csv", &bytes)], &opts).unwrap();
    assert_eq!(a.len(), b.len());
    assert_eq!(a.columns(), b.columns());
    for leg in a.legs() {
        let other = b.get(leg.key()).expect("the same legs");
        assert_eq!(leg.trials(), other.trials());
        for &c in a.columns() {
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(leg.column(c)), bits(other.column(c)), "{c:?}");
        }
    }
    assert_eq!(b.files(), [PathBuf::from("kinematics.csv")]);
}
