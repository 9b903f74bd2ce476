//! The single-patient page as one self-contained, print-ready HTML page, from the
//! content `gait_study::patient` chose: the Plug-in Gait layout of kinematics (pelvis,
//! hip, knee, ankle, foot progression; sagittal, frontal, transverse columns), the
//! trunk and arms when the data have them, and the kinetics (hip, knee, ankle; the
//! moment's three planes and the power): a panel for every column the kinematics
//! table holds, each leg's mean ± SD over its trials (and each trial, when asked),
//! left red and right green, earlier visits dashed, with lines at the leg's foot off
//! and the opposite foot's off and contact, over the normal band; the patient and
//! spatiotemporal tables; the age note; the Movement Analysis Profile with each leg's
//! GPS and the overall GPS; with two or more sessions the GPS change against its MCID.
//! The normative set in use is named on every figure and table.

use std::fmt::Write as _;

use gait_study::patient::{panel_label, PatientPage, SIDES};
use gaitstats::indices::GPS_VARIABLES;
use gaitstats::Column;
use plotters::style::RGBColor;

use crate::figures::curves::{normal_label, NormalBand};
use crate::figures::patient::{
    LegSeries, MapFigure, MapGroup, PatientPanel, LEFT_COLOUR, PANEL, PANEL_NARROW, RIGHT_COLOUR,
};
use crate::figures::{to_svg, NORMAL_COLOUR};
use crate::html::{escape, table, CSP_META};
use crate::PagesError;

/// Where the page's inputs came from: the shipped synthetic sample is marked as such.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inputs {
    /// The shipped sample (`data/sample/`): the page says SYNTHETIC — NOT PATIENT DATA.
    ShippedSample,
    /// The user's own tables.
    Given,
}

