//! The reader takes any byte source: a path, a byte slice, an open file. The name the
//! caller gives stands where the path would in every error, so a file read from bytes
//! fails with the same text as the file read from its path.

use std::path::{Path, PathBuf};

use gait_c3d::{reader, Capture};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/c3d")
        .join(name)
}

#[test]
fn a_malformed_file_fails_alike_from_bytes_and_from_its_path() {
    for name in ["badParameterOffset.c3d", "Empty.c3d"] {
        let path = data(name);
        let shown = path.display().to_string();
        let given = format!("upload/{name}");
        let from_path = reader::read_path(&path).unwrap_err().to_string();
        assert!(from_path.starts_with(&shown), "{from_path}");
        let bytes = std::fs::read(&path).unwrap();
        let from_slice = reader::read_from(&given, bytes.as_slice())
            .unwrap_err()
            .to_string();
        assert_eq!(from_slice, from_path.replace(&shown, &given));
        let from_file = reader::read_from(&given, std::fs::File::open(&path).unwrap())
            .unwrap_err()
            .to_string();
        assert_eq!(from_file, from_slice);
        let from_capture = Capture::from_reader(&given, bytes.as_slice())
            .unwrap_err()
            .to_string();
        assert_eq!(from_capture, from_slice);
        // The bytes-and-name reader says the same.
        let in_memory = reader::read(Path::new(&given), &bytes)
            .unwrap_err()
            .to_string();
        assert_eq!(in_memory, from_slice);
    }
}

#[test]
fn a_file_reads_the_same_from_bytes_and_from_its_path() {
    let path = data("PiG_Motion3_FF.c3d");
    let from_path = reader::read_path(&path).unwrap();
    let from_file = reader::read_from(&path, std::fs::File::open(&path).unwrap()).unwrap();
    // Missing samples are NaN, so the two are compared as printed.
    assert_eq!(format!("{from_path:?}"), format!("{from_file:?}"));
    assert!(from_path.points.frames > 0);
}

#[test]
fn a_failing_source_is_an_io_error_naming_the_given_name() {
    struct Broken;
    impl std::io::Read for Broken {
        fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("connection reset"))
        }
    }
    let e = reader::read_from("stream.c3d", Broken).unwrap_err();
    assert!(matches!(e, gait_c3d::C3dError::Io { .. }), "{e:?}");
    assert_eq!(e.to_string(), "stream.c3d: cannot read the file");
    assert_eq!(e.path(), Path::new("stream.c3d"));
}
