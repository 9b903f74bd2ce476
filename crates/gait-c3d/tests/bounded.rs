//! Every count or size read from a C3D file is checked against the file before
//! anything is allocated, and no arithmetic on header fields wraps.
//!
//! The five crash classes found against c3dio 0.8, each on a file built in the test
//! (tests/support/build.rs), give a clean error or a correct read: a valid file with ≥ 53
//! events, `EVENT:USED` negative, `FORCE_PLATFORM:CHANNEL` missing, an analog count of 0
//! in the header, analog samples per frame = −1 (and the other u16 header and
//! parameter counts at their extremes). This test binary's allocator records the largest
//! single allocation of each thread: it must stay under 8 × the file's length + 16 MiB
//! (a decoded f64 sample is at most 4× the 2 bytes it comes from).

// The crate's error carries the file's path and the offending value, as the library does.
#![allow(clippy::result_large_err)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;

use gait_c3d::{import_capture, C3dError, Capture, ImportOptions, Side};

#[path = "support/build.rs"]
mod build;
use build::{gait_events, Param, Spec, Val};

struct Peak;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

// A counting allocator is unsafe by its trait's contract; it only forwards to the
// system allocator and records the largest request.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        System.realloc(ptr, layout, new_size)
    }
}

fn note(size: usize) {
    let _ = LARGEST.try_with(|c| c.set(c.get().max(size)));
}

#[global_allocator]
static ALLOC: Peak = Peak;

/// Reads `bytes` as the reader, as a capture, and imports it (with an EMG channel
/// named), asserting the bound on the largest single allocation; returns the import.
fn exercise(name: &str, bytes: &[u8]) -> Result<gait_c3d::FileImport, C3dError> {
    LARGEST.with(|c| c.set(0));
    let path = Path::new(name);
    let read = gait_c3d::reader::read(path, bytes);
    if let Ok(f) = &read {
        let _ = gait_c3d::info::file_info(path, f);
        let _ = gait_c3d::info::write_points_csv(f, std::io::sink(), path);
        let _ = gait_c3d::info::write_analogs_csv(f, std::io::sink(), path);
    }
    let result = Capture::from_bytes(path, bytes).and_then(|c| {
        let options = ImportOptions {
            emg_channels: vec![(Side::Left, "EMG1".into())],
            ..Default::default()
        };
        import_capture(&c, &options)
    });
    let largest = LARGEST.with(Cell::get);
    let bound = 8 * bytes.len() + (16 << 20);
    assert!(
        largest <= bound,
        "{name}: largest single allocation {largest} bytes > 8 × {} + 16 MiB",
        bytes.len()
    );
    result
}

fn walking(strides: usize) -> Spec {
    let mut s = Spec::pig(0);
    s.events = gait_events(strides, 0.4, 0.05);
    let last = s.events.iter().map(|e| e.2).fold(0.0f32, f32::max);
    s.frames = (last * 100.0) as usize + 20;
    s
}

#[test]
fn a_valid_file_with_53_or_more_events_imports_every_cycle() {
    for strides in [13, 14, 40] {
        let spec = walking(strides);
        // 2 sides × (strides + 1 strikes + strides offs)
        let n = 2 * (2 * strides + 1);
        assert!(n >= 54, "{n}");
        let f = exercise("many_events.c3d", &spec.build()).unwrap();
        for side in &f.sides {
            assert_eq!(
                side.cycles.len(),
                strides,
                "{:?}: {:?}",
                side.side,
                side.skipped
            );
            assert!(side.skipped.is_empty(), "{:?}", side.skipped);
            // Foot off at 60 % of each 40-frame stride.
            for c in &side.cycles {
                assert_eq!(c.cycle.end - c.cycle.start, 40);
                assert!((c.foot_off_pct - 60.0).abs() < 2.6, "{}", c.foot_off_pct);
            }
        }
        let capture = Capture::from_bytes(Path::new("x.c3d"), &spec.build()).unwrap();
        assert_eq!(capture.events().len(), n);
    }
}

