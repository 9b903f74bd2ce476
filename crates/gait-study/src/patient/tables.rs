//! The patient page's tables: spatiotemporal parameters, GVS and GPS per session and
//! leg, and the GPS change against its minimal clinically important difference.

use gaitstats::indices::{GPS_MCID_DEG, GPS_VARIABLES};
use gaitstats::{Column, Spatiotemporal};

use super::{PatientPage, SIDES};
use crate::table_model::{Cell, Table};

/// A variable's panel title and axis text (unit, and the positive direction in
/// Plug-in Gait signs, as the table stores it).
pub fn panel_label(c: Column) -> (&'static str, &'static str) {
    match c {
        Column::PelvisTilt => ("Pelvic tilt", "deg (anterior +)"),
        Column::PelvisObliquity => ("Pelvic obliquity", "deg (up +)"),
        Column::PelvisRotation => ("Pelvic rotation", "deg (internal +)"),
        Column::HipFlexion => ("Hip flexion", "deg (flexion +)"),
        Column::HipAdduction => ("Hip adduction", "deg (adduction +)"),
        Column::HipRotation => ("Hip rotation", "deg (internal +)"),
        Column::KneeFlexion => ("Knee flexion", "deg (flexion +)"),
        Column::KneeAdduction => ("Knee varus/valgus", "deg (varus +)"),
        Column::KneeRotation => ("Knee rotation", "deg (internal +)"),
        Column::AnkleDorsiflexion => ("Ankle dorsiflexion", "deg (dorsiflexion +)"),
        Column::AnkleInversion => ("Ankle inversion", "deg (inversion +)"),
        Column::AnkleRotation => ("Ankle rotation", "deg (internal +)"),
        Column::FootProgressionTilt => ("Foot tilt", "deg (PiG FootProgress X)"),
        Column::FootProgressionObliquity => ("Foot obliquity", "deg (PiG FootProgress Y)"),
        Column::FootProgression => ("Foot progression", "deg (internal +)"),
        Column::ThoraxTilt => ("Thorax tilt", "deg (PiG Thorax X)"),
        Column::ThoraxObliquity => ("Thorax obliquity", "deg (PiG Thorax Y)"),
        Column::ThoraxRotation => ("Thorax rotation", "deg (PiG Thorax Z)"),
        Column::SpineFlexion => ("Spine flexion", "deg (PiG Spine X)"),
        Column::SpineLateralFlexion => ("Spine lateral flexion", "deg (PiG Spine Y)"),
        Column::SpineRotation => ("Spine rotation", "deg (PiG Spine Z)"),
        Column::ShoulderFlexion => ("Shoulder flexion", "deg (PiG Shoulder X)"),
        Column::ShoulderAbduction => ("Shoulder abduction", "deg (PiG Shoulder Y)"),
        Column::ShoulderRotation => ("Shoulder rotation", "deg (PiG Shoulder Z)"),
        Column::ElbowFlexion => ("Elbow flexion", "deg (flexion +)"),
        Column::HipMomentSagittal => ("Hip moment, sagittal", "N·m/kg (extensor +)"),
        Column::HipMomentFrontal => ("Hip moment, frontal", "N·m/kg (abductor +)"),
        Column::HipMomentTransverse => ("Hip moment, transverse", "N·m/kg (PiG Z)"),
        Column::KneeMomentSagittal => ("Knee moment, sagittal", "N·m/kg (extensor +)"),
        Column::KneeMomentFrontal => ("Knee moment, frontal", "N·m/kg (abductor +)"),
        Column::KneeMomentTransverse => ("Knee moment, transverse", "N·m/kg (PiG Z)"),
        Column::AnkleMoment => ("Ankle moment, sagittal", "N·m/kg (plantarflexor +)"),
        Column::AnkleMomentFrontal => ("Ankle moment, frontal", "N·m/kg (PiG Y)"),
        Column::AnkleMomentTransverse => ("Ankle moment, transverse", "N·m/kg (PiG Z)"),
        Column::HipPower => ("Hip power", "W/kg (generation +)"),
        Column::KneePower => ("Knee power", "W/kg (generation +)"),
        Column::AnklePower => ("Ankle power", "W/kg (generation +)"),
    }
}

