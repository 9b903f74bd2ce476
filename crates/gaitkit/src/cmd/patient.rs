//! `gaitkit patient --legs L --kinematics K PATIENT_ID [--visit DATE ...]
//! [--condition C ...] [--normative FILE] [--speed S] [--out patient.html] [--pdf]`:
//! the single-patient clinical report, one self-contained print-ready HTML page.
//!
//! The page: the Plug-in Gait layout of kinematics (pelvis, hip, knee, ankle, foot
//! progression; sagittal, frontal, transverse columns) and the kinetics the data have
//! (ankle moment and power), each leg's mean ± SD over its trials with its toe-off, left
//! red and right green, earlier visits dashed, over the normal band; the spatiotemporal
//! table (trials, toe-off); the Movement Analysis Profile with each leg's Gait Profile
//! Score and the overall GPS (Baker et al. 2009, from `gaitstats::indices`); with two or
//! more visits the GPS change against its minimal clinically important difference of
//! 1.6° (Baker et al. 2012). The normative set in use is named on every figure and
//! table. See docs/patient.md.
//!
//! Exit codes: 0 success; 1 bad input (an unknown patient, visit or condition, a
//! normative table without a needed variable), an unwritable file, or `--pdf` without
//! headless Chromium (the HTML page is written first); 2 usage.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::{bail, Context};
use chrono::NaiveDate;
use clap::Args;
use gaitstats::indices::{LegScores, MovementAnalysisProfile, GPS_MCID_DEG, GPS_VARIABLES};
use gaitstats::normative::NormativeSet;
use gaitstats::{Column, Kinematics, LegCurves, LegKey, LegRecord, LegsTable, Side};

use super::input::{NormativeArgs, SAMPLE_LEGS};
use super::report::{esc, html_table};
use crate::figures::curves::{normal_label, NormalBand};
use crate::figures::patient::{
    LegSeries, MapFigure, MapGroup, PatientPanel, LEFT_COLOUR, RIGHT_COLOUR,
};
use crate::figures::{self, NORMAL_COLOUR};
use crate::render::{num, Table};
use gait_study::Cell;

#[derive(Args, Debug)]
pub struct PatientArgs {
    /// The patient, as the legs table's `patient_id`.
    #[arg(value_name = "PATIENT_ID")]
    pub patient: String,
    /// The legs table (CSV, one row per leg per gait analysis).
    #[arg(long, value_name = "FILE")]
    pub legs: PathBuf,
    /// Kinematics: a CSV file or glob pattern (repeat the flag for more; one value per
    /// flag, so that PATIENT_ID may follow).
    #[arg(long, value_name = "FILE|GLOB", required = true)]
    pub kinematics: Vec<String>,
    /// A visit to show, YYYY-MM-DD (repeatable); default: every visit of the patient.
    #[arg(long = "visit", value_name = "DATE")]
    pub visits: Vec<String>,
    /// A condition to show (repeatable; default: every condition of the visits shown);
    /// needs a `condition` column in the legs table.
    #[arg(long = "condition", value_name = "C")]
    pub conditions: Vec<String>,
    #[command(flatten)]
    pub normative: NormativeArgs,
    /// The HTML file to write.
    #[arg(long, value_name = "FILE.html", default_value = "patient.html")]
    pub out: PathBuf,
    /// Also print the page to PDF (the --out path with .pdf) through headless Chromium
    /// (`chromium` on PATH, or the CHROMIUM variable).
    #[arg(long)]
    pub pdf: bool,
}

/// One visit (and condition) of the patient: its legs' records, curves and scores.
struct Visit<'a> {
    date: NaiveDate,
    condition: Option<String>,
    /// Left then right, where the legs table has the leg.
    records: Vec<&'a LegRecord>,
    /// Left, right: the leg's curves where the kinematics have it.
    curves: [Option<&'a LegCurves>; 2],
    scores: [Option<LegScores>; 2],
}

impl Visit<'_> {
    /// `2003-11-07`, or `2003-11-07 afo` with a condition.
    fn name(&self) -> String {
        match &self.condition {
            Some(c) => format!("{} {c}", self.date),
            None => self.date.to_string(),
        }
    }

    fn map(&self) -> Option<MovementAnalysisProfile> {
        Some(MovementAnalysisProfile {
            left: self.scores[0].clone()?,
            right: self.scores[1].clone()?,
        })
    }

    fn gps(&self, side: usize) -> Option<f64> {
        self.scores[side].as_ref().and_then(LegScores::gps)
    }

    fn overall(&self) -> Option<f64> {
        self.map().and_then(|m| m.overall_gps())
    }
}

