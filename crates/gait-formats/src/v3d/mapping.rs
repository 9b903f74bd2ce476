//! Which Visual3D signal is which column of the kinematics table, with its sign.
//!
//! A signal is named by its variable (row 2 of the export, e.g. `Left Hip Angles`) and
//! its component (row 5: `X`, `Y`, `Z`). The built-in table ([`Mapping::builtin`])
//! knows Visual3D's gait-template names — the joint signals `Pelvic Angles`, `Hip
//! Angles`, `Knee Angles`, `Ankle Angles`, `Foot Progression`, `Hip Moment`, … with
//! their X/Y/Z components, and the clinical single-plane names (`Pelvic Tilt`, `Hip
//! Adduction`, `Ankle Plantarflexor Moment`, `Hip Sagittal Power Generation`, …) —
//! each after a side word `Left` or `Right`. Every built-in sign is +1: the template
//! exports both sides in the clinical (Plug-in Gait) convention the kinematics table
//! stores, which the names state for the kinetics (plantarflexor, extensor moments;
//! power generation) and the curves show for the angles (docs/formats.md). A lab whose
//! names or signs differ gives a mapping file ([`Mapping::read`]), whose rows are
//! looked up before the built-in table.

use std::path::Path;

use gait_core::{Column, Side};

use super::error::V3dError;

/// Where a signal goes: a column and the factor (+1 or −1) applied to its values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Target {
    /// The kinematics table's column.
    pub column: Column,
    /// +1, or −1 to flip the sign.
    pub sign: f64,
}

/// One row of a mapping: a signal name (without the side word for the built-in
/// table), a component (`None`: any), the side (`None`: from the name's side word)
/// and the target (`None`: deliberately left out).
#[derive(Debug, Clone, PartialEq)]
struct Entry {
    name: String,
    component: Option<String>,
    side: Option<Side>,
    target: Option<Target>,
}

/// The signal-to-column table: a lab's rows first, then the built-in ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Mapping {
    lab: Vec<Entry>,
    builtin: Vec<Entry>,
}

/// What a signal of the export is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lookup {
    /// A column of the table, for this side.
    Column(Side, Target),
    /// Known, but not a column of the table (a ground reaction force, foot pitch, a
    /// frontal power): left out with a note.
    LeftOut,
    /// Not in the mapping: left out with a note.
    Unknown,
}

/// The built-in rows: (name without the side word, component or "" for any, column).
const BUILTIN: [(&str, &str, Option<Column>); 54] = [
    ("Pelvic Angles", "X", Some(Column::PelvisTilt)),
    ("Pelvic Angles", "Y", Some(Column::PelvisObliquity)),
    ("Pelvic Angles", "Z", Some(Column::PelvisRotation)),
    ("Hip Angles", "X", Some(Column::HipFlexion)),
    ("Hip Angles", "Y", Some(Column::HipAdduction)),
    ("Hip Angles", "Z", Some(Column::HipRotation)),
    ("Knee Angles", "X", Some(Column::KneeFlexion)),
    ("Knee Angles", "Y", Some(Column::KneeAdduction)),
    ("Knee Angles", "Z", Some(Column::KneeRotation)),
    ("Ankle Angles", "X", Some(Column::AnkleDorsiflexion)),
    ("Ankle Angles", "Y", Some(Column::AnkleInversion)),
    ("Ankle Angles", "Z", Some(Column::AnkleRotation)),
    ("Foot Progression", "Z", Some(Column::FootProgression)),
    ("Foot Progression", "", None),
    ("Foot Pitch Angles", "", None),
    ("Foot Pitch", "", None),
    ("Hip Moment", "X", Some(Column::HipMomentSagittal)),
    ("Hip Moment", "Y", Some(Column::HipMomentFrontal)),
    ("Hip Moment", "Z", Some(Column::HipMomentTransverse)),
    ("Knee Moment", "X", Some(Column::KneeMomentSagittal)),
    ("Knee Moment", "Y", Some(Column::KneeMomentFrontal)),
    ("Knee Moment", "Z", Some(Column::KneeMomentTransverse)),
    ("Ankle Moment", "X", Some(Column::AnkleMoment)),
    ("Ankle Moment", "Y", Some(Column::AnkleMomentFrontal)),
    ("Ankle Moment", "Z", Some(Column::AnkleMomentTransverse)),
    ("Hip Power", "X", Some(Column::HipPower)),
    ("Knee Power", "X", Some(Column::KneePower)),
    ("Ankle Power", "X", Some(Column::AnklePower)),
    ("Hip Power", "", None),
    ("Knee Power", "", None),
    ("Ankle Power", "", None),
    ("GRF", "", None),
    // The clinical single-plane names, any component.
    ("Pelvic Tilt", "", Some(Column::PelvisTilt)),
    ("Pelvic Obliquity", "", Some(Column::PelvisObliquity)),
    ("Pelvic Rotation", "", Some(Column::PelvisRotation)),
    ("Hip Flexion", "", Some(Column::HipFlexion)),
    ("Hip Adduction", "", Some(Column::HipAdduction)),
    ("Hip Rotation", "", Some(Column::HipRotation)),
    ("Knee Flexion", "", Some(Column::KneeFlexion)),
    ("Knee Adduction", "", Some(Column::KneeAdduction)),
    ("Knee Rotation", "", Some(Column::KneeRotation)),
    ("Ankle Dorsiflexion", "", Some(Column::AnkleDorsiflexion)),
    ("Ankle Inversion", "", Some(Column::AnkleInversion)),
    ("Ankle Rotation", "", Some(Column::AnkleRotation)),
    ("Ankle Plantarflexor Moment", "", Some(Column::AnkleMoment)),
    (
        "Ankle Eversion Moment",
        "",
        Some(Column::AnkleMomentFrontal),
    ),
    ("Hip Extensor Moment", "", Some(Column::HipMomentSagittal)),
    ("Hip Valgus Moment", "", Some(Column::HipMomentFrontal)),
    ("Knee Extensor Moment", "", Some(Column::KneeMomentSagittal)),
    ("Knee Valgus Moment", "", Some(Column::KneeMomentFrontal)),
    (
        "Ankle Sagittal Power Generation",
        "",
        Some(Column::AnklePower),
    ),
    ("Hip Sagittal Power Generation", "", Some(Column::HipPower)),
    (
        "Knee Sagittal Power Generation",
        "",
        Some(Column::KneePower),
    ),
    ("Vertical GRF", "", None),
];

