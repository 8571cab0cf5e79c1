//! Marked copies of generated files in the Markdown documentation: finding, checking and
//! refreshing them.
//!
//! A Markdown file of the repository shows generated results as marked copies:
//!
//! ```text
//! <!-- copied from results/tables.md -->
//! ## RMS position error (mm)
//!
//! | task | 1 | 2 | ...
//! <!-- end of copy -->
//! ```
//!
//! A copy is whole paragraphs (runs of non-blank lines; a table is one) of the named file,
//! a path from the repository root: its first line starts a paragraph of the file, and the
//! copy is that paragraph and as many following ones as the copy has. So a results file
//! rewritten by its command fails the check (`tests/tests/doc_copies.rs`) until the copies
//! are refreshed (`cargo run -p taskspace-tests --bin doc-copies`, which rewrites each copy
//! from its first line), and a hand-edited or partial copy fails at once.
//!
//! The first line must start only one paragraph of the file, or the copy could be checked
//! against the wrong one (two tables with the same header row). When it starts several, the
//! marker names the section that holds the copy by its heading's anchor, as GitHub spells it
//! ([`slug`]): `<!-- copied from results/arms/panda/tables.md#rms-position-error-mm -->`.
//! The section runs from its heading to the next heading of the same or a higher level.
use std::path::{Path, PathBuf};

/// The line that opens a copy, before the source path and ` -->`.
pub const OPEN: &str = "<!-- copied from ";
/// The line that closes a copy.
pub const CLOSE: &str = "<!-- end of copy -->";

/// One marked copy.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Copy {
    /// Line of the opening marker (1-based).
    pub line: usize,
    /// The copied file, relative to the repository root.
    pub source: String,
    /// The anchor of the section of `source` that holds the copy, if the marker names one.
    pub section: Option<String>,
    /// The lines between the markers.
    pub lines: Vec<String>,
}

/// The marked copies of a Markdown text; an error for a marker without its pair or an
/// empty copy.
pub fn copies(text: &str) -> Result<Vec<Copy>, String> {
    let mut out = Vec::new();
    let mut open: Option<Copy> = None;
    for (n, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix(OPEN) {
            if let Some(c) = &open {
                return Err(format!("line {}: copy opened at line {} not closed", n + 1, c.line));
            }
            let target = rest.strip_suffix("-->").ok_or(format!("line {}: bad marker", n + 1))?;
            let (source, section) = match target.trim().split_once('#') {
                Some((path, id)) => (path, Some(id.to_string())),
                None => (target.trim(), None),
            };
            let source = source.to_string();
            open = Some(Copy { line: n + 1, source, section, lines: vec![] });
        } else if t == CLOSE {
            let c = open.take().ok_or(format!("line {}: end of a copy never opened", n + 1))?;
            if c.lines.iter().all(|l| l.trim().is_empty()) {
                return Err(format!("line {}: empty copy", c.line));
            }
            out.push(c);
        } else if let Some(c) = &mut open {
            c.lines.push(line.to_string());
        }
    }
    match open {
        Some(c) => Err(format!("line {}: copy never closed", c.line)),
        None => Ok(out),
    }
}

fn blank(line: &str) -> bool {
    line.trim().is_empty()
}

/// Paragraphs (runs of non-blank lines) in `lines`.
fn paragraphs(lines: &[String]) -> usize {
    let mut n = 0;
    let mut prev_blank = true;
    for l in lines {
        if !blank(l) && prev_blank {
            n += 1;
        }
        prev_blank = blank(l);
    }
    n
}

/// `count` paragraphs of `src` from line `start` (blank lines between them kept).
fn take(src: &[&str], start: usize, count: usize) -> Vec<String> {
    let mut out = Vec::new();
    let mut seen = 0;
    let mut prev_blank = true;
    for l in &src[start..] {
        if !blank(l) && prev_blank {
            if seen == count {
                break;
            }
            seen += 1;
        }
        prev_blank = blank(l);
        out.push(l.trim_end().to_string());
    }
    while out.last().is_some_and(|l| blank(l)) {
        out.pop();
    }
    out
}

fn same(a: &[String], b: &[String]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.trim_end() == y.trim_end())
}

/// The anchor GitHub gives a heading: lower case, spaces as hyphens, punctuation other
/// than `-` and `_` dropped (`RMS position error (mm)` is `rms-position-error-mm`).
pub fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// A heading's level and text.
fn heading(line: &str) -> Option<(usize, &str)> {
    let level = line.chars().take_while(|&c| c == '#').count();
    let text = line[level..].strip_prefix(' ')?;
    (1..=6).contains(&level).then_some((level, text))
}

