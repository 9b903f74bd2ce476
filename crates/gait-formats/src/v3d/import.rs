//! A whole Visual3D export imported: its trial curves cut into one cycle per source
//! file and side, its normal curves, its temporal-distance summary; and the tables
//! written through the one writer of each format.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gait_c3d::kinematics::{CycleColumns, TrialKey, ANGLE_COLUMNS, CYCLE_SAMPLES};
use gait_c3d::spatiotemporal::{write_spatiotemporal_rows, SpatiotemporalRow};
use gait_core::{Column, Side};
use gaitstats::normative::{normative_variable, NormalCurve};

use super::error::V3dError;
use super::file::{ExportColumn, ExportFile, FileKind};
use super::mapping::{split_side, Lookup, Mapping, Target};

/// The speed a Visual3D norm is written under: gaitkit's default (`Free`), so that
/// `--normative FILE` takes it without `--normative-speed`.
pub const NORM_SPEED: &str = gaitstats::normative::DEFAULT_SPEED;

/// What the caller decides about an import.
#[derive(Debug, Clone)]
pub struct V3dOptions {
    /// The patient id of every trial.
    pub patient_id: String,
    /// The visit date (ISO `YYYY-MM-DD`).
    pub visit_date: String,
    /// The condition of every trial, written as a `condition` column; `None`: none.
    pub condition: Option<String>,
    /// Which signal is which column.
    pub mapping: Mapping,
}

/// One cycle of one side of one source file, in the kinematics table's signs.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct V3dCycle {
    /// The source file (row 1 of the export), e.g. `Gait FB - IOR 1.c3d`.
    pub source: String,
    /// The side.
    pub side: Side,
    /// `foot_off_pct`: the side's mean stance time over its mean cycle time in the
    /// temporal-distance table (%; the export gives no foot off per trial).
    pub foot_off_pct: f64,
    /// The nine angles, [`ANGLE_COLUMNS`] order, 101 samples each.
    pub angles: Vec<Vec<f64>>,
    /// Ankle moment, N·m/kg.
    pub ankle_moment: Option<Vec<f64>>,
    /// Ankle power, W/kg.
    pub ankle_power: Option<Vec<f64>>,
    /// One per [`gait_c3d::OPTIONAL_COLUMNS`].
    pub optional: Vec<Option<Vec<f64>>>,
}

impl CycleColumns for V3dCycle {
    fn foot_off_pct(&self) -> f64 {
        self.foot_off_pct
    }
    fn angles(&self) -> &[Vec<f64>] {
        &self.angles
    }
    fn ankle_moment(&self) -> Option<&[f64]> {
        self.ankle_moment.as_deref()
    }
    fn ankle_power(&self) -> Option<&[f64]> {
        self.ankle_power.as_deref()
    }
    fn optional(&self, k: usize) -> Option<&[f64]> {
        self.optional.get(k).and_then(Option::as_deref)
    }
}

/// Something of the export not imported, and why.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Note {
    /// The file it is in.
    pub file: PathBuf,
    /// What was left out and why.
    pub note: String,
}

/// One file of the export and what it was read as.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct FileRead {
    /// The file.
    pub path: PathBuf,
    /// What it holds.
    pub kind: FileKind,
}

/// A whole export imported.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct V3dImport {
    /// The options' patient, visit and condition.
    pub patient_id: String,
    /// The visit date.
    pub visit_date: String,
    /// The condition.
    pub condition: Option<String>,
    /// Every file read, in name order.
    pub files: Vec<FileRead>,
    /// The cycles, left then right, each side in the export's column order.
    pub cycles: Vec<V3dCycle>,
    /// The normal curves found (the normative table's variable names), in column order.
    #[serde(skip)]
    pub normative: Vec<(String, NormalCurve)>,
    /// The spatiotemporal parameters per side, from the temporal-distance table.
    #[serde(skip)]
    pub spatiotemporal: Vec<SpatiotemporalRow>,
    /// Visual3D's own MAP values (name as in `MAP.txt`, value), when the export has one.
    pub visual3d_map: Vec<(String, f64)>,
    /// What was left out, and why.
    pub notes: Vec<Note>,
}

/// Whether a source file is a static (standing) trial: its name says `static`, as
/// Visual3D's and Nexus's static trials are named.
pub fn is_static(source: &str) -> bool {
    source.to_ascii_lowercase().contains("static")
}

