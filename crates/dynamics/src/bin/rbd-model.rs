//! `rbd-model codegen [flags]`: writes a `const` Rust model of a URDF chain (run it as
//! `cargo xtask codegen-model [flags]`; the flags are in
//! [`rbd_dynamics::io::codegen::USAGE`]).
//!
//! `rbd-model dynamics [flags]`: RNEA, CRBA, ABA, kinematics and Jacobians of a robot file for
//! a list of states, in the fixtures' format (run it as `cargo xtask dynamics [flags]`; see
//! [`rbd_dynamics::io::evaluate`]).
//!
//! Every failure (bad flags, a missing or unreadable file, a malformed, truncated or
//! inconsistent URDF, JSON model or states file) is one line `error: ...` naming the problem
//! on standard error and exit status 2; `--help` prints the usage.
use rbd_dynamics::io::{codegen, evaluate};
use std::process::ExitCode;

fn codegen(flags: &[String]) -> Result<(), String> {
    let request = codegen::Request::from_args(flags).map_err(|e| format!("{e} (see --help)"))?;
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

fn dynamics(flags: &[String]) -> Result<(), String> {
    let request = evaluate::Request::from_args(flags).map_err(|e| format!("{e} (see --help)"))?;
    let n = request.run(std::path::Path::new("."))?;
    eprintln!("wrote {} ({n} states)", request.out);
    Ok(())
}

fn run(args: &[String]) -> Result<(), String> {
    match args.split_first().map(|(c, f)| (c.as_str(), f)) {
        Some(("codegen", flags)) => codegen(flags),
        Some(("dynamics", flags)) => dynamics(flags),
        _ => Err("expected the subcommand `codegen` or `dynamics` (see --help)".to_string()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        match args.first().map(String::as_str) {
            Some("dynamics") => println!("{}", evaluate::USAGE),
            Some("codegen") => println!("{}", codegen::USAGE),
            _ => println!("{}\n\n{}", codegen::USAGE, evaluate::USAGE),
        }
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
