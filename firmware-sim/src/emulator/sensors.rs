//! Emulated joint sensors and the host implementations of the `taskspace-hal` traits.
//!
//! Position: `q_meas = round((q + n) / res) * res`, `n ~ N(0, sigma_q^2)`: an absolute
//! encoder (or potentiometer behind an ADC) of resolution `res` with analogue noise before
//! the quantiser. Torque (load cells): `tau_meas = tau_act + N(0, sigma_tau^2)`, the actuator's
//! output torque, since the cell sits between piston and link. A resolution or standard
//! deviation of zero switches that effect off. Noise comes from the seeded streams of
//! [`crate::emulator::noise`], so one seed fixes every sample.
use crate::emulator::noise::{Rng, Stream};
use taskspace_hal::{ActuatorError, Actuators, Clock, SensorError, SensorReading, Sensors};

/// Sensor parameters (the same for every joint).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorParams {
    /// Position quantisation step (rad); 0 = none.
    pub resolution: f64,
    /// Position noise standard deviation before quantisation (rad); 0 = none.
    pub position_noise: f64,
    /// Whether the joints have load cells.
    pub load_cells: bool,
    /// Load-cell noise standard deviation (N m); 0 = none.
    pub torque_noise: f64,
}

/// The emulated sensor bus: holds the latest frame for the servo loop to read.
#[derive(Clone, Debug)]
pub struct SimSensors<const N: usize> {
    /// Parameters.
    pub params: SensorParams,
    rng_q: Rng,
    rng_tau: Rng,
    frame: SensorReading<f64, N>,
}

impl<const N: usize> SimSensors<N> {
    /// Sensors whose noise is drawn from the streams of `seed`.
    pub fn new(params: SensorParams, seed: u64) -> Self {
        Self {
            params,
            rng_q: Rng::stream(seed, Stream::Position),
            rng_tau: Rng::stream(seed, Stream::Torque),
            frame: SensorReading::default(),
        }
    }

    /// Samples the true joint positions and actuator torques at time `t_us`.
    pub fn sample(&mut self, q: &[f64; N], tau: &[f64; N], t_us: u64) {
        let p = self.params;
        for i in 0..N {
            let noisy = q[i] + p.position_noise * self.rng_q.gaussian();
            self.frame.q[i] = quantise(noisy, p.resolution);
            self.frame.tau_measured[i] =
                if p.load_cells { tau[i] + p.torque_noise * self.rng_tau.gaussian() } else { 0.0 };
        }
        self.frame.has_torque = p.load_cells;
        self.frame.valid = [true; N];
        self.frame.sequence = self.frame.sequence.wrapping_add(1);
        self.frame.timestamp_us = t_us;
    }

    /// The latest frame (what the next read returns).
    pub fn frame(&self) -> &SensorReading<f64, N> {
        &self.frame
    }

    /// Mutable access to the latest frame, for fault-injection tests.
    pub fn frame_mut(&mut self) -> &mut SensorReading<f64, N> {
        &mut self.frame
    }
}

/// `x` rounded to the nearest multiple of `res` (`res <= 0`: unchanged).
pub fn quantise(x: f64, res: f64) -> f64 {
    if res > 0.0 {
        libm::round(x / res) * res
    } else {
        x
    }
}

impl<const N: usize> Sensors<f64, N> for SimSensors<N> {
    fn read(&mut self) -> Result<SensorReading<f64, N>, SensorError> {
        if self.frame.sequence == 0 {
            Err(SensorError::NotReady)
        } else {
            Ok(self.frame)
        }
    }
}

/// The emulated valve drivers: keep the last command until the emulator applies it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimActuators<const N: usize> {
    /// The last command written (N m).
    pub command: [f64; N],
    /// Number of writes so far.
    pub writes: u64,
}

impl<const N: usize> Default for SimActuators<N> {
    fn default() -> Self {
        Self { command: [0.0; N], writes: 0 }
    }
}

impl<const N: usize> Actuators<f64, N> for SimActuators<N> {
    fn write(&mut self, tau: &[f64; N]) -> Result<(), ActuatorError> {
        self.command = *tau;
        self.writes += 1;
        Ok(())
    }
}

/// Emulated time, advanced by the emulator.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SimClock {
    /// Microseconds since the start of the run.
    pub t_us: u64,
}

impl Clock for SimClock {
    fn now_us(&self) -> u64 {
        self.t_us
    }
}
