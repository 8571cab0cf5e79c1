//! Collision detection in the servo tick and the reaction it selects.
//!
//! In, per accepted frame the loop controls on: the model, `q` (N, rad), the velocity
//! estimate `qd` (N, rad/s), the torque that acted over the period just ended (N, N m: the
//! frame's load-cell torques when it has them, else the last written command) and the
//! frame's step `h` (s). Out: a [`Collision`] on the tick the detector trips, which the loop
//! turns into the event `Collision` and the latched state `Faulted(Collision)`
//! ([`crate::fault`]); the posture at that tick, which the stop reaction holds.
//!
//! The residual is the generalised-momentum observer of `taskspace_contact::observer` (De
//! Luca and Mattone, ICRA 2003; Haddadin et al., "Robot Collisions: A Survey on Detection,
//! Isolation, and Identification", IEEE T-RO 33(6), 2017), the event its per-joint
//! threshold held for `n` ticks (`taskspace_contact::detect`, same survey, sec. 4). The
//! observer assumes one period per update: a frame whose step differs from `dt` by more than
//! a quarter period (dropped frames, a late tick) or a tick the law did not run on (a
//! rejected frame, a hold) restarts it, and its residual rises again from zero; engaging
//! restarts the detector too.
//!
//! The loop is generic over its monitor ([`ContactMonitor`]): [`NoContact`], the default, is
//! empty and its methods are constants, so a loop without collision detection has neither
//! its code nor its RAM; [`CollisionMonitor`] runs the observer, and `Option` of a monitor is
//! one that may be switched off at run time.
use crate::collision::{CollisionConfig, Reaction};
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{Data, Model};
use taskspace_contact::{Collision, DetectorState, ObserverState};

/// What the servo loop asks of a collision monitor.
pub trait ContactMonitor<T: Real, const N: usize> {
    /// Whether the monitor can detect anything: `false` compiles the loop's collision stages
    /// out ([`NoContact`]).
    const ENABLED: bool = true;
    /// Forgets everything (the law engages): observer and detector from scratch.
    fn engage(&mut self);
    /// A gap in the samples: the observer restarts, the detector keeps its counts.
    fn gap(&mut self);
    /// One period on an accepted frame (module docs): `Some` on the tick a collision is
    /// detected. Leaves `data` overwritten.
    fn update(
        &mut self,
        model: &Model<T, N>,
        data: &mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
        h: T,
    ) -> Option<Collision>;
    /// The reaction to a detected collision, the posture it was detected at and the
    /// torque-rate limit (N m/s per joint) of the commands while reacting; `None` before a
    /// detection (or without a monitor).
    fn reaction(&self) -> Option<(Reaction, &SVector<T, N>, &SVector<T, N>)>;
    /// The period the observer was configured for (s); `None` without one.
    fn period(&self) -> Option<T>;
}

/// No collision detection: the loop's default, free in code and RAM.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoContact;

impl<T: Real, const N: usize> ContactMonitor<T, N> for NoContact {
    const ENABLED: bool = false;
    #[inline(always)]
    fn engage(&mut self) {}
    #[inline(always)]
    fn gap(&mut self) {}
    #[inline(always)]
    fn update(
        &mut self,
        _: &Model<T, N>,
        _: &mut Data<T, N>,
        _: &SVector<T, N>,
        _: &SVector<T, N>,
        _: &SVector<T, N>,
        _: T,
    ) -> Option<Collision> {
        None
    }
    #[inline(always)]
    fn reaction(&self) -> Option<(Reaction, &SVector<T, N>, &SVector<T, N>)> {
        None
    }
    #[inline(always)]
    fn period(&self) -> Option<T> {
        None
    }
}

/// The observer and detector of a [`CollisionConfig`], with their state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionMonitor<T: Real, const N: usize> {
    config: CollisionConfig<T, N>,
    observer: ObserverState<T, N>,
    detector: DetectorState<N>,
    /// The posture at the detection.
    q_hit: Option<SVector<T, N>>,
}

impl<T: Real, const N: usize> CollisionMonitor<T, N> {
    /// A monitor of `config`, not started.
    pub fn new(config: CollisionConfig<T, N>) -> Self {
        Self { config, observer: ObserverState::new(), detector: DetectorState::new(), q_hit: None }
    }

    /// The configuration.
    pub fn config(&self) -> &CollisionConfig<T, N> {
        &self.config
    }

    /// The residual `r` (N m per joint): the estimated external joint torques.
    pub fn residual(&self) -> &SVector<T, N> {
        self.observer.residual()
    }

    /// The detection, once the detector has tripped (until the law re-engages).
    pub fn detected(&self) -> Option<Collision> {
        self.detector.tripped()
    }
}

impl<T: Real, const N: usize> ContactMonitor<T, N> for CollisionMonitor<T, N> {
    fn engage(&mut self) {
        self.observer.reset();
        self.detector.reset();
        self.q_hit = None;
    }

    fn gap(&mut self) {
        self.observer.reset();
    }

    // Out of line: inlined into the tick, the observer's recursion shares the law's registers
    // and stack frame, which costs a Cortex-M4F tick some 800 instructions of spills
    // (`cargo xtask firmware`, the contact image).
    #[inline(never)]
    fn update(
        &mut self,
        model: &Model<T, N>,
        data: &mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
        h: T,
    ) -> Option<Collision> {
        let c = &self.config;
        let dt = c.gains.dt();
        if !((h - dt).abs() <= dt * T::c(0.25)) {
            self.observer.reset();
        }
        let r = match self.observer.update(&c.gains, c.viscous, model, data, q, qd, tau) {
            Ok(r) => *r,
            // A state the model turns non-finite: no residual to trust, so an exceedance
            // (the detector's rule for a failed observer).
            Err(_) => SVector::repeat(T::c(f64::NAN)),
        };
        let hit = self.detector.update(&c.detector, &r);
        if hit.is_some() {
            self.q_hit = Some(*q);
        }
        hit
    }

    fn reaction(&self) -> Option<(Reaction, &SVector<T, N>, &SVector<T, N>)> {
        let q = self.q_hit.as_ref()?;
        Some((self.config.reaction, q, &self.config.torque_rate))
    }

    fn period(&self) -> Option<T> {
        Some(self.config.gains.dt())
    }
}

/// A monitor that may be off (`None`: as [`NoContact`]).
impl<T: Real, const N: usize, M: ContactMonitor<T, N>> ContactMonitor<T, N> for Option<M> {
    fn engage(&mut self) {
        if let Some(m) = self {
            m.engage();
        }
    }

    fn gap(&mut self) {
        if let Some(m) = self {
            m.gap();
        }
    }

    fn update(
        &mut self,
        model: &Model<T, N>,
        data: &mut Data<T, N>,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
        h: T,
    ) -> Option<Collision> {
        self.as_mut().and_then(|m| m.update(model, data, q, qd, tau, h))
    }

    fn reaction(&self) -> Option<(Reaction, &SVector<T, N>, &SVector<T, N>)> {
        self.as_ref().and_then(|m| m.reaction())
    }

    fn period(&self) -> Option<T> {
        self.as_ref().and_then(|m| m.period())
    }
}
