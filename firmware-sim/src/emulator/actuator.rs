//! Reduced model of a hydraulic joint actuator under local torque control.
//!
//! A hydraulic joint is torque-controlled by a fast local loop (servo valve, chamber
//! pressures, load cell) around which the task controller commands torque. Instead of the
//! full valve/pressure model (flow through the valve orifices, oil compressibility in the
//! chambers, piston motion) this emulator uses the reduced model a control engineer would
//! identify from a torque step response: the closed torque loop as a second-order low pass
//!
//! ```text
//! tau'' = w_n^2 (sat(tau_cmd) - tau) - 2 zeta w_n tau'
//! ```
//!
//! with `w_n = 2 pi f_bw` and `zeta = 1/sqrt 2`, so that `f_bw` is the -3 dB bandwidth, plus
//! the two limits that matter for a controller: the torque limit `|tau| <= tau_max` (supply
//! pressure times piston area and lever arm) and a slew-rate limit `|tau'| <= rate_max` (the
//! valve's maximum flow). Integrated exactly over each plant step (zero-order hold of the
//! command, closed-form transition matrix of the underdamped loop, `0 < zeta < 1`), then
//! the slew and torque limits are applied; so the loop's response does not depend on the
//! plant step.
//!
//! Sources: torque-loop bandwidths of a few tens of Hz are typical of hydraulic joints under
//! load-cell torque control (T. Boaventura et al., "Dynamic torque control of a hydraulic
//! quadruped robot", ICRA 2012, who also discuss the velocity feedback of the piston that
//! limits them); the reduced second-order form follows standard valve-controlled actuator
//! analysis (H. E. Merritt, *Hydraulic Control Systems*, 1967, ch. 6). No data of the Sarcos
//! Master Arm's own loops are public; the default parameters are in [`crate::emulator::config`].

/// Parameters of one actuator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorParams {
    /// -3 dB bandwidth of the closed torque loop (Hz).
    pub bandwidth_hz: f64,
    /// Damping ratio of the loop, in `(0, 1)` (1/sqrt 2 makes `bandwidth_hz` the -3 dB point).
    pub damping: f64,
    /// Torque limit (N m).
    pub tau_max: f64,
    /// Torque slew-rate limit (N m / s).
    pub rate_max: f64,
}

/// Exact zero-order-hold step of the loop `x' = A x + B c`, `x = (tau, tau')`, over `h`:
/// `x+ = Phi x + Gamma c` (closed form for `0 < zeta < 1`).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Zoh {
    phi: [[f64; 2]; 2],
    gamma: [f64; 2],
}

impl Zoh {
    fn new(p: &ActuatorParams, h: f64) -> Self {
        let wn = 2.0 * core::f64::consts::PI * p.bandwidth_hz;
        let z = p.damping.clamp(1e-3, 0.999);
        let (sigma, wd) = (z * wn, wn * libm::sqrt(1.0 - z * z));
        let (e, c, s) = (libm::exp(-sigma * h), libm::cos(wd * h), libm::sin(wd * h));
        let phi = [
            [e * (c + sigma / wd * s), e * s / wd],
            [-e * wn * wn / wd * s, e * (c - sigma / wd * s)],
        ];
        // (tau, tau') = (c, 0) is the fixed point: Gamma = (I - Phi) (1, 0).
        Self { phi, gamma: [1.0 - phi[0][0], -phi[1][0]] }
    }
}

/// State of `N` actuators: output torques and their rates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuators<const N: usize> {
    /// Parameters per joint.
    pub params: [ActuatorParams; N],
    /// Output torque (N m).
    pub tau: [f64; N],
    /// Output torque rate (N m / s).
    pub tau_dot: [f64; N],
    /// Transition matrices for the last step length.
    zoh: Option<(f64, [Zoh; N])>,
}

impl<const N: usize> Actuators<N> {
    /// Actuators at rest with output `tau0` (e.g. holding the arm against gravity).
    pub fn new(params: [ActuatorParams; N], tau0: [f64; N]) -> Self {
        let mut tau = tau0;
        for (t, p) in tau.iter_mut().zip(&params) {
            *t = t.clamp(-p.tau_max, p.tau_max);
        }
        Self { params, tau, tau_dot: [0.0; N], zoh: None }
    }

    /// Advances by `dt` under the command `cmd`; returns the output torques.
    pub fn step(&mut self, cmd: &[f64; N], dt: f64) -> &[f64; N] {
        let zoh = match self.zoh {
            Some((h, z)) if h == dt => z,
            _ => {
                let z = core::array::from_fn(|i| Zoh::new(&self.params[i], dt));
                self.zoh = Some((dt, z));
                z
            }
        };
        for i in 0..N {
            let p = &self.params[i];
            // A non-finite command is treated as zero: the valve cannot do anything else.
            let c = if cmd[i].is_finite() { cmd[i].clamp(-p.tau_max, p.tau_max) } else { 0.0 };
            let (f, g) = (&zoh[i].phi, &zoh[i].gamma);
            let (x, v) = (self.tau[i], self.tau_dot[i]);
            let x1 = f[0][0] * x + f[0][1] * v + g[0] * c;
            let v1 = f[1][0] * x + f[1][1] * v + g[1] * c;
            let dx = (x1 - x).clamp(-p.rate_max * dt, p.rate_max * dt);
            self.tau[i] = (x + dx).clamp(-p.tau_max, p.tau_max);
            self.tau_dot[i] = v1.clamp(-p.rate_max, p.rate_max);
        }
        &self.tau
    }
}
