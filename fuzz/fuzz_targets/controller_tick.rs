//! The task controllers' tick on arbitrary inputs: `q`, `qd`, the desired task state and
//! `dt`, finite or not, over a sequence of ticks (so that the controllers' internal state,
//! integrators and differentiators, is fuzzed too). Every tick must return finite torques
//! within the model's limits, in `f64` and `f32`.
#![no_main]
use fpu_real::Real;
use libfuzzer_sys::fuzz_target;
use nalgebra::SVector;
use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Data, Model};
use taskspace_control::{
    Config, ControllerKind, Desired, LoopTiming, Quat, TaskController, TickInput,
};
use taskspace_fuzz::Bytes;

const N: usize = 7;

fn input<T: Real>(b: &mut Bytes<'_>) -> (TickInput<T, N>, T) {
    let v = |x: [f64; N]| SVector::<T, N>::from_fn(|i, _| T::c(x[i]));
    let v3 = |x: [f64; 3]| nalgebra::Vector3::new(T::c(x[0]), T::c(x[1]), T::c(x[2]));
    let q = v(b.reals(1e-3));
    let qd = v(b.reals(1e-2));
    let d: [f64; 19] = b.reals(1e-4);
    let desired = Desired {
        p: v3([d[0], d[1], d[2]]),
        p_dot: v3([d[3], d[4], d[5]]),
        p_ddot: v3([d[6], d[7], d[8]]),
        quat: Quat::new(T::c(d[9]), T::c(d[10]), T::c(d[11]), T::c(d[12])),
        w: v3([d[13], d[14], d[15]]),
        w_dot: v3([d[16], d[17], d[18]]),
    };
    let dt = T::c(b.real(1e-5));
    (TickInput { q, qd, reference: desired }, dt)
}

fn run<T: Real, const M: usize>(kind: ControllerKind, low: bool, data: &[u8]) {
    let Ok(model) = Model::<T, N>::new(&SARCOS_MASTER_ARM) else { return };
    let mut b = Bytes::new(data);
    let q0 = SVector::<T, N>::from_fn(|i, _| T::c(b.real(1e-3)));
    let cfg = if low {
        Config::low(&model, &q0, &LoopTiming::builtin_hydraulic())
    } else {
        Config::high(&model, &q0, &LoopTiming::builtin_hydraulic())
    };
    // A non-finite rest posture is a configuration error, refused up front.
    let Ok(mut c) = TaskController::<T, N, M>::new(kind, cfg) else { return };
    let mut ws = Data::new();
    let (first, _) = input::<T>(&mut b);
    c.engage(&first.q, &first.qd);
    for _ in 0..64 {
        if b.is_empty() {
            break;
        }
        let (inp, dt) = input::<T>(&mut b);
        let out = c.tick(&model, &mut ws, &inp, dt);
        for i in 0..N {
            let t = out.tau[i];
            assert!(t.finite(), "{kind:?} M={M}: tau[{i}] = {t:?} for {inp:?}, dt {dt:?}");
            assert!(t.abs() <= model.tau_max()[i], "{kind:?}: |tau[{i}]| = {t:?} > limit");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&head, rest)) = data.split_first() else { return };
    let Some(kind) = ControllerKind::from_number(head % 8 + 1) else { return };
    let low = head & 0x10 != 0;
    match (head & 0x08 != 0, head & 0x20 != 0) {
        (false, false) => run::<f64, 3>(kind, low, rest),
        (true, false) => run::<f64, 6>(kind, low, rest),
        (false, true) => run::<f32, 3>(kind, low, rest),
        (true, true) => run::<f32, 6>(kind, low, rest),
    }
});
