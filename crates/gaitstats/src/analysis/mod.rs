//! The study's analysis: descriptives per group, the Spearman correlations, the
//! group comparisons ([`run`]) and the pointwise comparison of curves over
//! the gait cycle ([`curves`]), on the included legs of a [`Cohort`](crate::Cohort).
//!
//! Every number comes from [`crate::stats`]; this module decides *what* is tested on
//! *which* observations:
//!
//! * **Observations.** A parameter is the mean of a variable (paper signs) over a
//!   window of the leg's trial-averaged curve ([`crate::params`]). With
//!   [`Unit::Leg`] (the default, as in the paper) each leg is one observation; when a
//!   patient contributes more than one leg to a test, the record counts such
//!   patients (`patients_with_two_legs`), since their legs are not independent. With
//!   [`Unit::Patient`] the legs of one patient in a group are averaged into one
//!   observation (field by field, after the missing-data rule).
//! * **Missing data.** A leg without a value that a test needs (empty kinetics
//!   somewhere in the window, an empty `age_years`) is left out of that test only;
//!   n is reduced and the record lists the leg with the reason (`left_out`).
//! * **Not computable.** A statistic that cannot be computed (n too small, zero
//!   variance, a group with no legs at all) is `null` in JSON with a `reason`;
//!   never NaN.
//! * **Multiplicity.** With [`Adjust::Holm`](crate::stats::Adjust::Holm) or [`Adjust::BenjaminiHochberg`](crate::stats::Adjust::BenjaminiHochberg) the
//!   p-values of every computable correlation and comparison of the report form one
//!   family (`p_adjusted`); [`Adjust::None`](crate::stats::Adjust::None) (the default, as in the paper) leaves
//!   `p_adjusted` equal to `p`.
//!
//! ```no_run
//! use std::path::{Path, PathBuf};
//! use gaitstats::analysis::{self, AnalysisConfig};
//! use gaitstats::{Cohort, Criteria, Kinematics, LegsTable, Parameter};
//!
//! let legs = LegsTable::read(Path::new("legs.csv"))?;
//! let kin = Kinematics::read(&[PathBuf::from("kinematics.csv")])?;
//! let cohort = Cohort::apply(&legs, &kin, &Criteria::default())?;
//! let mut config = AnalysisConfig::new(AnalysisConfig::study_windows());
//! config.comparisons = AnalysisConfig::study_comparisons("hemiplegia", "diplegia", &["stance"]);
//! config.correlations = AnalysisConfig::correlation_set(
//!     &["hemiplegia"],
//!     &["stance"],
//!     &[Parameter::AnklePlantarflexion],
//!     &[Parameter::PelvicRetraction],
//! );
//! let report = analysis::run(&cohort, &kin, &legs, &config).unwrap();
//! for c in &report.correlations {
//!     println!("{} {:?} {} vs {}: rho = {:?}", c.group, c.window, c.x, c.y, c.stats.rho);
//! }
//! # Ok::<(), gaitstats::Error>(())
//! ```

mod ancova_curves;
mod anova2_curves;
mod anova_curves;
mod curve_ci;
mod design_curves;
mod hotelling_curves;
mod paired;

pub use ancova_curves::{CovariateData, CovariateName};
pub use anova_curves::{anova_curves, sidak, AnovaFactors, AnovaSpec, Balance};
pub use curve_ci::CurveCi;
pub use design_curves::{
    design_curves, CurveDesignSpec, DesignCurves, DesignEntry, FieldDesign, FieldDesignCurves,
    PostHoc,
};
pub use hotelling_curves::{hotelling_curves, HotellingGroups, HotellingSpec};
mod clustered;
mod config;
mod curves;
mod gather;
mod regression;
mod rows;
mod run;

pub use config::{
    curve_parameter, parameter, parameter_at, AnalysisConfig, AnalysisError, ComparisonDesign,
    ComparisonSpec, CorrCi, CorrMethod, CorrelationSpec, PairedSpec, Pairing, Test, Unit,
    CYCLE_0_25, GROUP_A, GROUP_B,
};
pub use curves::{
    curves, curves_with_inputs, curves_with_legs, CurveMethod, CurvesConfig, CurvesReport,
    RegressionCurves, ToeOff, VariableCurves, DEFAULT_CURVE_VARIABLES,
};
pub use gather::LegInputs;
pub use regression::regression_curves;
pub use rows::{
    AnalysisReport, ClusteredKeys, ComparisonRow, CorrelationRow, DescriptiveRow, LeftOut,
    Settings, Skipped, Unmatched, SMALL_N,
};
pub use run::{run, run_with};

