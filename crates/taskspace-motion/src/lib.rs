#![doc = include_str!("../README.md")]
//!
//! # Method
//!
//! | module | what |
//! |---|---|
//! | [`state`] | one axis's state, limits, and a phase of constant jerk |
//! | [`profile`] | the nine-phase profile (brake + seven) and its sampling |
//! | [`brake`] | bringing a start outside the limits back inside |
//! | [`segment`] | the velocity change `(v0, a0) -> (v1, a1)` (to and from a velocity plateau) |
//! | [`roots`] | every root of a scalar residual on an interval |
//! | [`poly`] | every root of a residual that is a polynomial of known degree |
//! | [`bernstein`] | how many roots such a polynomial can have (none or one: no isolation) |
//! | [`check`] | validity of a candidate profile (durations, target, limits) |
//! | [`step1`] | the time-optimal profile and all extremal ones of one axis |
//! | [`block`] | the blocked duration intervals of one axis |
//! | [`step2`], [`udud`] | a profile of a given duration (synchronisation) |
//! | [`generator`] | the N-axis generator [`Motion`] |
//! | [`stop`] | the stop of the numerical fallback; the brake in front of a profile |
//! | [`axes`], [`orientation`] | the joint-space, Cartesian and orientation wrappers |
//!
//! The time-optimal profile of one axis has jerk `+j, 0, -j, 0, -j, 0, +j` or its mirror:
//! the acceleration rises to a peak, falls to a trough and rises to the target's; phase 2
//! holds the acceleration limit, phase 4 the velocity limit, phase 6 the negative
//! acceleration limit, each only when reached. For each combination of reached limits the
//! target's position, velocity and acceleration leave at most one free parameter, found as
//! the roots of the position residual; the valid candidates are all extremal profiles, the
//! shortest is the minimum, and pairs of the others bound the durations the axis cannot
//! take (a target with a velocity may be reachable early or late but not in between).
//! Synchronisation picks the smallest duration no axis blocks and stretches the other axes
//! to it: through a velocity plateau of free height, else by holding one acceleration
//! extreme below the limit, else by one more swing of the acceleration ([`udud`]).
//!
//! The step-1 residuals without a velocity plateau are polynomials in their parameter (of
//! degree 4 for acc0 and acc1, 6 for none after a factor `D^3`): they are interpolated at
//! Chebyshev points; the sign changes of their Bernstein coefficients ([`bernstein`]) show
//! most of them to have no root in the interval or exactly one (one bracketed solve), and
//! only the others have their roots isolated by those of the derivatives; every root is
//! polished on the residual ([`poly`]), as the reference solves them in closed form and
//! polishes by Newton steps. Acc0 and acc1 exclude each other but near one boundary (the
//! sign of a closed-form bound on their holds), and a target at rest stops at its first valid
//! profile, trying the cheapest solves first, in the direction its displacement from the
//! start's rest point gives. The step-2 residual of the plateau family is bracketed from 9
//! samples (33 when those find no valid root), the held and swinging ones from 17
//! ([`roots`]). Candidates are kept as their seven phases ([`profile::Phases`]); each axis's
//! profile is built once. Both steps are checked against the reference (durations within
//! 1e-13 relative on 13,000 random cases, `python/tests/test_motion_ruckig.py`). Cost on the
//! Cortex-M4F (`f32`, 6 axes, QEMU instruction counts of the firmware's
//! `taskspace-firmware-motion`, run by `cargo xtask firmware`): a sample of all axes about
//! 590 instructions, a plan about 123,000 and a re-plan about 100,000 (256,000 and 265,000
//! before the Bernstein test, the step-2 coarse search and the by-value candidates); most of
//! the rest is the end-position integrations of step 1's fits (`n + 1` per family and
//! direction) and of step 2's samples. The goal of 30,000 for the re-plan is not
//! reached: it would take the residual polynomials' coefficients in closed form and a
//! bracket of the plateau velocity from analytic bounds.
//!
//! # Supported, and not
//!
//! - Target states with position, velocity and acceleration; a target must be inside the
//!   limits and holdable (`|v + a |a| / (2 j_max)| <= v_max`), else [`MotionError::Target`].
//! - Symmetric limits only (`|v| <= v_max` etc.); no minimum-duration or phase
//!   synchronisation, no discrete durations.
//! - Numerical failure (no valid profile found for an axis) is never a panic or a non-finite
//!   sample: [`Motion::plan`] returns [`MotionError::NoProfile`] and holds a stop of every
//!   axis; a failed synchronisation falls back to each axis's own minimum-time profile
//!   (`synchronised: false`).
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod axes;
pub mod bernstein;
pub mod block;
pub mod brake;
pub mod check;
pub mod error;
pub mod generator;
pub mod orientation;
pub mod poly;
pub mod profile;
pub mod roots;
pub mod segment;
pub mod state;
pub mod step1;
pub mod step2;
pub mod stop;
pub mod udud;

pub use axes::{CartesianMotion, JointMotion};
pub use error::{LimitKind, MotionError};
pub use generator::{Motion, Plan};
pub use orientation::OrientationMotion;
pub use profile::Profile;
pub use state::{Limits, Sample, State};
