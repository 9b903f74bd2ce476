//! `gait_core::output`: outputs over inputs (spelled otherwise, through a symlink or a
//! hardlink), two outputs on one path, and writes that fail halfway.

use std::fs;
use std::io::{self, Write};
use std::path::PathBuf;

use gait_core::output::{write, write_with, OutputError, Plan};
fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gait-core-output-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn same_path_spelled_differently_is_refused() {
    let d = dir("spelled");
    let legs = d.join("legs.csv");
    fs::write(&legs, "x").unwrap();
    let dotted = d.join(".").join("legs.csv");
    let e = Plan::new()
        .input("--legs", &legs)
        .output("--out", &dotted)
        .check()
        .unwrap_err();
    assert!(matches!(e, OutputError::OverInput { .. }), "{e}");
    assert!(e.to_string().contains("--legs"), "{e}");
}

#[cfg(unix)]
#[test]
fn symlink_and_hardlink_count_as_the_input() {
    let d = dir("links");
    let legs = d.join("legs.csv");
    fs::write(&legs, "x").unwrap();
    std::os::unix::fs::symlink(&legs, d.join("sym.csv")).unwrap();
    fs::hard_link(&legs, d.join("hard.csv")).unwrap();
    for out in ["sym.csv", "hard.csv"] {
        let e = Plan::new()
            .input("--legs", &legs)
            .output("--out", d.join(out))
            .check()
            .unwrap_err();
        assert!(matches!(e, OutputError::OverInput { .. }), "{out}: {e}");
    }
    // The hardlink has its own path: the error says how it is the input.
    let e = Plan::new()
        .input("--legs", &legs)
        .output("--out", d.join("hard.csv"))
        .check()
        .unwrap_err();
    assert!(e.to_string().contains("through a link"), "{e}");
}

#[test]
fn two_outputs_on_one_new_path_are_refused() {
    let d = dir("two");
    let e = Plan::new()
        .output("--out", d.join("k.csv"))
        .output("--spatiotemporal-out", d.join("./k.csv"))
        .check()
        .unwrap_err();
    assert!(matches!(e, OutputError::TwoOutputs { .. }), "{e}");
}

#[test]
fn failing_write_keeps_the_old_file_and_leaves_no_temporary() {
    let d = dir("atomic");
    let p = d.join("t.csv");
    fs::write(&p, "old").unwrap();
    let r: Result<(), OutputError> = write_with(&p, |f| {
        f.write_all(b"half").unwrap();
        Err(OutputError::Io {
            path: p.clone(),
            action: "writing",
            source: io::Error::other("disk full"),
        })
    });
    assert!(r.is_err());
    assert_eq!(fs::read_to_string(&p).unwrap(), "old");
    assert_eq!(
        fs::read_dir(&d).unwrap().count(),
        1,
        "no temporary file left"
    );
    write(&p, "new").unwrap();
    assert_eq!(fs::read_to_string(&p).unwrap(), "new");
    assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
}

#[cfg(unix)]
#[test]
fn writing_through_a_symlink_keeps_the_link() {
    let d = dir("keeplink");
    let real = d.join("real.csv");
    fs::write(&real, "old").unwrap();
    let link = d.join("link.csv");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    write(&link, "new").unwrap();
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(fs::read_to_string(&real).unwrap(), "new");
}
