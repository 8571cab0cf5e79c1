//! Refreshes the marked copies of generated files in every Markdown file of the repository
//! (see `taskspace_tests::doc_copies`): run after a command rewrote files under `results/`.
//!
//! `cargo run -p taskspace-tests --bin doc-copies` rewrites the copies in place and names the
//! files it changed; `--check` only reports stale copies and exits non-zero if there are any.
use std::process::ExitCode;
use taskspace_tests::doc_copies::{check, copies, markdown_files, refresh, root};

fn run(check_only: bool) -> Result<usize, String> {
    let root = root();
    let mut stale = 0;
    for file in markdown_files(&root) {
        let name = file.strip_prefix(&root).unwrap_or(&file).display().to_string();
        let text = std::fs::read_to_string(&file).map_err(|e| format!("{name}: {e}"))?;
        if check_only {
            for c in copies(&text).map_err(|e| format!("{name}: {e}"))? {
                let source = std::fs::read_to_string(root.join(&c.source))
                    .map_err(|e| format!("{name}:{}: {}: {e}", c.line, c.source))?;
                if let Err(e) = check(&c.lines, &source, c.section.as_deref()) {
                    println!("{name}:{}: the copy of {} {e}", c.line, c.source);
                    stale += 1;
                }
            }
            continue;
        }
        let fresh = refresh(&text, &root).map_err(|e| format!("{name}: {e}"))?;
        if fresh != text {
            std::fs::write(&file, &fresh).map_err(|e| format!("{name}: {e}"))?;
            println!("refreshed {name}");
            stale += 1;
        }
    }
    Ok(stale)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let check_only = match args.as_slice() {
        [] => false,
        [a] if a == "--check" => true,
        _ => {
            eprintln!("error: usage: doc-copies [--check]");
            return ExitCode::from(2);
        }
    };
    match run(check_only) {
        Ok(n) if check_only && n > 0 => ExitCode::FAILURE,
        Ok(n) => {
            if n == 0 {
                println!("every copy is up to date");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
