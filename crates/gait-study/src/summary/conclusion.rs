//! One conclusion per group, in plain words, answering the study's question: is
//! the hip and pelvis pattern that goes with plantarflexion consistent with a
//! direct effect of triceps overactivity (the push against the floor, in stance,
//! in the direction the model gives it) or with a compensation; how strong the
//! evidence is (effect size, p, n, power, legs counted twice); what the model's
//! claims and its uncertainty do to it. Every sentence is read from the typed
//! verdicts, cells and claims of the report: docs/summary.md's decision table.

use triceps_sim::sensitivity::{Beside, Report};

use super::*;

/// What a group's pattern is consistent with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Pattern {
    /// Associations within stance in the model's direction, none against it.
    DirectEffect,
    /// Associations within stance against the model's direction, none with it.
    Compensation,
    /// Associations both with and against the model's direction.
    Mixed,
    /// No association within stance on any variable judged.
    NoAssociation,
    /// No variable could be judged (too few legs, SPM{t} not computable).
    CannotJudge,
}

/// One group's conclusion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Conclusion {
    /// The group.
    pub group: String,
    /// What the pattern is consistent with.
    pub pattern: Pattern,
    /// Whether a sensitivity study was read into it (`summary --sensitivity`).
    pub uncertainty_assessed: bool,
    /// The conclusion in words.
    pub text: String,
}

/// The model's uncertainty as the conclusions read it: a sensitivity study
/// (`gaitkit sensitivity --format json`) put beside the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelUncertainty {
    /// The report file.
    pub file: String,
    /// Its base samples.
    pub samples: u64,
    /// Its design (`lhs`, `sobol`).
    pub design: String,
    /// Whether its defaults are this summary's model values.
    pub defaults_match: bool,
    /// Per claim (1–4), the share of samples in which it holds.
    pub claims: Vec<(u8, Option<f64>)>,
    /// Per summary variable, the share of samples whose stance mean with both
    /// muscles keeps the default's direction.
    pub directions: Vec<(String, Option<f64>)>,
}

impl ModelUncertainty {
    /// The uncertainty of `report`, put `beside` the summary.
    pub fn new(beside: &Beside, report: &Report) -> Self {
        ModelUncertainty {
            file: beside.file.clone(),
            samples: beside.samples,
            design: beside.design.clone(),
            defaults_match: beside.defaults_match,
            claims: report
                .claims
                .iter()
                .map(|c| (c.claim, c.share_holding))
                .collect(),
            directions: beside
                .verdicts
                .iter()
                .map(|v| (v.variable.clone(), v.share_agreeing))
                .collect(),
        }
    }

    fn direction_share(&self, variable: &str) -> Option<f64> {
        self.directions
            .iter()
            .find(|(v, _)| v == variable)
            .and_then(|(_, s)| *s)
    }
}

/// A model direction held in at least this share of the sensitivity samples does
/// not rest on the default parameters.
pub const ROBUST_SHARE: f64 = 0.95;

/// A group whose n detects at 80 % power only correlations of at least this size
/// (a large effect, [`effect_size_word`]) is too small for a missing association to
/// favour a compensation.
pub const UNDERPOWERED_RHO: f64 = 0.5;

/// Below this many sensitivity samples the shares are called coarse.
pub const FEW_SAMPLES: u64 = 100;

/// z of 1 − α/2 for α 0.05 (the normal quantile 0.975).
const Z_ALPHA: f64 = 1.959_963_984_540_054;
/// z of the power 0.8 (the normal quantile 0.8).
const Z_POWER: f64 = 0.841_621_233_572_914_3;

/// The smallest Spearman |rho| that `n` observations detect with 80 % power at
/// α 0.05, two-sided: tanh((z₀.₉₇₅ + z₀.₈) · √(1.06 / (n − 3))), Fisher's z with
/// Fieller, Hartley & Pearson's (1957) variance 1.06 / (n − 3) for Spearman's rho;
/// `None` for n ≤ 3.
pub fn detectable_rho(n: usize) -> Option<f64> {
    (n > 3).then(|| ((Z_ALPHA + Z_POWER) * (1.06 / (n as f64 - 3.0)).sqrt()).tanh())
}

/// Cohen's (1988) words for a correlation's size.
pub fn effect_size_word(rho: f64) -> &'static str {
    match rho.abs() {
        r if r < 0.1 => "negligible",
        r if r < 0.3 => "small",
        r if r < 0.5 => "moderate",
        _ => "large",
    }
}