/// A grid of panels: its rows, each a label and its cells (`None`: an empty cell).
type Layout = [(&'static str, [Option<Column>; 3])];

/// The Plug-in Gait layout of the kinematics: rows pelvis, hip, knee, ankle, foot
/// progression; columns sagittal, frontal, transverse (as Nexus and Polygon lay out
/// the conventional report).
const KINEMATICS: [(&str, [Option<Column>; 3]); 5] = [
    (
        "Pelvis",
        [
            Some(Column::PelvisTilt),
            Some(Column::PelvisObliquity),
            Some(Column::PelvisRotation),
        ],
    ),
    (
        "Hip",
        [
            Some(Column::HipFlexion),
            Some(Column::HipAdduction),
            Some(Column::HipRotation),
        ],
    ),
    (
        "Knee",
        [
            Some(Column::KneeFlexion),
            Some(Column::KneeAdduction),
            Some(Column::KneeRotation),
        ],
    ),
    (
        "Ankle",
        [
            Some(Column::AnkleDorsiflexion),
            Some(Column::AnkleInversion),
            Some(Column::AnkleRotation),
        ],
    ),
    (
        "Foot progression",
        [
            Some(Column::FootProgressionTilt),
            Some(Column::FootProgressionObliquity),
            Some(Column::FootProgression),
        ],
    ),
];

/// The trunk and arms, shown when the data have any of them: thorax, spine, shoulder,
/// elbow; the same three planes.
const UPPER_BODY: [(&str, [Option<Column>; 3]); 4] = [
    (
        "Thorax",
        [
            Some(Column::ThoraxTilt),
            Some(Column::ThoraxObliquity),
            Some(Column::ThoraxRotation),
        ],
    ),
    (
        "Spine",
        [
            Some(Column::SpineFlexion),
            Some(Column::SpineLateralFlexion),
            Some(Column::SpineRotation),
        ],
    ),
    (
        "Shoulder",
        [
            Some(Column::ShoulderFlexion),
            Some(Column::ShoulderAbduction),
            Some(Column::ShoulderRotation),
        ],
    ),
    ("Elbow", [Some(Column::ElbowFlexion), None, None]),
];

/// The kinetics: rows hip, knee, ankle; columns the moment's three planes, then the
/// power (the conventional kinetics report).
const KINETICS: [(&str, [Column; 4]); 3] = [
    (
        "Hip",
        [
            Column::HipMomentSagittal,
            Column::HipMomentFrontal,
            Column::HipMomentTransverse,
            Column::HipPower,
        ],
    ),
    (
        "Knee",
        [
            Column::KneeMomentSagittal,
            Column::KneeMomentFrontal,
            Column::KneeMomentTransverse,
            Column::KneePower,
        ],
    ),
    (
        "Ankle",
        [
            Column::AnkleMoment,
            Column::AnkleMomentFrontal,
            Column::AnkleMomentTransverse,
            Column::AnklePower,
        ],
    ),
];

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em auto;max-width:1200px;padding:0 1em;color:#111}\
h1{font-size:1.5em;margin:.2em 0}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:.15em;margin-top:1.4em}\
table{border-collapse:collapse;margin:.6em 0;font-size:.85em}caption{text-align:left;font-weight:bold;padding:.3em 0}\
th,td{border:1px solid #ddd;padding:.15em .45em}th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}td:first-child{white-space:nowrap}\
figure{margin:0}figure svg{width:100%;height:auto;display:block}figcaption{font-size:.85em;color:#444}\
.grid{display:grid;grid-template-columns:6em repeat(3,1fr);gap:.3em .6em;align-items:center}\
.grid4{grid-template-columns:4em repeat(4,1fr)}\
.grid .head{font-weight:bold;text-align:center}.grid .row{font-weight:bold}\
.missing{font-size:.8em;color:#666;border:1px dashed #ccc;padding:.5em;text-align:center}\
.legend{display:flex;flex-wrap:wrap;gap:.4em 1.4em;font-size:.85em;margin:.4em 0}.legend svg{vertical-align:middle}\
.note,.age-note{background:#fff8e0;border:1px solid #e8d890;padding:.4em .8em;font-size:.9em}.refs{font-size:.8em;color:#444}\
@page{size:A4 portrait;margin:10mm}\
@media print{body{margin:0;max-width:none;font-size:10pt}h2{break-after:avoid}figure,table,.grid>*{break-inside:avoid}\
#map-section{break-before:page}}";

/// Each leg's series in the panel of column `c`, session by session, left then right
/// (with its trials when the page overlays them); a leg whose curve of `c` has no
/// finite sample is left out.
fn series(page: &PatientPage, c: Column) -> Vec<LegSeries> {
    let n = page.visits.len();
    let mut out = Vec::new();
    for (i, v) in page.visits.iter().enumerate() {
        for (s, leg) in v.legs.iter().enumerate() {
            let Some(leg) = leg else { continue };
            let curves = &leg.curves;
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
                trials: curves
                    .trial_curves()
                    .filter(|_| page.trials)
                    .map(|t| t.iter().map(|t| t.column(c).to_vec()).collect())
                    .unwrap_or_default(),
                events: leg.events(),
            });
        }
    }
    out
}

/// The panel of `c` as a `<figure>` with inline SVG, or a note when the data lack it.
fn panel(page: &PatientPage, c: Column, size: (u32, u32)) -> Result<String, PagesError> {
    let (title, y_desc) = panel_label(c);
    let series = series(page, c);
    if !page.columns.contains(&c) || series.is_empty() {
        let why = if page.columns.contains(&c) {
            "no data for this patient"
        } else {
            "not in the kinematics table"
        };
        return Ok(format!(
            "<div class=\"missing\" id=\"missing-{}\">{title}: {why}</div>",
            c.name()
        ));
    }
    let events = events_attribute(page, &series);
    let set = &page.normative;
    let normal = set.column(c).map(|n| NormalBand {
        pct: n.pct().to_vec(),
        mean: n.mean().to_vec(),
        sd: n.sd().to_vec(),
        label: normal_label(set),
    });
    let p = PatientPanel {
        id: format!("panel-{}", c.name()),
        title: title.to_owned(),
        y_desc: y_desc.to_owned(),
        series,
        normal,
        size,
    };
    let svg = to_svg(&p)?;
    Ok(format!(
        "<figure class=\"figure panel\" data-normal=\"{}\" data-events=\"{}\" id=\"{}\">{svg}</figure>",
        escape(set.column(c).map_or("", |_| gaitstats::normative::normative_variable(c))),
        escape(&events),
        p.id,
    ))
}

/// The events a panel draws, for readers of the page: `L 2024-05-01: foot off 61.1,
/// opposite foot off 9.4, opposite foot contact 50.5; R …` (% of cycle).
fn events_attribute(page: &PatientPage, series: &[LegSeries]) -> String {
    series
        .iter()
        .map(|s| {
            let e = s.events;
            let mut parts = vec![format!("foot off {:.1}", e.foot_off)];
            if let Some(t) = e.opposite_foot_off {
                parts.push(format!("opposite foot off {t:.1}"));
            }
            if let Some(t) = e.opposite_foot_contact {
                parts.push(format!("opposite foot contact {t:.1}"));
            }
            format!(
                "{} {}: {}",
                if s.left { "L" } else { "R" },
                page.visits[s.visit_index].name(),
                parts.join(", ")
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// A grid of panels: a header row, then each row's label and panels; a row whose
/// columns the data do not have at all is left out when `skip_empty`.
fn grid(
    page: &PatientPage,
    heads: &[&str],
    rows: &[(&str, Vec<Option<Column>>)],
    skip_empty: bool,
) -> Result<String, PagesError> {
    let size = if heads.len() == 4 {
        PANEL_NARROW
    } else {
        PANEL
    };
    let mut s = format!(
        "<div class=\"grid{}\"><div></div>",
        if heads.len() == 4 { " grid4" } else { "" }
    );
    for h in heads {
        let _ = write!(s, "<div class=\"head\">{}</div>", escape(h));
    }
    s.push('\n');
    for (row, cells) in rows {
        let has = |c: &Option<Column>| c.is_some_and(|c| !series(page, c).is_empty());
        if skip_empty && !cells.iter().any(has) {
            continue;
        }
        let _ = write!(s, "<div class=\"row\">{}</div>", escape(row));
        for cell in cells {
            match cell {
                Some(c) => s.push_str(&panel(page, *c, size)?),
                None => s.push_str("<div></div>"),
            }
        }
        s.push('\n');
    }
    s.push_str("</div>\n");
    Ok(s)
}

/// Session `i` as the legend and notes name it: with several sessions, its line style
/// (the last solid, earlier ones dashed).
fn visit_label(page: &PatientPage, i: usize) -> String {
    let v = &page.visits[i];
    let style = if i + 1 == page.visits.len() {
        "solid"
    } else {
        "dashed"
    };
    if page.visits.len() > 1 {
        format!("{} ({style})", v.name())
    } else {
        v.name()
    }
}

/// The legend of the curve panels: sides, sessions, SD band, trials, event lines,
/// Perry's phases, normal band.
fn legend(page: &PatientPage) -> String {
    let line = |colour: RGBColor, dashed: bool| {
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
    let n = page.visits.len();
    if n > 1 {
        for i in 0..n {
            let _ = write!(
                s,
                "<span>{} {}</span>",
                line(RGBColor(90, 90, 90), i + 1 != n),
                escape(&visit_label(page, i))
            );
        }
    }
    let vline = |dashed: bool| {
        format!(
            "<svg width=\"12\" height=\"16\" aria-hidden=\"true\"><line x1=\"6\" y1=\"1\" x2=\"6\" y2=\"15\" \
             stroke=\"rgb(90,90,90)\" stroke-width=\"2\"{}/></svg>",
            if dashed { " stroke-dasharray=\"4,3\"" } else { "" }
        )
    };
    if page.trials {
        s.push_str("<span>thin lines: each trial</span>");
    }
    let _ = write!(
        s,
        "<span>lighter band: ± 1 SD over the leg's trials</span>\
         <span>{} the leg's mean foot off</span><span>{} {}</span>\
         <span>grey strip at the top: Perry's phases at their normal timing (LR loading response, MSt mid stance, \
         TSt terminal stance, PSw pre-swing, ISw/MSw/TSw initial, mid, terminal swing)</span>\
         <span><svg width=\"24\" height=\"12\" aria-hidden=\"true\"><rect width=\"24\" height=\"12\" \
         fill=\"rgb({},{},{})\"/></svg> {}</span></div>",
        vline(false),
        vline(true),
        if page.spatiotemporal.is_some() {
            "the opposite foot's mean off and contact (spatiotemporal table)"
        } else {
            "the opposite foot's off and contact: need --spatiotemporal"
        },
        NORMAL_COLOUR.0,
        NORMAL_COLOUR.1,
        NORMAL_COLOUR.2,
        escape(&normal_label(&page.normative))
    );
    s
}

/// The Movement Analysis Profile: each GVS, each leg's GPS and the overall GPS, a bar
/// per session and leg with kinematics.
pub fn map_figure(page: &PatientPage) -> MapFigure {
    let mut groups = Vec::new();
    for c in GPS_VARIABLES {
        let mut bars = Vec::new();
        for (i, v) in page.visits.iter().enumerate() {
            for s in 0..2 {
                if v.legs[s].is_some() {
                    bars.push((Some(s == 0), i, v.scores(s).and_then(|x| x.gvs(c))));
                }
            }
        }
        groups.push(MapGroup {
            label: panel_label(c).0.to_owned(),
            bars,
        });
    }
    let mut bars = Vec::new();
    let mut overall = Vec::new();
    for (i, v) in page.visits.iter().enumerate() {
        for s in 0..2 {
            if v.legs[s].is_some() {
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
        visits: page.visits.len(),
        normative: page.normative.label(),
    }
}

/// The whole page; `version` is the program's, named in its first paragraph.
pub fn html(page: &PatientPage, version: &str, inputs: Inputs) -> Result<String, PagesError> {
    let set = &page.normative;
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">{CSP_META}\
         <title>gaitkit patient {id}</title><style>{STYLE}</style></head><body>\n\
         <h1>Gait analysis: patient {id}</h1>\n\
         <p>Diagnosis: {diag}. Visit{plural} shown: {visits}. Normal reference: <b>{set}</b>. \
         Legs table <code>{legs}</code>; kinematics <code>{kin}</code>; gaitkit {version}.</p>\n",
        id = escape(&page.patient),
        diag = escape(page.diagnosis().unwrap_or("—")),
        plural = if page.visits.len() > 1 { "s" } else { "" },
        visits = escape(
            &page
                .visits
                .iter()
                .map(|v| v.name())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        set = escape(&set.label()),
        legs = escape(&page.legs.display().to_string()),
        kin = escape(&page.kinematics.join(", ")),
    );
    if let Some(note) = page.age_note() {
        let _ = writeln!(
            s,
            "<p class=\"age-note\" id=\"age-note\"><b>Age:</b> {}</p>",
            escape(&note)
        );
    }
    if inputs == Inputs::ShippedSample {
        s.push_str(
            "<p class=\"note\">These inputs are the shipped sample: SYNTHETIC — NOT PATIENT DATA \
             (see data/sample/README.txt).</p>\n",
        );
    }
    for (i, v) in page.visits.iter().enumerate() {
        for (leg, (_, code)) in v.legs.iter().zip(SIDES) {
            if leg.is_none() {
                let _ = writeln!(
                    s,
                    "<p class=\"note\">Visit {}: no kinematics for the {code} leg; it is left out.</p>",
                    escape(&visit_label(page, i))
                );
            }
        }
    }

    s.push_str("<h2 id=\"kinematics\">Kinematics</h2>\n");
    s.push_str(&legend(page));
    let planes = ["Sagittal", "Frontal", "Transverse"];
    let rows = |layout: &Layout| -> Vec<(&str, Vec<Option<Column>>)> {
        layout.iter().map(|(r, c)| (*r, c.to_vec())).collect()
    };
    s.push_str(&grid(page, &planes, &rows(&KINEMATICS), false)?);
    if UPPER_BODY
        .iter()
        .flat_map(|(_, c)| c.iter().flatten())
        .any(|c| !series(page, *c).is_empty())
    {
        s.push_str("<h2 id=\"upper-body\">Thorax, spine and arms</h2>\n");
        s.push_str(&grid(page, &planes, &rows(&UPPER_BODY), true)?);
    }

    s.push_str("<h2 id=\"kinetics\">Kinetics</h2>\n");
    let kinetics: Vec<(&str, Vec<Option<Column>>)> = KINETICS
        .iter()
        .map(|(r, c)| (*r, c.iter().copied().map(Some).collect()))
        .collect();
    if kinetics
        .iter()
        .flat_map(|(_, c)| c.iter().flatten())
        .any(|c| !series(page, *c).is_empty())
    {
        s.push_str(&grid(
            page,
            &[
                "Moment, sagittal",
                "Moment, frontal",
                "Moment, transverse",
                "Power",
            ],
            &kinetics,
            false,
        )?);
    } else {
        s.push_str("<p class=\"note\" id=\"no-kinetics\">No kinetics for this patient (every moment and power column is empty or absent).</p>\n");
    }

    s.push_str("<h2 id=\"spatiotemporal\">Patient and spatiotemporal parameters</h2>\n");
    s.push_str(&table(&page.patient_table()));
    s.push_str(&table(&page.spatiotemporal_table()));
    match &page.spatiotemporal {
        Some(p) => {
            let _ = writeln!(
                s,
                "<p class=\"refs\">Spatiotemporal parameters: the means over each leg's cycles in <code>{}</code>. \
                 The normative set ({}) holds curves only, no spatiotemporal values, so none are shown beside them.</p>",
                escape(&p.display().to_string()),
                escape(&set.label())
            );
        }
        None => s.push_str("<p class=\"missing\">Walking speed, cadence, step and stride length, step width and support times: give the spatiotemporal table (<code>--spatiotemporal FILE</code>, written by <code>gaitkit import-c3d --spatiotemporal-out</code>).</p>\n"),
    }

    s.push_str("<section id=\"map-section\"><h2 id=\"map\">Movement Analysis Profile and Gait Profile Score</h2>\n");
    let _ = writeln!(
        s,
        "<figure class=\"figure\" id=\"fig-map\">{}<figcaption>Gait Variable Score (RMS difference from the normal mean over the {} samples of {}) of each variable, \
         each leg's GPS (RMS of its nine GVS) and the overall GPS (15 GVS: the left pelvis and both legs' hip, knee, ankle and foot), \
         Baker et al. 2009. Left red, right green{}.</figcaption></figure>",
        to_svg(&map_figure(page))?,
        set.column(Column::KneeFlexion)
            .map(|c| c.pct().len())
            .unwrap_or(0),
        escape(&set.label()),
        if page.visits.len() > 1 {
            "; earlier visits pale, the last full colour; visits in date order within each group"
        } else {
            ""
        }
    );
    s.push_str(&table(&page.gvs_table()));
    if let Some(t) = page.change_table() {
        s.push_str(&table(&t));
    }
    s.push_str("</section>\n");
    let _ = writeln!(
        s,
        "<p class=\"refs\">Baker R, McGinley JL, Schwartz MH, Beynon S, Rozumalski A, Graham HK, Tirosh O. \
         The Gait Profile Score and Movement Analysis Profile. Gait Posture 30 (2009) 265–269. \
         Baker R, McGinley JL, Schwartz M, Thomason P, Rodda J, Graham HK. The minimal clinically important \
         difference for the Gait Profile Score. Gait Posture 35 (2012) 612–615. \
         Normal reference: {} (shipped: Schwartz MH, Rozumalski A, Trost JP. J Biomech 41 (2008) 1639–1650).</p>",
        escape(&set.label())
    );
    if let Some(g) = &page.gdi {
        s.push_str(&gdi_line(page, g));
    }
    s.push_str("</body></html>\n");
    Ok(s)
}

/// The Gait Deviation Index of each leg shown, visit by visit, with what it was
/// computed from.
fn gdi_line(page: &PatientPage, g: &gaitstats::gdi::GdiSummary) -> String {
    let visits: Vec<String> = page
        .visits
        .iter()
        .map(|v| {
            let legs: Vec<String> = ["left", "right"]
                .iter()
                .zip(&v.legs)
                .filter_map(|(side, l)| {
                    let l = l.as_ref()?;
                    Some(match l.gdi {
                        Some(x) => format!("{side} {x:.1}"),
                        None => format!("{side} — (no trial with all nine angles)"),
                    })
                })
                .collect();
            format!("{}: {}", escape(&v.name()), legs.join(", "))
        })
        .collect();
    format!(
        "<p class=\"gdi\" id=\"gdi\"><b>Gait Deviation Index</b> {}. \
         100 is the controls' mean; each 10 points below it is one SD (of the controls' ln distance) further from them. \
         Controls: <code>{}</code> ({} trials); feature basis: the first {} right singular vectors of the controls' and the {} trials read \
         (Schwartz MH, Rozumalski A. The gait deviation index: a new comprehensive index of gait pathology. Gait Posture 28 (2008) 351–357).</p>\n",
        visits.join("; "),
        escape(&g.controls),
        g.control_trials,
        g.features,
        g.cohort_trials
    )
}
