//! Every command's output on the shipped samples, byte for byte, against the outputs
//! saved before the library-first redesign (`tests/golden/`).
//!
//! Each line of `tests/golden/cases.txt` is `NAME | ARGS`: the command runs in an
//! empty directory (so the files it writes are its own) that holds one symbolic link,
//! `@`, to the repository root; ARGS name the shipped files through it
//! (`@/data/sample/legs.csv`), so that what the outputs print of a path, and the
//! widths of the tables that print it, do not depend on where the clone is. Its exit code, standard output, standard error and every file
//! it wrote are compared with `tests/golden/NAME/` (the root's path written back as
//! `@`). Set `GAITKIT_BLESS=1` to write the saved outputs instead of comparing; a
//! change of output is then visible, and reviewable, in `git diff`. An output over
//! 256 KiB is saved as its size and 64-bit FNV-1a hash (`PATH.fnv64`): still a
//! byte-for-byte check, without megabytes of synthetic cohort in the repository.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    fs::canonicalize(Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")).expect("repository root")
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// The cases of `cases.txt`: name and arguments.
fn cases() -> Vec<(String, Vec<String>)> {
    let text = fs::read_to_string(golden_dir().join("cases.txt")).expect("cases.txt");
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|l| {
            let (name, args) = l.split_once('|').expect("NAME | ARGS");
            let args = args.split_whitespace().map(str::to_owned).collect();
            (name.trim().to_owned(), args)
        })
        .collect()
}

/// Every file under `dir`, by path relative to it (symbolic links are not followed:
/// the `@` link to the repository is not an output).
fn files_under(dir: &Path, base: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
    for entry in fs::read_dir(dir).expect("read_dir") {
        let entry = entry.expect("entry");
        let path = entry.path();
        let kind = entry.file_type().expect("file type");
        if kind.is_symlink() {
            continue;
        }
        if kind.is_dir() {
            files_under(&path, base, out);
        } else {
            let rel = path.strip_prefix(base).expect("under base");
            out.insert(
                rel.to_string_lossy().into_owned(),
                fs::read(&path).expect("read output"),
            );
        }
    }
}

/// `bytes` with the repository root's path (and the scratch directory's) written
/// as `@` and `$OUT`, so that saved outputs do not depend on where the clone is.
fn portable(bytes: &[u8], root: &str, scratch: &str) -> Vec<u8> {
    match std::str::from_utf8(bytes) {
        Ok(text) => untimed(&text.replace(scratch, "$OUT").replace(root, "@")).into_bytes(),
        Err(_) => bytes.to_vec(),
    }
}

/// `text` with the one measured quantity of any output, `synth`'s time to write
/// (`written in 0.05 s`, `"seconds": 0.070149613`), written as `_`.
fn untimed(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let keep = |prefix: &str, suffix: &str| -> Option<String> {
            let start = line.find(prefix)? + prefix.len();
            let end = start + line[start..].find(suffix)?;
            line[start..end]
                .parse::<f64>()
                .ok()
                .map(|_| format!("{}{prefix}_{}", &line[..start - prefix.len()], &line[end..]))
        };
        match keep("written in ", " s").or_else(|| {
            keep(
                "\"seconds\": ",
                if line.trim_end().ends_with(',') {
                    ","
                } else {
                    "\n"
                },
            )
        }) {
            Some(l) => out.push_str(&l),
            None => out.push_str(line),
        }
    }
    out
}