// What the paired designs (paired, design_curves) share with the rest of the module.
use curves::spm_record;
use gather::{by_unit, missing_group, present, Context, Field, Ids, LegView};

#[cfg(test)]
mod tests {
    use super::config::cycle_0_25;
    use super::gather::patients_of;
    use super::*;
    use crate::variable::Parameter;
    use std::collections::BTreeSet;

    #[test]
    fn study_sets_are_the_papers() {
        let groups = [GROUP_A, GROUP_B];
        let windows = ["stance", "midstance"];
        let mut c = AnalysisConfig::new(AnalysisConfig::study_windows());
        c.correlations = AnalysisConfig::correlation_set(
            &groups,
            &windows,
            &[Parameter::AnklePlantarflexion],
            &[Parameter::PelvicRetraction, Parameter::HipInternalRotation],
        );
        c.comparisons = AnalysisConfig::study_comparisons(GROUP_A, GROUP_B, &windows);
        assert_eq!(c.correlations.len(), 8);
        assert_eq!(c.comparisons.len(), 13);
        assert_eq!(c.groups(), ["hemiplegia", "diplegia"]);
        for name in c
            .correlations
            .iter()
            .map(|x| x.window.as_deref().unwrap())
            .chain(c.comparisons.iter().map(|x| x.window.as_deref().unwrap()))
        {
            assert!(c.window_index(name).is_ok(), "{name}");
        }
        // 0–25 % holds the samples 0..=25.
        assert_eq!(cycle_0_25().samples(60.0), 0..=25);
        assert!(c.window_index("swing").is_err());
    }

    #[test]
    fn unit_leg_counts_two_leg_patients_and_unit_patient_averages() {
        let rows = [
            ("P1", [1.0, 10.0]),
            ("P2", [2.0, 20.0]),
            ("P1", [3.0, 30.0]),
        ];
        let (v, patients, two) = by_unit(&rows, 2, Unit::Leg);
        assert_eq!(v, [vec![1.0, 2.0, 3.0], vec![10.0, 20.0, 30.0]]);
        assert_eq!((patients, two), (2, 1));
        let (v, patients, two) = by_unit(&rows, 2, Unit::Patient);
        // P1: (1 + 3)/2 = 2, (10 + 30)/2 = 20; P2 as is; patients in order of first leg.
        assert_eq!(v, [vec![2.0, 2.0], vec![20.0, 20.0]]);
        assert_eq!((patients, two), (2, 0));
        // Rows sorted by patient (the cohort's order) are grouped by runs, others
        // through a map: the same patients, in order of first appearance.
        let sorted = [("P1", ()), ("P1", ()), ("P2", ()), ("P3", ())];
        assert_eq!(patients_of(&sorted), [vec![0, 1], vec![2], vec![3]]);
        let unsorted = [("P2", ()), ("P1", ()), ("P2", ()), ("P3", ())];
        assert_eq!(patients_of(&unsorted), [vec![0, 2], vec![1], vec![3]]);
        let (v, patients, two) = by_unit(
            &[("P1", [1.0]), ("P1", [3.0]), ("P2", [5.0])],
            1,
            Unit::Patient,
        );
        assert_eq!((v, patients, two), (vec![vec![2.0, 5.0]], 2, 0));
    }

    #[test]
    fn names_parse() {
        assert_eq!("Patient".parse::<Unit>().unwrap(), Unit::Patient);
        assert!("legs".parse::<Unit>().is_err());
        assert_eq!(parameter("knee_flexion").unwrap(), Parameter::KneeFlexion);
        assert!(parameter("knee")
            .unwrap_err()
            .to_string()
            .contains("unknown parameter `knee`"));
        let present: BTreeSet<&str> = ["hemiplegia"].into_iter().collect();
        assert_eq!(missing_group(&present, "hemiplegia"), None);
        assert_eq!(
            missing_group(&present, "diplegia").as_deref(),
            Some("group `diplegia` has no observations")
        );
    }
}