/// The files of the inputs: each file as given, each folder's `*.txt` files (not its
/// subfolders), sorted by path.
pub fn export_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, V3dError> {
    let mut out = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let io = |source| V3dError::Io {
                path: input.clone(),
                source,
            };
            for e in std::fs::read_dir(input).map_err(io)? {
                let p = e.map_err(io)?.path();
                if p.is_file() && p.extension().is_some_and(|x| x.eq_ignore_ascii_case("txt")) {
                    out.push(p);
                }
            }
        } else {
            out.push(input.clone());
        }
    }
    out.sort();
    out.dedup();
    if out.is_empty() {
        return Err(V3dError::Export(format!(
            "no Visual3D export file (*.txt) in {}",
            inputs
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(out)
}

/// A signal's curve on its way into a cycle: the values and where they came from.
struct Signal<'a> {
    file: &'a Path,
    column: &'a ExportColumn,
    target: Target,
}

/// The variable a normal curve's signal names: `Right Hip Angles_X_RHS_RHS` → (`Right
/// Hip Angles`, `X`), Visual3D's name of a norm made from the right cycles.
fn norm_signal(variable: &str) -> Option<(&str, &str)> {
    let mut parts = variable.rsplitn(4, '_');
    let (_, _, component, name) = (parts.next()?, parts.next()?, parts.next()?, parts.next()?);
    Some((name, component))
}

/// The temporal-distance table's values by name.
fn temporal_values(f: &ExportFile) -> Result<BTreeMap<String, f64>, V3dError> {
    if f.samples != 1 {
        return Err(V3dError::Format {
            path: f.path.clone(),
            row: None,
            column: None,
            value: None,
            reason: format!(
                "a temporal-distance table has one row of values; this one has {}",
                f.samples
            ),
        });
    }
    Ok(f.columns
        .iter()
        .filter_map(|c| c.values[0].map(|v| (c.variable.clone(), v)))
        .collect())
}

/// The spatiotemporal row of one side from the temporal-distance values (the mapping
/// is in docs/formats.md), with its foot off.
fn side_spatiotemporal(
    values: &BTreeMap<String, f64>,
    side: Side,
    file: &Path,
    options: &V3dOptions,
) -> (Option<f64>, SpatiotemporalRow) {
    let s = if side == Side::Left { "Left" } else { "Right" };
    let o = if side == Side::Left { "Right" } else { "Left" };
    let get = |name: &str| values.get(name).copied();
    let side_mean = |what: &str| get(&format!("{s}_{what}_Mean"));
    let cycle = side_mean("Cycle_Time");
    let ratio = |a: Option<f64>| match (a, cycle) {
        (Some(a), Some(c)) if c > 0.0 => Some(100.0 * a / c),
        _ => None,
    };
    let foot_off = ratio(side_mean("Stance_Time"));
    let double = match (
        side_mean("Initial_Double_Limb_Support_Time"),
        side_mean("Terminal_Double_Limb_Support_Time"),
    ) {
        (Some(a), Some(b)) => Some(a + b),
        _ => get("Double_Limb_Support_Time_Ave").or(get("Double_Limb_Support_Time_Mean")),
    };
    let step = side_mean("Step_Time");
    let values = [
        cycle,
        side_mean("Strides_Per_Minute").map(|x| 2.0 * x),
        foot_off,
        ratio(side_mean("Initial_Double_Limb_Support_Time")),
        match (step, cycle) {
            (Some(st), Some(c)) if c > 0.0 => Some(100.0 * (c - st) / c),
            _ => None,
        },
        step,
        get(&format!("{o}_Swing_Time_Mean")),
        double,
        side_mean("Stride_Length"),
        side_mean("Step_Length"),
        get(&format!("{s}_Speed")).or(get("Speed")),
        get("Stride_Width_Mean"),
    ];
    (
        foot_off,
        SpatiotemporalRow {
            patient_id: options.patient_id.clone(),
            side,
            visit_date: options.visit_date.clone(),
            condition: options.condition.clone(),
            trial: String::new(),
            file: file.display().to_string(),
            start_frame: None,
            end_frame: None,
            values,
        },
    )
}

/// Imports the export files (or folders of them) `inputs`.
pub fn import(inputs: &[PathBuf], options: &V3dOptions) -> Result<V3dImport, V3dError> {
    let paths = export_files(inputs)?;
    let files = paths
        .iter()
        .map(|p| ExportFile::read(p))
        .collect::<Result<Vec<_>, _>>()?;
    import_files(&files, options)
}

/// [`import`] of files already read.
pub fn import_files(files: &[ExportFile], options: &V3dOptions) -> Result<V3dImport, V3dError> {
    let mut notes = Vec::new();
    let mut read = Vec::new();
    // (side, source) → column → signal; sources in first-seen order per side.
    let mut signals: BTreeMap<(Side, usize), BTreeMap<Column, Signal<'_>>> = BTreeMap::new();
    let mut sources: Vec<String> = Vec::new();
    let mut statics: Vec<(String, &Path)> = Vec::new();
    let mut normative: Vec<(String, NormalCurve)> = Vec::new();
    let mut norm_from: BTreeMap<String, &Path> = BTreeMap::new();
    let mut temporal: Option<(&Path, BTreeMap<String, f64>)> = None;
    let mut visual3d_map = Vec::new();
    for f in files {
        let kind = f.kind();
        read.push(FileRead {
            path: f.path.clone(),
            kind,
        });
        match kind {
            FileKind::Map => {
                visual3d_map.extend(f.columns.iter().filter_map(|c| {
                    c.values
                        .first()
                        .copied()
                        .flatten()
                        .map(|v| (c.variable.clone(), v))
                }));
            }
            FileKind::TemporalDistance => {
                if let Some((first, _)) = &temporal {
                    return Err(V3dError::Export(format!(
                        "two temporal-distance tables: {} and {}",
                        first.display(),
                        f.path.display()
                    )));
                }
                temporal = Some((&f.path, temporal_values(f)?));
            }
            FileKind::Norm => {
                let (mean, sd) = (&f.columns[0], &f.columns[1]);
                let target = norm_signal(&mean.variable)
                    .and_then(|(name, comp)| options.mapping.normative_column(name, comp));
                let Some(target) = target else {
                    notes.push(Note {
                        file: f.path.clone(),
                        note: format!(
                            "normal curve `{}`: not a column of the kinematics table, left out",
                            mean.variable
                        ),
                    });
                    continue;
                };
                let variable = normative_variable(target.column).to_owned();
                if let Some(first) = norm_from.insert(variable.clone(), &f.path) {
                    return Err(V3dError::Export(format!(
                        "two normal curves of {variable}: {} and {}",
                        first.display(),
                        f.path.display()
                    )));
                }
                let n = f.samples;
                let full = |c: &ExportColumn| -> Result<Vec<f64>, V3dError> {
                    c.values
                        .iter()
                        .enumerate()
                        .map(|(i, v)| {
                            v.ok_or_else(|| {
                                V3dError::cell(
                                    &f.path,
                                    i + 6,
                                    c.number,
                                    "",
                                    "a normal curve needs every sample",
                                )
                            })
                        })
                        .collect()
                };
                let pct = (0..n)
                    .map(|i| 100.0 * i as f64 / (n.max(2) - 1) as f64)
                    .collect();
                let means = full(mean)?.into_iter().map(|v| v * target.sign).collect();
                let curve =
                    NormalCurve::new(pct, means, full(sd)?).map_err(|reason| V3dError::Format {
                        path: f.path.clone(),
                        row: None,
                        column: None,
                        value: None,
                        reason,
                    })?;
                normative.push((variable, curve));
            }
            FileKind::Curves => {
                let mut unknown: Vec<String> = Vec::new();
                for c in &f.columns {
                    if is_static(&c.source) {
                        if !statics.iter().any(|(s, _)| *s == c.source) {
                            statics.push((c.source.clone(), &f.path));
                        }
                        continue;
                    }
                    let target = match options.mapping.lookup(&c.variable, &c.component) {
                        Lookup::Column(side, t) => (side, t),
                        other => {
                            let what = format!("`{}` {}", c.variable, c.component);
                            if !unknown.contains(&what) {
                                notes.push(Note {
                                    file: f.path.clone(),
                                    note: format!(
                                        "{what}: {}, left out",
                                        if other == Lookup::LeftOut {
                                            "not a column of the kinematics table"
                                        } else {
                                            "not a signal the mapping knows (a mapping file names a lab's own signals)"
                                        }
                                    ),
                                });
                                unknown.push(what);
                            }
                            continue;
                        }
                    };
                    if f.samples != CYCLE_SAMPLES {
                        return Err(V3dError::Format {
                            path: f.path.clone(),
                            row: None,
                            column: Some(c.number),
                            value: None,
                            reason: format!(
                                "{} samples: a trial's curve has 101 (0, 1, …, 100 % of the cycle; Visual3D's time normalisation to 101 points)",
                                f.samples
                            ),
                        });
                    }
                    let source = match sources.iter().position(|s| *s == c.source) {
                        Some(i) => i,
                        None => {
                            sources.push(c.source.clone());
                            sources.len() - 1
                        }
                    };
                    let (side, target) = target;
                    let slot = signals.entry((side, source)).or_default();
                    if let Some(first) = slot.get(&target.column) {
                        return Err(V3dError::Format {
                            path: f.path.clone(),
                            row: Some(2),
                            column: Some(c.number),
                            value: Some(c.variable.clone()),
                            reason: format!(
                                "{} of {} ({}) is also in {}, column {}",
                                target.column.name(),
                                c.source,
                                side.letter(),
                                first.file.display(),
                                first.column.number
                            ),
                        });
                    }
                    slot.insert(
                        target.column,
                        Signal {
                            file: &f.path,
                            column: c,
                            target,
                        },
                    );
                }
            }
        }
    }
    for (source, file) in &statics {
        notes.push(Note {
            file: file.to_path_buf(),
            note: format!("{source}: a static trial (its name says so), left out"),
        });
    }
    if signals.is_empty() {
        return Err(V3dError::Export(
            "the export has no walking trial's curves the mapping knows (Left Hip Angles, …)"
                .into(),
        ));
    }
    let (td_path, td) = temporal.ok_or_else(|| {
        V3dError::Export(
            "the export has no temporal-distance table (Temporal Distance.txt): the kinematics table needs each side's foot off (Left_Stance_Time_Mean / Left_Cycle_Time_Mean)".into(),
        )
    })?;
    let mut spatiotemporal = Vec::new();
    let mut foot_off = BTreeMap::new();
    for side in Side::BOTH {
        if !signals.keys().any(|(s, _)| *s == side) {
            continue;
        }
        let (fo, row) = side_spatiotemporal(&td, side, td_path, options);
        let s = if side == Side::Left { "Left" } else { "Right" };
        let fo = fo.filter(|f| *f > 0.0 && *f < 100.0).ok_or_else(|| {
            V3dError::Export(format!(
                "{}: no {s}_Stance_Time_Mean and {s}_Cycle_Time_Mean giving a foot off between 0 and 100 % (the kinematics table needs each side's foot off)",
                td_path.display()
            ))
        })?;
        foot_off.insert(side, fo);
        spatiotemporal.push(row);
    }
    let mut cycles = Vec::new();
    for ((side, source), cols) in &signals {
        cycles.push(cycle(
            &sources[*source],
            *side,
            foot_off[side],
            cols,
            &mut notes,
        )?);
    }
    Ok(V3dImport {
        patient_id: options.patient_id.clone(),
        visit_date: options.visit_date.clone(),
        condition: options.condition.clone(),
        files: read,
        cycles,
        normative,
        spatiotemporal,
        visual3d_map,
        notes,
    })
}

/// One cycle from its signals: the nine angles required, the rest where present (a
/// kinetic curve with an empty sample is left out with a note).
fn cycle(
    source: &str,
    side: Side,
    foot_off_pct: f64,
    cols: &BTreeMap<Column, Signal<'_>>,
    notes: &mut Vec<Note>,
) -> Result<V3dCycle, V3dError> {
    let curve = |column: Column| -> Option<Result<Vec<f64>, (&Signal<'_>, usize)>> {
        let s = cols.get(&column)?;
        Some(
            s.column
                .values
                .iter()
                .enumerate()
                .map(|(i, v)| v.map(|v| v * s.target.sign).ok_or((s, i)))
                .collect(),
        )
    };
    let mut angles = Vec::with_capacity(ANGLE_COLUMNS.len());
    for column in &Column::ALL[..ANGLE_COLUMNS.len()] {
        match curve(*column) {
            Some(Ok(v)) => angles.push(v),
            Some(Err((s, i))) => {
                return Err(V3dError::cell(
                    s.file,
                    i + 6,
                    s.column.number,
                    "",
                    format!("{source}: an angle ({}) needs every sample of the cycle", column.name()),
                ))
            }
            None => {
                return Err(V3dError::Export(format!(
                    "{source} ({}): no signal gives {} (the nine angles of the kinematics table are required; a mapping file names a lab's own signals)",
                    side.letter(),
                    column.name()
                )))
            }
        }
    }
    let mut optional_curve = |column: Column| match curve(column) {
        Some(Ok(v)) => Some(v),
        Some(Err((s, i))) => {
            notes.push(Note {
                file: s.file.to_path_buf(),
                note: format!(
                    "{source} ({}): {} has an empty sample (row {}), left empty",
                    side.letter(),
                    column.name(),
                    i + 6
                ),
            });
            None
        }
        None => None,
    };
    let ankle_moment = optional_curve(Column::AnkleMoment);
    let ankle_power = optional_curve(Column::AnklePower);
    let optional = Column::OPTIONAL
        .iter()
        .map(|c| optional_curve(*c))
        .collect();
    Ok(V3dCycle {
        source: source.to_owned(),
        side,
        foot_off_pct,
        angles,
        ankle_moment,
        ankle_power,
        optional,
    })
}

impl V3dImport {
    /// The kinematics rows: each cycle a trial `<source stem>_<side>1` (one cycle per
    /// source file and side), left then right.
    pub fn trials(&self) -> Vec<(TrialKey, &V3dCycle)> {
        self.cycles
            .iter()
            .map(|c| {
                let stem = Path::new(&c.source)
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| c.source.clone());
                (
                    TrialKey {
                        patient_id: self.patient_id.clone(),
                        side: c.side,
                        visit_date: self.visit_date.clone(),
                        condition: self.condition.clone(),
                        trial: format!("{stem}_{}1", c.side.letter()),
                    },
                    c,
                )
            })
            .collect()
    }

    /// Writes the kinematics table (gait-c3d's writer, the format `import-c3d` writes).
    pub fn write_kinematics<W: std::io::Write>(&self, out: W, path: &Path) -> Result<(), V3dError> {
        Ok(gait_c3d::kinematics::write_table(
            out,
            &self.trials(),
            path,
        )?)
    }

    /// Writes the normal curves as a normative table at [`NORM_SPEED`] (the format
    /// `--normative` reads); an export without a norm is an error.
    pub fn write_normative<W: std::io::Write>(&self, out: W, path: &Path) -> Result<(), V3dError> {
        if self.normative.is_empty() {
            return Err(V3dError::Export(
                "the export has no normal curve (Norm … files: two P2D columns, mean and SD) the mapping knows".into(),
            ));
        }
        Ok(gaitstats::normative::write_table(
            out,
            path,
            NORM_SPEED,
            &self.normative,
        )?)
    }

    /// Writes the per-side spatiotemporal parameters (the format `import-c3d
    /// --spatiotemporal-out` writes, one row per side).
    pub fn write_spatiotemporal<W: std::io::Write>(
        &self,
        out: W,
        path: &Path,
    ) -> Result<(), V3dError> {
        Ok(write_spatiotemporal_rows(out, &self.spatiotemporal, path)?)
    }

    /// The side word of a signal, for a caller that shows the export's names.
    pub fn side_of(variable: &str) -> Option<Side> {
        split_side(variable).map(|(s, _)| s)
    }
}

/// Where an import writes its tables (`None`: not written).
#[derive(Debug, Clone, Default)]
pub struct V3dOutputs {
    /// The kinematics table.
    pub kinematics: PathBuf,
    /// The normative table of the export's norm.
    pub normative: Option<PathBuf>,
    /// The per-side spatiotemporal table.
    pub spatiotemporal: Option<PathBuf>,
}

impl V3dImport {
    /// Writes the tables `outputs` names: kinematics, then normative and
    /// spatiotemporal.
    pub fn write(&self, outputs: &V3dOutputs) -> Result<(), V3dError> {
        type Writer =
            fn(&V3dImport, std::io::BufWriter<std::fs::File>, &Path) -> Result<(), V3dError>;
        let tables: [(Option<&PathBuf>, Writer); 3] = [
            (Some(&outputs.kinematics), |i, w, p| {
                i.write_kinematics(w, p)
            }),
            (outputs.normative.as_ref(), |i, w, p| {
                i.write_normative(w, p)
            }),
            (outputs.spatiotemporal.as_ref(), |i, w, p| {
                i.write_spatiotemporal(w, p)
            }),
        ];
        // Everything checked before a file is created: a norm-less export asked for a
        // normative table leaves no kinematics file behind.
        if outputs.normative.is_some() && self.normative.is_empty() {
            return self.write_normative(std::io::sink(), Path::new(""));
        }
        for (path, write) in tables {
            let Some(path) = path else { continue };
            let f = std::fs::File::create(path).map_err(|source| V3dError::Io {
                path: path.clone(),
                source,
            })?;
            write(self, std::io::BufWriter::new(f), path)?;
        }
        Ok(())
    }
}

/// [`import`] and [`V3dImport::write`]: the one call of `gaitkit import-v3d`.
pub fn import_to(
    inputs: &[PathBuf],
    options: &V3dOptions,
    outputs: &V3dOutputs,
) -> Result<V3dImport, V3dError> {
    let imported = import(inputs, options)?;
    imported.write(outputs)?;
    Ok(imported)
}
