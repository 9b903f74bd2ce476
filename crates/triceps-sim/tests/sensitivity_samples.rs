//! A study's samples table (`--samples-out`), the reasons of indices that cannot be
//! computed, and slice files of the older version (v1).

use std::path::{Path, PathBuf};

use triceps_sim::sensitivity::{
    self as sens, Design, Outcome, Ranges, SensitivityError, Study, StudyOptions,
};
use triceps_sim::{Parameters, PostureLibrary, Side};

const SMALL: &str = "\
[[parameter]]
name = \"muscle_shortening_m\"
distribution = \"uniform\"
low = 0.04
high = 0.06
reason = \"t\"

[[parameter]]
name = \"posture.toe_off.knee_flexion_offset_deg\"
distribution = \"uniform\"
low = -5.0
high = 5.0
reason = \"t\"

[[parameter]]
name = \"ankle_set\"
distribution = \"discrete\"
values = [\"equinus\", \"perry\"]
reason = \"t\"
";

fn study(n: usize, design: Design) -> Study {
    let library = PostureLibrary::builtin().unwrap();
    Study {
        ranges: Ranges::parse(SMALL, Path::new("small.toml"), &library, "equinus").unwrap(),
        design,
        samples: n,
        seed: 5,
        posture_set: "equinus".into(),
        base: Parameters::default(),
        library,
        side: Side::Right,
    }
}

#[test]
fn too_few_samples_give_a_reason_and_a_warning_naming_the_minimum() {
    // Three varying factors: partial rank correlation needs 3 + 3 = 6 samples.
    let s = study(4, Design::Lhs);
    let warning = s.too_few_samples().expect("4 < 6");
    assert!(
        warning.contains("--samples 4") && warning.contains("--samples 6"),
        "{warning}"
    );
    assert_eq!(study(6, Design::Lhs).too_few_samples(), None);
    assert!(study(1, Design::Sobol)
        .too_few_samples()
        .unwrap()
        .contains("at least 2"));
    assert_eq!(study(2, Design::Sobol).too_few_samples(), None);

    let samples = s.run_rows(0..4, 2, &|| {}).unwrap();
    let defaults = s.default_runs(2).unwrap();
    let rep = s.summarize(&defaults, &samples);
    assert!(rep.indices.is_empty());
    let why = rep.indices_reason.as_deref().unwrap();
    assert!(why.contains("needs at least 6 usable samples"), "{why}");
    assert_eq!(rep.index_gaps.len(), 18);
    assert!(rep.index_gaps.iter().all(|g| g.parameter.is_none()));
    // In the JSON.
    let json = serde_json::to_value(&rep).unwrap();
    assert_eq!(json["indices_reason"].as_str(), Some(why));
    assert!(json["index_gaps"][0]["reason"]
        .as_str()
        .unwrap()
        .contains("4 of 4"));

    // The samples table: one row per sample, factors as used, the stance means.
    let table = s.sample_table(&samples);
    let header = table.header();
    assert_eq!(header[0], "sample");
    assert_eq!(
        &header[1..4],
        [
            "muscle_shortening_m",
            "posture.toe_off.knee_flexion_offset_deg",
            "ankle_set"
        ]
    );
    assert_eq!(header[4], "pelvic_retraction/soleus");
    assert_eq!(header.len(), 1 + 3 + 18 + 2 * 6);
    assert_eq!(
        header.last().unwrap(),
        "swing_lift.toe_off.knee_flexion_deg"
    );
    assert_eq!(table.rows.len(), 4);
    for (row, sample) in table.rows.iter().zip(&samples) {
        assert_eq!(row.sample, sample.sample);
        match &row.factors[2] {
            sens::Scalar::Text(t) => assert_eq!(t, &sample.posture_set),
            other => panic!("ankle_set as its name, got {other:?}"),
        }
        assert_eq!(
            row.outputs[0],
            sample.stance_mean(2, triceps_sim::Muscle::Soleus)
        );
    }
    let mut csv = Vec::new();
    table.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    assert_eq!(text.lines().count(), 5);
    assert!(text.starts_with("sample,muscle_shortening_m,"));
}

#[test]
fn samples_out_refuses_parquet() {
    match sens::SampleTable::check_path(Path::new("out.parquet")) {
        Err(e @ SensitivityError::SamplesFormat { .. }) => {
            assert!(e.to_string().contains("Parquet"), "{e}")
        }
        other => panic!("expected SamplesFormat, got {other:?}"),
    }
    assert!(sens::SampleTable::check_path(Path::new("out.csv")).is_ok());
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("triceps-sens-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn slices_merge_with_their_samples_and_v1_slices_only_among_themselves() {
    let ranges = temp("small.toml");
    std::fs::write(&ranges, SMALL).unwrap();
    let options = |shard: &str| StudyOptions {
        samples: 2,
        seed: 5,
        design: Design::Lhs,
        posture_set: None,
        ranges: Some(ranges.clone()),
        postures: None,
        set: vec!["t_max_s=0.3".into()],
        threads: Some(2),
        shard: Some(shard.into()),
    };
    let mut files = Vec::new();
    for k in ["1/2", "2/2"] {
        let (Outcome::Slice(slice), table) = sens::run_with_samples(&options(k), &()).unwrap()
        else {
            panic!("a slice")
        };
        assert_eq!(slice.kind, sens::shard::SLICE_KIND);
        assert_eq!(table.rows.len(), 1);
        let path = temp(&format!("slice{}.json", slice.shard));
        std::fs::write(&path, slice.to_json().unwrap()).unwrap();
        files.push(path);
    }
    let (report, table) = sens::merge_files_with_samples(&files).unwrap();
    assert_eq!(report.samples, 2);
    assert_eq!(
        table.rows.iter().map(|r| r.sample).collect::<Vec<_>>(),
        [0, 1]
    );

    // A slice of the older kind (no lifts) still merges with its own kind …
    let old: Vec<PathBuf> = files
        .iter()
        .map(|f| {
            // An older slice has no digest: the current file without its first key.
            let text = std::fs::read_to_string(f).unwrap();
            let (_, body) = text.split_once("\",").unwrap();
            let text =
                format!("{{{body}").replace(sens::shard::SLICE_KIND, sens::shard::SLICE_KIND_V1);
            let path = f.with_extension("v1.json");
            std::fs::write(&path, text).unwrap();
            path
        })
        .collect();
    let (old_report, _) = sens::merge_files_with_samples(&old).unwrap();
    assert_eq!(old_report.cells, report.cells);
    // … but not with the new one.
    match sens::merge_files(&[files[0].clone(), old[1].clone()]) {
        Err(e @ SensitivityError::MixedSliceKinds { .. }) => {
            assert!(e.to_string().contains("run the older shards again"), "{e}")
        }
        other => panic!("expected MixedSliceKinds, got {other:?}"),
    }

    // A slice edited by hand is refused, naming the file: a changed value, an extra
    // key, the digest removed. (The digest is XXH64 of the file's text without it.)
    let text = std::fs::read_to_string(&files[0]).unwrap();
    assert!(text.starts_with("{\"digest\":\"xxh64:"), "{text:.80}");
    let key = "\"sample\":";
    let at = text.find(key).unwrap() + key.len();
    let changed = format!("{}{}", &text[..at], text[at..].replacen('0', "7", 1));
    let extra = text.replacen("\"shard\":", "\"note\":1,\"shard\":", 1);
    let (_, body) = text.split_once("\",").unwrap();
    let undigested = format!("{{{body}");
    for (name, edited, expect) in [
        ("changed", changed, "does not match its digest"),
        ("extra", extra, "does not match its digest"),
        ("undigested", undigested, "has no digest"),
    ] {
        let path = temp(&format!("edited-{name}.json"));
        std::fs::write(&path, edited).unwrap();
        match sens::merge_files(&[path.clone(), files[1].clone()]) {
            Err(e @ SensitivityError::SliceDigest { .. }) => {
                let m = e.to_string();
                assert!(
                    m.contains(expect) && m.contains(&path.display().to_string()),
                    "{m}"
                );
            }
            other => panic!("{name}: expected SliceDigest, got {other:?}"),
        }
    }
}
