//! What the paper's claims say of one proximal variable: the criteria of claims 1
//! (soleus) and 2 (gastrocnemius) that are the sign of that variable's change, read
//! from the one evaluation of the claims (`triceps_sim::claims::evaluate`) that the
//! summary's claims table shows, so a verdict cannot assert an effect the claims
//! table says fails.

use super::*;

/// A criterion on the variable that failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailedCriterion {
    /// The start posture of the run.
    pub posture: String,
    /// The sign the paper predicts for the change (+1 or −1, the model's sign).
    pub expected: i8,
    /// The model's change, deg.
    pub value_deg: f64,
}

/// One claim's criteria on the variable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimOnVariable {
    /// The claim (1 or 2).
    pub claim: u8,
    /// The muscle condition its criteria are on.
    pub muscle: Muscle,
    /// Criteria on the variable checked.
    pub checked: usize,
    /// Of them, how many held.
    pub held: usize,
    /// The ones that failed, posture by posture.
    pub failures: Vec<FailedCriterion>,
}

/// What the paper's claims say of one proximal variable in this model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableClaims {
    /// The claims with criteria on the variable, in order (empty when the claims
    /// were not evaluated).
    pub claims: Vec<ClaimOnVariable>,
    /// Why the claims were not evaluated (null when they were).
    pub reason: Option<String>,
}

impl VariableClaims {
    /// The criteria of `claims` on model angle `variable`; `reason` when the claims
    /// could not be evaluated.
    pub fn of(variable: &str, claims: &[ClaimVerdict], reason: Option<&str>) -> Self {
        let claims = claims
            .iter()
            .filter_map(|c| {
                let on: Vec<_> = c
                    .angle_criteria
                    .iter()
                    .filter(|k| k.angle == variable)
                    .collect();
                let first = on.first()?;
                Some(ClaimOnVariable {
                    claim: c.claim,
                    muscle: first.muscle,
                    checked: on.len(),
                    held: on.iter().filter(|k| k.held).count(),
                    failures: on
                        .iter()
                        .filter(|k| !k.held)
                        .map(|k| FailedCriterion {
                            posture: k.posture.clone(),
                            expected: k.expected,
                            value_deg: k.value_deg,
                        })
                        .collect(),
                })
            })
            .collect();
        VariableClaims {
            claims,
            reason: reason.map(str::to_owned),
        }
    }

    /// Whether the claims were evaluated and every criterion on the variable held.
    pub fn hold(&self) -> bool {
        self.reason.is_none() && self.claims.iter().all(|c| c.failures.is_empty())
    }

    /// The claims whose criteria on the variable failed.
    pub fn failing(&self) -> Vec<u8> {
        self.claims
            .iter()
            .filter(|c| !c.failures.is_empty())
            .map(|c| c.claim)
            .collect()
    }

    /// The claims in words, as the verdict's model part quotes them: `the paper's
    /// claims on it hold in this model (claim 1: 7/7, claim 2: 7/7 criteria)` or
    /// `the paper's claim 1 (soleus: preswing +0.44°, toe_off +0.04°, where the paper
    /// has −; 3/5 criteria hold) fails for it in this model`.
    pub fn text(&self) -> String {
        if let Some(reason) = &self.reason {
            return format!("the paper's claims were not evaluated ({reason})");
        }
        if self.claims.is_empty() {
            return "no claim of the paper is on it".into();
        }
        let counts = |c: &ClaimOnVariable| format!("{}/{}", c.held, c.checked);
        if self.hold() {
            let each: Vec<String> = self
                .claims
                .iter()
                .map(|c| format!("claim {}: {}", c.claim, counts(c)))
                .collect();
            return format!(
                "the paper's claims on it hold in this model ({} criteria)",
                each.join(", ")
            );
        }
        let failing: Vec<&ClaimOnVariable> = self
            .claims
            .iter()
            .filter(|c| !c.failures.is_empty())
            .collect();
        let each: Vec<String> = failing
            .iter()
            .map(|c| {
                let mut by_sign: Vec<String> = Vec::new();
                for expected in [1i8, -1] {
                    let values: Vec<String> = c
                        .failures
                        .iter()
                        .filter(|f| f.expected == expected)
                        .map(|f| format!("{} {:+.2}°", f.posture, f.value_deg))
                        .collect();
                    if !values.is_empty() {
                        by_sign.push(format!(
                            "{}, where the paper has {}",
                            values.join(", "),
                            if expected > 0 { "+" } else { "−" }
                        ));
                    }
                }
                format!(
                    "claim {} ({}: {}; {} criteria hold)",
                    c.claim,
                    c.muscle.name(),
                    by_sign.join("; "),
                    counts(c)
                )
            })
            .collect();
        format!(
            "the paper's {} for it in this model",
            if failing.len() == 1 {
                format!("{} fails", each[0])
            } else {
                format!("{} fail", each.join(" and "))
            }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use triceps_sim::claims::AngleCriterion;

    fn criterion(posture: &str, muscle: Muscle, expected: i8, value_deg: f64) -> AngleCriterion {
        AngleCriterion {
            posture: posture.into(),
            muscle,
            angle: "pelvic_retraction",
            expected,
            value_deg,
            held: value_deg * f64::from(expected) > 0.0,
        }
    }

    fn claim(n: u8, criteria: Vec<AngleCriterion>) -> ClaimVerdict {
        let failures: Vec<String> = criteria
            .iter()
            .filter(|c| !c.held)
            .map(|c| c.posture.clone())
            .collect();
        ClaimVerdict {
            claim: n,
            statement: "",
            reproduced: failures.is_empty(),
            checked: criteria.len(),
            held: criteria.len() - failures.len(),
            failures,
            angle_criteria: criteria,
        }
    }

    #[test]
    fn a_claim_that_fails_on_the_variable_is_said_to_fail() {
        let claims = [claim(
            1,
            vec![
                criterion("mid_stance", Muscle::Soleus, 1, 2.0),
                criterion("preswing", Muscle::Soleus, -1, 0.44),
                criterion("toe_off", Muscle::Soleus, -1, 0.04),
            ],
        )];
        let v = VariableClaims::of("pelvic_retraction", &claims, None);
        assert!(!v.hold());
        assert_eq!(v.failing(), vec![1]);
        assert_eq!(
            v.text(),
            "the paper's claim 1 (soleus: preswing +0.44°, toe_off +0.04°, where the paper has −; 1/3 criteria hold) fails for it in this model"
        );
        // Another variable's criteria are not this one's.
        let other = VariableClaims::of("hip_adduction", &claims, None);
        assert!(other.claims.is_empty() && other.hold());
    }

    #[test]
    fn claims_that_hold_are_counted() {
        let claims = [
            claim(1, vec![criterion("mid_stance", Muscle::Soleus, 1, 2.0)]),
            claim(
                2,
                vec![criterion("mid_stance", Muscle::Gastrocnemius, 1, 1.0)],
            ),
        ];
        let v = VariableClaims::of("pelvic_retraction", &claims, None);
        assert!(v.hold());
        assert_eq!(
            v.text(),
            "the paper's claims on it hold in this model (claim 1: 1/1, claim 2: 1/1 criteria)"
        );
    }

    #[test]
    fn claims_not_evaluated_never_hold() {
        let v = VariableClaims::of("pelvic_retraction", &[], Some("no toe_off run"));
        assert!(!v.hold());
        assert_eq!(
            v.text(),
            "the paper's claims were not evaluated (no toe_off run)"
        );
    }
}
