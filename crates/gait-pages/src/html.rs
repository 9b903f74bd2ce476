//! HTML text: the one escaping of text from data, tables and figures as the pages
//! write them.

use std::fmt::Write as _;

use gait_study::Table;

/// Escapes text for HTML (element content and double-quoted attribute values): `&`,
/// `<`, `>` and `"`.
///
/// ```
/// assert_eq!(gait_pages::html::escape("a < b & \"c\""), "a &lt; b &amp; &quot;c&quot;");
/// ```
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// A [`Table`] as an HTML table (`id="table-<name>"`) with its title as caption;
/// number cells get `class="num"` (right-aligned).
pub fn table(t: &Table) -> String {
    let mut s = format!(
        "<table id=\"table-{}\"><caption>{}</caption><thead><tr>",
        escape(&t.name),
        escape(&t.title)
    );
    for h in &t.header {
        let _ = write!(s, "<th>{}</th>", escape(h));
    }
    s.push_str("</tr></thead><tbody>");
    for row in &t.rows {
        s.push_str("<tr>");
        for c in row {
            let _ = write!(
                s,
                "<td{}>{}</td>",
                if c.is_numeric() { " class=\"num\"" } else { "" },
                escape(&c.display())
            );
        }
        s.push_str("</tr>");
    }
    s.push_str("</tbody></table>\n");
    s
}

/// An inline SVG as a `<figure>` with its caption.
pub fn figure(id: &str, caption: &str, svg: &str) -> String {
    format!(
        "<figure class=\"figure\" id=\"{}\">{}<figcaption>{}</figcaption></figure>\n",
        escape(id),
        svg,
        escape(caption)
    )
}