/// One variable of one group, as a conclusion reads it.
struct Read<'a> {
    p: &'a Proximal,
    row: &'a SummaryRow,
    verdict: &'a GroupVerdict,
    cell: &'a ClinicCell,
    /// The model's direction (+1, −1, 0).
    direction: f64,
}

impl Read<'_> {
    /// "more pelvic retraction (Spearman rho 0.42, moderate, p 0.003; over 43 % of
    /// stance)", in the sign of the association (`sign`).
    fn association(&self, sign: f64) -> String {
        let noun = if sign > 0.0 {
            self.p.positive_noun
        } else {
            self.p.negative_noun
        };
        let rho = match (self.cell.rho, self.cell.p) {
            (Some(r), Some(pv)) => format!(
                "Spearman rho {:.2}, {}, p {}",
                sign * r,
                effect_size_word(r),
                format_p(pv, PStyle::Threshold)
            ),
            _ => "Spearman not computable".into(),
        };
        let over = self
            .verdict
            .stance_share
            .map(|s| format!("; SPM{{t}} over {}", super::stance::share_text(s)))
            .unwrap_or_default();
        format!("more {noun} ({rho}{over})")
    }

    /// The swing parts of the clusters that decide the verdict.
    fn swing_parts(&self) -> Vec<String> {
        self.cell
            .spm
            .clusters
            .iter()
            .filter(|c| super::verdicts::in_stance(c))
            .filter_map(|c| c.swing_part_pct)
            .map(|[a, b]| format!("{a:.0}–{b:.0} % of cycle"))
            .collect()
    }
}

/// "a", "a and b", "a, b and c".
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