/// The side word a name starts with (`Left`, `Right`, any case) and the rest.
pub fn split_side(name: &str) -> Option<(Side, &str)> {
    let name = name.trim();
    for (word, side) in [("left", Side::Left), ("right", Side::Right)] {
        if name.len() > word.len()
            && name[..word.len()].eq_ignore_ascii_case(word)
            && name[word.len()..].starts_with([' ', '_'])
        {
            return Some((side, name[word.len() + 1..].trim()));
        }
    }
    None
}

fn same(a: &str, b: &str) -> bool {
    a.trim().eq_ignore_ascii_case(b.trim())
}

impl Entry {
    fn matches(&self, name: &str, component: &str) -> bool {
        same(&self.name, name) && self.component.as_deref().is_none_or(|c| same(c, component))
    }
}

impl Default for Mapping {
    fn default() -> Self {
        Mapping::builtin()
    }
}

impl Mapping {
    /// The built-in table only (see the module's documentation).
    pub fn builtin() -> Mapping {
        Mapping {
            lab: Vec::new(),
            builtin: BUILTIN
                .iter()
                .map(|(name, comp, column)| Entry {
                    name: (*name).to_owned(),
                    component: (!comp.is_empty()).then(|| (*comp).to_owned()),
                    side: None,
                    target: column.map(|column| Target { column, sign: 1.0 }),
                })
                .collect(),
        }
    }

    /// The built-in table with a lab's mapping file's rows before it: a CSV with the
    /// header `variable,component,side,column,sign` — `variable` the signal as row 2
    /// of the export names it (with its side word, e.g. `Left Hip Angles`, or without
    /// one when `side` is given), `component` as row 5 names it (empty: any), `side`
    /// `L`/`R` (empty: from the variable's side word), `column` a kinematics column
    /// (`hip_flexion`, …; empty: leave the signal out), `sign` `1` or `-1` (empty: 1).
    pub fn read(path: &Path) -> Result<Mapping, V3dError> {
        let text = gait_core::input::read_text_bounded(path).map_err(|source| V3dError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Mapping::parse(&text, path)
    }

    /// [`read`](Self::read) from the file's text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Mapping, V3dError> {
        const HEADER: [&str; 5] = ["variable", "component", "side", "column", "sign"];
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text.lines().enumerate();
        let header: Vec<&str> = lines
            .next()
            .map(|(_, l)| l.split(',').map(str::trim).collect())
            .unwrap_or_default();
        if header != HEADER {
            return Err(V3dError::row(
                path,
                1,
                format!(
                    "a mapping file's header is `{}` (found `{}`)",
                    HEADER.join(","),
                    header.join(",")
                ),
            ));
        }
        let mut lab = Vec::new();
        for (i, line) in lines {
            let row = i + 1;
            if line.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = line.split(',').map(str::trim).collect();
            if f.len() != HEADER.len() {
                return Err(V3dError::row(
                    path,
                    row,
                    format!("the row has {} field(s), the header 5", f.len()),
                ));
            }
            if f[0].is_empty() {
                return Err(V3dError::cell(path, row, 1, f[0], "a variable is required"));
            }
            let side = match f[2] {
                "" => None,
                s => Some(
                    Side::parse(s)
                        .ok_or_else(|| V3dError::cell(path, row, 3, s, "expected L, R or empty"))?,
                ),
            };
            if side.is_none() && split_side(f[0]).is_none() {
                return Err(V3dError::cell(
                    path,
                    row,
                    1,
                    f[0],
                    "the variable has no side word (Left …, Right …): give the side (L or R)",
                ));
            }
            let sign = match f[4] {
                "" | "1" | "+1" => 1.0,
                "-1" => -1.0,
                s => return Err(V3dError::cell(path, row, 5, s, "expected 1 or -1")),
            };
            let target = match f[3] {
                "" => None,
                c => Some(Target {
                    column: Column::from_name(c).ok_or_else(|| {
                        V3dError::cell(
                            path,
                            row,
                            4,
                            c,
                            "not a column of the kinematics table (pelvis_tilt, hip_flexion, …, docs/formats.md)",
                        )
                    })?,
                    sign,
                }),
            };
            lab.push(Entry {
                name: f[0].to_owned(),
                component: (!f[1].is_empty()).then(|| f[1].to_owned()),
                side,
                target,
            });
        }
        Ok(Mapping {
            lab,
            builtin: Mapping::builtin().builtin,
        })
    }