/// The outputs of one case: `exit`, `stdout`, `stderr` and `files/<path>`.
fn run_case(args: &[String]) -> BTreeMap<String, Vec<u8>> {
    let root = root();
    let root_s = root.to_str().expect("UTF-8 root").to_owned();
    let scratch = tempfile::tempdir().expect("tempdir");
    let scratch_path = fs::canonicalize(scratch.path()).expect("canonical tempdir");
    let scratch_s = scratch_path.to_str().expect("UTF-8 tempdir").to_owned();
    std::os::unix::fs::symlink(&root, scratch_path.join("@")).expect("link @ to the root");
    let out = Command::new(env!("CARGO_BIN_EXE_gaitkit"))
        .args(args)
        .current_dir(&scratch_path)
        .env("COLUMNS", "120")
        .env_remove("GAITKIT_BLESS")
        .output()
        .expect("run gaitkit");
    let mut got = BTreeMap::new();
    got.insert(
        "exit".to_owned(),
        format!("{:?}\n", out.status.code()).into_bytes(),
    );
    got.insert(
        "stdout".to_owned(),
        portable(&out.stdout, &root_s, &scratch_s),
    );
    got.insert(
        "stderr".to_owned(),
        portable(&out.stderr, &root_s, &scratch_s),
    );
    let mut files = BTreeMap::new();
    files_under(&scratch_path, &scratch_path, &mut files);
    for (path, bytes) in files {
        let (path, bytes) = saveable(
            &format!("files/{path}"),
            portable(&bytes, &root_s, &scratch_s),
        );
        got.insert(path, bytes);
    }
    got
}

/// Outputs larger than this are saved as size and hash.
const LARGE: usize = 256 * 1024;

/// FNV-1a, 64 bits: a change detector (not a defence against a crafted collision).
fn fnv64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// What is saved for an output: itself, or its size and hash.
fn saveable(path: &str, bytes: Vec<u8>) -> (String, Vec<u8>) {
    if bytes.len() > LARGE {
        let digest = format!("{} bytes, fnv64 {:016x}\n", bytes.len(), fnv64(&bytes));
        (format!("{path}.fnv64"), digest.into_bytes())
    } else {
        (path.to_owned(), bytes)
    }
}

fn saved(name: &str) -> BTreeMap<String, Vec<u8>> {
    let dir = golden_dir().join(name);
    let mut out = BTreeMap::new();
    if dir.is_dir() {
        files_under(&dir, &dir, &mut out);
    }
    out
}

#[test]
fn every_output_is_unchanged() {
    let bless = std::env::var_os("GAITKIT_BLESS").is_some();
    let mut differences = Vec::new();
    for (name, args) in cases() {
        let got = run_case(&args);
        if bless {
            let dir = golden_dir().join(&name);
            let _ = fs::remove_dir_all(&dir);
            for (path, bytes) in &got {
                let file = dir.join(path);
                fs::create_dir_all(file.parent().expect("parent")).expect("mkdir");
                fs::write(&file, bytes).expect("write saved output");
            }
            continue;
        }
        let want = saved(&name);
        if want.is_empty() {
            differences.push(format!(
                "{name}: no saved outputs (run with GAITKIT_BLESS=1)"
            ));
            continue;
        }
        for path in want
            .keys()
            .chain(got.keys())
            .collect::<std::collections::BTreeSet<_>>()
        {
            match (want.get(path), got.get(path)) {
                (Some(w), Some(g)) if w == g => {}
                (Some(w), Some(g)) => {
                    let first = w
                        .iter()
                        .zip(g)
                        .position(|(a, b)| a != b)
                        .unwrap_or(w.len().min(g.len()));
                    let context = |b: &[u8]| {
                        let lo = first.saturating_sub(80);
                        String::from_utf8_lossy(&b[lo..(first + 80).min(b.len())]).into_owned()
                    };
                    differences.push(format!(
                        "{name}/{path}: differs at byte {first}\n  saved: {:?}\n  now:   {:?}",
                        context(w),
                        context(g)
                    ));
                }
                (Some(_), None) => differences.push(format!("{name}/{path}: no longer written")),
                (None, _) => differences.push(format!("{name}/{path}: new output")),
            }
        }
    }
    assert!(
        differences.is_empty(),
        "{} outputs changed:\n{}",
        differences.len(),
        differences.join("\n")
    );
}