fn names(reads: &[&Read<'_>]) -> String {
    and_list(
        &reads
            .iter()
            .map(|r| r.row.variable.to_owned())
            .collect::<Vec<_>>(),
    )
}

fn pct(share: f64) -> String {
    format!("{:.0} %", 100.0 * share)
}

/// The conclusions of `r`, one per group, with `uncertainty` worded in when given.
pub(super) fn conclusions(
    r: &SummaryReport,
    uncertainty: Option<&ModelUncertainty>,
) -> Vec<Conclusion> {
    r.groups
        .iter()
        .map(|g| conclusion(r, g, uncertainty))
        .collect()
}

fn conclusion(r: &SummaryReport, group: &str, u: Option<&ModelUncertainty>) -> Conclusion {
    let reads: Vec<Read<'_>> = r
        .rows
        .iter()
        .filter_map(|row| {
            let p = PROXIMAL.iter().find(|p| p.model == row.variable)?;
            let verdict = row.groups.iter().find(|v| v.group == group)?;
            let cell = row
                .clinic
                .iter()
                .find(|c| c.group == group && c.window == "stance")?;
            let (direction, _) = super::verdicts::model_direction(&row.model)?;
            Some(Read {
                p,
                row,
                verdict,
                cell,
                direction,
            })
        })
        .collect();
    let with = |a: Agreement| -> Vec<&Read<'_>> {
        reads.iter().filter(|x| x.verdict.agreement == a).collect()
    };
    let (agree, against, mixed, none, unpredicted) = (
        with(Agreement::Agrees),
        with(Agreement::Contradicts),
        with(Agreement::Mixed),
        with(Agreement::NoAssociation),
        with(Agreement::Unpredicted),
    );
    let judged = agree.len() + against.len() + mixed.len() + none.len() + unpredicted.len();
    let pattern = if judged == 0 {
        Pattern::CannotJudge
    } else if !mixed.is_empty() || (!agree.is_empty() && !against.is_empty()) {
        Pattern::Mixed
    } else if !agree.is_empty() {
        Pattern::DirectEffect
    } else if !against.is_empty() {
        Pattern::Compensation
    } else {
        Pattern::NoAssociation
    };

    let n = reads.iter().map(|x| x.cell.n).max().unwrap_or(0);
    let patients = reads.iter().map(|x| x.cell.patients).max().unwrap_or(0);
    let two = reads
        .iter()
        .map(|x| x.cell.patients_with_two_legs)
        .max()
        .unwrap_or(0);
    let head = match r.unit {
        Unit::Leg if patients > 0 && patients != n => {
            format!("{group} ({n} legs of {patients} patients)")
        }
        Unit::Leg => format!("{group} ({n} legs)"),
        _ => format!("{group} ({n} patients)"),
    };
    let legs = if r.unit == Unit::Leg {
        "legs"
    } else {
        "patients"
    };
    let power = detectable_rho(n).map(|d| {
        format!("with {n} {legs} a correlation of about {d:.2} is found with 80 % power, so weaker effects may be missed")
    });
    let predicted = |xs: &[&Read<'_>]| {
        let k = xs.iter().filter(|x| x.direction != 0.0).count();
        if k == xs.len() {
            "although the model predicts an effect on each".to_owned()
        } else if k == 0 {
            "and the model predicts no clear effect on them".to_owned()
        } else {
            format!("although the model predicts an effect on {k} of them")
        }
    };

    let mut s: Vec<String> = Vec::new();
    let decisive: Vec<&Read<'_>> = agree
        .iter()
        .chain(&against)
        .chain(&mixed)
        .copied()
        .collect();
    match pattern {
        Pattern::CannotJudge => {
            let why: Vec<String> = reads
                .iter()
                .map(|x| match x.verdict.agreement {
                    Agreement::TooFewLegs => {
                        format!("{}: fewer than {SMALL_N} legs", x.row.variable)
                    }
                    _ => format!(
                        "{}: {}",
                        x.row.variable,
                        x.cell.spm.reason.as_deref().unwrap_or("not computable")
                    ),
                })
                .collect();
            s.push(format!(
                "{head}: the data cannot answer whether triceps overactivity acts directly on the hip and pelvis or is compensated ({}).",
                why.join("; ")
            ));
        }
        Pattern::NoAssociation => {
            let largest = none
                .iter()
                .filter_map(|x| Some((x, x.cell.rho?.abs(), x.cell.p?)))
                .max_by(|a, b| a.1.total_cmp(&b.1));
            let largest = largest.map_or(String::new(), |(x, rho, pv)| {
                format!(
                    " (largest Spearman |rho| {rho:.2}, {}, p {})",
                    x.row.variable,
                    format_p(pv, PStyle::Threshold)
                )
            });
            // The scalar correlation alone may reach α where the SPM{t} finds no
            // cluster: said, with its Bonferroni reading, and the headline softened.
            let spearman_only: Vec<&&Read<'_>> = none
                .iter()
                .filter(|x| x.cell.p.is_some_and(|p| p < ALPHA))
                .collect();
            if spearman_only.is_empty() {
                s.push(format!(
                    "{head}: the data show no sign of a direct effect of triceps overactivity on the hip and pelvis: none of the {} judged is associated with plantarflexion within stance{largest}, {}.",
                    count(none.len(), "variable"),
                    predicted(&none)
                ));
            } else {
                let level = ALPHA / judged as f64;
                let each: Vec<String> = spearman_only
                    .iter()
                    .map(|x| {
                        let rho = x.cell.rho.unwrap_or(f64::NAN);
                        let way = if x.direction == 0.0 {
                            "where the model has no clear effect"
                        } else if rho.signum() == x.direction {
                            "in the model's direction"
                        } else {
                            "against the model's direction"
                        };
                        format!(
                            "{} (rho {rho:.2}, {}, p {}, {way})",
                            x.row.variable,
                            effect_size_word(rho),
                            format_p(x.cell.p.unwrap_or(f64::NAN), PStyle::Threshold)
                        )
                    })
                    .collect();
                let survive = spearman_only
                    .iter()
                    .all(|x| x.cell.p.is_some_and(|p| p < level));
                s.push(format!(
                    "{head}: the data give no clear sign of a direct effect of triceps overactivity on the hip and pelvis: the SPM{{t}} finds no cluster within stance on any of the {} judged, {}.",
                    count(none.len(), "variable"),
                    predicted(&none)
                ));
                s.push(format!(
                    "The scalar Spearman correlation alone reaches p < {ALPHA} for {}; {}.",
                    and_list(&each),
                    if survive {
                        format!("below the Bonferroni level {level:.4} for {}, but found at no % of the cycle: weak evidence", count(judged, "test"))
                    } else {
                        format!("not below the Bonferroni level {level:.4} for {}, and found at no % of the cycle: little evidence of an effect", count(judged, "test"))
                    }
                ));
            }
            if let Some(power) = &power {
                s.push(format!("{}.", capitalize(power)));
            }
        }
        Pattern::DirectEffect => {
            let assoc: Vec<String> = agree.iter().map(|x| x.association(x.direction)).collect();
            s.push(format!(
                "{head}: the pattern is consistent with a direct effect of triceps overactivity on {}: within stance, legs with more plantarflexion have {}, the direction this model gives the triceps' push.",
                names(&agree),
                and_list(&assoc)
            ));
        }
        Pattern::Compensation => {
            let assoc: Vec<String> = against
                .iter()
                .map(|x| x.association(-x.direction))
                .collect();
            s.push(format!(
                "{head}: the pattern points to a compensation rather than a direct effect: within stance, legs with more plantarflexion have {}, against the direction this model gives the triceps' push.",
                and_list(&assoc)
            ));
        }
        Pattern::Mixed => {
            let with_model: Vec<String> = agree
                .iter()
                .chain(&mixed)
                .map(|x| x.association(x.direction))
                .collect();
            let against_model: Vec<String> = against
                .iter()
                .chain(&mixed)
                .map(|x| x.association(-x.direction))
                .collect();
            s.push(format!(
                "{head}: the pattern is mixed, so the data do not settle between a direct effect and a compensation: within stance, legs with more plantarflexion have {} (the direction this model gives the triceps' push) but also {} (against it).",
                and_list(&with_model),
                and_list(&against_model)
            ));
        }
    }

    if !decisive.is_empty() {
        // How strong: how many of the variables tested, at the Bonferroni level.
        let level = ALPHA / judged as f64;
        let below = decisive
            .iter()
            .filter(|x| x.cell.p.is_some_and(|p| p < level))
            .count();
        let k = decisive.len();
        let keep = match (below, k) {
            (1, 1) => "it keeps its".to_owned(),
            (0, 1) => "it does not keep its".to_owned(),
            (2, 2) => "both keep their".to_owned(),
            (b, k) if b == k => "all keep their".to_owned(),
            (0, _) => "none keeps its".to_owned(),
            (b, _) => format!("{b} keep their"),
        };
        s.push(format!(
            "Of the {} judged, {k} {} associated within stance, and {keep} Spearman p below {level:.4} (Bonferroni for {}).",
            count(judged, "variable"),
            if k == 1 { "is" } else { "are" },
            count(judged, "test"),
        ));
        // Where in the cycle: the push acts only in stance.
        let into_swing: Vec<&Read<'_>> = decisive
            .iter()
            .copied()
            .filter(|x| x.verdict.into_swing)
            .collect();
        let in_stance: Vec<&Read<'_>> = decisive
            .iter()
            .copied()
            .filter(|x| !x.verdict.into_swing)
            .collect();
        if !into_swing.is_empty() {
            let parts: Vec<String> = into_swing.iter().flat_map(|x| x.swing_parts()).collect();
            s.push(format!(
                "The association with {} goes on through swing ({}), when the foot is off the floor and the triceps cannot push against it: that part fits a lasting offset (a fixed rotation or posture, or a shared cause such as severity) as well as a direct effect.",
                names(&into_swing),
                and_list(&parts)
            ));
        }
        if !in_stance.is_empty() {
            s.push(format!(
                "The association with {} lies within stance, where the push acts.",
                names(&in_stance)
            ));
        }
        if !none.is_empty() {
            s.push(format!(
                "No association within stance for {}, {}{}.",
                names(&none),
                predicted(&none),
                power.as_ref().map_or(String::new(), |p| format!("; {p}"))
            ));
        }
    }
    if !unpredicted.is_empty() {
        s.push(format!(
            "{} {} associated with plantarflexion within stance although the model predicts no clear effect on {}: neither a direct effect in this model nor its absence explains that.",
            names(&unpredicted),
            if unpredicted.len() == 1 { "is" } else { "are" },
            if unpredicted.len() == 1 { "it" } else { "them" },
        ));
    }
    if r.unit == Unit::Leg && two > 0 {
        s.push(format!(
            "The {n} legs include both legs of {two} patients, counted as independent observations, so the p values are somewhat optimistic."
        ));
    }

    // The model's own standing: its claims, once evaluated for the claims table.
    let claims_overall = if let Some(reason) = &r.claims_reason {
        format!("the paper's claims were not evaluated in it ({reason})")
    } else {
        let failing: Vec<String> = r
            .claims
            .iter()
            .filter(|c| !c.reproduced)
            .map(|c| c.claim.to_string())
            .collect();
        match failing.len() {
            0 => "the paper's four claims hold in it".to_owned(),
            k if k == r.claims.len() => "none of the paper's four claims holds in it".to_owned(),
            _ => format!("the paper's claims {} fail in it", and_list(&failing)),
        }
    };
    if !decisive.is_empty() {
        let failing: Vec<&Read<'_>> = decisive
            .iter()
            .copied()
            .filter(|x| !x.row.model_claims.hold())
            .collect();
        if failing.is_empty() {
            s.push(format!(
                "The model reproduces the paper's predictions for {}; {claims_overall}.",
                names(&decisive)
            ));
        } else {
            let mut claims: Vec<String> = Vec::new();
            for x in &failing {
                for c in x.row.model_claims.failing() {
                    let c = c.to_string();
                    if !claims.contains(&c) {
                        claims.push(c);
                    }
                }
            }
            let which = if claims.is_empty() {
                String::new()
            } else {
                format!(
                    " (claim{} {} fails for {})",
                    if claims.len() == 1 { "" } else { "s" },
                    and_list(&claims),
                    if failing.len() == 1 { "it" } else { "them" }
                )
            };
            s.push(format!(
                "But the model itself does not reproduce the paper's predictions for {}{which}, and {claims_overall}: its agreement in direction does not confirm the paper's mechanism.",
                names(&failing)
            ));
        }
    } else if pattern == Pattern::NoAssociation {
        let underpowered = detectable_rho(n).is_none_or(|d| d >= UNDERPOWERED_RHO);
        s.push(crouch_sentence(r, group, underpowered));
        s.push(format!("As for the model, {claims_overall}."));
    }

    s.push(uncertainty_sentence(u, &decisive, &none, pattern));
    if r.data.synthetic_sample {
        s.push(
            "(SYNTHETIC sample: this describes how the sample was generated, not patients.)".into(),
        );
    }
    Conclusion {
        group: group.to_owned(),
        pattern,
        uncertainty_assessed: u.is_some(),
        text: s
            .into_iter()
            .filter(|x| !x.is_empty())
            .collect::<Vec<_>>()
            .join(" "),
    }
}

