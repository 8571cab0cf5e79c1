//! What an indefinite `M(q)` does to the controllers: controllers 3, 4, 6, 7 and 8 (those
//! that use `M`; 6-8 also solve with it) run the eight benchmark tasks on each identified
//! model, one noise seed, exactly as `paper --model ...` would (same emulator, same
//! controller configuration, which factors `M` every tick and reports `MODEL_FAULT` with the
//! safe torque when it is not positive definite; the servo loop then latches a fault and the
//! run stops, see [`crate::runner::run`]).
use super::outcome::{Estimator, Identification};
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::runner::pool::run_all;
use crate::runner::run::{Record, RunResult, RunSpec};
use crate::runner::tasks;
use inertial_ident::jacobi::eigenvalues;
use rbd_dynamics::{crba::crba, Data};

/// The controllers that use `M`.
pub const CONTROLLERS: [u8; 5] = [3, 4, 6, 7, 8];

/// The runs of every identified model.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison<const N: usize> {
    /// Controllers run.
    pub controllers: Vec<u8>,
    /// Tasks run.
    pub tasks: Vec<u8>,
    /// Noise seed.
    pub seed: u64,
    /// Per estimator: the runs (controller-major) and `min eig M(q0)` at the start posture.
    pub results: Vec<(Estimator, Vec<RunResult<N>>, f64)>,
}

impl<const N: usize> Comparison<N> {
    /// The run of `e`, controller `c`, task `t`.
    pub fn run(&self, e: Estimator, c: u8, t: u8) -> Option<&RunResult<N>> {
        let (_, runs, _) = self.results.iter().find(|r| r.0 == e)?;
        runs.iter().find(|r| r.spec.controller == c && r.spec.task == t)
    }
}

/// Runs [`CONTROLLERS`] on all tasks for every model of `ident`.
pub fn compare<const N: usize>(
    ident: &Identification<N>,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    seed: u64,
    jobs: usize,
) -> Result<Comparison<N>, String> {
    let tasks: Vec<u8> = tasks::ALL.to_vec();
    let mut results = Vec::new();
    for m in &ident.models {
        let mut specs = Vec::new();
        for &controller in &CONTROLLERS {
            for &task in &tasks {
                specs.push(RunSpec {
                    controller,
                    task,
                    seed,
                    model: m.model,
                    payload_kg: 0.0,
                    push: None,
                    record: Record::default(),
                    max_time: None,
                });
            }
        }
        let runs = run_all(&specs, cfg, arm, jobs, false).into_iter().collect::<Result<_, _>>()?;
        let M = *crba(&m.model, &mut Data::new(), &arm.q0);
        let square = core::array::from_fn(|r| core::array::from_fn(|c| M[(r, c)]));
        results.push((m.estimator, runs, eigenvalues::<N>(&square).min()));
    }
    Ok(Comparison { controllers: CONTROLLERS.to_vec(), tasks, seed, results })
}
