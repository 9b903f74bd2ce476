//! Input repeated in a message: at most [`MAX_ECHO_CHARS`] characters of any text a
//! message echoes from a file, a cell or an argument, so a hostile or broken input (a
//! 300 MB header line, a binary cell) cannot flood a terminal or a log.
//!
//! Every error type that repeats an input passes it through [`clip`].

use std::borrow::Cow;

/// The most characters of an input a message repeats (docs/safety.md).
pub const MAX_ECHO_CHARS: usize = 200;

/// `text` when it has at most [`MAX_ECHO_CHARS`] characters; else its first
/// [`MAX_ECHO_CHARS`] characters, then `…` and the text's full length in bytes.
pub fn clip(text: &str) -> Cow<'_, str> {
    match text.char_indices().nth(MAX_ECHO_CHARS) {
        None => Cow::Borrowed(text),
        Some((end, _)) => Cow::Owned(format!("{}… ({} bytes in all)", &text[..end], text.len())),
    }
}

/// A message from another library (a TOML parser's, which quotes the offending line)
/// with each of its lines passed through [`clip`].
pub fn clip_lines(message: &str) -> String {
    message.lines().map(clip).collect::<Vec<_>>().join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_text_is_kept_and_long_text_is_cut_at_a_character() {
        assert_eq!(clip("knee_flexion"), "knee_flexion");
        let exact = "é".repeat(MAX_ECHO_CHARS);
        assert_eq!(clip(&exact), exact.as_str());
        let long = "é".repeat(MAX_ECHO_CHARS + 1);
        let c = clip(&long);
        assert!(c.starts_with(&"é".repeat(MAX_ECHO_CHARS)));
        assert!(
            c.ends_with(&format!("… ({} bytes in all)", long.len())),
            "{c}"
        );
        assert_eq!(c.chars().filter(|&ch| ch == 'é').count(), MAX_ECHO_CHARS);
        let m = clip_lines(&format!("line 2\n2 | foo = {}\n  ^", "x".repeat(1000)));
        assert_eq!(m.lines().count(), 3);
        assert!(
            m.lines().all(|l| l.chars().count() < MAX_ECHO_CHARS + 30),
            "{m}"
        );
    }
}
