//! Parquet and Arrow IPC tables read as their CSV is: the shipped samples and the
//! spatiotemporal fixture converted (`columnar::write::convert`, what `gaitkit convert`
//! runs) give the same legs and the same curves bit for bit, and the same analysis,
//! parameter table and pointwise curve comparison (what `analyze`, `params` and
//! `curves` print) to the last digit (the expected values are the CSV reader's own
//! results on the same table); hand-made columnar tables with a bad cell give the CSV
//! reader's error for the same table as CSV (same row, column, value and reason).

use std::path::{Path, PathBuf};

use gaitstats::analysis::{self, curves, AnalysisConfig, CurvesConfig, GROUP_A, GROUP_B};
use gaitstats::ingest::columnar::write::{convert, write_table, ColumnData};
use gaitstats::ingest::columnar::Columnar;
use gaitstats::{
    Cohort, Column, Criteria, Kinematics, LegsTable, ParamTable, Parameter, ReadOptions,
    SpatiotemporalTable,
};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn kin(paths: &[PathBuf]) -> Kinematics {
    Kinematics::read_with(paths, &ReadOptions::default().threads(2).block_bytes(4096)).unwrap()
}

/// Every leg's curves, SDs, toe-off and trial count as bits.
fn kin_bits(k: &Kinematics) -> Vec<(String, usize, u64, Vec<u64>)> {
    k.legs()
        .map(|l| {
            let mut bits = Vec::new();
            for c in Column::EVERY {
                bits.extend(l.column(c).iter().map(|v| v.to_bits()));
                bits.extend(l.column_sd(c).unwrap().iter().map(|v| v.to_bits()));
            }
            (
                l.key().to_string(),
                l.trials(),
                l.foot_off_pct().to_bits(),
                bits,
            )
        })
        .collect()
}

#[test]
fn samples_converted_read_to_the_same_bits() {
    let dir = tempfile::tempdir().unwrap();
    for sample in ["data/sample", "data/sample-paired"] {
        let legs_csv = root().join(sample).join("legs.csv");
        let kin_csv = root().join(sample).join("kinematics.csv");
        let want_legs = LegsTable::read(&legs_csv).unwrap();
        let want_kin = kin(std::slice::from_ref(&kin_csv));
        for (format, ext) in [
            (Columnar::Parquet, "parquet"),
            (Columnar::ArrowFile, "arrow"),
        ] {
            let legs_out = dir.path().join(format!("legs.{ext}"));
            let kin_out = dir.path().join(format!("kinematics.{ext}"));
            convert(&legs_csv, &legs_out, format).unwrap();
            convert(&kin_csv, &kin_out, format).unwrap();
            let legs = LegsTable::read(&legs_out).unwrap();
            assert_eq!(legs.legs().len(), want_legs.legs().len());
            for (a, b) in legs.legs().iter().zip(want_legs.legs()) {
                assert_eq!(a.key, b.key);
                assert_eq!(a.row, b.row);
                assert_eq!(a.diagnosis, b.diagnosis);
                assert_eq!(a.involved, b.involved);
                assert_eq!(a.age_years.map(f64::to_bits), b.age_years.map(f64::to_bits));
                assert_eq!(
                    a.body_mass_kg.map(f64::to_bits),
                    b.body_mass_kg.map(f64::to_bits)
                );
                assert_eq!(a.mg_terminal_swing, b.mg_terminal_swing);
                assert_eq!(a.last_botox_date, b.last_botox_date);
            }
            let k = kin(std::slice::from_ref(&kin_out));
            assert_eq!(k.columns(), want_kin.columns(), "{sample} {ext}");
            assert_eq!(kin_bits(&k), kin_bits(&want_kin), "{sample} {ext}");
            // One thread and large blocks: the same again.
            let one =
                Kinematics::read_with(&[kin_out], &ReadOptions::default().threads(1)).unwrap();
            assert_eq!(kin_bits(&one), kin_bits(&want_kin));
        }
    }
}

