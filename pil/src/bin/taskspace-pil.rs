//! `taskspace-pil`: processor-in-the-loop runs (see `taskspace_pil::cli`), or with
//! `pil-faults` first the link-fault table (`taskspace_pil::faults`); `cargo xtask pil` and
//! `cargo xtask pil-faults` build the images and run this from the repository root.
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    // `cargo xtask pil` passes its command name first.
    if args.first().is_some_and(|a| a == "pil") {
        args.remove(0);
    }
    let root = std::env::current_dir().unwrap_or_default();
    let result = if args.first().is_some_and(|a| a == "pil-faults") {
        taskspace_pil::faults::main(&args[1..], &root)
    } else {
        taskspace_pil::cli::main(&args, &root)
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