#[test]
fn event_used_negative_is_an_error_naming_it() {
    for used in [-1i16, -32768] {
        let mut spec = walking(3);
        spec.replace.push(Param {
            group: "EVENT".into(),
            name: "USED".into(),
            value: Val::Ints(vec![used]),
        });
        let e = exercise("neg_used.c3d", &spec.build()).unwrap_err();
        let msg = e.to_string();
        assert!(
            matches!(&e, C3dError::BadParameter { group, name, .. } if group == "EVENT" && name == "USED"),
            "{e:?}"
        );
        assert!(
            msg.contains("EVENT:USED") && msg.contains(&used.to_string()),
            "{msg}"
        );
    }
    // More events declared than the file lists: an error naming the counts.
    let mut spec = walking(3);
    spec.replace.push(Param {
        group: "EVENT".into(),
        name: "USED".into(),
        value: Val::Ints(vec![i16::MAX]),
    });
    let msg = exercise("big_used.c3d", &spec.build())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("EVENT:USED = 32767"), "{msg}");
}

#[test]
fn force_platform_channel_missing_is_read() {
    let mut spec = walking(3);
    spec.drop.push("FORCE_PLATFORM:CHANNEL".into());
    let f = exercise("no_fp_channel.c3d", &spec.build()).unwrap();
    assert_eq!(f.sides[0].cycles.len(), 3);
    assert_eq!(f.sides[1].cycles.len(), 3);
    // FORCE_PLATFORM:USED = 1 with no group at all.
    let mut spec = walking(3);
    for n in ["USED", "TYPE", "ZERO", "CORNERS", "ORIGIN", "CHANNEL"] {
        if n != "USED" {
            spec.drop.push(format!("FORCE_PLATFORM:{n}"));
        }
    }
    assert_eq!(
        exercise("fp_used_only.c3d", &spec.build()).unwrap().sides[0]
            .cycles
            .len(),
        3
    );
}

#[test]
fn an_analog_count_of_zero_in_the_header_reads() {
    // Header word 3 (analog measurements per frame) = 0 while ANALOG:USED = 2: the
    // parameters decide (as ezc3d); the data section holds the analogs.
    let mut spec = walking(3);
    spec.header_words.push((3, 0));
    let bytes = spec.build();
    let f = exercise("analog0_header.c3d", &bytes).unwrap();
    assert_eq!(f.sides[0].cycles.len(), 3);
    let file = gait_c3d::reader::read(Path::new("x"), &bytes).unwrap();
    assert_eq!(file.analogs.count, 2);
    assert_eq!(file.analogs.samples(), spec.frames * 10);
    // No analog at all: header 0, samples per frame 0, ANALOG:USED 0 and no labels.
    let mut spec = walking(3);
    spec.analog_channels = 0;
    spec.analog_per_frame = 0;
    spec.replace.push(Param {
        group: "ANALOG".into(),
        name: "RATE".into(),
        value: Val::Floats(vec![0.0]),
    });
    let bytes = spec.build();
    let f = exercise("no_analog.c3d", &bytes).unwrap();
    assert_eq!(f.sides[1].cycles.len(), 3);
    // The EMG channel asked for is absent: the side's EMG says why, the kinematics stay.
    let p = f.emg[0].problem.as_deref().unwrap();
    assert!(p.contains("no analog channel EMG1"), "{p}");
    let file = gait_c3d::reader::read(Path::new("x"), &bytes).unwrap();
    assert_eq!((file.analogs.count, file.analogs.samples()), (0, 0));
    // Header analog count 0 and samples per frame 0 but ANALOG:USED > 0 and no rate.
    let mut spec = walking(3);
    spec.header_words.push((3, 0));
    spec.header_words.push((10, 0));
    spec.drop.push("ANALOG:RATE".into());
    let _ = exercise("analog0_spf0.c3d", &spec.build());
}

