//! Parallel runs: many independent jobs on a few worker threads, results in input order.
//!
//! Determinism: each job depends only on its own input, jobs are handed to the workers from
//! a shared counter and their results are stored by index, so the results are the same bit
//! for bit whatever the number of threads or their timing.
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::runner::run::{run, RunResult, RunSpec};
use std::io::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// `job` applied to every input on `jobs` threads; results in the order of `inputs`.
/// `done(n)` is called after each job with the number of jobs finished so far (progress).
pub fn map<I: Sync, R: Send>(
    inputs: &[I],
    jobs: usize,
    done: &(dyn Fn(usize) + Sync),
    job: impl Fn(&I) -> Result<R, String> + Sync,
) -> Vec<Result<R, String>> {
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<Result<R, String>>>> =
        inputs.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1).min(inputs.len().max(1)) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(input) = inputs.get(i) else { break };
                let r = job(input);
                if let Some(Ok(mut slot)) = slots.get(i).map(Mutex::lock) {
                    *slot = Some(r);
                }
                done(finished.fetch_add(1, Ordering::Relaxed) + 1);
            });
        }
    });
    slots
        .into_iter()
        .map(|m| m.into_inner().ok().flatten().unwrap_or_else(|| Err("run did not finish".into())))
        .collect()
}

/// A text progress bar of `total` runs on stderr (`n` runs done).
fn text_bar(n: usize, total: usize) {
    let width = 40;
    let filled = n * width / total.max(1);
    eprint!("\r  [{}{}] {n}/{total} runs", "#".repeat(filled), " ".repeat(width - filled));
    let _ = std::io::stderr().flush();
}

/// The benchmark runs `specs` on `arm` ([`run`]) on `jobs` threads, in the order of `specs`;
/// with `progress`, a progress bar on stderr.
pub fn run_all<const N: usize>(
    specs: &[RunSpec<N>],
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    jobs: usize,
    progress: bool,
) -> Vec<Result<RunResult<N>, String>> {
    let total = specs.len();
    let done = |n: usize| {
        if progress {
            text_bar(n, total);
        }
    };
    done(0);
    let results = map(specs, jobs, &done, |spec| run(spec, cfg, arm));
    if progress {
        eprintln!();
    }
    results
}