const SIDES: [(Side, &str); 2] = [(Side::Left, "L"), (Side::Right, "R")];

pub fn run(args: &PatientArgs) -> anyhow::Result<ExitCode> {
    let set = args.normative.resolve()?;
    let legs = LegsTable::read(&args.legs).context("reading the legs table")?;
    if !args.conditions.is_empty() && !legs.has_column("condition") {
        bail!(
            "--condition {}: the legs table {} has no `condition` column",
            args.conditions.join(", "),
            args.legs.display()
        );
    }
    let records: Vec<&LegRecord> = legs
        .legs()
        .iter()
        .filter(|r| r.key.patient_id == args.patient)
        .collect();
    if records.is_empty() {
        let mut ids: Vec<&str> = legs
            .legs()
            .iter()
            .map(|r| r.key.patient_id.as_str())
            .collect();
        ids.dedup();
        let shown: Vec<&str> = ids.iter().take(5).copied().collect();
        bail!(
            "patient `{}` is not in the legs table {} (its {} patients include {})",
            args.patient,
            args.legs.display(),
            ids.len(),
            shown.join(", ")
        );
    }
    let mut dates: Vec<NaiveDate> = records.iter().map(|r| r.key.visit_date).collect();
    dates.sort();
    dates.dedup();
    let mut chosen = Vec::new();
    for v in &args.visits {
        let d: NaiveDate = v
            .trim()
            .parse()
            .with_context(|| format!("--visit {v}: expected a date YYYY-MM-DD"))?;
        if !dates.contains(&d) {
            bail!(
                "--visit {v}: patient `{}` has no visit on that date (visits: {})",
                args.patient,
                dates
                    .iter()
                    .map(|d| d.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        chosen.push(d);
    }
    let mut conditions: Vec<&str> = records
        .iter()
        .filter_map(|r| r.key.condition.as_deref())
        .collect();
    conditions.sort();
    conditions.dedup();
    for c in &args.conditions {
        if !conditions.contains(&c.as_str()) {
            bail!(
                "--condition {c}: patient `{}` has no such condition (conditions: {})",
                args.patient,
                if conditions.is_empty() {
                    "none".to_owned()
                } else {
                    conditions.join(", ")
                }
            );
        }
    }
    // The sessions shown: (visit, condition) pairs of the patient, filtered.
    let mut sessions: Vec<(NaiveDate, Option<String>)> = records
        .iter()
        .filter(|r| chosen.is_empty() || chosen.contains(&r.key.visit_date))
        .filter(|r| {
            args.conditions.is_empty()
                || r.key
                    .condition
                    .as_ref()
                    .is_some_and(|c| args.conditions.contains(c))
        })
        .map(|r| (r.key.visit_date, r.key.condition.clone()))
        .collect();
    // By date, then conditions in the order --condition gave them (the first is the
    // baseline of the GPS change), else alphabetically.
    let rank = |c: &Option<String>| {
        c.as_ref()
            .and_then(|c| args.conditions.iter().position(|x| x == c))
            .unwrap_or(usize::MAX)
    };
    sessions.sort_by(|a, b| (a.0, rank(&a.1), &a.1).cmp(&(b.0, rank(&b.1), &b.1)));
    sessions.dedup();
    if sessions.is_empty() {
        bail!(
            "patient `{}` has no visit {} in condition {}",
            args.patient,
            args.visits.join(", "),
            args.conditions.join(", ")
        );
    }
    let files = Kinematics::expand(&args.kinematics).context("finding the kinematics files")?;
    let kin = Kinematics::read(&files).context("reading the kinematics")?;

    let mut visits = Vec::new();
    for (date, condition) in sessions {
        let mut curves = [None, None];
        let mut scores = [None, None];
        for (i, (side, _)) in SIDES.iter().enumerate() {
            let key = LegKey {
                patient_id: args.patient.clone(),
                side: *side,
                visit_date: date,
                condition: condition.clone(),
            };
            if let Some(c) = kin.get(&key) {
                curves[i] = Some(c);
                scores[i] = Some(
                    LegScores::compute(c, &set)
                        .with_context(|| format!("the gait indices of leg {key}"))?,
                );
            }
        }
        visits.push(Visit {
            date,
            records: records
                .iter()
                .copied()
                .filter(|r| r.key.visit_date == date && r.key.condition == condition)
                .collect(),
            condition,
            curves,
            scores,
        });
    }
    if visits.iter().all(|v| v.curves.iter().all(Option::is_none)) {
        bail!(
            "patient `{}` has no kinematics in {} for the visits shown",
            args.patient,
            args.kinematics.join(", ")
        );
    }

    let page = Page {
        args,
        set: &set,
        kin: &kin,
        visits: &visits,
    };
    let html = page.html()?;
    std::fs::write(&args.out, html)
        .with_context(|| format!("--out: writing {}", args.out.display()))?;
    println!("{}", args.out.display());
    if args.pdf {
        let pdf = args.out.with_extension("pdf");
        print_pdf(&args.out, &pdf)?;
        println!("{}", pdf.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Headless Chromium: the CHROMIUM variable, or `chromium` / `chromium-browser` on PATH.
fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser"].iter().find_map(|name| {
        std::env::split_paths(&path)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    })
}

/// Prints the page to `pdf` (A4, the page's own print stylesheet).
fn print_pdf(html: &Path, pdf: &Path) -> anyhow::Result<()> {
    let Some(chromium) = find_chromium() else {
        bail!(
            "--pdf: headless Chromium was not found (install Debian's `chromium`, or set \
             CHROMIUM to its path); the HTML page {} was written",
            html.display()
        );
    };
    let abs = std::fs::canonicalize(html).with_context(|| format!("{}", html.display()))?;
    let profile = tempfile_dir(pdf)?;
    let out = Command::new(&chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-extensions",
            "--no-pdf-header-footer",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--print-to-pdf={}", pdf.display()))
        .arg(format!("file://{}", abs.display()))
        .output()
        .with_context(|| format!("--pdf: running {}", chromium.display()));
    let _ = std::fs::remove_dir_all(&profile);
    let out = out?;
    if !out.status.success() || !pdf.is_file() {
        bail!(
            "--pdf: {} could not print {}: {}",
            chromium.display(),
            html.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(())
}

/// A fresh Chromium profile directory beside the PDF.
fn tempfile_dir(pdf: &Path) -> anyhow::Result<PathBuf> {
    let dir = pdf
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .join(format!(".gaitkit-chromium-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    Ok(dir)
}

/// Table cells from the page's formatted text: numbers (as [`num`] wrote them, `+`
/// for a signed change, `—` for missing) become number cells, so they are aligned as
/// numbers; anything else stays text.
fn typed(row: Vec<String>) -> Vec<Cell> {
    row.into_iter()
        .map(|t| {
            if t == "—" {
                return Cell::num(None, 0);
            }
            match t.parse::<f64>() {
                Ok(v) => {
                    let decimals = t.split_once('.').map_or(0, |(_, d)| d.len());
                    if t.starts_with('+') {
                        Cell::signed(Some(v), decimals)
                    } else {
                        Cell::num(Some(v), decimals)
                    }
                }
                Err(_) => Cell::text(t),
            }
        })
        .collect()
}

/// A panel's title and axis text, Plug-in Gait signs.
fn describe(c: Column) -> (&'static str, &'static str) {
    match c {
        Column::PelvisTilt => ("Pelvic tilt", "deg (anterior +)"),
        Column::PelvisObliquity => ("Pelvic obliquity", "deg (up +)"),
        Column::PelvisRotation => ("Pelvic rotation", "deg (internal +)"),
        Column::HipFlexion => ("Hip flexion", "deg (flexion +)"),
        Column::HipAdduction => ("Hip adduction", "deg (adduction +)"),
        Column::HipRotation => ("Hip rotation", "deg (internal +)"),
        Column::KneeFlexion => ("Knee flexion", "deg (flexion +)"),
        Column::AnkleDorsiflexion => ("Ankle dorsiflexion", "deg (dorsiflexion +)"),
        Column::FootProgression => ("Foot progression", "deg (internal +)"),
        Column::AnkleMoment => ("Ankle moment", "N·m/kg (plantarflexor +)"),
        Column::AnklePower => ("Ankle power", "W/kg (generation +)"),
        // The optional columns: their name and unit (no panel of the layout uses them).
        c => (c.name(), c.unit()),
    }
}

/// The Plug-in Gait layout: rows pelvis, hip, knee, ankle (with the foot progression
/// in its transverse column, as in the conventional report); columns sagittal,
/// frontal, transverse; `Err(text)` a cell the kinematics table cannot fill.
type LayoutCell = Result<Column, &'static str>;
const LAYOUT: [(&str, [LayoutCell; 3]); 4] = [
    (
        "Pelvis",
        [
            Ok(Column::PelvisTilt),
            Ok(Column::PelvisObliquity),
            Ok(Column::PelvisRotation),
        ],
    ),
    (
        "Hip",
        [
            Ok(Column::HipFlexion),
            Ok(Column::HipAdduction),
            Ok(Column::HipRotation),
        ],
    ),
    (
        "Knee",
        [
            Ok(Column::KneeFlexion),
            Err("Knee varus/valgus: not in gaitkit's kinematics table"),
            Err("Knee rotation: not in gaitkit's kinematics table"),
        ],
    ),
    (
        "Ankle / foot",
        [
            Ok(Column::AnkleDorsiflexion),
            Err(""),
            Ok(Column::FootProgression),
        ],
    ),
];

struct Page<'a> {
    args: &'a PatientArgs,
    set: &'a NormativeSet,
    kin: &'a Kinematics,
    visits: &'a [Visit<'a>],
}

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em auto;max-width:1200px;padding:0 1em;color:#111}\
h1{font-size:1.5em;margin:.2em 0}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:.15em;margin-top:1.4em}\
table{border-collapse:collapse;margin:.6em 0;font-size:.85em}caption{text-align:left;font-weight:bold;padding:.3em 0}\
th,td{border:1px solid #ddd;padding:.15em .45em}th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}\
figure{margin:0}figure svg{width:100%;height:auto;display:block}figcaption{font-size:.85em;color:#444}\
.grid{display:grid;grid-template-columns:5.5em repeat(3,1fr);gap:.3em .6em;align-items:center}\
.grid .head{font-weight:bold;text-align:center}.grid .row{font-weight:bold}\
.missing{font-size:.8em;color:#666;border:1px dashed #ccc;padding:.5em;text-align:center}\
.kinetics{display:grid;grid-template-columns:repeat(3,1fr);gap:.3em .6em}\
.legend{display:flex;flex-wrap:wrap;gap:.4em 1.4em;font-size:.85em;margin:.4em 0}.legend svg{vertical-align:middle}\
.note{background:#fff8e0;border:1px solid #e8d890;padding:.4em .8em;font-size:.9em}.refs{font-size:.8em;color:#444}\
@page{size:A4 portrait;margin:10mm}\
@media print{body{margin:0;max-width:none;font-size:10pt}h2{break-after:avoid}figure,table,.grid>*{break-inside:avoid}\
#map-section{break-before:page}}";

impl Page<'_> {
    /// A leg's series in a panel of column `c`, visit by visit, left then right.
    fn series(&self, c: Column) -> Vec<LegSeries> {
        let n = self.visits.len();
        let mut out = Vec::new();
        for (i, v) in self.visits.iter().enumerate() {
            for (s, curves) in v.curves.iter().enumerate() {
                let Some(curves) = curves else { continue };
                let mean = curves.column(c).to_vec();
                if mean.iter().all(|x| !x.is_finite()) {
                    continue;
                }
                out.push(LegSeries {
                    left: s == 0,
                    visit_index: i,
                    visits: n,
                    mean,
                    sd: curves
                        .column_sd(c)
                        .expect("the patient report reads the kinematics with SDs")
                        .to_vec(),
                    toe_off_pct: curves.foot_off_pct(),
                });
            }
        }
        out
    }

    /// The panel of `c` as a `<figure>` with inline SVG, or a note when the data lack it.
    fn panel(&self, c: Column) -> anyhow::Result<String> {
        let (title, y_desc) = describe(c);
        let series = self.series(c);
        if !self.kin.columns().contains(&c) || series.is_empty() {
            return Ok(format!(
                "<div class=\"missing\" id=\"missing-{}\">{title}: no data for this patient</div>",
                c.name()
            ));
        }
        let normal = self.set.column(c).map(|n| NormalBand {
            pct: n.pct().to_vec(),
            mean: n.mean().to_vec(),
            sd: n.sd().to_vec(),
            label: normal_label(self.set),
        });
        let p = PatientPanel {
            id: format!("panel-{}", c.name()),
            title: title.to_owned(),
            y_desc: y_desc.to_owned(),
            series,
            normal,
        };
        let svg = figures::to_svg(&p)?;
        Ok(format!(
            "<figure class=\"figure panel\" id=\"{}\">{svg}</figure>",
            p.id
        ))
    }

    fn visit_label(&self, i: usize) -> String {
        let v = &self.visits[i];
        let style = if i + 1 == self.visits.len() {
            "solid"
        } else {
            "dashed"
        };
        if self.visits.len() > 1 {
            format!("{} ({style})", v.name())
        } else {
            v.name()
        }
    }

    fn legend(&self) -> String {
        let line = |colour: plotters::style::RGBColor, dashed: bool| {
            format!(
                "<svg width=\"34\" height=\"12\" aria-hidden=\"true\"><line x1=\"1\" y1=\"6\" x2=\"33\" y2=\"6\" \
                 stroke=\"rgb({},{},{})\" stroke-width=\"2.5\"{}/></svg>",
                colour.0,
                colour.1,
                colour.2,
                if dashed { " stroke-dasharray=\"5,4\"" } else { "" }
            )
        };
        let mut s = String::from("<div class=\"legend\">");
        let _ = write!(
            s,
            "<span>{} left</span><span>{} right</span>",
            line(LEFT_COLOUR, false),
            line(RIGHT_COLOUR, false)
        );
        if self.visits.len() > 1 {
            for i in 0..self.visits.len() {
                let _ = write!(
                    s,
                    "<span>{} {}</span>",
                    line(
                        plotters::style::RGBColor(90, 90, 90),
                        i + 1 != self.visits.len()
                    ),
                    esc(&self.visit_label(i))
                );
            }
        }
        let _ = write!(
            s,
            "<span>lighter band: ± 1 SD over the leg's trials</span>\
             <span>tick at the top: the leg's mean toe-off</span>\
             <span><svg width=\"24\" height=\"12\" aria-hidden=\"true\"><rect width=\"24\" height=\"12\" \
             fill=\"rgb({},{},{})\"/></svg> {}</span></div>",
            NORMAL_COLOUR.0,
            NORMAL_COLOUR.1,
            NORMAL_COLOUR.2,
            esc(&normal_label(self.set))
        );
        s
    }

    fn spatiotemporal(&self) -> Table {
        let mut t = Table::new(
            "spatiotemporal",
            "Spatiotemporal parameters (per leg, mean over its trials)",
            &[
                "visit",
                "side",
                "trials",
                "toe-off (% of cycle)",
                "toe-off SD (% of cycle)",
                "age (years)",
                "body mass (kg)",
            ],
        );
        for v in self.visits {
            for (s, (side, code)) in SIDES.iter().enumerate() {
                let Some(c) = v.curves[s] else { continue };
                let rec = v.records.iter().find(|r| r.key.side == *side);
                let sd = c.foot_off_sd();
                t.push(typed(vec![
                    v.name(),
                    (*code).to_owned(),
                    c.trials().to_string(),
                    num(Some(c.foot_off_pct()), 1),
                    num(sd.is_finite().then_some(sd), 1),
                    num(rec.and_then(|r| r.age_years), 1),
                    num(rec.and_then(|r| r.body_mass_kg), 1),
                ]));
            }
        }
        t
    }

    fn gvs_table(&self) -> Table {
        let mut header = vec!["variable".to_owned()];
        for v in self.visits {
            for (_, code) in SIDES {
                header.push(format!("{} {code} (deg)", v.name()));
            }
        }
        let h: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut t = Table::new(
            "gvs",
            &format!(
                "Gait Variable Scores and Gait Profile Scores (deg), against {}",
                self.set.label()
            ),
            &h,
        );
        for c in GPS_VARIABLES {
            let mut row = vec![format!("GVS {}", describe(c).0.to_lowercase())];
            for v in self.visits {
                for s in 0..2 {
                    row.push(num(v.scores[s].as_ref().and_then(|x| x.gvs(c)), 2));
                }
            }
            t.push(typed(row));
        }
        let mut row = vec!["GPS".to_owned()];
        for v in self.visits {
            for s in 0..2 {
                row.push(num(v.gps(s), 2));
            }
        }
        t.push(typed(row));
        let mut row = vec!["overall GPS (both legs)".to_owned()];
        for v in self.visits {
            row.push(num(v.overall(), 2));
            row.push(String::new());
        }
        t.push(typed(row));
        t
    }

    fn change_table(&self) -> Option<Table> {
        if self.visits.len() < 2 {
            return None;
        }
        let mut t = Table::new(
            "gps-change",
            &format!(
                "GPS change from the first visit (or condition) shown, against the minimal clinically important difference of {GPS_MCID_DEG}° (Baker et al. 2012); normal reference {}",
                self.set.label()
            ),
            &[
                "from",
                "to",
                "GPS",
                "from (deg)",
                "to (deg)",
                "change (deg)",
                "MCID (deg)",
                "meaning",
            ],
        );
        let first = &self.visits[0];
        for v in &self.visits[1..] {
            let rows: [(&str, Option<f64>, Option<f64>); 3] = [
                ("left", first.gps(0), v.gps(0)),
                ("right", first.gps(1), v.gps(1)),
                ("overall", first.overall(), v.overall()),
            ];
            for (what, a, b) in rows {
                let d = a.zip(b).map(|(a, b)| b - a);
                let meaning = match d {
                    None => "not computable",
                    Some(d) if d <= -GPS_MCID_DEG => "better by at least the MCID",
                    Some(d) if d >= GPS_MCID_DEG => "worse by at least the MCID",
                    Some(_) => "within the MCID",
                };
                t.push(typed(vec![
                    first.name(),
                    v.name(),
                    what.to_owned(),
                    num(a, 2),
                    num(b, 2),
                    d.map(|d| format!("{d:+.2}")).unwrap_or_else(|| "—".into()),
                    format!("{GPS_MCID_DEG}"),
                    meaning.to_owned(),
                ]));
            }
        }
        Some(t)
    }

    fn map_figure(&self) -> MapFigure {
        let mut groups = Vec::new();
        for c in GPS_VARIABLES {
            let mut bars = Vec::new();
            for (i, v) in self.visits.iter().enumerate() {
                for s in 0..2 {
                    if v.curves[s].is_some() {
                        bars.push((Some(s == 0), i, v.scores[s].as_ref().and_then(|x| x.gvs(c))));
                    }
                }
            }
            groups.push(MapGroup {
                label: describe(c).0.to_owned(),
                bars,
            });
        }
        let mut bars = Vec::new();
        let mut overall = Vec::new();
        for (i, v) in self.visits.iter().enumerate() {
            for s in 0..2 {
                if v.curves[s].is_some() {
                    bars.push((Some(s == 0), i, v.gps(s)));
                }
            }
            overall.push((None, i, v.overall()));
        }
        groups.push(MapGroup {
            label: "GPS".to_owned(),
            bars,
        });
        groups.push(MapGroup {
            label: "Overall GPS".to_owned(),
            bars: overall,
        });
        MapFigure {
            groups,
            visits: self.visits.len(),
            normative: self.set.label(),
        }
    }

    fn html(&self) -> anyhow::Result<String> {
        let a = self.args;
        let mut s = String::new();
        let first = self.visits[0].records.first();
        let diagnosis = first
            .and_then(|r| r.diagnosis.clone())
            .unwrap_or_else(|| "—".into());
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
             <title>gaitkit patient {id}</title><style>{STYLE}</style></head><body>\n\
             <h1>Gait analysis: patient {id}</h1>\n\
             <p>Diagnosis: {diag}. Visit{plural} shown: {visits}. Normal reference: <b>{set}</b>. \
             Legs table <code>{legs}</code>; kinematics <code>{kin}</code>; gaitkit {ver}.</p>\n",
            id = esc(&a.patient),
            diag = esc(&diagnosis),
            plural = if self.visits.len() > 1 { "s" } else { "" },
            visits = self
                .visits
                .iter()
                .map(Visit::name)
                .collect::<Vec<_>>()
                .join(", "),
            set = esc(&self.set.label()),
            legs = esc(&a.legs.display().to_string()),
            kin = esc(&a.kinematics.join(", ")),
            ver = env!("CARGO_PKG_VERSION"),
        );
        if a.legs.ends_with(SAMPLE_LEGS) {
            s.push_str(
                "<p class=\"note\">These inputs are the shipped sample: SYNTHETIC — NOT PATIENT DATA \
                 (see data/sample/README.txt).</p>\n",
            );
        }
        for (i, v) in self.visits.iter().enumerate() {
            for (k, (_, code)) in SIDES.iter().enumerate() {
                if v.curves[k].is_none() {
                    let _ = writeln!(
                        s,
                        "<p class=\"note\">Visit {}: no kinematics for the {code} leg; it is left out.</p>",
                        esc(&self.visit_label(i))
                    );
                }
            }
        }

        s.push_str("<h2 id=\"kinematics\">Kinematics</h2>\n");
        s.push_str(&self.legend());
        s.push_str("<div class=\"grid\"><div></div><div class=\"head\">Sagittal</div><div class=\"head\">Frontal</div><div class=\"head\">Transverse</div>\n");
        for (row, cells) in LAYOUT {
            let _ = write!(s, "<div class=\"row\">{row}</div>");
            for cell in cells {
                match cell {
                    Ok(c) => s.push_str(&self.panel(c)?),
                    Err("") => s.push_str("<div></div>"),
                    Err(note) => {
                        let _ = write!(s, "<div class=\"missing\">{}</div>", esc(note));
                    }
                }
            }
            s.push('\n');
        }
        s.push_str("</div>\n");

        s.push_str("<h2 id=\"kinetics\">Kinetics</h2>\n<div class=\"kinetics\">");
        let kinetic = [Column::AnkleMoment, Column::AnklePower];
        let mut any = false;
        for c in kinetic {
            if self.kin.columns().contains(&c) && !self.series(c).is_empty() {
                any = true;
                s.push_str(&self.panel(c)?);
            }
        }
        s.push_str("</div>\n");
        if !any {
            s.push_str("<p class=\"note\">No kinetics for this patient (the ankle moment and power columns are empty or absent): the kinetics panels are left out.</p>\n");
        }
        s.push_str("<p class=\"missing\">Hip and knee moments and powers are not in gaitkit's kinematics table: their panels are left out.</p>\n");

        s.push_str("<h2 id=\"spatiotemporal\">Spatiotemporal</h2>\n");
        s.push_str(&html_table(&self.spatiotemporal()));
        s.push_str("<p class=\"missing\">Walking speed, cadence and stride length are not in gaitkit's input tables: only the toe-off (stance phase) is shown.</p>\n");

        s.push_str("<section id=\"map-section\"><h2 id=\"map\">Movement Analysis Profile and Gait Profile Score</h2>\n");
        let map = self.map_figure();
        let _ = writeln!(
            s,
            "<figure class=\"figure\" id=\"fig-map\">{}<figcaption>Gait Variable Score (RMS difference from the normal mean over the {} samples of {}) of each variable, \
             each leg's GPS (RMS of its nine GVS) and the overall GPS (15 GVS: the left pelvis and both legs' hip, knee, ankle and foot), \
             Baker et al. 2009. Left red, right green{}.</figcaption></figure>",
            figures::to_svg(&map)?,
            self.set
                .column(Column::KneeFlexion)
                .map(|c| c.pct().len())
                .unwrap_or(0),
            esc(&self.set.label()),
            if self.visits.len() > 1 {
                "; earlier visits pale, the last full colour; visits in date order within each group"
            } else {
                ""
            }
        );
        s.push_str(&html_table(&self.gvs_table()));
        if let Some(t) = self.change_table() {
            s.push_str(&html_table(&t));
        }
        s.push_str("</section>\n");
        let _ = writeln!(
            s,
            "<p class=\"refs\">Baker R, McGinley JL, Schwartz MH, Beynon S, Rozumalski A, Graham HK, Tirosh O. \
             The Gait Profile Score and Movement Analysis Profile. Gait Posture 30 (2009) 265–269. \
             Baker R, McGinley JL, Schwartz M, Thomason P, Rodda J, Graham HK. The minimal clinically important \
             difference for the Gait Profile Score. Gait Posture 35 (2012) 612–615. \
             Normal reference: {} (shipped: Schwartz MH, Rozumalski A, Trost JP. J Biomech 41 (2008) 1639–1650).</p>",
            esc(&self.set.label())
        );
        s.push_str("</body></html>\n");
        Ok(s)
    }
}
