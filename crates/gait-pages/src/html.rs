//! HTML text: the one escaping of text from data, tables and figures as the pages
//! write them.

use std::fmt::Write as _;

use gait_study::Table;

/// The pages' Content-Security-Policy, as the first element of every page's `<head>`:
/// no script, no frame, no fetch of any kind (`default-src 'none'`); only the page's
/// own inline styles and `data:` images. A text from the data that escaped
/// [`escape`] would still be inert.
pub const CSP_META: &str =
    "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; \
     style-src 'unsafe-inline'; img-src data:\">";

/// Escapes text for HTML (element content and quoted attribute values): `&`, `<`,
/// `>`, `"` and `'`. Every text from data (ids, diagnoses, conditions, trials, labels,
/// study names, file names) goes through this one function.
///
/// ```
/// assert_eq!(
///     gait_pages::html::escape("a < b & \"c\" 'd'"),
///     "a &lt; b &amp; &quot;c&quot; &#39;d&#39;"
/// );
/// ```
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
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
