//! `rbd-model dynamics [flags]`: RNEA, CRBA, ABA, kinematics and Jacobians of a robot file for
//! a list of states, in the fixtures' format (run it as `cargo xtask dynamics [flags]`; see
//! [`rbd_dynamics::io::evaluate`]). The code generators (`cargo xtask codegen-model`) are the
//! workspace's `taskspace-codegen`.
//!
//! Every failure (bad flags, a missing or unreadable file, a malformed, truncated or
//! inconsistent URDF, JSON model or states file) is one line `error: ...` naming the problem
//! on standard error and exit status 2; `--help` prints the usage.
use rbd_dynamics::io::evaluate;
use std::process::ExitCode;

fn dynamics(flags: &[String]) -> Result<(), String> {
    let request = evaluate::Request::from_args(flags).map_err(|e| format!("{e} (see --help)"))?;
    let n = request.run(std::path::Path::new("."))?;
    eprintln!("wrote {} ({n} states)", request.out);
    Ok(())
}

fn run(args: &[String]) -> Result<(), String> {
    match args.split_first().map(|(c, f)| (c.as_str(), f)) {
        Some(("dynamics", flags)) => dynamics(flags),
        _ => Err("expected the subcommand `dynamics` (see --help)".to_string()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{}", evaluate::USAGE);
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
