//! README.md's worked example is what `gaitkit summary --format markdown` prints on the
//! shipped sample: every table of the "Worked example" section, with the heading above
//! it, byte for byte and in the same order. The README puts the summary's `###`
//! headings one level lower (`####`), under its own `## Worked example`.

use crate::common::{gaitkit, root, stdout_of};

/// One heading and the Markdown table below it (the table's lines, each ending in `\n`).
#[derive(Debug, PartialEq)]
struct Block {
    heading: String,
    table: String,
}

/// The blocks of `text`: each line starting with `marker` opens one; the lines starting
/// with `|` that follow it, up to the first other non-blank line, are its table.
fn blocks(text: &str, marker: &str) -> Vec<Block> {
    let mut out: Vec<Block> = Vec::new();
    let mut in_table = false;
    for line in text.lines() {
        if let Some(heading) = line.strip_prefix(marker) {
            out.push(Block {
                heading: heading.to_string(),
                table: String::new(),
            });
            in_table = false;
        } else if line.starts_with('|') {
            let block = out
                .last_mut()
                .unwrap_or_else(|| panic!("a table without a heading above it: {line}"));
            assert!(
                in_table || block.table.is_empty(),
                "two tables under one heading ({})",
                block.heading
            );
            block.table.push_str(line);
            block.table.push('\n');
            in_table = true;
        } else if !line.trim().is_empty() {
            in_table = false;
        }
    }
    out
}

/// The text of README.md's "Worked example" section, up to the next `## ` heading.
fn worked_example() -> String {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("read README.md");
    let start = readme
        .find("\n## Worked example\n")
        .expect("README.md has a \"## Worked example\" section");
    let rest = &readme[start + 1..];
    let end = rest[3..].find("\n## ").map_or(rest.len(), |i| i + 4);
    rest[..end].to_string()
}

#[test]
fn the_worked_example_is_the_summary_of_the_shipped_sample() {
    let shown = blocks(&worked_example(), "#### ");
    assert!(!shown.is_empty(), "the worked example shows no table");
    for b in &shown {
        assert!(!b.table.is_empty(), "no table under \"{}\"", b.heading);
    }
    let printed = stdout_of(gaitkit().args(["summary", "--format", "markdown"]));
    let printed = blocks(
        std::str::from_utf8(&printed).expect("the summary is UTF-8"),
        "### ",
    );
    for (i, (s, p)) in shown.iter().zip(&printed).enumerate() {
        assert_eq!(
            s.heading,
            p.heading,
            "heading of table {} in README.md's worked example",
            i + 1
        );
        assert_eq!(
            s.table,
            p.table,
            "table {} of README.md's worked example (\"{}\")",
            i + 1,
            s.heading
        );
    }
    assert_eq!(
        shown.len(),
        printed.len(),
        "README.md's worked example shows {} tables, the summary prints {}",
        shown.len(),
        printed.len()
    );
}
