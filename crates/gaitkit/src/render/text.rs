//! Aligned text tables that fit a width, as R prints a wide data frame: a table too
//! wide is first narrowed by wrapping its text at spaces, then split into column
//! groups printed one under the other, each repeating the key columns (the columns
//! that name a row, [`Table::key_columns`]). A cell is only ever broken at a space:
//! never inside a number or a word. A word or number wider than the width by itself
//! is printed whole, on a line that is then wider than the width (docs/formats.md,
//! "Text tables").

use std::cmp::Reverse;

use comfy_table::{presets, CellAlignment, ContentArrangement};
use unicode_width::UnicodeWidthStr;

use gait_study::Table;

/// A text column is narrowed (wrapped) to this many characters, or its longest word,
/// before the table is split into column groups: narrower, a note or a cluster list
/// reads as a column of single words.
const SOFT_TEXT: usize = 20;

/// The characters a table of `n` columns spends on borders and padding in the
/// `ASCII_BORDERS_ONLY_CONDENSED` layout: `| ` before the first column, ` | ` (spaces)
/// between two, ` |` after the last.
fn frame(n: usize) -> usize {
    3 * n + 1
}

/// The display width of `s`'s widest line.
fn width(s: &str) -> usize {
    s.split('\n').map(UnicodeWidthStr::width).max().unwrap_or(0)
}

/// The display width of `s`'s widest word.
fn longest_word(s: &str) -> usize {
    s.split([' ', '\n'])
        .map(UnicodeWidthStr::width)
        .max()
        .unwrap_or(0)
}

/// `s` wrapped at spaces to lines of at most `w` columns; a word wider than `w`
/// stands whole on a line of its own. Text that fits is returned as it is.
pub fn wrap(s: &str, w: usize) -> String {
    if width(s) <= w {
        return s.to_owned();
    }
    let mut lines: Vec<String> = Vec::new();
    for paragraph in s.split('\n') {
        let mut line = String::new();
        let mut line_width = 0;
        for word in paragraph.split(' ').filter(|w| !w.is_empty()) {
            let ww = UnicodeWidthStr::width(word);
            if line_width > 0 && line_width + 1 + ww > w {
                lines.push(std::mem::take(&mut line));
                line_width = 0;
            }
            if line_width > 0 {
                line.push(' ');
                line_width += 1;
            }
            line.push_str(word);
            line_width += ww;
        }
        lines.push(line);
    }
    lines.join("\n")
}

/// How wide one column can be.
#[derive(Debug, Clone, Copy)]
struct Column {
    /// Unwrapped: the widest cell or header.
    natural: usize,
    /// Narrowed before the table is split: its widest cell, at most [`SOFT_TEXT`]
    /// for text, never below `hard` (the header wraps at its spaces).
    soft: usize,
    /// The narrowest at all: the longest word (a number column: its widest number).
    hard: usize,
    /// Numbers, right-aligned.
    numeric: bool,
}

fn columns(header: &[String], rows: &[Vec<String>], t: &Table) -> Vec<Column> {
    (0..header.len())
        .map(|i| {
            let cells = rows.iter().filter_map(|r| r.get(i));
            let numeric = t.numeric_column(i);
            let widest_cell = cells.clone().map(|c| width(c)).max().unwrap_or(0);
            let natural = widest_cell.max(width(&header[i]));
            let longest = |c: &String| if numeric { width(c) } else { longest_word(c) };
            let hard = cells
                .map(longest)
                .fold(longest_word(&header[i]), usize::max);
            // A header wraps at its spaces before the table is split.
            let soft = widest_cell.min(SOFT_TEXT).max(hard);
            Column {
                natural,
                soft,
                hard,
                numeric,
            }
        })
        .collect()
}

/// One block of the printed table: its columns and their widths.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Group {
    columns: Vec<usize>,
    widths: Vec<usize>,
}

