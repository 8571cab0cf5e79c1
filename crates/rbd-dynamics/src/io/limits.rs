//! What a robot file may hold: limits checked before a parser sees the text, so that a
//! hostile or broken file (from an attacker or a faulty exporter) is refused at once with one
//! [`LoadError::Refused`] (or [`LoadError::TooLarge`]) instead of exhausting the stack, the
//! memory or the time of the process.
//!
//! In: a path, or the text of a URDF or JSON model. Out: the text, or the first limit it
//! exceeds with its 1-based line and column.
//!
//! | limit | value | what it prevents |
//! |---|---|---|
//! | file size | [`MAX_FILE_BYTES`] = 8 MiB | reading, parsing and storing a file of any size (at most `MAX_FILE_BYTES + 1` bytes are read) |
//! | URDF element nesting | [`MAX_DEPTH`] = 32 | urdf-rs's parsers recurse once per level: 100,000 levels overflow the stack (an abort, or a segmentation fault under Python), 200,000 took 2 min first |
//! | URDF name, attribute value, text run | [`MAX_VALUE_BYTES`] = 4 KiB | a 50 MB attribute cost 345 MB and 1.8 s of CPU before any check, and came back whole in the error message |
//! | URDF attributes of one element | [`MAX_ATTRIBUTES`] = 64 | storing a million attributes (10 MB of them: 290 MB) |
//! | URDF `<link>`s and `<joint>`s | [`MAX_LINKS`] = [`MAX_JOINTS`] = 1024 each, children of `<robot>` | building a tree of 100,000 links (1.4 GB) before the chain's size is known |
//! | URDF elements | [`MAX_ELEMENTS`] = 65,536 | storing millions of small elements (2,000,000 `<a/>`, 8 MB: 1.2 GB) |
//! | URDF document type declaration | refused | entity expansion (`<!ENTITY>`, the billion laughs): a URDF has no DTD, so none is read and no entity is declared |
//! | JSON model joints | [`MAX_JOINTS`] | the same tree as a list |
//! | JSON names | [`MAX_VALUE_BYTES`] | megabytes of name in every error message |
//!
//! JSON nesting needs no limit of its own: serde_json skips unknown values without
//! recursing, and every known value has a fixed shape, so an array where a number or an
//! object belongs is a parse error at once (both at 100,000 levels are tested).
//!
//! Real arms are far inside: the Panda's URDF is 15 KB, 5 levels deep, 13 links and 12
//! joints. The URDF limits are checked by one streaming pass
//! over the bytes ([`check_urdf`], in `prepass.rs`); the JSON ones while serde_json reads
//! (the joint list stops at its `MAX_JOINTS + 1`-th entry, names are measured as they come).
pub use super::prepass::check_urdf;
use super::{Format, LoadError};
use core::fmt;
use serde::de::{Deserialize, Deserializer, Error as _, SeqAccess, Visitor};
use std::io::Read;
use std::path::Path;
use std::string::{String, ToString};
use std::vec::Vec;

/// Largest robot file (bytes).
pub const MAX_FILE_BYTES: usize = 8 << 20;
/// Deepest element nesting of a URDF (`<robot>` is level 1).
pub const MAX_DEPTH: usize = 32;
/// Longest element or attribute name, attribute value or run of text between tags (bytes).
pub const MAX_VALUE_BYTES: usize = 4096;
/// Most attributes of one URDF element.
pub const MAX_ATTRIBUTES: usize = 64;
/// Most elements of a URDF.
pub const MAX_ELEMENTS: usize = 65_536;
/// Most `<link>` elements of a URDF.
pub const MAX_LINKS: usize = 1024;
/// Most `<joint>` elements of a URDF, and most joints of a JSON model.
pub const MAX_JOINTS: usize = 1024;