#[test]
fn analog_samples_per_frame_minus_one_is_bounded() {
    // Header word 10 = 0xFFFF (−1 as a signed word), with and without ANALOG:RATE, and
    // ANALOG:USED = −1 (65535 channels): the frame size exceeds the file, so no frame
    // is read (an error for import: the data section is too short), and nothing is
    // allocated from the declared sizes.
    for (drop_rate, used) in [
        (false, None),
        (true, None),
        (true, Some(-1i16)),
        (false, Some(-1)),
    ] {
        let mut spec = walking(3);
        spec.header_words.push((10, 0xFFFF));
        if drop_rate {
            spec.drop.push("ANALOG:RATE".into());
        }
        if let Some(u) = used {
            spec.replace.push(Param {
                group: "ANALOG".into(),
                name: "USED".into(),
                value: Val::Ints(vec![u]),
            });
        }
        let bytes = spec.build();
        let r = exercise("spf_minus_one.c3d", &bytes);
        if drop_rate || used.is_some() {
            let e = r.unwrap_err();
            assert!(matches!(e, C3dError::Truncated { .. }), "{e:?}");
        } else {
            // ANALOG:RATE / POINT:RATE gives the 10 samples per frame the data hold.
            assert_eq!(r.unwrap().sides[0].cycles.len(), 3);
        }
    }
    // ANALOG:RATE huge against a tiny POINT:RATE: samples per frame saturate; the
    // frame size is computed without wrapping and exceeds the file.
    for (arate, prate) in [(3.0e38f32, 1e-30f32), (f32::INFINITY, 100.0), (1e9, 1e-9)] {
        let mut spec = walking(3);
        spec.replace.push(Param {
            group: "ANALOG".into(),
            name: "RATE".into(),
            value: Val::Floats(vec![arate]),
        });
        spec.replace.push(Param {
            group: "POINT".into(),
            name: "RATE".into(),
            value: Val::Floats(vec![prate]),
        });
        let _ = exercise("rates.c3d", &spec.build());
    }
}

#[test]
fn extreme_counts_in_header_and_parameters_are_bounded() {
    // Every u16 count of the header and of POINT/ANALOG at 0, 1, 0x7FFF, 0x8000 and
    // 0xFFFF: an error or a read, never a panic or an allocation beyond the bound.
    let base = walking(2);
    for v in [0u16, 1, 0x7FFF, 0x8000, 0xFFFF] {
        for w in [2usize, 3, 4, 5, 9, 10, 151] {
            let mut s = base.clone();
            s.header_words.push((w, v));
            let _ = exercise("header_word.c3d", &s.build());
        }
        for (g, n) in [
            ("POINT", "USED"),
            ("POINT", "FRAMES"),
            ("ANALOG", "USED"),
            ("EVENT", "USED"),
            ("TRIAL", "ACTUAL_START_FIELD"),
        ] {
            let mut s = base.clone();
            let p = Param {
                group: g.into(),
                name: n.into(),
                value: Val::Ints(vec![v as i16, v as i16]),
            };
            if n == "ACTUAL_START_FIELD" {
                s.extra.push(p);
            } else {
                s.replace.push(p);
            }
            let _ = exercise("param_count.c3d", &s.build());
        }
    }
    // Event times that overflow a frame number: an error or a skip, never a wrap.
    for t in [f32::MAX, -f32::MAX, 1e30, -1e30] {
        let mut s = base.clone();
        s.events[1].2 = t;
        let _ = exercise("event_time.c3d", &s.build());
    }
}

/// Found by the `c3d` fuzz target (fuzz/README.md): a parameter with more dimensions
/// than the standard's 7 (up to 255 of up to 255 each) overflowed the product of its
/// dimensions ("attempt to multiply with overflow" in reader::parameter). Now the
/// product saturates and the record is refused as running past the next one.
#[test]
fn a_parameter_with_255_dimensions_is_an_error_not_an_overflow() {
    for (ndims, d) in [(8usize, 255u8), (20, 255), (255, 255), (255, 1), (9, 16)] {
        let mut spec = walking(2);
        spec.extra.push(Param {
            group: "POINT".into(),
            name: "DIMS".into(),
            value: Val::Raw {
                kind: 2,
                dims: vec![d; ndims],
                data: vec![0; 4],
            },
        });
        let r = exercise("many_dims.c3d", &spec.build());
        if d == 1 {
            // 255 dimensions of 1: one integer; the file reads (a gap after the record
            // is tolerated) and imports.
            assert_eq!(r.unwrap().sides[0].cycles.len(), 2);
            continue;
        }
        let e = r.unwrap_err();
        assert!(
            matches!(e, C3dError::Parameters { .. })
                && e.to_string().contains("run past the record"),
            "{e}"
        );
    }
}
