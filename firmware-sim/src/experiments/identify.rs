//! `taskspace-sim identify`: physically consistent identification of the arm's rigid-body
//! parameters on the emulated arm (SPEC sections 5 and 8), and the identified models that
//! the experiments' controllers use.
//!
//! Any `N`-joint arm (the built-in one, or `--robot PATH` with 6 or 7 joints): every step is
//! generic over `N`; the steps that hold the stacked parameters (normal equations, fits) also
//! over `P`, which must be `11 N` (10 inertial parameters and the viscous friction per link;
//! stable Rust cannot write `11 * N` in a type, so [`identify`] asserts it at compile time and
//! the command line picks `(N, P)` = (6, 66) or (7, 77) from the arm's joint count).
//!
//! Pipeline (deterministic: the same seed gives the same files, bit for bit):
//!
//! | step | what | module |
//! |---|---|---|
//! | protocol | trajectories, filter, weights and budgets, the nominal model | [`protocol`] |
//! | nominal | the "CAD" model: the built-in arm with every link's mass, COM inertia and viscous friction scaled by seeded factors in `[0.7, 1.3]` and its COM moved by up to 0.3 radii of gyration per axis ([`nominal_model`]); the prior of every estimator and the model of the excitation controller | [`crate::emulator::perturb`] |
//! | excitation | a training, a validation and a held-out test trajectory (different Fourier coefficients, periods 10 s, 7 s and 7 s) run on the emulated arm (ABA plant, 60 Hz torque loops, Coulomb/Stribeck friction, encoder noise and quantisation, noisy load cells) under PD + nominal feedforward | [`excitation`] |
//! | samples | encoder `q` and load-cell torque filtered by a zero-phase 2nd-order Butterworth (8 Hz), `qd`, `qdd` by central differences | [`samples`], [`filter`] |
//! | fits | streaming normal equations, OLS (ridge to the nominal), then the MAP prior (entropic divergence from the nominal, weight `sigma^2 / rho^2`, `rho` chosen on a validation trajectory) for virtual parameters (LM from the nominal and from the log-Cholesky solution, the better kept), log-Cholesky (LM) and gradient descent for comparison | [`estimate`] |
//! | files | `DIR/identified/{ols,virtual,log_cholesky}.json` in the fixtures' model format, named with the cache key | [`files`], [`cache`], [`output`] |
//! | report | the plant ([`plant`]), held-out torque RMS per joint, per-link consistency, `min eig M(q)` over 10,000 random postures, optionally controllers 3, 4, 6-8 on every identified model; `DIR/identification.md` | [`evaluate`], [`report`], [`controllers`], [`outcome`] |
//!
//! The experiments (`paper`, `sim`, `compliance`) use these models through
//! `--model identified|ols|log_cholesky` ([`crate::experiments::models::resolve`]): the files
//! in `DIR/identified/` are used when their key ([`cache`]) is that of the standard protocol
//! with seed [`crate::experiments::models::DEFAULT_SEED`] on the default emulator of the arm
//! (the key hashes the arm's description, so each arm, with `--robot` in its own
//! `results/arms/NAME/`, has its own files); otherwise
//! that identification runs in-process first (about a second in release) and writes them.
//! So a fresh clone needs no manual step; another identification (`--seed S`, `--quick`,
//! `--noiseless`) is used with `--model file:PATH`.
pub mod cache;
pub mod controllers;
pub mod estimate;
pub mod evaluate;
pub mod excitation;
pub mod files;
pub mod filter;
pub mod outcome;
pub mod output;
pub mod plant;
pub mod protocol;
pub mod report;
pub mod run;
pub mod samples;

pub use outcome::{Estimator, Evaluated, Identification, IdentifiedModel, RecordSummary};
pub use output::{prepare_out, write};
pub use protocol::{nominal_model, DataSource, Protocol};
pub use run::{identify, identify_recorded, record, Recordings};
