//! `gen-firmware-frames [--check | --robot PATH [--ee FRAME] --out FILE]`: writes the
//! firmware's test vector (see [`taskspace_codegen::frames`]). For an arm of one's own it
//! first prints `arm TAG` (the name of the arm's results directory, read by `cargo xtask
//! firmware --robot`). A bad flag or arm, or generated code that disagrees with the generic
//! algorithms: one line `error: gen-firmware-frames: ...` and exit status 2; `--check` on a
//! stale file: exit status 2 too.
use taskspace_codegen::frames::{output, parse_args};

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = parse_args(&args).and_then(|a| {
        let (text, path, tag) = output(&a)?;
        if let Some(tag) = tag {
            // Read by `cargo xtask firmware --robot`.
            println!("arm {tag}");
        }
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        if a.check {
            return if old == text {
                Ok(format!("{}: up to date", path.display()))
            } else {
                Err(format!("{}: stale", path.display()))
            };
        }
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(format!("{}: written", path.display()))
    });
    match result {
        Ok(what) => {
            println!("{what}");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: gen-firmware-frames: {e}");
            std::process::ExitCode::from(2)
        }
    }
}
