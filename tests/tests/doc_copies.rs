//! The figures of the documentation against the files the commands wrote.
//!
//! A Markdown file of the repository shows generated results as marked copies:
//!
//! ```text
//! <!-- copied from results/tables.md -->
//! | task | 1 | 2 | ...
//! <!-- end of copy -->
//! ```
//!
//! The lines between the markers must occur, in order and adjacent, in the named file (a
//! path from the repository root), and a table must be copied whole: a copy that starts or
//! ends with a table row may not continue a table of the source. So a results file
//! rewritten by its command (`cargo xtask paper`, `firmware`, ...) fails this test until
//! the copies are refreshed, and a hand-edited copy fails at once.
//!
//! In the top-level README a table with a numeric cell is a figure: it is either such a
//! copy, or the line before it says which command measured it (`<!-- measured by: COMMAND
//! -->`, for figures that no committed file holds, such as timings of this machine).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use std::path::{Path, PathBuf};

const COPY: &str = "<!-- copied from ";
const END: &str = "<!-- end of copy -->";
const MEASURED: &str = "<!-- measured by: ";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// One marked copy: where it is and which file it copies.
struct Copy {
    line: usize,
    source: String,
    lines: Vec<String>,
}

/// The marked copies of a Markdown text; an error for a marker without its pair.
fn copies(text: &str) -> Result<Vec<Copy>, String> {
    let mut out = Vec::new();
    let mut open: Option<Copy> = None;
    for (n, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix(COPY) {
            if let Some(c) = &open {
                return Err(format!("line {}: copy opened at line {} not closed", n + 1, c.line));
            }
            let source = rest.strip_suffix("-->").ok_or(format!("line {}: bad marker", n + 1))?;
            open = Some(Copy { line: n + 1, source: source.trim().to_string(), lines: vec![] });
        } else if t == END {
            let c = open.take().ok_or(format!("line {}: end of a copy never opened", n + 1))?;
            if c.lines.is_empty() {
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

fn is_row(line: &str) -> bool {
    line.trim_start().starts_with('|')
}

/// Whether `copy` occurs in `source` as adjacent lines, without cutting a table.
fn check(copy: &[String], source: &str) -> Result<(), String> {
    let src: Vec<&str> = source.lines().collect();
    let k = copy.len();
    let starts = (0..=src.len().saturating_sub(k)).filter(|&i| {
        i + k <= src.len()
            && src[i..i + k].iter().zip(copy).all(|(a, b)| a.trim_end() == b.trim_end())
    });
    let mut found = false;
    for i in starts {
        found = true;
        let cut_before = is_row(&copy[0]) && i > 0 && is_row(src[i - 1]);
        let cut_after = is_row(&copy[k - 1]) && src.get(i + k).is_some_and(|l| is_row(l));
        if !cut_before && !cut_after {
            return Ok(());
        }
    }
    Err(if found {
        "copies part of a table; copy the whole table".into()
    } else {
        let first = src.iter().any(|l| l.trim_end() == copy[0].trim_end());
        let hint =
            if first { "its first line is, a later one differs" } else { "nor its first line" };
        format!("is not in the file ({hint}: {:?})", copy[0])
    })
}

/// Markdown files of the repository, outside build output and hidden folders.
fn markdown_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let path = e.path();
        let name = e.file_name().to_string_lossy().to_string();
        if name.starts_with('.') || name == "target" {
            continue;
        }
        if path.is_dir() {
            markdown_files(&path, out);
        } else if name.ends_with(".md") {
            out.push(path);
        }
    }
}

#[test]
fn every_copy_matches_its_source() {
    let root = root();
    let mut files = Vec::new();
    markdown_files(&root, &mut files);
    files.sort();
    let mut errors = Vec::new();
    let mut count = 0;
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let name = file.strip_prefix(&root).unwrap_or(file).display().to_string();
        match copies(&text) {
            Err(e) => errors.push(format!("{name}: {e}")),
            Ok(cs) => {
                for c in cs {
                    count += 1;
                    let source = match std::fs::read_to_string(root.join(&c.source)) {
                        Ok(s) => s,
                        Err(e) => {
                            errors.push(format!("{name}:{}: {}: {e}", c.line, c.source));
                            continue;
                        }
                    };
                    if let Err(e) = check(&c.lines, &source) {
                        errors.push(format!("{name}:{}: the copy of {} {e}", c.line, c.source));
                    }
                }
            }
        }
    }
    println!("{count} copies checked in {} Markdown files", files.len());
    assert!(
        errors.is_empty(),
        "stale copies (refresh them from the files):\n{}",
        errors.join("\n")
    );
    assert!(count > 0, "no marked copy found");
}

/// Whether a table cell is a figure: a number once emphasis, daggers and separators go.
fn numeric(cell: &str) -> bool {
    let s: String = cell.chars().filter(|c| !matches!(c, '*' | '_' | ',' | ' ' | '†')).collect();
    !s.is_empty() && s.parse::<f64>().is_ok()
}

#[test]
fn every_readme_table_of_figures_has_a_source() {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut in_copy = false;
    let mut errors = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let t = lines[i].trim();
        if t.starts_with(COPY) {
            in_copy = true;
        } else if t == END {
            in_copy = false;
        }
        if !is_row(t) {
            i += 1;
            continue;
        }
        let start = i;
        while i < lines.len() && is_row(lines[i]) {
            i += 1;
        }
        let figures = lines[start..i].iter().any(|l| l.split('|').any(numeric));
        let measured = start > 0 && lines[start - 1].trim().starts_with(MEASURED);
        if figures && !in_copy && !measured {
            errors.push(format!("README.md:{}: {}", start + 1, lines[start]));
        }
    }
    assert!(
        errors.is_empty(),
        "tables of figures that neither copy a results file nor name the command that \
         measured them (see this test's docs):\n{}",
        errors.join("\n")
    );
}

#[test]
fn the_checks_can_fail() {
    let source = "intro\n\n| a | b |\n|---|---|\n| 1 | 2 |\n| 3 | 4 |\n\nend\n";
    let lines = |s: &str| s.lines().map(String::from).collect::<Vec<_>>();
    assert!(check(&lines("| a | b |\n|---|---|\n| 1 | 2 |\n| 3 | 4 |"), source).is_ok());
    assert!(check(&lines("end"), source).is_ok());
    // A changed figure, a dropped last row, a row out of order.
    assert!(check(&lines("| a | b |\n|---|---|\n| 1 | 2 |\n| 3 | 5 |"), source).is_err());
    assert!(check(&lines("| a | b |\n|---|---|\n| 1 | 2 |"), source).is_err());
    assert!(check(&lines("| a | b |\n|---|---|\n| 3 | 4 |\n| 1 | 2 |"), source).is_err());
    let marked = format!("{COPY}x.md -->\nline\n{END}\n");
    assert_eq!(copies(&marked).unwrap()[0].source, "x.md");
    assert!(copies(&format!("{COPY}x.md -->\nline\n")).is_err());
    assert!(copies(&format!("{COPY}x.md -->\n{END}\n")).is_err());
    assert!(copies(&format!("{END}\n")).is_err());
    assert!(numeric("**3.41**") && numeric("15,531") && numeric("500.0 †") && !numeric(" task "));
}
