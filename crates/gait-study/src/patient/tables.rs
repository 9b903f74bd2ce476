//! The patient page's tables: spatiotemporal parameters, GVS and GPS per session and
//! leg, and the GPS change against its minimal clinically important difference.

use gaitstats::indices::{GPS_MCID_DEG, GPS_VARIABLES};
use gaitstats::Column;

use super::{PatientPage, SIDES};
use crate::table_model::{Cell, Table};

/// A variable's panel title and axis text, in Plug-in Gait signs.
pub fn panel_label(c: Column) -> (&'static str, &'static str) {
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
    /// The spatiotemporal parameters of each leg with kinematics: trials, toe-off, age
    /// and body mass.
    pub fn spatiotemporal_table(&self) -> Table {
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
        for v in &self.visits {
            for (leg, (side, code)) in v.legs.iter().zip(SIDES) {
                let Some(leg) = leg else { continue };
                let c = &leg.curves;
                let rec = v.records.iter().find(|r| r.key.side == side);
                t.push(vec![
                    Cell::text(v.name()),
                    Cell::text(code),
                    Cell::Count(c.trials()),
                    number(Some(c.foot_off_pct()), 1),
                    number(Some(c.foot_off_sd()), 1),
                    number(rec.and_then(|r| r.age_years), 1),
                    number(rec.and_then(|r| r.body_mass_kg), 1),
                ]);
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
