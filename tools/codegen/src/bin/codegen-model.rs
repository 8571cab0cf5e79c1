//! `codegen-model [flags]`: writes a `const` Rust model of a URDF chain, or with `--dynamics`
//! a robot's specialised kinematics and dynamics (run it as `cargo xtask codegen-model
//! [flags]`; the flags are in [`taskspace_codegen::request::USAGE`]).
//!
//! Every failure (bad flags, a missing or unreadable file, a malformed, truncated or
//! inconsistent URDF) is one line `error: ...` naming the problem on standard error and exit
//! status 2; `--help` prints the usage.
use std::process::ExitCode;
use taskspace_codegen::request::{Request, USAGE};

fn run(flags: &[String]) -> Result<(), String> {
    let request = Request::from_args(flags).map_err(|e| format!("{e} (see --help)"))?;
    let source = request.generate(std::path::Path::new(".")).map_err(|e| e.to_string())?;
    match &request.out {
        Some(path) => {
            std::fs::write(path, source).map_err(|e| format!("cannot write {path}: {e}"))?;
            eprintln!("wrote {path}");
        }
        None => print!("{source}"),
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return ExitCode::SUCCESS;
    }
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line, whatever the parser's message looked like.
            let line: Vec<&str> = e.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
            eprintln!("error: {}", line.join(" "));
            ExitCode::from(2)
        }
    }
}