/// Narrows the widest column above its floor, one character at a time, until the
/// widths sum to at most `room`; false if the floors do not allow it.
fn narrow(widths: &mut [usize], floors: &[usize], room: usize) -> bool {
    while widths.iter().sum::<usize>() > room {
        let widest = (0..widths.len())
            .filter(|&i| widths[i] > floors[i])
            .max_by_key(|&i| (widths[i], Reverse(i)));
        match widest {
            Some(i) => widths[i] -= 1,
            None => return false,
        }
    }
    true
}

/// The group of `columns` at their natural widths narrowed to fit `w`: to the soft
/// widths first, then down to the longest words; `None` when even those do not fit.
fn fitted(cols: &[Column], columns: Vec<usize>, w: usize) -> Option<Group> {
    let room = w.checked_sub(frame(columns.len()))?;
    let mut widths: Vec<usize> = columns.iter().map(|&i| cols[i].natural).collect();
    let soft: Vec<usize> = columns.iter().map(|&i| cols[i].soft).collect();
    let hard: Vec<usize> = columns.iter().map(|&i| cols[i].hard).collect();
    (narrow(&mut widths, &soft, room) || narrow(&mut widths, &hard, room))
        .then_some(Group { columns, widths })
}

/// The column groups that print a table of `cols` within `w` columns, the first
/// `keys` columns repeated in each.
fn plan(cols: &[Column], keys: usize, w: usize) -> Vec<Group> {
    let n = cols.len();
    let all: Vec<usize> = (0..n).collect();
    let sum =
        |ix: &[usize], f: fn(&Column) -> usize| ix.iter().map(|&i| f(&cols[i])).sum::<usize>();
    if sum(&all, |c| c.soft) + frame(n) <= w {
        if let Some(g) = fitted(cols, all.clone(), w) {
            return vec![g];
        }
    }
    // The key columns take at most half the width (else fewer of them repeat).
    let mut k = keys.min(n.saturating_sub(1));
    while k > 1 && sum(&(0..k).collect::<Vec<_>>(), |c| c.soft) + frame(k) > w / 2 {
        k -= 1;
    }
    // A first column wider than half the width repeats nowhere: plain column groups.
    if cols.first().is_some_and(|c| c.soft + frame(1) > w / 2) {
        k = 0;
    }
    let key_ix: Vec<usize> = (0..k).collect();
    let key_soft = sum(&key_ix, |c| c.soft);
    let mut members: Vec<Vec<usize>> = vec![Vec::new()];
    for (c, column) in cols.iter().enumerate().skip(k) {
        let current = members.last_mut().expect("a group");
        let with = key_soft + sum(current, |c| c.soft) + column.soft + frame(k + current.len() + 1);
        if !current.is_empty() && with > w {
            members.push(vec![c]);
        } else {
            current.push(c);
        }
    }
    let mut groups: Vec<Group> = members
        .into_iter()
        .map(|m| {
            let with_keys: Vec<usize> = key_ix.iter().copied().chain(m.iter().copied()).collect();
            fitted(cols, with_keys.clone(), w)
                // A column too wide beside the keys is printed alone.
                .or_else(|| fitted(cols, m.clone(), w))
                // Wider than the width by itself: its longest words, printed whole.
                .unwrap_or_else(|| Group {
                    widths: m.iter().map(|&i| cols[i].hard).collect(),
                    columns: m,
                })
        })
        .collect();
    // Every group printed its column alone: the keys get a block of their own.
    if k > 0 && !groups.iter().any(|g| g.columns.first() == Some(&0)) {
        if let Some(g) = fitted(cols, key_ix, w) {
            groups.insert(0, g);
        }
    }
    groups
}

fn block(header: &[String], rows: &[Vec<String>], cols: &[Column], g: &Group) -> String {
    let mut c = comfy_table::Table::new();
    c.load_preset(presets::ASCII_BORDERS_ONLY_CONDENSED)
        .set_content_arrangement(ContentArrangement::Disabled);
    c.set_header(
        g.columns
            .iter()
            .zip(&g.widths)
            .map(|(&i, &w)| wrap(&header[i], w)),
    );
    for row in rows {
        c.add_row(
            g.columns
                .iter()
                .zip(&g.widths)
                .map(|(&i, &w)| wrap(row.get(i).map_or("", String::as_str), w)),
        );
    }
    for (j, col) in c.column_iter_mut().enumerate() {
        if cols[g.columns[j]].numeric {
            col.set_cell_alignment(CellAlignment::Right);
        }
    }
    c.to_string()
}

