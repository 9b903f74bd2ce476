//! Hostile study files: expansions past the limit, statistics asked twice, groups
//! listed twice or overlapping, permutation counts out of range. Each is an error
//! naming what is wrong, raised before anything is computed.

use std::time::Instant;

use gait_study::limits::MAX_STATISTICS;
use gait_study::Study;

const GROUPS: &str = "name = \"x\"\nconditions = [\"barefoot\", \"afo\"]\n\
[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n\
[[groups]]\nname = \"diplegia\"\nvalues = [\"diplegia\"]\n";

fn err(extra: &str) -> String {
    Study::from_toml_str(&format!("{GROUPS}{extra}"), None)
        .unwrap_err()
        .to_string()
}

fn list(name: &str, n: usize) -> String {
    let one = format!("\"{name}\"");
    vec![one; n].join(", ")
}

#[test]
fn a_million_correlations_are_refused_at_once_with_the_count() {
    let t = Instant::now();
    let e = err(&format!(
        "[[correlations]]\nx = [{}]\ny = [{}]\nwindows = [\"stance\"]\n",
        list("ankle_plantarflexion", 1000),
        list("knee_flexion", 1000)
    ));
    assert!(
        e.contains("correlations[1] expands to 4000000 statistics"),
        "{e}"
    );
    assert!(e.contains(&format!("limit of {MAX_STATISTICS}")), "{e}");
    assert!(
        e.contains("1000 x × 1000 y × 1 windows × 2 groups × 2 conditions"),
        "{e}"
    );
    assert!(t.elapsed().as_secs_f64() < 5.0, "{:?}", t.elapsed());
}

#[test]
fn a_million_identical_comparisons_are_refused_with_the_count() {
    let e = err(&format!(
        "[[comparisons]]\ndesign = \"unpaired\"\nparameters = [{}]\n",
        list("knee_flexion@stance", 1_000_000)
    ));
    assert!(
        e.contains("comparisons[1] expands to 2000000 statistics"),
        "{e}"
    );
}

#[test]
fn the_limit_counts_the_whole_study() {
    // 2 statistics (one parameter in two conditions), then 2 × 5000: 10,002 > 10,000.
    let e = err(&format!(
        "[[comparisons]]\ndesign = \"unpaired\"\nparameters = [\"knee_flexion@stance\"]\n\
         [[comparisons]]\ndesign = \"unpaired\"\nparameters = [{}]\n",
        list("hip_flexion@stance", 5000)
    ));
    assert!(
        e.contains("comparisons[2] expands to 10000 statistics"),
        "{e}"
    );
    assert!(e.contains("10002 in the study so far"), "{e}");
}

#[test]
fn the_same_comparison_twice_is_an_error_naming_both_entries() {
    let one = "[[comparisons]]\ndesign = \"unpaired\"\nparameters = [\"knee_flexion@stance\"]\n";
    let e = err(&format!("{one}{one}"));
    assert!(e.contains("comparisons[2] repeats comparisons[1]"), "{e}");
    assert!(
        e.contains("knee_flexion@stance hemiplegia against diplegia"),
        "{e}"
    );
    let e = err("[[comparisons]]\ndesign = \"unpaired\"\nparameters = [\"knee_flexion@stance\", \"knee_flexion@stance\"]\n");
    assert!(e.contains("comparisons[1] asks for it twice"), "{e}");
    let e = err("[[comparisons]]\ndesign = \"paired\"\nby = \"condition\"\na = \"barefoot\"\nb = \"afo\"\ntests = [\"wilcoxon\", \"wilcoxon\"]\nparameters = [\"knee_flexion@stance\"]\n");
    assert!(
        e.contains("asks for it twice: the paired knee_flexion@stance"),
        "{e}"
    );
}

#[test]
fn the_same_correlation_twice_is_an_error() {
    let one = "[[correlations]]\nx = \"ankle_plantarflexion\"\ny = \"knee_flexion\"\nwindows = [\"stance\"]\n";
    let e = err(&format!("{one}{one}"));
    assert!(e.contains("correlations[2] repeats correlations[1]"), "{e}");
    assert!(
        e.contains(
            "the correlation of ankle_plantarflexion with knee_flexion over stance in hemiplegia"
        ),
        "{e}"
    );
}

#[test]
fn a_group_listed_twice_in_a_design_is_an_error() {
    let e = err("[[comparisons]]\ndesign = \"unpaired\"\ngroups = [\"hemiplegia\", \"hemiplegia\"]\nparameters = [\"knee_flexion@stance\"]\n");
    assert!(
        e.contains("comparisons[1]: group `hemiplegia` is listed twice in groups"),
        "{e}"
    );
    let e = err("[[correlations]]\nx = \"ankle_plantarflexion\"\ny = \"knee_flexion\"\nwindows = [\"stance\"]\ngroups = [\"diplegia\", \"diplegia\"]\n");
    assert!(
        e.contains("correlations[1]: group `diplegia` is listed twice"),
        "{e}"
    );
}

#[test]
fn groups_with_overlapping_values_or_one_name_twice_are_errors_about_groups() {
    let e = Study::from_toml_str(
        "name = \"x\"\n[[groups]]\nname = \"cp\"\nvalues = [\"hemiplegia\", \"diplegia\"]\n[[groups]]\nname = \"bilateral\"\nvalues = [\" Diplegia \"]\n",
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("groups `cp` and `bilateral` both take diagnosis `Diplegia`"),
        "{e}"
    );
    assert!(!e.contains("criteria"), "{e}");
    let e = Study::from_toml_str(
        "name = \"x\"\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"hemiplegia\"]\n[[groups]]\nname = \"hemiplegia\"\nvalues = [\"diplegia\"]\n",
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("groups: group `hemiplegia` is defined twice"),
        "{e}"
    );
    assert!(!e.contains("criteria"), "{e}");
    // Different columns may share a value: a leg is matched on each group's column.
    Study::from_toml_str(
        "name = \"x\"\n[[groups]]\nname = \"a\"\nvalues = [\"x\"]\n[[groups]]\nname = \"b\"\ncolumn = \"condition\"\nvalues = [\"x\"]\n",
        None,
    )
    .expect("different columns");
}

#[test]
fn permutations_out_of_range_are_refused() {
    let e = err("[analysis]\nspearman_p = \"exact\"\npermutations = 9223372036854775807\n");
    assert!(e.contains("analysis.permutations"), "{e}");
    assert!(e.contains("at most 10000000"), "{e}");
}