    /// What the signal `variable` (row 2), component `component` (row 5) is.
    pub fn lookup(&self, variable: &str, component: &str) -> Lookup {
        let found = |e: &Entry, side: Option<Side>| match (e.target, side) {
            (Some(t), Some(s)) => Lookup::Column(s, t),
            _ => Lookup::LeftOut,
        };
        if let Some(e) = self.lab.iter().find(|e| e.matches(variable, component)) {
            return found(e, e.side.or_else(|| split_side(variable).map(|(s, _)| s)));
        }
        let Some((side, base)) = split_side(variable) else {
            return Lookup::Unknown;
        };
        match self.builtin.iter().find(|e| e.matches(base, component)) {
            Some(e) => found(e, Some(side)),
            None => Lookup::Unknown,
        }
    }

    /// The column of a normal curve's signal, the side ignored (a lab's norm holds one
    /// curve per signal): `Right Hip Angles`, `X` → hip flexion.
    pub fn normative_column(&self, variable: &str, component: &str) -> Option<Target> {
        match self.lookup(variable, component) {
            Lookup::Column(_, t) => Some(t),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_names_both_styles_and_sides() {
        let m = Mapping::builtin();
        let col = |v: &str, c: &str| match m.lookup(v, c) {
            Lookup::Column(s, t) => Some((s, t.column)),
            _ => None,
        };
        assert_eq!(
            col("Left Hip Angles", "Y"),
            Some((Side::Left, Column::HipAdduction))
        );
        assert_eq!(
            col("right knee angles", "x"),
            Some((Side::Right, Column::KneeFlexion))
        );
        assert_eq!(
            col("Left Pelvic Tilt", "X"),
            Some((Side::Left, Column::PelvisTilt))
        );
        assert_eq!(
            col("Right Ankle Plantarflexor Moment", "X"),
            Some((Side::Right, Column::AnkleMoment))
        );
        assert_eq!(m.lookup("Left GRF", "Z"), Lookup::LeftOut);
        assert_eq!(m.lookup("Left Ankle Power", "Y"), Lookup::LeftOut);
        assert_eq!(m.lookup("Hip Angles", "X"), Lookup::Unknown);
        assert_eq!(m.lookup("Left Thing", "X"), Lookup::Unknown);
    }

    #[test]
    fn a_lab_file_comes_first_and_its_errors_name_the_cell() {
        let m = Mapping::parse(
            "variable,component,side,column,sign\nLHipAngles,X,L,hip_flexion,-1\nLeft Hip Angles,Z,,,\n",
            Path::new("m.csv"),
        )
        .unwrap();
        assert_eq!(
            m.lookup("LHipAngles", "X"),
            Lookup::Column(
                Side::Left,
                Target {
                    column: Column::HipFlexion,
                    sign: -1.0
                }
            )
        );
        assert_eq!(m.lookup("Left Hip Angles", "Z"), Lookup::LeftOut);
        assert!(matches!(
            m.lookup("Left Hip Angles", "X"),
            Lookup::Column(Side::Left, _)
        ));
        let e = Mapping::parse(
            "variable,component,side,column,sign\nLHipAngles,X,L,hip_flex,1\n",
            Path::new("m.csv"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("m.csv, row 2, column 4 (`hip_flex`)"), "{e}");
        let e = Mapping::parse(
            "variable,component,side,column,sign\nLHipAngles,X,,hip_flexion,1\n",
            Path::new("m.csv"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("no side word"), "{e}");
    }
}
