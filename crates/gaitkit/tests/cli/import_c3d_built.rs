//! End-to-end tests of `gaitkit import-c3d` on C3D files built in the test
//! (`c3d_build`): the input classes that crashed other readers, and an import without
//! any gait cycle. The tests on the real files are in `import_c3d.rs`.

use std::path::Path;

use crate::common::gaitkit;
use crate::import_c3d::read_csv;

/// Writes a built C3D file into `dir`.
fn built(dir: &Path, name: &str, spec: &crate::c3d_build::Spec) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, spec.build()).unwrap();
    p
}

fn walking(strides: usize) -> crate::c3d_build::Spec {
    let mut s = crate::c3d_build::Spec::pig(0);
    s.events = crate::c3d_build::gait_events(strides, 0.4, 0.05);
    let last = s.events.iter().map(|e| e.2).fold(0.0f32, f32::max);
    s.frames = (last * 100.0) as usize + 20;
    s
}

fn import(file: &Path, out: &Path) -> std::process::Output {
    gaitkit()
        .args(["import-c3d"])
        .arg(file)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// The five classes of input that crashed the c3dio crate, end to end: each file built in the test
/// gives a table or a clean error naming the file, never a panic.
#[test]
fn the_five_c3dio_crash_classes_import_or_fail_cleanly() {
    use crate::c3d_build::{Param, Val};
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("k.csv");
    // 1. A valid file with 54 events (13 strides per side): every cycle imported.
    let f = built(tmp.path(), "many_events.c3d", &walking(13));
    let o = import(&f, &out);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let (_, rows) = read_csv(&out);
    assert_eq!(rows.len(), 2 * 13 * 101);
    // 2. EVENT:USED negative: an error naming the file and the parameter.
    let mut s = walking(3);
    s.replace.push(Param {
        group: "EVENT".into(),
        name: "USED".into(),
        value: Val::Ints(vec![-1]),
    });
    let f = built(tmp.path(), "neg_used.c3d", &s);
    let o = import(&f, &out);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("neg_used.c3d")
            && err.contains("EVENT:USED = [-1]")
            && !err.contains("panick"),
        "{err}"
    );
    // 3. FORCE_PLATFORM:CHANNEL missing: imported.
    let mut s = walking(3);
    s.drop.push("FORCE_PLATFORM:CHANNEL".into());
    let o = import(&built(tmp.path(), "no_fp_channel.c3d", &s), &out);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(read_csv(&out).1.len(), 2 * 3 * 101);
    // 4. Analog count 0 in the header: the parameters decide; imported.
    let mut s = walking(3);
    s.header_words.push((3, 0));
    let o = import(&built(tmp.path(), "analog0.c3d", &s), &out);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // 5. Analog samples per frame = −1 and no ANALOG:RATE: frames of 65535 × 2 analog
    // values cannot be in the file: an error naming it, in bounded memory.
    let mut s = walking(3);
    s.header_words.push((10, 0xFFFF));
    s.drop.push("ANALOG:RATE".into());
    let f = built(tmp.path(), "spf_minus_one.c3d", &s);
    let o = import(&f, &out);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("spf_minus_one.c3d") && err.contains("truncated") && !err.contains("panick"),
        "{err}"
    );
}

/// No silent empties: files that give no cycle are an error listing why, per file and
/// side, and no table is written (it used to be a header-only CSV and exit 0).
#[test]
fn an_import_without_any_cycle_is_an_error_with_the_reasons() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("k.csv");
    // No events at all.
    let mut none = walking(3);
    none.events.clear();
    let a = built(tmp.path(), "no_events.c3d", &none);
    // Foot offs removed: every pair of foot strikes is skipped.
    let mut no_off = walking(2);
    no_off.events.retain(|e| e.1 != "Foot Off");
    let b = built(tmp.path(), "no_foot_off.c3d", &no_off);
    for (files, wants) in [
        (
            vec![a.clone()],
            vec!["no_events.c3d: side L: fewer than two foot strikes", "no_events.c3d: side R"],
        ),
        (
            vec![a.clone(), b.clone()],
            vec![
                "from 2 file(s)",
                "no_foot_off.c3d: side L: cycle from frame 6 to 46 skipped: no foot off between the two foot strikes",
                "no_foot_off.c3d: side R: cycle from frame 26 to 66 skipped",
            ],
        ),
    ] {
        let o = gaitkit()
            .arg("import-c3d")
            .args(&files)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("no gait cycle could be imported"), "{err}");
        for w in wants {
            assert!(err.contains(w), "{w}: {err}");
        }
        assert!(!out.exists(), "no header-only table is written");
    }
    // One file with cycles beside them: exit 0, the others' skips in the report.
    let c = built(tmp.path(), "walk.c3d", &walking(2));
    let o = gaitkit()
        .arg("import-c3d")
        .args([&a, &b, &c])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(read_csv(&out).1.len(), 2 * 2 * 101);
}