/// The paper's analysis, the parameter table and the pointwise curves of one legs and
/// one kinematics file, as JSON (serde_json writes every f64 in its shortest
/// round-trip form: the same text is the same bits) with the file names taken out.
fn results(legs: &Path, kin: &Path) -> String {
    let legs_table = LegsTable::read(legs).unwrap();
    let k = Kinematics::read_with(
        &[kin.to_path_buf()],
        &ReadOptions::default().without_trial_sd(),
    )
    .unwrap();
    let cohort = Cohort::apply(&legs_table, &k, &Criteria::default()).unwrap();
    let windows = ["stance", "midstance"];
    let mut config = AnalysisConfig::new(AnalysisConfig::study_windows());
    config.correlations = AnalysisConfig::correlation_set(
        &[GROUP_A, GROUP_B],
        &windows,
        &[Parameter::AnklePlantarflexion],
        &[Parameter::PelvicRetraction, Parameter::HipInternalRotation],
    );
    config.comparisons = AnalysisConfig::study_comparisons(GROUP_A, GROUP_B, &windows);
    let report = analysis::run(&cohort, &k, &legs_table, &config).unwrap();
    let params = ParamTable::compute(&cohort, &k, &AnalysisConfig::study_windows());
    let curves = curves(&cohort, &k, &CurvesConfig::default()).unwrap();
    let text = format!(
        "{}\n{}\n{}",
        serde_json::to_string(&report).unwrap(),
        serde_json::to_string(&params).unwrap(),
        serde_json::to_string(&curves).unwrap()
    );
    text.replace(&legs.display().to_string(), "LEGS")
        .replace(&kin.display().to_string(), "KIN")
}

#[test]
fn analysis_params_and_curves_are_the_same_from_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let legs_csv = root().join("data/sample/legs.csv");
    let kin_csv = root().join("data/sample/kinematics.csv");
    let want = results(&legs_csv, &kin_csv);
    assert!(want.contains("\"correlations\""), "the analysis ran");
    for (format, ext) in [
        (Columnar::Parquet, "parquet"),
        (Columnar::ArrowFile, "arrow"),
    ] {
        let legs = dir.path().join(format!("legs.{ext}"));
        let kin = dir.path().join(format!("kinematics.{ext}"));
        convert(&legs_csv, &legs, format).unwrap();
        convert(&kin_csv, &kin, format).unwrap();
        assert!(
            results(&legs, &kin) == want,
            "{ext}: the results differ from the CSV's"
        );
    }
}

#[test]
fn kinematics_numbers_are_stored_as_exact_decimals_or_doubles() {
    // `convert` writes a kinematics number column as the smallest decimal that holds
    // every value exactly, else as doubles: here knee_flexion has a -0 (a decimal
    // has no negative zero) and hip_rotation a 17-digit value. Both read back to the
    // CSV's bits either way.
    let dir = tempfile::tempdir().unwrap();
    let mut csv = format!(
        "{KIN_HEAD}{}{}",
        trial("P1", 1, "60.25"),
        trial("P1", 2, "61")
    );
    csv = csv.replacen(
        ",30,1,0,20,-5,-10\n",
        ",30,1,0.30000000000000004,-0,-5,-10\n",
        1,
    );
    csv = csv.replacen(",-5,-10\n", ",-5.125,-10\n", 7);
    let csv_path = dir.path().join("k.csv");
    std::fs::write(&csv_path, &csv).unwrap();
    let out = dir.path().join("k.parquet");
    let converted = convert(&csv_path, &out, Columnar::Parquet).unwrap();
    let types: std::collections::BTreeMap<&str, &str> = converted
        .columns
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_str()))
        .collect();
    assert_eq!(types["cycle_pct"], "Decimal32(9, 0)");
    assert_eq!(types["foot_off_pct"], "Decimal32(9, 2)");
    assert_eq!(types["ankle_dorsiflexion"], "Decimal32(9, 3)");
    assert_eq!(types["knee_flexion"], "Float64");
    assert_eq!(types["hip_rotation"], "Float64");
    assert_eq!(types["patient_id"], "Dictionary(Int32, Utf8)");
    let want = kin(std::slice::from_ref(&csv_path));
    let got = kin(std::slice::from_ref(&out));
    assert_eq!(kin_bits(&got), kin_bits(&want));
}

#[test]
fn spatiotemporal_converted_reads_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let csv = root().join("tests/data/leg_params/spatiotemporal.csv");
    let want = SpatiotemporalTable::read(&csv).unwrap();
    let out = dir.path().join("st.parquet");
    convert(&csv, &out, Columnar::Parquet).unwrap();
    let got = SpatiotemporalTable::read(&out).unwrap();
    assert_eq!(got.len(), want.len());
    // Debug prints every f64 in its shortest round-trip form: equal text, equal bits.
    assert_eq!(
        format!("{got:?}").replace(&out.display().to_string(), "F"),
        format!("{want:?}").replace(&csv.display().to_string(), "F")
    );
}

