//! The figures of the documentation against the files the commands wrote.
//!
//! Every marked copy in a Markdown file of the repository is what its source file holds
//! now (the rule is in `taskspace_tests::doc_copies`); `cargo run -p taskspace-tests --bin
//! doc-copies` refreshes them after a command rewrote a file under `results/`.
//!
//! In the top-level README a table with a numeric cell is a figure: it is either such a
//! copy, or the line before it says which command measured it (`<!-- measured by: COMMAND
//! -->`, for figures that no committed file holds, such as timings of one machine).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_tests::doc_copies::{check, copies, expected, markdown_files, refresh, root, slug};
use taskspace_tests::doc_copies::{CLOSE, OPEN};

const MEASURED: &str = "<!-- measured by: ";

#[test]
fn every_copy_matches_its_source() {
    let root = root();
    let files = markdown_files(&root);
    let mut errors = Vec::new();
    let mut count = 0;
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let name = file.strip_prefix(&root).unwrap_or(file).display().to_string();
        let cs = match copies(&text) {
            Ok(cs) => cs,
            Err(e) => {
                errors.push(format!("{name}: {e}"));
                continue;
            }
        };
        for c in cs {
            count += 1;
            match std::fs::read_to_string(root.join(&c.source)) {
                Err(e) => errors.push(format!("{name}:{}: {}: {e}", c.line, c.source)),
                Ok(source) => {
                    if let Err(e) = check(&c.lines, &source, c.section.as_deref()) {
                        errors.push(format!("{name}:{}: the copy of {} {e}", c.line, c.source));
                    }
                }
            }
        }
    }
    println!("{count} copies checked in {} Markdown files", files.len());
    assert!(
        errors.is_empty(),
        "stale copies; `cargo run -p taskspace-tests --bin doc-copies` refreshes them:\n{}",
        errors.join("\n")
    );
    assert!(count > 0, "no marked copy found");
}

/// Whether a table cell is a figure: a number once emphasis, daggers and separators go.
fn numeric(cell: &str) -> bool {
    let s: String = cell.chars().filter(|c| !matches!(c, '*' | '_' | ',' | ' ' | '†')).collect();
    !s.is_empty() && s.parse::<f64>().is_ok()
}

fn is_row(line: &str) -> bool {
    line.trim_start().starts_with('|')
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
        if t.starts_with(OPEN) {
            in_copy = true;
        } else if t == CLOSE {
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
fn the_checks_can_fail_and_refresh_repairs() {
    let source = "intro\n\n| a | b |\n|---|---|\n| 1 | 2 |\n| 3 | 4 |\n\nnote\nmore\n\nend\n";
    let lines = |s: &str| s.lines().map(String::from).collect::<Vec<_>>();
    let table = "| a | b |\n|---|---|\n| 1 | 2 |\n| 3 | 4 |";
    // A copy whose marker names no section.
    let unmarked = |copy: &str, source: &str| check(&lines(copy), source, None);
    assert!(unmarked(table, source).is_ok());
    assert!(unmarked(&format!("{table}\n\nnote\nmore"), source).is_ok());
    assert!(unmarked("end", source).is_ok());
    // A changed figure, a dropped last row, rows out of order, half a paragraph, a copy that
    // starts inside a paragraph.
    assert!(unmarked("| a | b |\n|---|---|\n| 1 | 2 |\n| 3 | 5 |", source).is_err());
    assert!(unmarked("| a | b |\n|---|---|\n| 1 | 2 |", source).is_err());
    assert!(unmarked("| a | b |\n|---|---|\n| 3 | 4 |\n| 1 | 2 |", source).is_err());
    assert!(unmarked("note", source).is_err());
    assert!(unmarked("more", source).is_err());
    assert_eq!(expected(&lines("| a | b |\n| 9 |"), source, None).unwrap(), lines(table));

    // Two tables with the same header row (the Panda's position and orientation tables):
    // without a section the copy is refused even when it equals one of them, and a section
    // checks it against its own.
    let two = "# t\n\n## Position (mm)\n\n| a |\n|---|\n| 1 |\n\n## Angle |e| (x 10^-3)\n\n| a |\n|---|\n| 2 |\n";
    let (first, second) = ("| a |\n|---|\n| 1 |", "| a |\n|---|\n| 2 |");
    assert!(unmarked(first, two).is_err());
    let within = |copy: &str, id: &str| check(&lines(copy), two, Some(id));
    assert!(within(first, "position-mm").is_ok());
    assert!(within(second, "angle-e-x-10-3").is_ok());
    assert!(within(first, "angle-e-x-10-3").is_err());
    assert!(within(first, "t").is_err(), "a section holds its subsections");
    assert!(within(first, "missing").is_err());
    assert_eq!(slug("RMS orientation error |e_o| (x 10^-3)"), "rms-orientation-error-e_o-x-10-3");

    let marked = format!("{OPEN}x.md -->\nline\n{CLOSE}\n");
    assert_eq!(copies(&marked).unwrap()[0].source, "x.md");
    let anchored = copies(&format!("{OPEN}x.md#part-two -->\nline\n{CLOSE}\n")).unwrap();
    assert_eq!(
        (anchored[0].source.as_str(), anchored[0].section.as_deref()),
        ("x.md", Some("part-two"))
    );
    assert!(copies(&format!("{OPEN}x.md -->\nline\n")).is_err());
    assert!(copies(&format!("{OPEN}x.md -->\n\n{CLOSE}\n")).is_err());
    assert!(copies(&format!("{CLOSE}\n")).is_err());
    assert!(numeric("**3.41**") && numeric("15,531") && numeric("500.0 †") && !numeric(" task "));

    // Refreshing a stale copy writes the source's paragraphs from the same first line.
    let dir = std::env::temp_dir().join(format!("doc-copies-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("r.md"), source).unwrap();
    let doc =
        format!("# doc\n\n{OPEN}r.md -->\n| a | b |\n|---|---|\n| 1 | 7 |\n{CLOSE}\n\nafter\n");
    let fresh = refresh(&doc, &dir).unwrap();
    assert_eq!(fresh, format!("# doc\n\n{OPEN}r.md -->\n{table}\n{CLOSE}\n\nafter\n"));
    assert_eq!(refresh(&fresh, &dir).unwrap(), fresh);
    // ... and from the named section.
    std::fs::write(dir.join("two.md"), two).unwrap();
    let doc = format!("{OPEN}two.md#angle-e-x-10-3 -->\n{first}\n{CLOSE}\n");
    let want = format!("{OPEN}two.md#angle-e-x-10-3 -->\n{second}\n{CLOSE}\n");
    assert_eq!(refresh(&doc, &dir).unwrap(), want);
    assert!(refresh(&format!("{OPEN}two.md -->\n{first}\n{CLOSE}\n"), &dir).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