/// "1 test", "6 tests".
fn count(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

fn capitalize(s: &str) -> String {
    let mut chars = s.chars();
    chars.next().map_or_else(String::new, |first| {
        first.to_uppercase().collect::<String>() + chars.as_str()
    })
}

/// Whether the group walks more crouched than the other group (its measured stance
/// flexion higher, p < [`ALPHA`]), and what the model's crouch attenuation (claim 4)
/// says of that as an explanation.
fn crouch_sentence(r: &SummaryReport, group: &str, underpowered: bool) -> String {
    let instead = if underpowered {
        "with so few legs the missing association says little: these data cannot tell a direct effect from a compensation"
    } else {
        "a compensation, or another cause of the hip and pelvis pattern, fits this better than a direct effect"
    };
    let more: Vec<String> = r
        .flexion
        .iter()
        .filter_map(|f| {
            let (mine, other, other_name) = if f.group_a == group {
                (f.mean_a?, f.mean_b?, &f.group_b)
            } else if f.group_b == group {
                (f.mean_b?, f.mean_a?, &f.group_a)
            } else {
                return None;
            };
            (mine > other && f.p? < ALPHA).then(|| {
                format!(
                    "{} {mine:.1}° against {other:.1}° in {other_name}, p {}",
                    f.parameter.name(),
                    format_p(f.p.unwrap_or(f64::NAN), PStyle::Threshold)
                )
            })
        })
        .collect();
    if more.is_empty() {
        return format!("{}.", capitalize(instead));
    }
    let ratio = r
        .attenuation
        .iter()
        .find(|a| a.muscle == Muscle::Both)
        .and_then(|a| a.crouch_over_standing);
    let model = match ratio {
        Some(q) if q < 0.5 => format!(
            "in this model crouch attenuates the proximal effect ({} of standing's, claim 4 holds), which would explain the missing association",
            pct(q)
        ),
        Some(q) => format!(
            "but in this model crouch does not remove the proximal effect ({} of standing's; claim 4 fails), so crouch does not explain the missing association; {instead}",
            pct(q)
        ),
        None => "the model shows no proximal effect in standing to compare crouch with".into(),
    };
    format!(
        "The {group} group walks more crouched (in stance: {}); {model}.",
        more.join("; ")
    )
}

/// What the model's uncertainty does to the conclusion, or how to assess it.
fn uncertainty_sentence(
    u: Option<&ModelUncertainty>,
    decisive: &[&Read<'_>],
    none: &[&Read<'_>],
    pattern: Pattern,
) -> String {
    let Some(u) = u else {
        return "The model's uncertainty was not assessed: run `gaitkit sensitivity --format json > sensitivity.json` and give the summary `--sensitivity sensitivity.json` to word it in.".into();
    };
    let source = format!("{}: {} samples, {}", u.file, u.samples, u.design);
    let mut s = Vec::new();
    if !u.defaults_match {
        s.push("NOTE: the sensitivity file's defaults are not this summary's model values, so its shares describe another model setup.".to_owned());
    }
    let read: Vec<&Read<'_>> = match pattern {
        Pattern::NoAssociation => none
            .iter()
            .copied()
            .filter(|x| x.direction != 0.0)
            .collect(),
        _ => decisive.to_vec(),
    };
    let shares: Vec<(String, Option<f64>)> = read
        .iter()
        .map(|x| (x.row.variable.to_owned(), u.direction_share(x.row.variable)))
        .collect();
    let known: Vec<f64> = shares.iter().filter_map(|(_, s)| *s).collect();
    if !shares.is_empty() {
        let list: Vec<String> = shares
            .iter()
            .enumerate()
            .map(|(i, (v, s))| {
                format!(
                    "{}{} for {v}",
                    s.map_or("unknown".into(), pct),
                    if i == 0 { " of the samples" } else { "" }
                )
            })
            .collect();
        let min = known.iter().copied().fold(f64::INFINITY, f64::min);
        let reading = if known.len() < shares.len() {
            "the share is unknown where the study has no value".to_owned()
        } else if min >= ROBUST_SHARE {
            match pattern {
                Pattern::NoAssociation => {
                    "so the missing association is not explained by an uncertain model".into()
                }
                _ => "so the comparison with the model does not rest on its default parameters"
                    .into(),
            }
        } else if min >= 0.5 {
            "so the model's direction, and the comparison with it, is uncertain".into()
        } else {
            "so the comparison rests on the default parameters: in most samples the model's direction reverses".into()
        };
        s.push(format!(
            "Across the model's uncertainty ({source}), the model's direction with both muscles holds in {}, {reading}.",
            and_list(&list)
        ));
    }
    let claims: Vec<String> = u
        .claims
        .iter()
        .map(|(c, sh)| format!("{} (claim {c})", sh.map_or("unknown".into(), pct)))
        .collect();
    if !claims.is_empty() {
        s.push(format!(
            "The paper's claims hold in {} of samples{}.",
            and_list(&claims),
            if shares.is_empty() {
                format!(" ({source})")
            } else {
                String::new()
            }
        ));
    }
    if u.samples < FEW_SAMPLES {
        s.push(format!(
            "{} samples give coarse shares: run `gaitkit sensitivity` with more (--samples 200 is its default).",
            u.samples
        ));
    }
    s.join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    use super::super::verdicts::tests::{cell, effect};

    fn claims(hold: bool) -> VariableClaims {
        VariableClaims {
            claims: vec![ClaimOnVariable {
                claim: 1,
                muscle: Muscle::Soleus,
                checked: 5,
                held: if hold { 5 } else { 3 },
                failures: if hold {
                    Vec::new()
                } else {
                    vec![FailedCriterion {
                        posture: "preswing".into(),
                        expected: -1,
                        value_deg: 0.44,
                    }]
                },
            }],
            reason: None,
        }
    }

    /// (model stance mean, clusters (start, end, sign), claims on the variable hold).
    type Row<'a> = (f64, &'a [(f64, f64, i8)], bool);

    /// A summary of one group ("hemiplegia", stance 0–60 %) with one row per
    /// (model stance mean, clusters, claims on the variable hold), and the paper's
    /// four claims all holding or all failing.
    fn report(rows: &[Row<'_>], n: usize, all_claims: bool) -> SummaryReport {
        let rows = rows
            .iter()
            .zip(&PROXIMAL)
            .map(|(&(mean, clusters, hold), p)| {
                let c = cell(n, clusters);
                let model = vec![effect(mean)];
                let model_claims = claims(hold);
                let (verdict, groups) = verdict(p, &model, &model_claims, std::slice::from_ref(&c));
                SummaryRow {
                    variable: p.model,
                    model,
                    clinic: vec![c],
                    model_claims,
                    groups,
                    verdict,
                }
            })
            .collect();
        SummaryReport {
            data: DataNote {
                legs: "legs.csv".into(),
                kinematics: Vec::new(),
                synthetic_sample: false,
                study: "test".into(),
                study_file: None,
            },
            groups: vec!["hemiplegia".into()],
            condition: None,
            unit: Unit::Leg,
            posture_set: "equinus".into(),
            stance_postures: STANCE_POSTURES.to_vec(),
            rows,
            claims: (1..=4)
                .map(|claim| ClaimVerdict {
                    claim,
                    statement: "",
                    reproduced: all_claims,
                    failures: Vec::new(),
                    checked: 1,
                    held: usize::from(all_claims),
                    angle_criteria: Vec::new(),
                })
                .collect(),
            claims_reason: None,
            attenuation: Vec::new(),
            flexion: Vec::new(),
            explanation: String::new(),
            conclusions: Vec::new(),
            cohort: gaitstats::cohort::CohortReport {
                legs_in: 0,
                patients_in: 0,
                steps: Vec::new(),
                groups: Default::default(),
                removed: Vec::new(),
            },
            model_parameters: Parameters::default(),
        }
    }

    fn one(r: &SummaryReport, u: Option<&ModelUncertainty>) -> Conclusion {
        let mut c = conclusions(r, u);
        assert_eq!(c.len(), 1);
        c.remove(0)
    }

    #[test]
    fn an_association_within_stance_with_the_model_is_a_direct_effect() {
        let r = report(
            &[(3.0, &[(10.0, 40.0, 1)], true), (2.0, &[], true)],
            40,
            true,
        );
        let c = one(&r, None);
        assert_eq!(c.pattern, Pattern::DirectEffect);
        for part in [
            "hemiplegia (40 legs): the pattern is consistent with a direct effect of triceps overactivity on pelvic_retraction: within stance, legs with more plantarflexion have more pelvic retraction (Spearman rho 0.30, moderate, p 0.040; SPM{t} over 50 % of stance), the direction this model gives the triceps' push.",
            "Of the 2 variables judged, 1 is associated within stance, and it does not keep its Spearman p below 0.0250 (Bonferroni for 2 tests).",
            "The association with pelvic_retraction lies within stance, where the push acts.",
            "No association within stance for hip_internal_rotation, although the model predicts an effect on each; with 40 legs a correlation of about",
            "The model reproduces the paper's predictions for pelvic_retraction; the paper's four claims hold in it.",
            "The model's uncertainty was not assessed: run `gaitkit sensitivity --format json > sensitivity.json`",
        ] {
            assert!(c.text.contains(part), "{part}\n in {}", c.text);
        }
        assert!(!c.uncertainty_assessed);
    }

    #[test]
    fn a_claim_that_fails_keeps_the_model_from_confirming_the_mechanism() {
        let r = report(&[(3.0, &[(10.0, 40.0, 1)], false)], 40, false);
        let c = one(&r, None);
        assert_eq!(c.pattern, Pattern::DirectEffect);
        assert!(c.text.contains("But the model itself does not reproduce the paper's predictions for pelvic_retraction (claim 1 fails for it), and none of the paper's four claims holds in it: its agreement in direction does not confirm the paper's mechanism."), "{}", c.text);
    }

    #[test]
    fn a_cluster_in_swing_only_is_not_stance_support() {
        let r = report(&[(3.0, &[(70.0, 95.0, 1)], true)], 40, true);
        let c = one(&r, None);
        assert_eq!(c.pattern, Pattern::NoAssociation);
        assert!(
            c.text.starts_with(
                "hemiplegia (40 legs): the data give no clear sign of a direct effect"
            ),
            "{}",
            c.text
        );
    }

    #[test]
    fn a_spearman_p_without_an_spm_cluster_is_said_and_weighed() {
        // cell(): Spearman rho 0.30, p 0.04; no cluster.
        let r = report(&[(3.0, &[], true), (2.0, &[], true)], 40, true);
        let c = one(&r, None);
        assert_eq!(c.pattern, Pattern::NoAssociation);
        for part in [
            "the data give no clear sign of a direct effect",
            "The scalar Spearman correlation alone reaches p < 0.05 for pelvic_retraction (rho 0.30, moderate, p 0.040, in the model's direction) and hip_internal_rotation (rho 0.30, moderate, p 0.040, in the model's direction); not below the Bonferroni level 0.0250 for 2 tests, and found at no % of the cycle: little evidence of an effect.",
        ] {
            assert!(c.text.contains(part), "{part}\n in {}", c.text);
        }
    }

    #[test]
    fn an_association_through_swing_is_said_to_fit_an_offset_too() {
        let r = report(&[(3.0, &[(0.0, 100.0, 1)], true)], 40, true);
        let c = one(&r, None);
        assert_eq!(c.pattern, Pattern::DirectEffect);
        assert!(c.text.contains("The association with pelvic_retraction goes on through swing (60–100 % of cycle), when the foot is off the floor"), "{}", c.text);
    }

    #[test]
    fn patterns_against_the_model_or_both_ways() {
        let against = report(&[(3.0, &[(10.0, 40.0, -1)], true)], 40, true);
        let c = one(&against, None);
        assert_eq!(c.pattern, Pattern::Compensation);
        assert!(
            c.text.contains(
                "legs with more plantarflexion have more pelvic protraction (Spearman rho -0.30"
            ),
            "{}",
            c.text
        );
        let both = report(
            &[
                (3.0, &[(10.0, 40.0, 1)], true),
                (2.0, &[(10.0, 40.0, -1)], true),
            ],
            40,
            true,
        );
        assert_eq!(one(&both, None).pattern, Pattern::Mixed);
        // Never a conclusion on fewer than SMALL_N legs.
        let small = report(&[(3.0, &[(10.0, 40.0, 1)], true)], 4, true);
        let c = one(&small, None);
        assert_eq!(c.pattern, Pattern::CannotJudge);
        assert!(
            c.text.contains("pelvic_retraction: fewer than 5 legs"),
            "{}",
            c.text
        );
    }

    #[test]
    fn the_model_uncertainty_is_worded_in() {
        let r = report(&[(3.0, &[(10.0, 40.0, 1)], true)], 40, true);
        let u = |share: f64| ModelUncertainty {
            file: "s.json".into(),
            samples: 12,
            design: "lhs".into(),
            defaults_match: true,
            claims: vec![(1, Some(0.0)), (2, Some(0.25))],
            directions: vec![("pelvic_retraction".into(), Some(share))],
        };
        let robust = one(&r, Some(&u(1.0)));
        assert!(robust.uncertainty_assessed);
        for part in [
            "Across the model's uncertainty (s.json: 12 samples, lhs), the model's direction with both muscles holds in 100 % of the samples for pelvic_retraction, so the comparison with the model does not rest on its default parameters.",
            "The paper's claims hold in 0 % (claim 1) and 25 % (claim 2) of samples.",
            "12 samples give coarse shares",
        ] {
            assert!(robust.text.contains(part), "{part}\n in {}", robust.text);
        }
        assert!(one(&r, Some(&u(0.8))).text.contains("is uncertain"));
        assert!(one(&r, Some(&u(0.3)))
            .text
            .contains("in most samples the model's direction reverses"));
    }

    #[test]
    fn detectable_rho_matches_the_reference() {
        // tests/reference/summary_power.py: scipy's norm.ppf and numpy's tanh.
        let reference = include_str!("../../../../tests/reference/summary_power.json");
        let v: serde_json::Value = serde_json::from_str(reference).expect("reference JSON");
        for row in v["rows"].as_array().expect("rows") {
            let n = row["n"].as_u64().expect("n") as usize;
            let expected = row["detectable_rho"].as_f64().expect("rho");
            let got = detectable_rho(n).expect("n > 3");
            // Tolerance: 1e-12, the constants' last digits.
            assert!((got - expected).abs() < 1e-12, "n {n}: {got} vs {expected}");
        }
        assert_eq!(detectable_rho(3), None);
    }

    #[test]
    fn effect_sizes_follow_cohen() {
        assert_eq!(effect_size_word(0.05), "negligible");
        assert_eq!(effect_size_word(-0.2), "small");
        assert_eq!(effect_size_word(0.42), "moderate");
        assert_eq!(effect_size_word(0.5), "large");
    }
}
