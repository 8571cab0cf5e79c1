//! The generalised-momentum observer: the residual `r`, an estimate of the external joint
//! torques, from the measured state and the applied torques.
//!
//! In, once per control period `dt`: measured `q` (rad), `qd` (rad/s) and the torque `tau`
//! (N m) that acted on the joints over the period just ended (the previous tick's command
//! under zero-order hold, or the mean of a load cell's readings), N each; the model.
//! Out: `r` (N m per joint), held in [`ObserverState`].
//!
//! Continuous form (A. De Luca, R. Mattone, "Actuator failure detection and isolation
//! using generalized momenta", ICRA 2003; S. Haddadin et al., "Robot Collisions: A Survey
//! on Detection, Isolation, and Identification", IEEE T-RO 33(6), 2017, eq. 24):
//!
//! ```text
//! r = K_O (p - int_0^t (tau + C^T qd - g + r) ds - p0),   p = M(q) qd,   rd = K_O (tau_ext - r)
//! ```
//!
//! Discrete form, at the end of period `k`: the momentum balance over the period,
//! `y_k = (p_k - p_(k-1)) / dt - tau_k - (b_k + b_(k-1)) / 2` with `b = C^T qd - g`
//! ([`crate::momentum`](mod@crate::momentum), exact; the trapezoid integrates it over the period), is the
//! period's mean external torque; then `r_k = a r_(k-1) + (1 - a) y_k` with the pole
//! `a = exp(-K_O dt)` ([`crate::gains`]). Summed over the periods this is the integral
//! form above with `int` a sum and `K_O` replaced by `(1 - a) / dt`, the exact
//! discretisation of the first-order residual dynamics; the recursion keeps only
//! `p_(k-1)`, `b_(k-1)` and `r_(k-1)`, bounded quantities, where the integral grows.
//! The first update only records `p0` and `b0` and returns `r = 0`.
//!
//! What else appears in `r`: everything the model's `M qdd + C qd + g = tau` leaves out.
//! Joint friction `tau_f` (opposing motion): `r = tau_ext - tau_f`, so a viscous `d qd`
//! shows as `-d qd` on a moving joint and Coulomb friction as a step of `-F_c sign(qd)`;
//! [`Viscous::Model`] subtracts the model's viscous coefficients from `tau`, leaving only
//! what the model does not know. Model error (inertias, an unmodelled payload):
//! `r = tau_ext + dM qdd + dC qd + dg`, the same low-pass of the torque the model misses;
//! at rest only the gravity error `dg(q)` remains, which is what [`crate::payload`] uses.
//! Sampling: the trapezoid's error on `b` is `O(dt^2)` per period, and so is the
//! mismatch of a zero-order-hold `tau` against a plant integrated more finely.
use crate::gains::ObserverGains;
use crate::momentum::momentum;
use crate::NonFinite;
use fpu_real::{all_finite, Real};
use nalgebra::SVector;
use rbd_dynamics::{Data, Model};

/// Whether the observer subtracts the model's viscous friction `d qd` (the model's
/// `viscous()`, averaged over the period) from the applied torque.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Viscous {
    /// No: friction stays in the residual (`r = tau_ext - tau_f`).
    #[default]
    Ignore,
    /// Yes: `r = tau_ext - (tau_f - d qd)`.
    Model,
}

/// The observer's state: the last momentum, `C^T qd - g` and residual.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverState<T: Real, const N: usize> {
    p: SVector<T, N>,
    b: SVector<T, N>,
    qd: SVector<T, N>,
    r: SVector<T, N>,
    started: bool,
}

impl<T: Real, const N: usize> Default for ObserverState<T, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const N: usize> ObserverState<T, N> {
    /// Not started: the next update records `p0`.
    pub fn new() -> Self {
        let z = SVector::zeros();
        Self { p: z, b: z, qd: z, r: z, started: false }
    }

    /// Back to [`Self::new`] (e.g. after the arm was re-engaged or a gap in the samples).
    pub fn reset(&mut self) {
        *self = Self::new();
    }

    /// The residual `r` (N m), zero before the second update.
    pub fn residual(&self) -> &SVector<T, N> {
        &self.r
    }

    /// Whether `p0` has been recorded.
    pub fn is_started(&self) -> bool {
        self.started
    }