/// A CSV text's columns as a typed table: the named columns numbers, the rest text.
fn typed(csv: &str, numbers: &[&str]) -> Vec<(String, ColumnData)> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    header
        .iter()
        .enumerate()
        .map(|(j, h)| {
            let cells = rows.iter().map(|r| r[j]).filter(|_| true);
            let data = if numbers.contains(h) {
                ColumnData::Number(cells.map(|c| c.parse::<f64>().ok()).collect())
            } else {
                ColumnData::Text(
                    cells
                        .map(|c| (!c.is_empty()).then(|| c.to_owned()))
                        .collect(),
                )
            };
            ((*h).to_owned(), data)
        })
        .collect()
}

/// A kinematics trial of `n` samples on the grid (angles in range).
fn trial(patient: &str, trial: u32, foot_off: &str) -> String {
    (0..=100)
        .map(|k| format!("{patient},L,2020-01-15,{trial},{k},{foot_off},5,1,2,30,1,0,20,-5,-10\n"))
        .collect()
}

const KIN_HEAD: &str = "patient_id,side,visit_date,trial,cycle_pct,foot_off_pct,pelvis_tilt,pelvis_obliquity,pelvis_rotation,hip_flexion,hip_adduction,hip_rotation,knee_flexion,ankle_dorsiflexion,foot_progression\n";
const KIN_NUMBERS: [&str; 11] = [
    "cycle_pct",
    "foot_off_pct",
    "pelvis_tilt",
    "pelvis_obliquity",
    "pelvis_rotation",
    "hip_flexion",
    "hip_adduction",
    "hip_rotation",
    "knee_flexion",
    "ankle_dorsiflexion",
    "foot_progression",
];

#[test]
fn bad_kinematics_give_the_csv_error() {
    let dir = tempfile::tempdir().unwrap();
    let good = format!("{KIN_HEAD}{}{}", trial("P1", 1, "60"), trial("P1", 2, "61"));
    let cases: Vec<String> = vec![
        // An angle out of range on row 50.
        good.replacen(",30,1,0,20,", ",30,1,0,200,", 49),
        // A duplicate trial further down.
        format!("{good}{}", trial("P1", 1, "60")),
        // foot_off_pct differing within a trial.
        good.replacen(",60,", ",60.5,", 1),
        // An empty required cell (hip_flexion) on row 3.
        {
            let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
            lines[2] = lines[2].replacen(",30,", ",,", 1);
            lines.join("\n") + "\n"
        },
        // A bad side.
        good.replacen(",L,", ",X,", 150),
        // A trial that does not reach 100 %.
        {
            let mut lines: Vec<&str> = good.lines().collect();
            lines.remove(101);
            lines.join("\n") + "\n"
        },
    ];
    for (i, csv) in cases.iter().enumerate() {
        let csv_path = dir.path().join(format!("k{i}.csv"));
        std::fs::write(&csv_path, csv).unwrap();
        let want = Kinematics::read(std::slice::from_ref(&csv_path))
            .unwrap_err()
            .to_string();
        for (format, ext) in [
            (Columnar::Parquet, "parquet"),
            (Columnar::ArrowFile, "arrow"),
        ] {
            let path = dir.path().join(format!("k{i}.{ext}"));
            write_table(&path, format, &typed(csv, &KIN_NUMBERS)).unwrap();
            let got = Kinematics::read(std::slice::from_ref(&path))
                .unwrap_err()
                .to_string();
            assert_eq!(
                got.replace(&path.display().to_string(), "F"),
                want.replace(&csv_path.display().to_string(), "F"),
                "case {i} {ext}"
            );
        }
    }
}

#[test]
fn bad_legs_give_the_csv_error() {
    let dir = tempfile::tempdir().unwrap();
    for (i, csv) in [
        "patient_id,side,diagnosis,visit_date,age_years\nP1,L,diplegia,2020-01-15,7\nP1,L,diplegia,2020-01-15,7\n",
        "patient_id,side,diagnosis,visit_date,age_years\nP1,L,diplegia,2020-01-15,170\n",
        "patient_id,side,diagnosis,visit_date,age_years\nP1,L,diplegia,2020-13-15,7\n",
        "patient_id,side,visit_date,age_years\nP1,L,2020-01-15,7\n",
    ]
    .iter()
    .enumerate()
    {
        let csv_path = dir.path().join(format!("l{i}.csv"));
        std::fs::write(&csv_path, csv).unwrap();
        let want = LegsTable::read(&csv_path).unwrap_err().to_string();
        let path = dir.path().join(format!("l{i}.parquet"));
        write_table(&path, Columnar::Parquet, &typed(csv, &["age_years"])).unwrap();
        let got = LegsTable::read(&path).unwrap_err().to_string();
        assert_eq!(
            got.replace(&path.display().to_string(), "F"),
            want.replace(&csv_path.display().to_string(), "F"),
            "case {i}"
        );
    }
}