/// The spatiotemporal parameters of the page's table, in its column order, each with
/// its header and decimals.
const SPATIOTEMPORAL_COLUMNS: [(Spatiotemporal, &str, usize); 9] = [
    (Spatiotemporal::WalkingSpeed, "walking speed (m/s)", 2),
    (Spatiotemporal::Cadence, "cadence (steps/min)", 1),
    (Spatiotemporal::StrideLength, "stride length (m)", 3),
    (Spatiotemporal::StepLength, "step length (m)", 3),
    (Spatiotemporal::StepWidth, "step width (m)", 3),
    (Spatiotemporal::SingleSupport, "single support (s)", 2),
    (Spatiotemporal::DoubleSupport, "double support (s)", 2),
    (
        Spatiotemporal::OppositeFootOff,
        "opposite foot off (% of cycle)",
        1,
    ),
    (
        Spatiotemporal::OppositeFootContact,
        "opposite foot contact (% of cycle)",
        1,
    ),
];

/// What a GPS change means against the MCID.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GpsChangeMeaning {
    /// Lower by at least the MCID.
    Better,
    /// Higher by at least the MCID.
    Worse,
    /// Less than the MCID either way.
    Within,
    /// A GPS is missing at either end.
    NotComputable,
}

impl GpsChangeMeaning {
    /// The change `d` (deg, later − first) against [`GPS_MCID_DEG`].
    pub fn of(d: Option<f64>) -> Self {
        match d {
            None => GpsChangeMeaning::NotComputable,
            Some(d) if d <= -GPS_MCID_DEG => GpsChangeMeaning::Better,
            Some(d) if d >= GPS_MCID_DEG => GpsChangeMeaning::Worse,
            Some(_) => GpsChangeMeaning::Within,
        }
    }

    /// In words, as the table prints it.
    pub fn text(self) -> &'static str {
        match self {
            GpsChangeMeaning::Better => "better by at least the MCID",
            GpsChangeMeaning::Worse => "worse by at least the MCID",
            GpsChangeMeaning::Within => "within the MCID",
            GpsChangeMeaning::NotComputable => "not computable",
        }
    }
}

/// One GPS from the first session shown to a later one.
#[derive(Debug, Clone, PartialEq)]
pub struct GpsChange {
    /// Index of the later session in [`PatientPage::visits`] (the first is 0).
    pub visit: usize,
    /// `left`, `right` or `overall`.
    pub gps: &'static str,
    /// The first session's GPS (deg).
    pub from: Option<f64>,
    /// The later session's GPS (deg).
    pub to: Option<f64>,
    /// `to − from` (deg).
    pub change: Option<f64>,
    /// What the change means against the MCID.
    pub meaning: GpsChangeMeaning,
}

/// A number cell; a value that is not finite is missing (`—`).
fn number(value: Option<f64>, decimals: usize) -> Cell {
    Cell::num(value.filter(|v| v.is_finite()), decimals)
}

impl PatientPage {
    /// The patient's measures per session and leg: age, body mass, and the height and
    /// leg length where the legs table has them (`import-c3d --legs-out` writes
    /// `height_m` and `leg_length_m`).
    pub fn patient_table(&self) -> Table {
        let mut t = Table::new(
            "patient-details",
            "The patient (legs table)",
            &[
                "visit",
                "side",
                "age (years)",
                "body mass (kg)",
                "height (m)",
                "leg length (m)",
            ],
        );
        let cell = |r: Option<&gaitstats::LegRecord>, c: &str| {
            r.and_then(|r| r.cell(c))
                .and_then(|v| v.parse::<f64>().ok())
        };
        for v in &self.visits {
            for (leg, (side, code)) in v.legs.iter().zip(SIDES) {
                if leg.is_none() {
                    continue;
                }
                let rec = v.records.iter().find(|r| r.key.side == side);
                t.push(vec![
                    Cell::text(v.name()),
                    Cell::text(code),
                    number(rec.and_then(|r| r.age_years), 1),
                    number(rec.and_then(|r| r.body_mass_kg), 1),
                    number(cell(rec, "height_m"), 3),
                    number(cell(rec, "leg_length_m"), 3),
                ]);
            }
        }
        t
    }

    /// The spatiotemporal parameters of each leg with kinematics: trials and foot off
    /// from the kinematics; with a spatiotemporal table, each parameter's mean over
    /// the leg's cycles (cycles: how many rows of the table the leg has).
    pub fn spatiotemporal_table(&self) -> Table {
        let mut header: Vec<String> = [
            "visit",
            "side",
            "trials",
            "foot off (% of cycle)",
            "foot off SD (% of cycle)",
        ]
        .map(str::to_owned)
        .to_vec();
        if self.spatiotemporal.is_some() {
            header.push("cycles".to_owned());
            header.extend(SPATIOTEMPORAL_COLUMNS.map(|(_, h, _)| h.to_owned()));
        }
        let mut t = Table::with_header(
            "spatiotemporal",
            "Spatiotemporal parameters (per leg, mean over its trials and cycles)",
            header,
        );
        for v in &self.visits {
            for (leg, (_, code)) in v.legs.iter().zip(SIDES) {
                let Some(leg) = leg else { continue };
                let c = &leg.curves;
                let mut row = vec![
                    Cell::text(v.name()),
                    Cell::text(code),
                    Cell::Count(c.trials()),
                    number(Some(c.foot_off_pct()), 1),
                    number(Some(c.foot_off_sd()), 1),
                ];
                if self.spatiotemporal.is_some() {
                    let st = leg.spatiotemporal.as_ref();
                    row.push(match st {
                        Some(s) => Cell::Count(s.cycles),
                        None => Cell::num(None, 0),
                    });
                    for (p, _, decimals) in SPATIOTEMPORAL_COLUMNS {
                        row.push(number(st.and_then(|s| s.get(p)), decimals));
                    }
                }
                t.push(row);
            }
        }
        t
    }