/// The lines of the section of `src` whose heading has the anchor `id`.
fn section<'a>(src: &[&'a str], id: &str) -> Result<Vec<&'a str>, String> {
    let starts: Vec<(usize, usize)> = (0..src.len())
        .filter_map(|i| heading(src[i]).filter(|(_, t)| slug(t) == id).map(|(l, _)| (i, l)))
        .collect();
    let &[(start, level)] = starts.as_slice() else {
        return Err(format!("{} headings of the file have the anchor #{id}", starts.len()));
    };
    let end = (start + 1..src.len())
        .find(|&i| heading(src[i]).is_some_and(|(l, _)| l <= level))
        .unwrap_or(src.len());
    Ok(src[start..end].to_vec())
}

/// What `copy` should be, given the current text of its source: the paragraphs from the one
/// that starts with the copy's first line, within the section with the anchor `section` if
/// given; an error if no paragraph or several start with that line.
pub fn expected(
    copy: &[String],
    source: &str,
    section: Option<&str>,
) -> Result<Vec<String>, String> {
    let copy: Vec<String> = copy.iter().skip_while(|l| blank(l)).cloned().collect();
    let trimmed: Vec<String> = {
        let mut c = copy.clone();
        while c.last().is_some_and(|l| blank(l)) {
            c.pop();
        }
        c
    };
    let first = trimmed.first().ok_or("empty copy")?;
    let src: Vec<&str> = source.lines().collect();
    let src = match section {
        Some(id) => self::section(&src, id)?,
        None => src,
    };
    let starts: Vec<usize> = (0..src.len())
        .filter(|&i| src[i].trim_end() == first.trim_end() && (i == 0 || blank(src[i - 1])))
        .collect();
    let within = section.map_or(String::from("the file"), |id| format!("section #{id}"));
    match starts.as_slice() {
        [i] => Ok(take(&src, *i, paragraphs(&trimmed))),
        [] => Err(format!(
            "no paragraph of {within} starts with the copy's first line {first:?}; \
             copy the new text by hand"
        )),
        _ => Err(format!(
            "{} paragraphs of {within} start with the copy's first line {first:?}; \
             name the section in the marker (`FILE#anchor`)",
            starts.len()
        )),
    }
}

/// Whether `copy` is what its source holds now (see [`expected`]).
pub fn check(copy: &[String], source: &str, section: Option<&str>) -> Result<(), String> {
    let want = expected(copy, source, section)?;
    let mut have: Vec<String> = copy.iter().skip_while(|l| blank(l)).cloned().collect();
    while have.last().is_some_and(|l| blank(l)) {
        have.pop();
    }
    if same(&want, &have) {
        return Ok(());
    }
    let at = want.iter().zip(&have).position(|(a, b)| a.trim_end() != b.trim_end());
    let at = at.unwrap_or(want.len().min(have.len()));
    Err(format!(
        "differs from the file at its line {}: the file has {:?}",
        at + 1,
        want.get(at).map_or("(nothing)", String::as_str)
    ))
}

/// `text` with every copy rewritten from its source under `root`.
pub fn refresh(text: &str, root: &Path) -> Result<String, String> {
    let mut out = String::new();
    let mut lines = text.lines().enumerate();
    let all = copies(text)?;
    let mut next = all.iter().peekable();
    while let Some((n, line)) = lines.next() {
        out.push_str(line);
        out.push('\n');
        let Some(c) = next.next_if(|c| c.line == n + 1) else { continue };
        let path = root.join(&c.source);
        let source = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", c.source))?;
        let fresh = expected(&c.lines, &source, c.section.as_deref())
            .map_err(|e| format!("line {}: {e}", c.line))?;
        for l in &fresh {
            out.push_str(l);
            out.push('\n');
        }
        // Skip the old copy up to and including its closing marker.
        for (_, old) in lines.by_ref() {
            if old.trim() == CLOSE {
                out.push_str(old);
                out.push('\n');
                break;
            }
        }
    }
    if !text.ends_with('\n') {
        out.pop();
    }
    Ok(out)
}

/// Markdown files under `dir`, outside build output and hidden folders, sorted.
pub fn markdown_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    walk(dir, &mut out);
    out.sort();
    out
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let path = e.path();
        let name = e.file_name().to_string_lossy().to_string();
        if name.starts_with('.') || name == "target" {
            continue;
        }
        if path.is_dir() {
            walk(&path, out);
        } else if name.ends_with(".md") {
            out.push(path);
        }
    }
}

/// The repository root (this package's parent folder).
pub fn root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map(Path::to_path_buf).unwrap_or(here)
}
