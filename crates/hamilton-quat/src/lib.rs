#![doc = include_str!("../README.md")]
//!
//! # Conventions
//!
//! Pinned by the tests of this crate:
//! - [`Quat`] is a **Hamilton** quaternion `q = w + x i + y j + z k` with `i j = k`, stored
//!   and exchanged in the order **`[w, x, y, z]`** (scalar first; Siciliano's `[eta, eps]`).
//!   Note that nalgebra's `Quaternion::coords` is `[x, y, z, w]`: convert with
//!   [`Quat::from_array`] / [`Quat::to_array`] only in wxyz order.
//! - A unit quaternion `q` represents the rotation matrix `R(q)` with `R v = q (0, v) q^*`.
//!   When it describes a frame's orientation it is `o_R_b` (body coordinates to world
//!   coordinates), so `q_a * q_b` is "first `q_b`, then `q_a`" in world terms, exactly like
//!   the product of the matrices.
//! - `q` and `-q` are the same rotation; functions that need a hemisphere say which one they
//!   pick ([`Quat::from_rotation_matrix`] and [`Quat::log`] use `w >= 0`).
//! - [`Quat::exp`] takes the **full rotation vector** `r = theta u` (not `theta/2`), and
//!   [`Quat::log`] returns it; `|r| <= pi`.
//! - Angular velocities passed to [`Quat::integrate`] are in the world frame (left
//!   multiplication); [`Quat::integrate_body`] takes body-frame rates.
//! - [`orientation_error`] is SPEC eq. (37); for small errors it is `+r/2` where
//!   `current = exp(r) * desired` (world frame).
//!
//! No function panics: degenerate input (zero or non-finite quaternions, zero axes) falls
//! back to the identity as documented on each function.
//!
//! References: J. Sola, "Quaternion kinematics for the error-state Kalman filter", 2017;
//! S. W. Shepperd, "Quaternion from rotation matrix", J. Guidance and Control 1(3), 1978;
//! B. Siciliano et al., *Robotics: Modelling, Planning and Control*, 2009, sec. 3.7.3.
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
#![allow(non_snake_case)]

mod convert;
mod error;
mod explog;
mod quat;
mod slerp;

pub use error::orientation_error;
pub use quat::Quat;

/// 3-vector of the workspace scalar (the same type as `spatial_algebra::Vec3`).
pub type Vec3<T> = nalgebra::Vector3<T>;
/// 3x3 matrix of the workspace scalar (the same type as `spatial_algebra::Mat3`).
pub type Mat3<T> = nalgebra::Matrix3<T>;
