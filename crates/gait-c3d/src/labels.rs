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
    fn exact_beats_suffixed_and_punctuation_is_not_a_suffix() {
        let l = labels(&["LHipAnglesV", "LHipAngles", "LHipAngles.old"]);
        assert_eq!(find(&l, "LHipAngles"), Match::Found(1));
        let l = labels(&["A:LKneeAngles", "B:LKneeAngles"]);
        assert!(matches!(find(&l, "LKneeAngles"), Match::Ambiguous(_)));
    }
}
