//! `gen-torque-frames [--check]`: writes the torque-loop image's test vector
//! `firmware/src/torque_frames.rs` (see [`taskspace_codegen::torque`]); `--check` only
//! compares. An error or a stale file: one line `error: gen-torque-frames: ...`, exit status 2.
use std::path::PathBuf;
use taskspace_codegen::torque::{generate, PATH};

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..").join(PATH);
    let result = match args.as_slice() {
        [] => generate().and_then(|text| {
            std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(format!("{PATH}: written"))
        }),
        [c] if c == "--check" => generate().and_then(|text| {
            if std::fs::read_to_string(&path).unwrap_or_default() == text {
                Ok(format!("{PATH}: up to date"))
            } else {
                Err(format!("{PATH}: stale"))
            }
        }),
        _ => Err(format!("unknown arguments {args:?} (usage: gen-torque-frames [--check])")),
    };
    match result {
        Ok(what) => {
            println!("{what}");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: gen-torque-frames: {e}");
            std::process::ExitCode::from(2)
        }
    }
}
