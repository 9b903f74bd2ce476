//! Finding a Plug-in Gait output among the point labels by its core name.
//!
//! A label matches the core name `LHipAngles` when, after dropping a subject prefix
//! (everything up to the last `:`, as in `Matt:LHipAngles`) and surrounding blanks, it
//! equals the core name or starts with it followed by a model suffix made of letters,
//! digits or `_` (as in `LHipAnglesV`, `LHipAngles_PiG`), ignoring case. An exact match
//! (no suffix) wins over suffixed ones; several equally good matches are ambiguous.

/// How well a label matches a core name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Fit {
    Suffixed,
    Exact,
}

fn fit(label: &str, core: &str) -> Option<Fit> {
    let name = label.rsplit(':').next().unwrap_or(label).trim();
    if name.len() < core.len() || !name.is_char_boundary(core.len()) {
        return None;
    }
    let (head, tail) = name.split_at(core.len());
    if !head.eq_ignore_ascii_case(core) {
        return None;
    }
    if tail.is_empty() {
        Some(Fit::Exact)
    } else if tail.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Some(Fit::Suffixed)
    } else {
        None
    }
}

/// The result of looking a core name up.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Match {
    /// The label at this index.
    Found(usize),
    /// No label matches.
    Missing,
    /// These labels match equally well.
    Ambiguous(Vec<String>),
}

/// Looks `core` up among `labels`.
pub fn find(labels: &[String], core: &str) -> Match {
    let mut best: Option<Fit> = None;
    let mut hits: Vec<usize> = Vec::new();
    for (i, l) in labels.iter().enumerate() {
        if let Some(f) = fit(l, core) {
            match best {
                Some(b) if f < b => {}
                Some(b) if f == b => hits.push(i),
                _ => {
                    best = Some(f);
                    hits = vec![i];
                }
            }
        }
    }
    match hits.as_slice() {
        [] => Match::Missing,
        [i] => Match::Found(*i),
        _ => Match::Ambiguous(hits.iter().map(|&i| labels[i].clone()).collect()),
    }
}

/// A lab's choice among several model outputs or subjects in one file.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LabelChoice {
    /// Keep only labels with this subject prefix (`Name:` before the output name).
    pub subject: Option<String>,
    /// Keep only labels with this model suffix after the output name (`V` for
    /// `LHipAnglesV`; empty for the unsuffixed outputs).
    pub model: Option<String>,
}

fn prefix(label: &str) -> Option<&str> {
    label.rsplit_once(':').map(|(p, _)| p.trim())
}

fn suffix<'a>(label: &'a str, core: &str) -> Option<&'a str> {
    let name = label.rsplit(':').next().unwrap_or(label).trim();
    fit(label, core).map(|_| &name[core.len()..])
}

/// Looks `core` up among the labels `choice` keeps (indices into `labels`).
pub fn find_with(labels: &[String], core: &str, choice: &LabelChoice) -> Match {
    if choice.subject.is_none() && choice.model.is_none() {
        return find(labels, core);
    }
    let kept: Vec<usize> = (0..labels.len())
        .filter(|&i| {
            let l = &labels[i];
            choice
                .subject
                .as_deref()
                .is_none_or(|s| prefix(l).is_some_and(|p| p.eq_ignore_ascii_case(s.trim())))
                && choice.model.as_deref().is_none_or(|m| {
                    suffix(l, core).is_some_and(|t| t.eq_ignore_ascii_case(m.trim()))
                })
        })
        .collect();
    let sub: Vec<String> = kept.iter().map(|&i| labels[i].clone()).collect();
    match find(&sub, core) {
        Match::Found(j) => Match::Found(kept[j]),
        other => other,
    }
}

/// The subject prefixes and model suffixes among `candidates` of `core` (for an error
/// that says how to choose).
pub fn choices(candidates: &[String], core: &str) -> (Vec<String>, Vec<String>) {
    let mut subjects: Vec<String> = candidates
        .iter()
        .filter_map(|l| prefix(l).map(str::to_owned))
        .collect();
    subjects.sort();
    subjects.dedup();
    let mut models: Vec<String> = candidates
        .iter()
        .filter_map(|l| suffix(l, core).map(str::to_owned))
        .collect();
    models.sort();
    models.dedup();
    (subjects, models)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn prefix_and_suffix() {
        let l = labels(&[
            "Matt:LHipAngles",
            "LAbsAnkleAngleV",
            "LAnkleAnglesV",
            "LAnkleMoment",
        ]);
        assert_eq!(find(&l, "LHipAngles"), Match::Found(0));
        assert_eq!(find(&l, "LAnkleAngles"), Match::Found(2));
        assert_eq!(find(&l, "RHipAngles"), Match::Missing);
        // `LAnkleMoment` is not `LAnkle` + suffix `Moment` of `LAnkleAngles`.
        assert_eq!(
            find(&l, "LAnkle"),
            Match::Ambiguous(labels(&["LAnkleAnglesV", "LAnkleMoment"]))
        );
    }

    #[test]
    fn subject_and_model_choose_among_outputs() {
        let l = labels(&[
            "A:LKneeAngles",
            "B:LKneeAngles",
            "A:LKneeAnglesV",
            "LKneeAnglesC2",
        ]);
        let subject = |s: &str| LabelChoice {
            subject: Some(s.into()),
            model: None,
        };
        let model = |m: &str| LabelChoice {
            subject: None,
            model: Some(m.into()),
        };
        assert!(matches!(find(&l, "LKneeAngles"), Match::Ambiguous(_)));
        assert_eq!(find_with(&l, "LKneeAngles", &subject("b")), Match::Found(1));
        // Subject A: the exact output wins over A's suffixed one.
        assert_eq!(find_with(&l, "LKneeAngles", &subject("A")), Match::Found(0));
        assert_eq!(find_with(&l, "LKneeAngles", &model("V")), Match::Found(2));
        assert_eq!(find_with(&l, "LKneeAngles", &model("c2")), Match::Found(3));
        assert_eq!(find_with(&l, "LKneeAngles", &subject("C")), Match::Missing);
        let both = LabelChoice {
            subject: Some("A".into()),
            model: Some("".into()),
        };
        assert_eq!(find_with(&l, "LKneeAngles", &both), Match::Found(0));
        let (s, m) = choices(&l, "LKneeAngles");
        assert_eq!(s, ["A", "B"]);
        assert_eq!(m, ["", "C2", "V"]);
    }

    #[test]
    fn exact_beats_suffixed_and_punctuation_is_not_a_suffix() {
        let l = labels(&["LHipAnglesV", "LHipAngles", "LHipAngles.old"]);
        assert_eq!(find(&l, "LHipAngles"), Match::Found(1));
        let l = labels(&["A:LKneeAngles", "B:LKneeAngles"]);
        assert!(matches!(find(&l, "LKneeAngles"), Match::Ambiguous(_)));
    }
}