    /// One period (module docs): returns the new residual. Non-finite `q`, `qd` or `tau`
    /// (or a model that turns them non-finite) leave the state unchanged.
    pub fn update(
        &mut self,
        gains: &ObserverGains<T, N>,
        viscous: Viscous,
        model: &Model<T, N>,
        data: &mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> Result<&SVector<T, N>, NonFinite> {
        let all = |v: &SVector<T, N>| all_finite(v.as_slice());
        if !(all(q) && all(qd) && all(tau)) {
            return Err(NonFinite);
        }
        let m = momentum(model, data, q, qd);
        let b = m.ct_qd - m.g;
        if !(all(&m.p) && all(&b)) {
            return Err(NonFinite);
        }
        if self.started {
            let dt = gains.dt();
            let half = T::c(0.5);
            let mut tau_net = *tau;
            if viscous == Viscous::Model {
                tau_net -= model.viscous().component_mul(&(qd + self.qd)) * half;
            }
            let y = (m.p - self.p) / dt - tau_net - (b + self.b) * half;
            for i in 0..N {
                let a = gains.pole()[i];
                self.r[i] = a * self.r[i] + (T::one() - a) * y[i];
            }
        }
        self.p = m.p;
        self.b = b;
        self.qd = *qd;
        self.started = true;
        Ok(&self.r)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;
    use crate::test_util::{arm, posture};
    use rbd_dynamics::{aba, crba, rnea};

    type V7 = SVector<f64, 7>;

    /// The rigid arm integrated with RK4 at `dt / 10` under `tau + tau_ext`, the observer at
    /// `dt`: returns the residual after `ticks` periods.
    fn run(tau_ext: &V7, ticks: usize, viscous: Viscous) -> (V7, ObserverGains<f64, 7>) {
        let model = arm::<f64>();
        let gains = ObserverGains::rule(0.002).unwrap();
        let (mut d, mut od) = (Data::new(), Data::new());
        let mut st = ObserverState::new();
        let q0 = posture::<f64>(0.0);
        let (mut q, mut qd) = (q0, V7::zeros());
        let m_diag = crba::crba(&model, &mut d, &q0).diagonal();
        let h = 0.0002;
        // The torque held over the period that ends at the update.
        let mut tau = V7::zeros();
        for k in 0..ticks {
            st.update(&gains, viscous, &model, &mut od, &q, &qd, &tau).unwrap();
            // A joint PD with gravity compensation (10 rad/s on the diagonal of M) along
            // a sinusoid of 0.3 rad about the start.
            let g = *rnea::gravity(&model, &mut d, &q);
            let t = k as f64 * 0.002;
            let q_ref = q0 + V7::from_fn(|i, _| 0.3 * (2.0 * t + i as f64).sin());
            tau = g + m_diag.component_mul(&((q_ref - q) * 100.0 - qd * 20.0));
            let mut f = |q: &V7, qd: &V7| *aba::aba(&model, &mut d, q, qd, &(tau + tau_ext));
            for _ in 0..10 {
                let k1 = f(&q, &qd);
                let k2 = f(&(q + qd * (h / 2.0)), &(qd + k1 * (h / 2.0)));
                let k3 = f(&(q + (qd + k1 * (h / 2.0)) * (h / 2.0)), &(qd + k2 * (h / 2.0)));
                let k4 = f(&(q + (qd + k2 * (h / 2.0)) * h), &(qd + k3 * h));
                let q_next = q + (qd + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)) * h;
                qd += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
                q = q_next;
            }
        }
        (*st.residual(), gains)
    }

    #[test]
    fn no_contact_gives_a_residual_near_zero_while_moving() {
        let (r, _) = run(&V7::zeros(), 400, Viscous::Ignore);
        assert!(r.amax() < 1e-3, "{r}");
    }

    #[test]
    fn a_constant_external_torque_is_recovered_after_settling() {
        let tau_ext = V7::from_fn(|i, _| 2.0 - 0.5 * i as f64);
        let (r, gains) = run(&tau_ext, 200, Viscous::Ignore);
        assert!(200.0 * 0.002 > 2.0 * gains.settling_time(0.01));
        assert!((r - tau_ext).amax() < 1e-2, "{}", r - tau_ext);
    }

    #[test]
    fn non_finite_input_changes_nothing() {
        let model = arm::<f32>();
        let gains = ObserverGains::rule(0.002).unwrap();
        let mut st = ObserverState::<f32, 7>::new();
        let mut d = Data::new();
        let q = posture::<f32>(0.0);
        let z = SVector::zeros();
        let mut bad = z;
        bad[3] = f32::NAN;
        assert_eq!(
            st.update(&gains, Viscous::Ignore, &model, &mut d, &q, &bad, &z),
            Err(NonFinite)
        );
        assert!(!st.is_started());
        st.update(&gains, Viscous::Ignore, &model, &mut d, &q, &z, &z).unwrap();
        let before = st;
        assert_eq!(
            st.update(&gains, Viscous::Ignore, &model, &mut d, &bad, &z, &z),
            Err(NonFinite)
        );
        assert_eq!(st, before);
    }
}
