//! The streaming pre-pass over a URDF's bytes that checks it against the loaders'
//! [`limits`](super::limits) before urdf-rs sees it.
//!
//! In: the text. Out: `Ok`, or [`LoadError::Refused`] with the first limit exceeded and its
//! 1-based line and column. One pass, no allocation: element starts and ends (comments,
//! processing instructions and CDATA skipped, quoted attribute values read whole), counting
//! depth, elements and the `<link>` and `<joint>` children of the root, measuring every name,
//! value and text run. A text cut short inside a comment or tag passes, for the parser to
//! report as truncated.
use super::limits::{refuse, Limit, MAX_ATTRIBUTES, MAX_DEPTH, MAX_ELEMENTS, MAX_FILE_BYTES};
use super::limits::{MAX_JOINTS, MAX_LINKS, MAX_VALUE_BYTES};
use super::{Format, LoadError};

/// The byte offset just past the first `end` at or after `from`, if any.
fn past(b: &[u8], from: usize, end: &[u8]) -> Option<usize> {
    b.get(from..)?.windows(end.len()).position(|w| w == end).map(|i| from + i + end.len())
}

/// Checks a URDF's text against every limit (module docs) in one pass.
pub fn check_urdf(text: &str) -> Result<(), LoadError> {
    let refuse = |at: usize, limit| Err(refuse(Format::Urdf, text, at, limit));
    if text.len() > MAX_FILE_BYTES {
        return refuse(0, Limit::FileSize);
    }
    let b = text.as_bytes();
    let (mut depth, mut elements, mut links, mut joints) = (0usize, 0usize, 0usize, 0usize);
    let mut i = 0;
    while i < b.len() {
        // Text up to the next tag.
        let start = i;
        i = b[i..].iter().position(|&c| c == b'<').map_or(b.len(), |k| i + k);
        if i - start > MAX_VALUE_BYTES {
            return refuse(start, Limit::ValueSize);
        }
        let rest = &b[i..];
        // The offset past the construct at `i` and its length beyond the fixed markup that
        // counts against `MAX_VALUE_BYTES` (comments do not count); `None`: left open.
        let (next, len) = if rest.is_empty() {
            return Ok(());
        } else if rest.starts_with(b"<!--") {
            (past(b, i + 4, b"-->"), 0)
        } else if rest.starts_with(b"<![CDATA[") {
            let end = past(b, i + 9, b"]]>");
            (end, end.map_or(0, |e| e - i - 12))
        } else if rest.starts_with(b"<!") {
            return refuse(i, Limit::Doctype);
        } else if rest.starts_with(b"<?") {
            let end = past(b, i + 2, b"?>");
            (end, end.map_or(0, |e| e - i - 4))
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            let end = past(b, i + 2, b">");
            (end, end.map_or(0, |e| e - i - 3))
        } else {
            let StartTag { end, closed, name } = match start_tag(b, i + 1) {
                Ok(t) => t,
                Err((at, limit)) => return refuse(at, limit),
            };
            depth += 1;
            elements += 1;
            let root_child = depth == 2;
            links += usize::from(root_child && name == b"link");
            joints += usize::from(root_child && name == b"joint");
            let exceeded = [
                (depth > MAX_DEPTH, Limit::Depth),
                (elements > MAX_ELEMENTS, Limit::Elements),
                (links > MAX_LINKS, Limit::Links),
                (joints > MAX_JOINTS, Limit::Joints),
            ];
            if let Some((_, limit)) = exceeded.iter().find(|(over, _)| *over) {
                return refuse(i, *limit);
            }
            if closed {
                depth -= 1;
            }
            (end, 0)
        };
        if len > MAX_VALUE_BYTES {
            return refuse(i, Limit::ValueSize);
        }
        // A construct left open: the document is cut short, which the parser reports.
        let Some(next) = next else { return Ok(()) };
        i = next;
    }
    Ok(())
}

/// A start tag as the pass reads it.
struct StartTag<'a> {
    /// The offset past its `>`; `None` if the text ends first.
    end: Option<usize>,
    /// Whether it closes itself (`/>`).
    closed: bool,
    /// The element's name.
    name: &'a [u8],
}

/// Reads the start tag whose name begins at `from`, or says where and which limit a name, a
/// value or the attribute count exceeds.
fn start_tag(b: &[u8], from: usize) -> Result<StartTag<'_>, (usize, Limit)> {
    let is_end = |c: u8| c.is_ascii_whitespace() || c == b'/' || c == b'>';
    let name_len = b[from..].iter().position(|&c| is_end(c)).unwrap_or(b.len() - from);
    if name_len > MAX_VALUE_BYTES {
        return Err((from, Limit::ValueSize));
    }
    let name = &b[from..from + name_len];
    let (mut i, mut attributes, mut word) = (from + name_len, 0usize, 0usize);
    while let Some(&c) = b.get(i) {
        match c {
            b'>' => {
                let closed = b.get(i.wrapping_sub(1)) == Some(&b'/');
                return Ok(StartTag { end: Some(i + 1), closed, name });
            }
            b'"' | b'\'' => {
                let close = b[i + 1..].iter().position(|&q| q == c);
                if close.unwrap_or(b.len() - i - 1) > MAX_VALUE_BYTES {
                    return Err((i, Limit::ValueSize));
                }
                let Some(len) = close else {
                    return Ok(StartTag { end: None, closed: false, name });
                };
                attributes += 1;
                if attributes > MAX_ATTRIBUTES {
                    return Err((i, Limit::Attributes));
                }
                i += len + 2;
                word = 0;
                continue;
            }
            c if c.is_ascii_whitespace() || c == b'=' => word = 0,
            _ => word += 1,
        }
        // An attribute name.
        if word > MAX_VALUE_BYTES {
            return Err((i, Limit::ValueSize));
        }
        i += 1;
    }
    Ok(StartTag { end: None, closed: false, name })
}
