//! The generated articulated-body algorithm of a built-in robot for a plant whose true
//! model is that robot's rigid body, so that the plant's step runs the robot-specialised
//! code of `rbd_dynamics::generated` instead of the generic recursion.
//!
//! Input: the plant's true model (`N` joints). Output: the generated `aba` of the built-in
//! robot (Sarcos Master Arm, Panda, iiwa) with the same joints, link inertias and gravity
//! (what the generated code has compiled in; limits, friction and the end-effector frame do
//! not enter ABA), or `None` (another arm, a payload or a perturbation merged in, `N != 7`).
//! The generated code computes the same recursion in another order, so the accelerations
//! agree to rounding (a test checks 1e-9 relative). Reference: R. Featherstone, *Rigid Body
//! Dynamics Algorithms*, Springer 2008, ch. 7; the generator is `tools/codegen`.
use core::any::Any;
use nalgebra::SVector;
use rbd_dynamics::generated::{iiwa, panda, sarcos};
use rbd_dynamics::robots::BUILTIN;
use rbd_dynamics::{Data, Model};

/// `aba(data, q, qd, tau)`: writes the joint accelerations to `data.qdd`.
pub type AbaFn<const N: usize> =
    fn(&mut Data<f64, N>, &SVector<f64, N>, &SVector<f64, N>, &SVector<f64, N>);

/// The generated ABA for `model` (module docs).
pub fn generated_aba<const N: usize>(model: &Model<f64, N>) -> Option<AbaFn<N>> {
    let fns: [AbaFn<7>; 3] = [sarcos::aba::<f64>, panda::aba::<f64>, iiwa::aba::<f64>];
    BUILTIN.iter().zip(fns).find_map(|(b, f)| {
        let builtin = Model::<f64, 7>::new(b.spec).ok()?;
        // `N == 7` exactly when the 7-joint function is also an `N`-joint one.
        let f = *(&f as &dyn Any).downcast_ref::<AbaFn<N>>()?;
        let m = (model as &dyn Any).downcast_ref::<Model<f64, 7>>()?;
        let same = m.joints() == builtin.joints()
            && m.inertias() == builtin.inertias()
            && m.gravity() == builtin.gravity();
        same.then_some(f)
    })
}