/// `t` as aligned text (numbers right-aligned) under its title, within `fit`
/// columns (`None`: at full width, never wrapped or split).
pub fn to_text(t: &Table, fit: Option<usize>) -> String {
    let rows = t.display_rows();
    let cols = columns(&t.header, &rows, t);
    let (title, groups) = match fit {
        Some(w) => (wrap(&t.title, w), plan(&cols, t.key_columns(), w)),
        None => (
            t.title.clone(),
            vec![Group {
                columns: (0..cols.len()).collect(),
                widths: cols.iter().map(|c| c.natural).collect(),
            }],
        ),
    };
    let mut out = format!("{title}\n");
    for g in &groups {
        out.push_str(&block(&t.header, &rows, &cols, g));
        out.push('\n');
    }
    out
}

/// `t` as a Markdown table under a `###` title (never wrapped: a Markdown row is one
/// line).
pub fn to_markdown(t: &Table) -> String {
    let mut c = comfy_table::Table::new();
    c.load_preset(presets::ASCII_MARKDOWN)
        .set_content_arrangement(ContentArrangement::Disabled)
        .set_header(t.header.clone());
    for row in t.display_rows() {
        c.add_row(row);
    }
    for (i, col) in c.column_iter_mut().enumerate() {
        if t.numeric_column(i) {
            col.set_cell_alignment(CellAlignment::Right);
        }
    }
    format!("### {}\n\n{c}\n", t.title)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gait_study::table_model::Cell;

    fn widest(s: &str) -> usize {
        s.lines().map(UnicodeWidthStr::width).max().unwrap_or(0)
    }

    #[test]
    fn wrap_breaks_only_at_spaces() {
        assert_eq!(wrap("a bb ccc dddd", 6), "a bb\nccc\ndddd");
        assert_eq!(wrap("fits as it is", 13), "fits as it is");
        // A word wider than the width stands whole.
        assert_eq!(
            wrap("PiG_Motion-FlatFoot-Full.c3d x", 8),
            "PiG_Motion-FlatFoot-Full.c3d\nx"
        );
    }

    #[test]
    fn a_wide_table_splits_into_groups_repeating_the_key() {
        let header: Vec<String> = std::iter::once("variable".to_owned())
            .chain((0..12).map(|i| format!("value {i} (deg)")))
            .collect();
        let mut t = Table::with_header("t", "Title", header);
        for v in ["pelvic_retraction", "hip_internal_rotation"] {
            let mut row = vec![Cell::text(v)];
            row.extend((0..12).map(|i| Cell::num(Some(1234.5678 * f64::from(i)), 4)));
            t.push(row);
        }
        let text = to_text(&t, Some(80));
        assert!(widest(&text) <= 80, "{text}");
        // Every block names its rows.
        let blocks = text.matches("| variable").count();
        assert!(blocks >= 3, "{text}");
        assert_eq!(text.matches("hip_internal_rotation").count(), blocks);
        // Every number whole.
        for i in 0..12 {
            let n = format!("{:.4}", 1234.5678 * f64::from(i));
            assert!(text.contains(&n), "{n} in {text}");
        }
        // Full width: one block.
        assert_eq!(to_text(&t, None).matches("| variable").count(), 1);
    }

    #[test]
    fn a_long_word_is_printed_whole() {
        let mut t = Table::new("t", "Files", &["file", "frames"]);
        let name = "a_file_name_that_is_longer_than_forty_columns_by_itself.c3d";
        t.push(vec![Cell::text(name), Cell::Count(315)]);
        let text = to_text(&t, Some(40));
        assert!(text.contains(name), "{text}");
        assert!(text.contains("315"), "{text}");
    }
}