#[test]
fn a_damaged_or_mistyped_file_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cut.parquet");
    std::fs::write(&path, b"PAR1 not really").unwrap();
    let e = LegsTable::read(&path).unwrap_err().to_string();
    assert!(e.contains("not a readable Parquet file"), "{e}");
    let e = Kinematics::read(&[path]).unwrap_err().to_string();
    assert!(e.contains("not a readable Parquet file"), "{e}");
    // A number column stored as text.
    let csv = format!("{KIN_HEAD}{}", trial("P1", 1, "60"));
    let mut t = typed(&csv, &KIN_NUMBERS);
    t[9].1 = ColumnData::Text(vec![Some("30".into()); 101]);
    let path = dir.path().join("text.parquet");
    write_table(&path, Columnar::Parquet, &t).unwrap();
    let e = Kinematics::read(&[path]).unwrap_err().to_string();
    assert!(
        e.contains("hip_flexion") && e.contains("unsupported column type"),
        "{e}"
    );
}

/// `table` (a Parquet file) written again with its rows in three row groups, the
/// middle one empty (pyarrow writes such groups: an empty table, or a batch size that
/// divides the row-group length).
fn with_an_empty_row_group(table: &Path, out: &Path) {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    use parquet::arrow::arrow_writer::compute_leaves;
    use parquet::arrow::ArrowWriter;

    let reader = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(table).unwrap())
        .unwrap()
        .with_batch_size(usize::MAX)
        .build()
        .unwrap();
    let schema = arrow_array::RecordBatchReader::schema(&reader);
    let batches: Vec<_> = reader.map(Result::unwrap).collect();
    let all = arrow_select::concat::concat_batches(&schema, &batches).unwrap();
    let half = all.num_rows() / 2;
    let parts = [
        all.slice(0, half),
        all.slice(half, 0),
        all.slice(half, all.num_rows() - half),
    ];
    // The writer's own file writer and column factory: a row group written column
    // by column, which may hold no rows (ArrowWriter::write skips an empty batch).
    let (mut writer, factory) =
        ArrowWriter::try_new(std::fs::File::create(out).unwrap(), schema.clone(), None)
            .unwrap()
            .into_serialized_writer()
            .unwrap();
    for (i, part) in parts.iter().enumerate() {
        let mut columns = factory.create_column_writers(i).unwrap();
        let mut next = columns.iter_mut();
        for (field, array) in schema.fields().iter().zip(part.columns()) {
            for leaf in compute_leaves(field, array).unwrap() {
                next.next().unwrap().write(&leaf).unwrap();
            }
        }
        let mut group = writer.next_row_group().unwrap();
        for c in columns {
            c.close().unwrap().append_to_row_group(&mut group).unwrap();
        }
        group.close().unwrap();
    }
    let meta = writer.close().unwrap();
    let rows: Vec<i64> = meta.row_groups().iter().map(|g| g.num_rows()).collect();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[1], 0, "{rows:?}");
}

#[test]
fn an_empty_row_group_is_not_the_end_of_the_table() {
    // Every row after an empty row group is read, with one thread (one row group a
    // window) and with two.
    let dir = tempfile::tempdir().unwrap();
    let sample = root().join("data/sample");
    let (kin_csv, legs_csv) = (sample.join("kinematics.csv"), sample.join("legs.csv"));
    let (kin_pq, legs_pq) = (
        dir.path().join("kinematics.parquet"),
        dir.path().join("legs.parquet"),
    );
    convert(&kin_csv, &kin_pq, Columnar::Parquet).unwrap();
    convert(&legs_csv, &legs_pq, Columnar::Parquet).unwrap();
    let (kin_gap, legs_gap) = (
        dir.path().join("kinematics-gap.parquet"),
        dir.path().join("legs-gap.parquet"),
    );
    with_an_empty_row_group(&kin_pq, &kin_gap);
    with_an_empty_row_group(&legs_pq, &legs_gap);
    let want = kin(std::slice::from_ref(&kin_csv));
    for threads in [1, 2] {
        let k = Kinematics::read_with(
            std::slice::from_ref(&kin_gap),
            &ReadOptions::default().threads(threads),
        )
        .unwrap();
        assert_eq!(k.len(), want.len(), "{threads} threads");
        assert_eq!(kin_bits(&k), kin_bits(&want), "{threads} threads");
    }
    let legs = LegsTable::read(&legs_gap).unwrap();
    let want = LegsTable::read(&legs_csv).unwrap();
    assert_eq!(legs.legs().len(), want.legs().len());
    for (a, b) in legs.legs().iter().zip(want.legs()) {
        assert_eq!((&a.key, a.row), (&b.key, b.row));
    }
}