    /// Each GVS, each leg's GPS and the overall GPS, one column per session and leg.
    pub fn gvs_table(&self) -> Table {
        let mut header = vec!["variable".to_owned()];
        for v in &self.visits {
            for (_, code) in SIDES {
                header.push(format!("{} {code} (deg)", v.name()));
            }
        }
        let mut t = Table::with_header(
            "gvs",
            &format!(
                "Gait Variable Scores and Gait Profile Scores (deg), against {}",
                self.normative.label()
            ),
            header,
        );
        for c in GPS_VARIABLES {
            let mut row = vec![Cell::text(format!(
                "GVS {}",
                panel_label(c).0.to_lowercase()
            ))];
            for v in &self.visits {
                for s in 0..2 {
                    row.push(number(v.scores(s).and_then(|x| x.gvs(c)), 2));
                }
            }
            t.push(row);
        }
        let mut row = vec![Cell::text("GPS")];
        for v in &self.visits {
            for s in 0..2 {
                row.push(number(v.gps(s), 2));
            }
        }
        t.push(row);
        let mut row = vec![Cell::text("overall GPS (both legs)")];
        for v in &self.visits {
            row.push(number(v.overall(), 2));
            row.push(Cell::text(""));
        }
        t.push(row);
        t
    }

    /// Each GPS (left, right, overall) from the first session to every later one;
    /// empty with one session.
    pub fn gps_changes(&self) -> Vec<GpsChange> {
        let Some(first) = self.visits.first() else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for (i, v) in self.visits.iter().enumerate().skip(1) {
            let rows: [(&str, Option<f64>, Option<f64>); 3] = [
                ("left", first.gps(0), v.gps(0)),
                ("right", first.gps(1), v.gps(1)),
                ("overall", first.overall(), v.overall()),
            ];
            for (gps, from, to) in rows {
                let change = from.zip(to).map(|(a, b)| b - a);
                out.push(GpsChange {
                    visit: i,
                    gps,
                    from,
                    to,
                    change,
                    meaning: GpsChangeMeaning::of(change),
                });
            }
        }
        out
    }

    /// The GPS changes as a table (`None` with one session).
    pub fn change_table(&self) -> Option<Table> {
        if self.visits.len() < 2 {
            return None;
        }
        let mut t = Table::new(
            "gps-change",
            &format!(
                "GPS change from the first visit (or condition) shown, against the minimal clinically important difference of {GPS_MCID_DEG}° (Baker et al. 2012); normal reference {}",
                self.normative.label()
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
        let first = self.visits[0].name();
        for c in self.gps_changes() {
            t.push(vec![
                Cell::text(first.clone()),
                Cell::text(self.visits[c.visit].name()),
                Cell::text(c.gps),
                number(c.from, 2),
                number(c.to, 2),
                // A change of two finite scores is finite; written with its sign.
                Cell::signed(c.change, 2),
                // 1.6 deg, as Baker et al. 2012 give it.
                Cell::num(Some(GPS_MCID_DEG), 1),
                Cell::text(c.meaning.text()),
            ]);
        }
        Some(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_change_of_at_least_the_mcid_is_meaningful() {
        assert_eq!(GpsChangeMeaning::of(Some(-1.6)), GpsChangeMeaning::Better);
        assert_eq!(GpsChangeMeaning::of(Some(1.6)), GpsChangeMeaning::Worse);
        assert_eq!(GpsChangeMeaning::of(Some(1.59)), GpsChangeMeaning::Within);
        assert_eq!(GpsChangeMeaning::of(None), GpsChangeMeaning::NotComputable);
    }

    #[test]
    fn a_missing_number_is_a_dash() {
        assert_eq!(number(Some(f64::NAN), 2).display(), "—");
        assert_eq!(number(Some(1.234), 1).display(), "1.2");
        assert!(number(None, 1).is_numeric());
    }
}
