//! `taskspace-pil`: processor-in-the-loop runs (see `taskspace_pil::cli`); `cargo xtask pil`
//! builds the images and runs this from the repository root.
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    // `cargo xtask pil` passes its command name first.
    if args.first().is_some_and(|a| a == "pil") {
        args.remove(0);
    }
    let root = std::env::current_dir().unwrap_or_default();
    match taskspace_pil::cli::main(&args, &root) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