/// Which limit a file exceeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// A text of more than [`MAX_FILE_BYTES`] (a file that large is
    /// [`LoadError::TooLarge`]).
    FileSize,
    /// Elements nested deeper than [`MAX_DEPTH`].
    Depth,
    /// A name, attribute value or text run longer than [`MAX_VALUE_BYTES`].
    ValueSize,
    /// More than [`MAX_ATTRIBUTES`] attributes on one element.
    Attributes,
    /// More than [`MAX_ELEMENTS`] elements.
    Elements,
    /// More than [`MAX_LINKS`] links.
    Links,
    /// More than [`MAX_JOINTS`] joints.
    Joints,
    /// A document type declaration (`<!DOCTYPE`, or any other `<!` markup but comments and
    /// CDATA).
    Doctype,
}

impl Limit {
    /// Every limit, for telling one from its message.
    const ALL: [Limit; 8] = [
        Limit::FileSize,
        Limit::Depth,
        Limit::ValueSize,
        Limit::Attributes,
        Limit::Elements,
        Limit::Links,
        Limit::Joints,
        Limit::Doctype,
    ];

    /// The limit a parser's message reports, if it is one of ours raised inside serde (its
    /// text).
    pub(crate) fn in_message(message: &str) -> Option<Limit> {
        Self::ALL.into_iter().find(|l| message.starts_with(&l.to_string()))
    }
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::FileSize => write!(f, "the text is larger than {MAX_FILE_BYTES} bytes"),
            Limit::Depth => write!(f, "elements nested deeper than {MAX_DEPTH} levels"),
            Limit::ValueSize => {
                write!(f, "a name, attribute value or text longer than {MAX_VALUE_BYTES} bytes")
            }
            Limit::Attributes => write!(f, "an element with more than {MAX_ATTRIBUTES} attributes"),
            Limit::Elements => write!(f, "more than {MAX_ELEMENTS} elements"),
            Limit::Links => write!(f, "more than {MAX_LINKS} links"),
            Limit::Joints => write!(f, "more than {MAX_JOINTS} joints"),
            Limit::Doctype => f.write_str(
                "a document type declaration (<!DOCTYPE ...>): a URDF has none, and its entities \
                 could expand without bound",
            ),
        }
    }
}

/// The refusal of `text` for `limit` at byte `at`, with its line and column.
pub(crate) fn refuse(format: Format, text: &str, at: usize, limit: Limit) -> LoadError {
    let before = text.get(..at).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    LoadError::Refused { format, line, column, limit }
}

/// Reads a whole file of at most `max` bytes, telling "not found" apart from other failures;
/// a larger file is [`LoadError::TooLarge`] after reading `max + 1` bytes.
pub(crate) fn read_at_most(path: &Path, max: usize) -> Result<String, LoadError> {
    let io = |e: std::io::Error| {
        let path = path.display().to_string();
        if e.kind() == std::io::ErrorKind::NotFound {
            LoadError::NotFound { path }
        } else {
            LoadError::Io { path, message: e.to_string() }
        }
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut text = String::new();
    let cap = u64::try_from(max).unwrap_or(u64::MAX).saturating_add(1);
    file.take(cap).read_to_string(&mut text).map_err(io)?;
    if text.len() > max {
        return Err(LoadError::TooLarge { path: path.display().to_string(), max });
    }
    Ok(text)
}

/// Deserializes a list of at most [`MAX_JOINTS`] entries, refused at the next one (read but
/// not stored).
pub(crate) fn at_most_joints<'de, D, T>(d: D) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct List<T>(core::marker::PhantomData<T>);
    impl<'de, T: Deserialize<'de>> Visitor<'de> for List<T> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "a list of at most {MAX_JOINTS} joints")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
            let mut out = Vec::new();
            while out.len() < MAX_JOINTS {
                match seq.next_element()? {
                    Some(x) => out.push(x),
                    None => return Ok(out),
                }
            }
            match seq.next_element::<serde::de::IgnoredAny>()? {
                Some(_) => Err(A::Error::custom(Limit::Joints)),
                None => Ok(out),
            }
        }
    }
    d.deserialize_seq(List(core::marker::PhantomData))
}

/// Deserializes a name of at most [`MAX_VALUE_BYTES`].
pub(crate) fn short_string<'de, D: Deserializer<'de>>(d: D) -> Result<String, D::Error> {
    let s = String::deserialize(d)?;
    if s.len() > MAX_VALUE_BYTES {
        return Err(D::Error::custom(Limit::ValueSize));
    }
    Ok(s)
}
